//! Client commands: the raw packet (number and argument) and the typed commands the link
//! sends.

use super::frame::{MAX_PAYLOAD, encode_frame};
use crate::error::PacketError;

/// Argument type byte: a positive (or zero) integer follows.
pub const ARG_POSITIVE_INT: u8 = 0x3B;
/// Argument type byte: a negative integer follows (its magnitude).
pub const ARG_NEGATIVE_INT: u8 = 0x1B;
/// Argument type byte: a length-prefixed string follows.
pub const ARG_STRING: u8 = 0x2B;

/// The longest string argument: the payload holds the command, type and length bytes too.
pub const MAX_STRING: usize = MAX_PAYLOAD - 3;

/// A command's argument.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Argument {
    /// No argument.
    None,
    /// A signed 16-bit integer, sent as a sign in the type byte and a 2-byte magnitude.
    Int(i16),
    /// A string of at most [`MAX_STRING`] bytes.
    Str(Vec<u8>),
}

/// A client command as it is on the wire: a number and an argument.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ClientPacket {
    /// The command number.
    pub command: u8,
    /// Its argument.
    pub argument: Argument,
}

impl ClientPacket {
    /// The payload bytes: number, then the argument's type byte and data.
    pub fn payload(&self) -> Result<Vec<u8>, PacketError> {
        let mut payload = vec![self.command];
        match &self.argument {
            Argument::None => {}
            Argument::Int(value) => {
                let type_byte = if *value < 0 {
                    ARG_NEGATIVE_INT
                } else {
                    ARG_POSITIVE_INT
                };
                payload.push(type_byte);
                payload.extend_from_slice(&value.unsigned_abs().to_le_bytes());
            }
            Argument::Str(text) => {
                if text.len() > MAX_STRING {
                    return Err(PacketError::TooLong {
                        length: text.len() + 3,
                        max: MAX_PAYLOAD,
                    });
                }
                payload.push(ARG_STRING);
                // At most MAX_STRING = 195 bytes: fits the length byte.
                payload.push(text.len() as u8);
                payload.extend_from_slice(text);
            }
        }
        Ok(payload)
    }

    /// The whole packet, header to checksum.
    pub fn encode(&self) -> Result<Vec<u8>, PacketError> {
        encode_frame(&self.payload()?)
    }

    /// Parses a frame's payload.
    pub fn decode(payload: &[u8]) -> Result<Self, PacketError> {
        let (&command, rest) = payload.split_first().ok_or(PacketError::Empty)?;
        let argument = match rest {
            [] => Argument::None,
            [type_byte @ (ARG_POSITIVE_INT | ARG_NEGATIVE_INT), data @ ..] => {
                let [low, high] = data else {
                    return Err(PacketError::ArgumentLength {
                        command,
                        expected: 3,
                        found: rest.len(),
                    });
                };
                let magnitude = i32::from(u16::from_le_bytes([*low, *high]));
                let value = if *type_byte == ARG_NEGATIVE_INT {
                    -magnitude
                } else {
                    magnitude
                };
                let value = i16::try_from(value)
                    .map_err(|_| PacketError::IntegerOutOfRange { command, value })?;
                Argument::Int(value)
            }
            [ARG_STRING, length, text @ ..] => {
                if text.len() != usize::from(*length) {
                    return Err(PacketError::ArgumentLength {
                        command,
                        expected: usize::from(*length) + 2,
                        found: rest.len(),
                    });
                }
                Argument::Str(text.to_vec())
            }
            [ARG_STRING] => {
                return Err(PacketError::ArgumentLength {
                    command,
                    expected: 2,
                    found: 1,
                });
            }
            [type_byte, ..] => {
                return Err(PacketError::UnknownArgumentType {
                    command,
                    type_byte: *type_byte,
                });
            }
        };
        Ok(Self { command, argument })
    }
}

/// Which phase of the connection a packet is read in: the same bytes mean SYNC1 during the
/// handshake and OPEN after it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// The SYNC0-SYNC1-SYNC2 handshake.
    Sync,
    /// After the handshake.
    Connected,
}

/// Command numbers (Pioneer operations manual).
mod number {
    pub(super) const SYNC0: u8 = 0;
    pub(super) const SYNC1: u8 = 1;
    pub(super) const SYNC2: u8 = 2;
    pub(super) const PULSE: u8 = 0;
    pub(super) const OPEN: u8 = 1;
    pub(super) const CLOSE: u8 = 2;
    pub(super) const ENABLE: u8 = 4;
    pub(super) const VEL: u8 = 11;
    pub(super) const RVEL: u8 = 21;
}

/// The commands the link sends.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Command {
    /// Handshake step 0.
    Sync0,
    /// Handshake step 1.
    Sync1,
    /// Handshake step 2; the server answers with its name, class and subclass.
    Sync2,
    /// Keep-alive: resets the server's watchdog.
    Pulse,
    /// Start the controller (after the handshake).
    Open,
    /// Close the connection; the robot stops.
    Close,
    /// Enable (`true`) or disable the motors.
    Enable(bool),
    /// Translational velocity, mm/s, positive forward.
    Vel(i16),
    /// Rotational velocity, deg/s, positive counter-clockwise.
    RVel(i16),
}

