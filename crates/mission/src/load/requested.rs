//! What the value being read asked the parser for, recorded by [`Recording`]: the integer type
//! of an "Integer is out of bounds" (ron's message does not say which type's bounds), and
//! whether the value is the content of an `Option` (for a `Some` written oddly).

use serde::de::{
    DeserializeSeed, Deserializer, EnumAccess, MapAccess, SeqAccess, VariantAccess, Visitor,
};
use std::cell::Cell;
use std::fmt;

/// An integer type a value was read as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum IntegerType {
    I8,
    I16,
    I32,
    I64,
    I128,
    U8,
    U16,
    U32,
    U64,
    U128,
}

impl IntegerType {
    /// The type a literal's suffix names (`u8` in `300u8`).
    pub(super) fn of_suffix(suffix: &str) -> Option<Self> {
        Some(match suffix {
            "i8" => IntegerType::I8,
            "i16" => IntegerType::I16,
            "i32" => IntegerType::I32,
            "i64" => IntegerType::I64,
            "i128" => IntegerType::I128,
            "u8" => IntegerType::U8,
            "u16" => IntegerType::U16,
            "u32" => IntegerType::U32,
            "u64" => IntegerType::U64,
            "u128" => IntegerType::U128,
            _ => return None,
        })
    }

    /// The smallest and the largest value of the type, in decimal.
    pub(super) fn bounds(self) -> (String, String) {
        fn pair(min: impl ToString, max: impl ToString) -> (String, String) {
            (min.to_string(), max.to_string())
        }
        match self {
            IntegerType::I8 => pair(i8::MIN, i8::MAX),
            IntegerType::I16 => pair(i16::MIN, i16::MAX),
            IntegerType::I32 => pair(i32::MIN, i32::MAX),
            IntegerType::I64 => pair(i64::MIN, i64::MAX),
            IntegerType::I128 => pair(i128::MIN, i128::MAX),
            IntegerType::U8 => pair(0, u8::MAX),
            IntegerType::U16 => pair(0, u16::MAX),
            IntegerType::U32 => pair(0, u32::MAX),
            IntegerType::U64 => pair(0, u64::MAX),
            IntegerType::U128 => pair(0, u128::MAX),
        }
    }
}

/// The last value the parser was asked for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) struct Requested {
    /// Its integer type, when it was asked for as an integer.
    pub(super) integer: Option<IntegerType>,
    /// Whether it is the content of an `Option` (what `Some(...)` holds, or the bare value
    /// written for it).
    pub(super) in_option: bool,
}

/// A deserializer that passes every call to `inner` unchanged, and records in `last` what
/// each value asked for, so that after an error `last` says what the value at fault was
/// read as. Every deserializer it hands on (for the entries of a list, the fields of a
/// struct, the content of an option or a variant) records too.
pub(super) struct Recording<'r, D> {
    inner: D,
    last: &'r Cell<Requested>,
    in_option: bool,
}

impl<'r, D> Recording<'r, D> {
    pub(super) fn new(inner: D, last: &'r Cell<Requested>) -> Self {
        Recording {
            inner,
            last,
            in_option: false,
        }
    }

    fn record(&self, integer: Option<IntegerType>) {
        self.last.set(Requested {
            integer,
            in_option: self.in_option,
        });
    }

    fn visitor<V>(&self, inner: V) -> RecordingVisitor<'r, V> {
        RecordingVisitor {
            inner,
            last: self.last,
        }
    }
}

/// The deserializer's methods: record what the value was asked for as (an integer type, or
/// `None`), then pass the call on with its arguments and a recording visitor.
macro_rules! forward {
    ($($method:ident($($argument:ident: $type:ty),*) => $integer:expr),* $(,)?) => {$(
        fn $method<V: Visitor<'de>>(
            self,
            $($argument: $type,)*
            visitor: V,
        ) -> Result<V::Value, D::Error> {
            self.record($integer);
            let visitor = self.visitor(visitor);
            self.inner.$method($($argument,)* visitor)
        }
    )*};
}

