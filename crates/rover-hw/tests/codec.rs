//! Property tests of the Pioneer codec: every command and packet round-trips, and the
//! decoder survives any byte stream.

use proptest::prelude::*;
use uavplan_rover_hw::protocol::{
    Argument, ClientPacket, Command, FrameDecoder, ServerPacket, Sip, encode_frame,
};

fn command() -> impl Strategy<Value = Command> {
    prop_oneof![
        Just(Command::Sync0),
        Just(Command::Sync1),
        Just(Command::Sync2),
        Just(Command::Pulse),
        Just(Command::Open),
        Just(Command::Close),
        any::<bool>().prop_map(Command::Enable),
        any::<i16>().prop_map(Command::Vel),
        any::<i16>().prop_map(Command::RVel),
    ]
}

fn argument() -> impl Strategy<Value = Argument> {
    prop_oneof![
        Just(Argument::None),
        any::<i16>().prop_map(Argument::Int),
        prop::collection::vec(any::<u8>(), 0..=195).prop_map(Argument::Str),
    ]
}

fn sip() -> impl Strategy<Value = Sip> {
    (
        (
            0u8..16,
            0u16..0x8000,
            0u16..0x8000,
            any::<i16>(),
            any::<i16>(),
            any::<i16>(),
        ),
        (
            any::<u8>(),
            any::<u16>(),
            any::<i16>(),
            any::<u16>(),
            any::<u8>(),
        ),
        prop::collection::vec((any::<u8>(), any::<u16>()), 0..20),
        prop::collection::vec(any::<u8>(), 0..40),
    )
        .prop_map(
            |(
                (motor_status, x, y, heading, left, right),
                (battery, stall, control, flags, compass),
                sonar,
                rest,
            )| Sip {
                motor_status,
                x,
                y,
                heading,
                left_velocity: left,
                right_velocity: right,
                battery,
                stall_and_bumpers: stall,
                control,
                flags,
                compass,
                sonar,
                rest,
            },
        )
}

fn decode_all(bytes: &[u8]) -> Vec<Vec<u8>> {
    let mut decoder = FrameDecoder::new();
    decoder.push(bytes);
    std::iter::from_fn(|| decoder.next_frame()).collect()
}

proptest! {
    #[test]
    fn every_command_round_trips(command in command()) {
        let frames = decode_all(&command.encode());
        prop_assert_eq!(frames.len(), 1);
        let packet = ClientPacket::decode(&frames[0]).unwrap();
        prop_assert_eq!(Command::from_packet(&packet, command.phase()), Ok(command));
    }

    #[test]
    fn every_client_packet_round_trips(number in any::<u8>(), argument in argument()) {
        let packet = ClientPacket { command: number, argument };
        let frames = decode_all(&packet.encode().unwrap());
        prop_assert_eq!(frames.len(), 1);
        prop_assert_eq!(ClientPacket::decode(&frames[0]), Ok(packet));
    }

    #[test]
    fn every_sip_round_trips(sip in sip()) {
        let packet = ServerPacket::Sip(sip);
        let frames = decode_all(&packet.encode().unwrap());
        prop_assert_eq!(ServerPacket::decode(&frames[0]), Ok(packet));
    }

    #[test]
    fn random_bytes_never_panic_and_every_byte_is_accounted_for(
        chunks in prop::collection::vec(prop::collection::vec(any::<u8>(), 0..300), 0..8),
    ) {
        let mut decoder = FrameDecoder::new();
        let mut pushed = 0u64;
        let mut in_frames = 0u64;
        for chunk in &chunks {
            decoder.push(chunk);
            pushed += chunk.len() as u64;
            while let Some(payload) = decoder.next_frame() {
                in_frames += payload.len() as u64 + 5;
                let _ = ClientPacket::decode(&payload);
                let _ = ServerPacket::decode(&payload);
            }
        }
        let stats = decoder.stats();
        let skipped = stats.garbage_bytes + 2 * (stats.short + stats.oversized + stats.bad_checksum);
        prop_assert_eq!(pushed, in_frames + skipped + decoder.buffered() as u64);
    }

    #[test]
    fn frames_between_garbage_are_all_found(
        pieces in prop::collection::vec(
            (prop::collection::vec(any::<u8>().prop_filter("no header start", |b| *b != 0xFA), 0..20),
             prop::collection::vec(any::<u8>(), 1..60)),
            1..10),
    ) {
        let mut bytes = Vec::new();
        let mut payloads = Vec::new();
        let mut garbage = 0u64;
        for (junk, payload) in &pieces {
            bytes.extend(junk);
            garbage += junk.len() as u64;
            bytes.extend(encode_frame(payload).unwrap());
            payloads.push(payload.clone());
        }
        let mut decoder = FrameDecoder::new();
        decoder.push(&bytes);
        let found: Vec<Vec<u8>> = std::iter::from_fn(|| decoder.next_frame()).collect();
        prop_assert_eq!(found, payloads);
        prop_assert_eq!(decoder.stats().garbage_bytes, garbage);
    }
}
