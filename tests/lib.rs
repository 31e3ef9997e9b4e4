//! Helpers shared by the workspace integration tests.

use serde_json::Value;

/// `value` with every number rounded to `digits` decimals, so snapshots do not depend on the
/// last bits of a floating-point sum.
pub fn rounded(value: Value, digits: i32) -> Value {
    match value {
        Value::Number(n) => match n.as_f64() {
            Some(x) if !n.is_i64() && !n.is_u64() => {
                let scale = 10f64.powi(digits);
                let r = (x * scale).round() / scale;
                serde_json::Number::from_f64(if r == 0.0 { 0.0 } else { r })
                    .map_or(Value::Null, Value::Number)
            }
            _ => Value::Number(n),
        },
        Value::Array(items) => {
            Value::Array(items.into_iter().map(|v| rounded(v, digits)).collect())
        }
        Value::Object(map) => Value::Object(
            map.into_iter()
                .map(|(k, v)| (k, rounded(v, digits)))
                .collect(),
        ),
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_keeps_integers_and_structure() {
        let v = serde_json::json!({"a": [1.23456789, 2, null], "b": -0.0000001});
        assert_eq!(
            rounded(v, 4),
            serde_json::json!({"a": [1.2346, 2, null], "b": 0.0})
        );
    }
}
