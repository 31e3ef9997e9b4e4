//! Packet framing: encoding one frame, and the streaming decoder that finds checksummed
//! frames in a byte stream, skipping and counting everything else. It never panics.

use super::checksum::checksum;
use crate::error::PacketError;

/// The two header bytes of every packet.
pub const HEADER: [u8; 2] = [0xFA, 0xFB];

/// The largest byte count: "must be less than 201" (Pioneer manuals).
pub const MAX_BYTE_COUNT: usize = 200;

/// The largest payload one packet carries: the count less the 2 checksum bytes.
pub const MAX_PAYLOAD: usize = MAX_BYTE_COUNT - 2;

/// The smallest byte count: one payload byte (a command or packet type) and the checksum.
const MIN_BYTE_COUNT: usize = 3;

/// Frames `payload`: header, byte count, payload, checksum (high byte first).
pub fn encode_frame(payload: &[u8]) -> Result<Vec<u8>, PacketError> {
    if payload.is_empty() {
        return Err(PacketError::Empty);
    }
    if payload.len() > MAX_PAYLOAD {
        return Err(PacketError::TooLong {
            length: payload.len(),
            max: MAX_PAYLOAD,
        });
    }
    let mut bytes = Vec::with_capacity(payload.len() + 5);
    bytes.extend_from_slice(&HEADER);
    // MAX_PAYLOAD + 2 = 200 fits a byte.
    bytes.push((payload.len() + 2) as u8);
    bytes.extend_from_slice(payload);
    bytes.extend_from_slice(&checksum(payload).to_be_bytes());
    Ok(bytes)
}

/// What the decoder has seen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DecoderStats {
    /// Frames with a good checksum, handed out.
    pub frames: u64,
    /// Frames whose checksum did not match; their header was skipped.
    pub bad_checksum: u64,
    /// Headers with a byte count below 3 (no room for a payload byte and the checksum).
    pub short: u64,
    /// Headers with a byte count above [`MAX_BYTE_COUNT`].
    pub oversized: u64,
    /// Bytes skipped while looking for a header.
    pub garbage_bytes: u64,
}

/// A streaming frame decoder: push bytes as they arrive, take frames out.
///
/// On a bad checksum, a short or an oversized count, only the header is dropped and the
/// search resumes after it, so a real packet that started inside a corrupt one is still
/// found. The buffer never holds more than one incomplete frame beyond what was pushed.
#[derive(Clone, Debug, Default)]
pub struct FrameDecoder {
    buffer: Vec<u8>,
    stats: DecoderStats,
}

impl FrameDecoder {
    /// An empty decoder.
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends bytes read from the stream.
    pub fn push(&mut self, bytes: &[u8]) {
        self.buffer.extend_from_slice(bytes);
    }

    /// The counts so far.
    pub fn stats(&self) -> DecoderStats {
        self.stats
    }

    /// Bytes held, waiting for the rest of a frame.
    pub fn buffered(&self) -> usize {
        self.buffer.len()
    }

