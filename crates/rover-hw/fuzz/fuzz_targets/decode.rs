//! Fuzz target: the Pioneer frame decoder and packet parsers on arbitrary bytes, pushed in
//! arbitrary chunks (`cargo +nightly fuzz run decode` in crates/rover-hw).
#![no_main]

use libfuzzer_sys::fuzz_target;
use uavplan_rover_hw::protocol::{ClientPacket, FrameDecoder, ServerPacket};

fuzz_target!(|data: &[u8]| {
    let mut decoder = FrameDecoder::new();
    // The first byte picks the chunk size, so splits across pushes are exercised too.
    let chunk = usize::from(data.first().copied().unwrap_or(1)).max(1);
    for piece in data.chunks(chunk) {
        decoder.push(piece);
        while let Some(payload) = decoder.next_frame() {
            let _ = ClientPacket::decode(&payload);
            let _ = ServerPacket::decode(&payload);
        }
    }
});