impl<'de, D: Deserializer<'de>> Deserializer<'de> for Recording<'_, D> {
    type Error = D::Error;

    forward! {
        deserialize_any() => None,
        deserialize_bool() => None,
        deserialize_i8() => Some(IntegerType::I8),
        deserialize_i16() => Some(IntegerType::I16),
        deserialize_i32() => Some(IntegerType::I32),
        deserialize_i64() => Some(IntegerType::I64),
        deserialize_i128() => Some(IntegerType::I128),
        deserialize_u8() => Some(IntegerType::U8),
        deserialize_u16() => Some(IntegerType::U16),
        deserialize_u32() => Some(IntegerType::U32),
        deserialize_u64() => Some(IntegerType::U64),
        deserialize_u128() => Some(IntegerType::U128),
        deserialize_f32() => None,
        deserialize_f64() => None,
        deserialize_char() => None,
        deserialize_str() => None,
        deserialize_string() => None,
        deserialize_bytes() => None,
        deserialize_byte_buf() => None,
        deserialize_option() => None,
        deserialize_unit() => None,
        deserialize_seq() => None,
        deserialize_map() => None,
        deserialize_identifier() => None,
        deserialize_ignored_any() => None,
        deserialize_unit_struct(name: &'static str) => None,
        deserialize_newtype_struct(name: &'static str) => None,
        deserialize_tuple(len: usize) => None,
        deserialize_tuple_struct(name: &'static str, len: usize) => None,
        deserialize_struct(name: &'static str, fields: &'static [&'static str]) => None,
        deserialize_enum(name: &'static str, variants: &'static [&'static str]) => None,
    }

    fn is_human_readable(&self) -> bool {
        self.inner.is_human_readable()
    }
}

/// A visitor that hands its value's parts on through recording deserializers.
struct RecordingVisitor<'r, V> {
    inner: V,
    last: &'r Cell<Requested>,
}

/// The visits of a plain value: passed on unchanged.
macro_rules! visit {
    ($($method:ident($type:ty)),* $(,)?) => {$(
        fn $method<E: serde::de::Error>(self, value: $type) -> Result<V::Value, E> {
            self.inner.$method(value)
        }
    )*};
}

impl<'de, V: Visitor<'de>> Visitor<'de> for RecordingVisitor<'_, V> {
    type Value = V::Value;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.inner.expecting(f)
    }

    visit! {
        visit_bool(bool),
        visit_i8(i8),
        visit_i16(i16),
        visit_i32(i32),
        visit_i64(i64),
        visit_i128(i128),
        visit_u8(u8),
        visit_u16(u16),
        visit_u32(u32),
        visit_u64(u64),
        visit_u128(u128),
        visit_f32(f32),
        visit_f64(f64),
        visit_char(char),
        visit_str(&str),
        visit_borrowed_str(&'de str),
        visit_string(String),
        visit_bytes(&[u8]),
        visit_borrowed_bytes(&'de [u8]),
        visit_byte_buf(Vec<u8>),
    }

    fn visit_none<E: serde::de::Error>(self) -> Result<V::Value, E> {
        self.inner.visit_none()
    }

    fn visit_unit<E: serde::de::Error>(self) -> Result<V::Value, E> {
        self.inner.visit_unit()
    }

    fn visit_some<D: Deserializer<'de>>(self, content: D) -> Result<V::Value, D::Error> {
        self.inner.visit_some(Recording {
            inner: content,
            last: self.last,
            in_option: true,
        })
    }

    fn visit_newtype_struct<D: Deserializer<'de>>(self, content: D) -> Result<V::Value, D::Error> {
        self.inner
            .visit_newtype_struct(Recording::new(content, self.last))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<V::Value, A::Error> {
        self.inner.visit_seq(RecordingAccess {
            inner: seq,
            last: self.last,
        })
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<V::Value, A::Error> {
        self.inner.visit_map(RecordingAccess {
            inner: map,
            last: self.last,
        })
    }

    fn visit_enum<A: EnumAccess<'de>>(self, data: A) -> Result<V::Value, A::Error> {
        self.inner.visit_enum(RecordingAccess {
            inner: data,
            last: self.last,
        })
    }
}

/// A list's entries, a map's keys and values, an enum's variant: each read through a
/// recording deserializer.
struct RecordingAccess<'r, A> {
    inner: A,
    last: &'r Cell<Requested>,
}

impl<'r, A> RecordingAccess<'r, A> {
    fn seed<S>(&self, inner: S) -> RecordingSeed<'r, S> {
        RecordingSeed {
            inner,
            last: self.last,
        }
    }
}

impl<'de, A: SeqAccess<'de>> SeqAccess<'de> for RecordingAccess<'_, A> {
    type Error = A::Error;

    fn next_element_seed<T: DeserializeSeed<'de>>(
        &mut self,
        seed: T,
    ) -> Result<Option<T::Value>, A::Error> {
        let seed = self.seed(seed);
        self.inner.next_element_seed(seed)
    }

    fn size_hint(&self) -> Option<usize> {
        self.inner.size_hint()
    }
}

impl<'de, A: MapAccess<'de>> MapAccess<'de> for RecordingAccess<'_, A> {
    type Error = A::Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, A::Error> {
        let seed = self.seed(seed);
        self.inner.next_key_seed(seed)
    }

    fn next_value_seed<T: DeserializeSeed<'de>>(&mut self, seed: T) -> Result<T::Value, A::Error> {
        let seed = self.seed(seed);
        self.inner.next_value_seed(seed)
    }

    fn size_hint(&self) -> Option<usize> {
        self.inner.size_hint()
    }
}

impl<'de, 'r, A: EnumAccess<'de>> EnumAccess<'de> for RecordingAccess<'r, A> {
    type Error = A::Error;
    type Variant = RecordingAccess<'r, A::Variant>;

    fn variant_seed<T: DeserializeSeed<'de>>(
        self,
        seed: T,
    ) -> Result<(T::Value, Self::Variant), A::Error> {
        let last = self.last;
        let seed = self.seed(seed);
        let (value, variant) = self.inner.variant_seed(seed)?;
        Ok((
            value,
            RecordingAccess {
                inner: variant,
                last,
            },
        ))
    }
}