    /// The next complete frame's payload with a good checksum, or `None` when more bytes are
    /// needed.
    pub fn next_frame(&mut self) -> Option<Vec<u8>> {
        loop {
            // Skip to the next header; keep a trailing 0xFA, which may start one.
            let start = self
                .buffer
                .windows(2)
                .position(|w| w == HEADER)
                .unwrap_or_else(|| {
                    if self.buffer.last() == Some(&HEADER[0]) {
                        self.buffer.len() - 1
                    } else {
                        self.buffer.len()
                    }
                });
            if start > 0 {
                self.stats.garbage_bytes += start as u64;
                self.buffer.drain(..start);
            }
            let count = usize::from(*self.buffer.get(2)?);
            if count < MIN_BYTE_COUNT {
                self.stats.short += 1;
                self.buffer.drain(..2);
                continue;
            }
            if count > MAX_BYTE_COUNT {
                self.stats.oversized += 1;
                self.buffer.drain(..2);
                continue;
            }
            let end = 3 + count;
            if self.buffer.len() < end {
                return None;
            }
            let payload = &self.buffer[3..end - 2];
            let sent = u16::from_be_bytes([self.buffer[end - 2], self.buffer[end - 1]]);
            if checksum(payload) != sent {
                self.stats.bad_checksum += 1;
                self.buffer.drain(..2);
                continue;
            }
            let payload = payload.to_vec();
            self.buffer.drain(..end);
            self.stats.frames += 1;
            return Some(payload);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decode_all(bytes: &[u8]) -> (Vec<Vec<u8>>, DecoderStats) {
        let mut decoder = FrameDecoder::new();
        decoder.push(bytes);
        let frames = std::iter::from_fn(|| decoder.next_frame()).collect();
        (frames, decoder.stats())
    }

    #[test]
    fn sync0_is_the_documented_bytes() {
        assert_eq!(
            encode_frame(&[0]).unwrap(),
            vec![0xFA, 0xFB, 0x03, 0x00, 0x00, 0x00]
        );
        assert_eq!(
            encode_frame(&[1]).unwrap(),
            vec![0xFA, 0xFB, 0x03, 0x01, 0x00, 0x01]
        );
    }

    #[test]
    fn garbage_before_and_between_frames_is_counted() {
        let mut bytes = vec![0x00, 0xFA, 0x17];
        bytes.extend(encode_frame(&[4, 0x3B, 1, 0]).unwrap());
        bytes.extend([0xFB, 0xFB]);
        bytes.extend(encode_frame(&[2]).unwrap());
        let (frames, stats) = decode_all(&bytes);
        assert_eq!(frames, vec![vec![4, 0x3B, 1, 0], vec![2]]);
        assert_eq!(stats.garbage_bytes, 5);
        assert_eq!(stats.frames, 2);
    }

    #[test]
    fn bad_checksum_is_skipped_and_a_frame_inside_it_is_found() {
        let inner = encode_frame(&[11, 0x3B, 0x64, 0x00]).unwrap();
        // A frame claiming 9 bytes whose body holds a whole good frame, checksum wrong.
        let mut bytes = vec![0xFA, 0xFB, 9];
        bytes.extend(&inner);
        bytes.extend([0xAA, 0xBB]);
        let (frames, stats) = decode_all(&bytes);
        assert_eq!(frames, vec![vec![11, 0x3B, 0x64, 0x00]]);
        assert_eq!(stats.bad_checksum, 1);
    }

    #[test]
    fn short_and_oversized_counts_are_skipped() {
        let mut bytes = vec![0xFA, 0xFB, 2, 0xFA, 0xFB, 201];
        bytes.extend(encode_frame(&[0]).unwrap());
        let (frames, stats) = decode_all(&bytes);
        assert_eq!(frames, vec![vec![0]]);
        assert_eq!((stats.short, stats.oversized), (1, 1));
    }

    #[test]
    fn a_frame_split_across_pushes_is_decoded_once_complete() {
        let frame = encode_frame(&[21, 0x1B, 10, 0]).unwrap();
        let mut decoder = FrameDecoder::new();
        for byte in &frame[..frame.len() - 1] {
            decoder.push(&[*byte]);
            assert_eq!(decoder.next_frame(), None);
        }
        decoder.push(&frame[frame.len() - 1..]);
        assert_eq!(decoder.next_frame(), Some(vec![21, 0x1B, 10, 0]));
        assert_eq!(decoder.stats().garbage_bytes, 0);
    }

    #[test]
    fn payloads_too_long_or_empty_are_refused() {
        assert_eq!(encode_frame(&[]), Err(PacketError::Empty));
        assert_eq!(
            encode_frame(&[0; MAX_PAYLOAD + 1]),
            Err(PacketError::TooLong {
                length: MAX_PAYLOAD + 1,
                max: MAX_PAYLOAD
            })
        );
        assert!(encode_frame(&[0; MAX_PAYLOAD]).is_ok());
    }
}
