//! Every decoder on arbitrary bytes: none may panic, and what decodes must
//! be consistent.  The first input byte picks the motor preset and the
//! frame's CAN id; the rest is the payload, of any length.

#![no_main]

use canbus::protocol::{
    PRESETS, Special, decode_command, decode_reply, decode_reply_from, decode_request,
    encode_command,
};
use canbus::{BusMap, Frame};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|input: &[u8]| {
    let Some((&sel, data)) = input.split_first() else {
        return;
    };
    let ranges = &PRESETS[usize::from(sel) % PRESETS.len()].ranges;
    let _ = Special::from_bytes(data);
    let _ = decode_request(data, ranges);
    let _ = decode_reply_from(data, sel, ranges);
    if let Ok(r) = decode_reply(data, ranges) {
        assert!(data.len() == 6 || data.len() == 8);
        assert!(ranges.p.contains(r.p) && ranges.v.contains(r.v) && ranges.t.contains(r.t));
    }
    match decode_command(data, ranges) {
        Ok(c) => {
            assert_eq!(data.len(), 8);
            assert!(encode_command(&c, ranges).clamps.is_empty());
        }
        Err(_) => assert_ne!(data.len(), 8),
    }
    if let Ok(frame) = Frame::new(u16::from(sel) & 0x0F, data) {
        let _ = map().decode_reply(&frame);
    }
});

fn map() -> &'static BusMap {
    static MAP: std::sync::OnceLock<BusMap> = std::sync::OnceLock::new();
    MAP.get_or_init(|| {
        BusMap::parse(
            include_str!("../../../../models/can.toml"),
            "models/can.toml".as_ref(),
        )
        .expect("models/can.toml is valid")
    })
}