impl<'de, A: VariantAccess<'de>> VariantAccess<'de> for RecordingAccess<'_, A> {
    type Error = A::Error;

    fn unit_variant(self) -> Result<(), A::Error> {
        self.inner.unit_variant()
    }

    fn newtype_variant_seed<T: DeserializeSeed<'de>>(self, seed: T) -> Result<T::Value, A::Error> {
        let seed = self.seed(seed);
        self.inner.newtype_variant_seed(seed)
    }

    fn tuple_variant<V: Visitor<'de>>(self, len: usize, visitor: V) -> Result<V::Value, A::Error> {
        let visitor = RecordingVisitor {
            inner: visitor,
            last: self.last,
        };
        self.inner.tuple_variant(len, visitor)
    }

    fn struct_variant<V: Visitor<'de>>(
        self,
        fields: &'static [&'static str],
        visitor: V,
    ) -> Result<V::Value, A::Error> {
        let visitor = RecordingVisitor {
            inner: visitor,
            last: self.last,
        };
        self.inner.struct_variant(fields, visitor)
    }
}

/// A seed that reads its value through a recording deserializer.
struct RecordingSeed<'r, S> {
    inner: S,
    last: &'r Cell<Requested>,
}

impl<'de, S: DeserializeSeed<'de>> DeserializeSeed<'de> for RecordingSeed<'_, S> {
    type Value = S::Value;

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<S::Value, D::Error> {
        self.inner
            .deserialize(Recording::new(deserializer, self.last))
    }
}