impl Command {
    /// The phase this command is sent in.
    pub fn phase(&self) -> Phase {
        match self {
            Self::Sync0 | Self::Sync1 | Self::Sync2 => Phase::Sync,
            _ => Phase::Connected,
        }
    }

    /// The wire form.
    pub fn to_packet(&self) -> ClientPacket {
        let (command, argument) = match *self {
            Self::Sync0 => (number::SYNC0, Argument::None),
            Self::Sync1 => (number::SYNC1, Argument::None),
            Self::Sync2 => (number::SYNC2, Argument::None),
            Self::Pulse => (number::PULSE, Argument::None),
            Self::Open => (number::OPEN, Argument::None),
            Self::Close => (number::CLOSE, Argument::None),
            Self::Enable(on) => (number::ENABLE, Argument::Int(i16::from(on))),
            Self::Vel(mm_per_s) => (number::VEL, Argument::Int(mm_per_s)),
            Self::RVel(deg_per_s) => (number::RVEL, Argument::Int(deg_per_s)),
        };
        ClientPacket { command, argument }
    }

    /// The whole packet, header to checksum. Typed commands always fit.
    pub fn encode(&self) -> Vec<u8> {
        // A typed command's payload is at most 4 bytes, so framing cannot fail.
        self.to_packet().encode().unwrap_or_default()
    }

    /// Reads a packet as a typed command in `phase`.
    pub fn from_packet(packet: &ClientPacket, phase: Phase) -> Result<Self, PacketError> {
        let unknown = PacketError::UnknownCommand {
            command: packet.command,
        };
        Ok(match (phase, packet.command, &packet.argument) {
            (Phase::Sync, number::SYNC0, Argument::None) => Self::Sync0,
            (Phase::Sync, number::SYNC1, Argument::None) => Self::Sync1,
            (Phase::Sync, number::SYNC2, Argument::None) => Self::Sync2,
            (Phase::Connected, number::PULSE, Argument::None) => Self::Pulse,
            (Phase::Connected, number::OPEN, Argument::None) => Self::Open,
            (Phase::Connected, number::CLOSE, Argument::None) => Self::Close,
            (Phase::Connected, number::ENABLE, Argument::Int(value @ (0 | 1))) => {
                Self::Enable(*value == 1)
            }
            (Phase::Connected, number::VEL, Argument::Int(value)) => Self::Vel(*value),
            (Phase::Connected, number::RVEL, Argument::Int(value)) => Self::RVel(*value),
            _ => return Err(unknown),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(command: Command, bytes: &[u8]) {
        assert_eq!(command.encode(), bytes, "{command:?}");
    }

    #[test]
    fn documented_byte_layouts() {
        check(Command::Sync0, &[0xFA, 0xFB, 3, 0, 0x00, 0x00]);
        check(Command::Sync2, &[0xFA, 0xFB, 3, 2, 0x00, 0x02]);
        // ENABLE 1: count 6, payload 04 3B 01 00, checksum 0x043B + 0x0100 = 0x053B.
        check(
            Command::Enable(true),
            &[0xFA, 0xFB, 6, 4, 0x3B, 1, 0, 0x05, 0x3B],
        );
        // VEL -300 mm/s: negative type, magnitude 300 = 0x012C low byte first.
        check(
            Command::Vel(-300),
            &[
                0xFA,
                0xFB,
                6,
                11,
                0x1B,
                0x2C,
                0x01,
                0x0B + 0x2C,
                0x1B + 0x01,
            ],
        );
    }

    #[test]
    fn the_most_negative_integer_round_trips_and_a_larger_positive_does_not_fit() {
        let packet = ClientPacket {
            command: 11,
            argument: Argument::Int(i16::MIN),
        };
        assert_eq!(ClientPacket::decode(&packet.payload().unwrap()), Ok(packet));
        assert_eq!(
            ClientPacket::decode(&[11, ARG_POSITIVE_INT, 0x00, 0x80]),
            Err(PacketError::IntegerOutOfRange {
                command: 11,
                value: 32768
            })
        );
    }

    #[test]
    fn malformed_arguments_name_the_command() {
        assert_eq!(
            ClientPacket::decode(&[21, 0x4B, 0]),
            Err(PacketError::UnknownArgumentType {
                command: 21,
                type_byte: 0x4B
            })
        );
        assert_eq!(
            ClientPacket::decode(&[21, ARG_POSITIVE_INT, 0]),
            Err(PacketError::ArgumentLength {
                command: 21,
                expected: 3,
                found: 2
            })
        );
        assert_eq!(
            ClientPacket::decode(&[40, ARG_STRING, 3, b'a']),
            Err(PacketError::ArgumentLength {
                command: 40,
                expected: 5,
                found: 3
            })
        );
    }
}
