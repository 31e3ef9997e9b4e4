//! The Pioneer packet checksum.

/// The checksum of a packet's payload (the bytes after the byte count, before the checksum):
/// successive byte pairs taken as big-endian 16-bit words and summed modulo 2^16, with an
/// odd last byte XOR'ed into the low byte. Sent high byte first.
pub fn checksum(payload: &[u8]) -> u16 {
    let mut pairs = payload.chunks_exact(2);
    let mut sum: u16 = 0;
    for pair in pairs.by_ref() {
        sum = sum.wrapping_add(u16::from_be_bytes([pair[0], pair[1]]));
    }
    if let [last] = pairs.remainder() {
        sum ^= u16::from(*last);
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::checksum;

    fn check(payload: &[u8], expected: u16) {
        assert_eq!(checksum(payload), expected, "payload {payload:02X?}");
    }

    #[test]
    fn known_packets() {
        // SYNC0 packet FA FB 03 00 00 00, SYNC1 FA FB 03 01 00 01, SYNC2 FA FB 03 02 00 02.
        check(&[0x00], 0x0000);
        check(&[0x01], 0x0001);
        check(&[0x02], 0x0002);
        // ENABLE 1: payload 04 3B 01 00, words 0x043B + 0x0100.
        check(&[0x04, 0x3B, 0x01, 0x00], 0x053B);
        // An odd last byte is XOR'ed in, not added.
        check(&[0x0B, 0x3B, 0x64], 0x0B3B ^ 0x0064);
        // Sums wrap at 16 bits.
        check(&[0xFF, 0xFF, 0x00, 0x02], 0x0001);
    }
}
