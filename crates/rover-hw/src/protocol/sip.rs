//! Server packets: the SYNC echoes of the handshake and the server information packet (SIP)
//! that carries the robot's pose.

use super::frame::{MAX_PAYLOAD, encode_frame};
use crate::error::PacketError;

/// Angular units of the SIP's heading: 4096 per turn (AngleConvFactor 0.001534 rad).
pub const HEADING_UNITS_PER_TURN: i32 = 4096;

/// XPOS and YPOS keep their 15 least significant bits and roll over.
pub const POSITION_MASK: u16 = 0x7FFF;

/// The SIP's fixed fields, type byte to sonar count.
pub const SIP_FIXED_LENGTH: usize = 20;

/// A standard server information packet (Pioneer 2/3, AROS/P2OS layout).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Sip {
    /// The low nibble of the type byte `0x3S`: 2 motors stopped, 3 moving (others: no power
    /// and firmware-specific states).
    pub motor_status: u8,
    /// XPOS: encoder-integrated x, mm (15 bits, rolls over).
    pub x: u16,
    /// YPOS: encoder-integrated y, mm (15 bits, rolls over).
    pub y: u16,
    /// THPOS: heading in 4096ths of a turn.
    pub heading: i16,
    /// Left wheel velocity, mm/s.
    pub left_velocity: i16,
    /// Right wheel velocity, mm/s.
    pub right_velocity: i16,
    /// Battery charge in tenths of a volt.
    pub battery: u8,
    /// Motor stall and bumper bits.
    pub stall_and_bumpers: u16,
    /// The heading servo's set point, 4096ths of a turn.
    pub control: i16,
    /// Status flags.
    pub flags: u16,
    /// Compass heading in 2-degree units.
    pub compass: u8,
    /// New sonar readings: disc number and range.
    pub sonar: Vec<(u8, u16)>,
    /// Whatever follows the sonar readings (gripper, I/O ports, later firmware's additions),
    /// kept verbatim.
    pub rest: Vec<u8>,
}

impl Sip {
    /// The payload bytes. Integers go low byte first.
    pub fn payload(&self) -> Result<Vec<u8>, PacketError> {
        let mut payload =
            Vec::with_capacity(SIP_FIXED_LENGTH + 3 * self.sonar.len() + self.rest.len());
        payload.push(0x30 | (self.motor_status & 0x0F));
        payload.extend_from_slice(&(self.x & POSITION_MASK).to_le_bytes());
        payload.extend_from_slice(&(self.y & POSITION_MASK).to_le_bytes());
        payload.extend_from_slice(&self.heading.to_le_bytes());
        payload.extend_from_slice(&self.left_velocity.to_le_bytes());
        payload.extend_from_slice(&self.right_velocity.to_le_bytes());
        payload.push(self.battery);
        payload.extend_from_slice(&self.stall_and_bumpers.to_le_bytes());
        payload.extend_from_slice(&self.control.to_le_bytes());
        payload.extend_from_slice(&self.flags.to_le_bytes());
        payload.push(self.compass);
        let count = u8::try_from(self.sonar.len()).map_err(|_| PacketError::TooLong {
            length: self.sonar.len(),
            max: MAX_PAYLOAD,
        })?;
        payload.push(count);
        for (disc, range) in &self.sonar {
            payload.push(*disc);
            payload.extend_from_slice(&range.to_le_bytes());
        }
        payload.extend_from_slice(&self.rest);
        Ok(payload)
    }

    /// The whole packet.
    pub fn encode(&self) -> Result<Vec<u8>, PacketError> {
        encode_frame(&self.payload()?)
    }

    /// Parses a payload whose type byte is `0x3S`.
    pub fn decode(payload: &[u8]) -> Result<Self, PacketError> {
        if payload.len() < SIP_FIXED_LENGTH {
            return Err(PacketError::SipTooShort {
                expected: SIP_FIXED_LENGTH,
                found: payload.len(),
            });
        }
        let u16_at = |i: usize| u16::from_le_bytes([payload[i], payload[i + 1]]);
        let i16_at = |i: usize| i16::from_le_bytes([payload[i], payload[i + 1]]);
        let sonar_count = usize::from(payload[19]);
        let sonar_end = SIP_FIXED_LENGTH + 3 * sonar_count;
        if payload.len() < sonar_end {
            return Err(PacketError::SipTooShort {
                expected: sonar_end,
                found: payload.len(),
            });
        }
        let sonar = payload[SIP_FIXED_LENGTH..sonar_end]
            .chunks_exact(3)
            .map(|reading| (reading[0], u16::from_le_bytes([reading[1], reading[2]])))
            .collect();
        Ok(Self {
            motor_status: payload[0] & 0x0F,
            x: u16_at(1) & POSITION_MASK,
            y: u16_at(3) & POSITION_MASK,
            heading: i16_at(5),
            left_velocity: i16_at(7),
            right_velocity: i16_at(9),
            battery: payload[11],
            stall_and_bumpers: u16_at(12),
            control: i16_at(14),
            flags: u16_at(16),
            compass: payload[18],
            sonar,
            rest: payload[sonar_end..].to_vec(),
        })
    }

    /// The heading in radians, counter-clockwise from +x.
    pub fn heading_radians(&self) -> f64 {
        f64::from(self.heading) * std::f64::consts::TAU / f64::from(HEADING_UNITS_PER_TURN)
    }

    /// Forward speed, the mean of the wheel velocities, in m/s.
    pub fn speed(&self) -> f64 {
        (f64::from(self.left_velocity) + f64::from(self.right_velocity)) / 2000.0
    }
}

/// A packet from the robot.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ServerPacket {
    /// The echo of SYNC `step` (0, 1 or 2); SYNC2's carries the robot's name, class and
    /// subclass as NUL-terminated strings in `rest`.
    SyncReply {
        /// The handshake step echoed.
        step: u8,
        /// The bytes after the step.
        rest: Vec<u8>,
    },
    /// A server information packet.
    Sip(Sip),
    /// Any other packet type (configuration, encoder, I/O packets...), kept verbatim.
    Other {
        /// The type byte.
        kind: u8,
        /// The bytes after it.
        rest: Vec<u8>,
    },
}

impl ServerPacket {
    /// Parses a frame's payload.
    pub fn decode(payload: &[u8]) -> Result<Self, PacketError> {
        let (&kind, rest) = payload.split_first().ok_or(PacketError::Empty)?;
        Ok(match kind {
            0..=2 => Self::SyncReply {
                step: kind,
                rest: rest.to_vec(),
            },
            0x30..=0x3F => Self::Sip(Sip::decode(payload)?),
            _ => Self::Other {
                kind,
                rest: rest.to_vec(),
            },
        })
    }

    /// The payload bytes.
    pub fn payload(&self) -> Result<Vec<u8>, PacketError> {
        Ok(match self {
            Self::SyncReply { step, rest } | Self::Other { kind: step, rest } => {
                let mut payload = vec![*step];
                payload.extend_from_slice(rest);
                payload
            }
            Self::Sip(sip) => sip.payload()?,
        })
    }

    /// The whole packet.
    pub fn encode(&self) -> Result<Vec<u8>, PacketError> {
        encode_frame(&self.payload()?)
    }
}
