//! The Pioneer client-server protocol that ARIA speaks to a Pioneer 2/3's AROS/P2OS firmware
//! and to the MobileSim simulator: framing, checksum, client commands and server
//! information packets.
//!
//! Written from the public facts of the Pioneer operations manuals (no code copied):
//! - a packet is `0xFA 0xFB`, a byte count, the payload, and a 2-byte checksum; the count
//!   is the payload's length plus 2 (the checksum) and must be less than 201;
//! - the checksum ([`checksum()`]) sums the payload as successive big-endian 16-bit words
//!   into 16 bits, XORs in an odd last byte, and is sent high byte first;
//! - a client command payload is the command number and an optional argument, introduced
//!   by a type byte: `0x3B` a positive integer, `0x1B` a negative integer (both followed by
//!   the magnitude as 2 bytes, low byte first), `0x2B` a string (a length byte, then the
//!   bytes);
//! - commands: SYNC0/1/2 = 0/1/2 in the handshake, and after it PULSE = 0, OPEN = 1,
//!   CLOSE = 2, ENABLE = 4 (int 1 or 0), VEL = 11 (mm/s), RVEL = 21 (deg/s);
//! - the server answers each SYNC by echoing it, SYNC2's echo followed by the robot's name,
//!   class and subclass as NUL-terminated strings; once open it sends a server information
//!   packet (SIP, type `0x3S`, S the motor status) every 100 ms by default, carrying the
//!   15-bit wrapping encoder position, the heading in 4096ths of a turn (AngleConvFactor
//!   0.001534 rad), the wheel velocities and more ([`sip`]);
//! - the firmware stops the robot when no command arrives for its watchdog time (about
//!   2 s), which is what PULSE is for.

pub mod checksum;
pub mod command;
pub mod frame;
pub mod sip;

pub use checksum::checksum;
pub use command::{Argument, ClientPacket, Command, Phase};
pub use frame::{DecoderStats, FrameDecoder, MAX_BYTE_COUNT, MAX_PAYLOAD, encode_frame};
pub use sip::{ServerPacket, Sip};
