//! Property tests of the codec: round trips within one quantisation step,
//! clamping, no field overflow for any input, and decoders that never panic
//! on arbitrary bytes (the fuzz target's property, in the ordinary test run).

use canbus::protocol::{
    Command, Field, KD_BITS, KP_BITS, MotorRanges, P_BITS, PRESETS, Range, Reply, Special, T_BITS,
    V_BITS, decode_command, decode_reply, decode_reply_from, decode_request, encode_command,
    encode_reply, float_to_uint,
};
use canbus::{BusMap, Frame};
use proptest::prelude::*;

fn ranges() -> impl Strategy<Value = MotorRanges> {
    (0..PRESETS.len()).prop_map(|i| PRESETS[i].ranges)
}

/// A value inside `r`, its edges included.
fn inside(r: Range) -> impl Strategy<Value = f32> {
    prop_oneof![
        Just(r.min),
        Just(r.max),
        (0.0f32..=1.0).prop_map(move |u| (r.min + u * (r.max - r.min)).clamp(r.min, r.max)),
    ]
}

/// Any f32 at all, with the special values well represented.
fn any_value() -> impl Strategy<Value = f32> {
    prop_oneof![
        Just(f32::NAN),
        Just(f32::INFINITY),
        Just(f32::NEG_INFINITY),
        Just(f32::MAX),
        Just(f32::MIN),
        -1e3f32..1e3,
        any::<f32>(),
    ]
}

/// The five fields of packed bytes, as the firmware unpacks them.
fn fields(d: &[u8; 8]) -> [u32; 5] {
    let b = |i: usize| u32::from(d[i]);
    [
        (b(0) << 8) | b(1),
        (b(2) << 4) | (b(3) >> 4),
        ((b(3) & 0xF) << 8) | b(4),
        (b(5) << 4) | (b(6) >> 4),
        ((b(6) & 0xF) << 8) | b(7),
    ]
}

/// One quantisation step, with room for f32 rounding in the arithmetic.
fn within_step(got: f32, want: f32, r: Range, bits: u32) -> bool {
    (got - want).abs() <= r.step(bits) * 1.001 + 1e-5 * r.max.abs().max(r.min.abs())
}

fn per_field(c: &Command) -> [f32; 5] {
    [c.p, c.v, c.kp, c.kd, c.t]
}

fn per_range(r: &MotorRanges) -> [(Range, u32); 5] {
    [
        (r.p, P_BITS),
        (r.v, V_BITS),
        (r.kp, KP_BITS),
        (r.kd, KD_BITS),
        (r.t, T_BITS),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn in_range_commands_round_trip_within_one_step(
        (r, c) in ranges().prop_flat_map(|r| {
            let c = (inside(r.p), inside(r.v), inside(r.kp), inside(r.kd), inside(r.t))
                .prop_map(|(p, v, kp, kd, t)| Command { p, v, kp, kd, t });
            (Just(r), c)
        })
    ) {
        let e = encode_command(&c, &r);
        prop_assert!(e.clamps.is_empty(), "{:?}", e.clamps);
        let d = decode_command(&e.data, &r).unwrap();
        for ((got, want), (rg, bits)) in per_field(&d).into_iter().zip(per_field(&c)).zip(per_range(&r)) {
            prop_assert!(within_step(got, want, rg, bits), "{got} vs {want} in {rg:?}");
            // Truncation: the decoded value never lies above the input
            // (except by f32 rounding).
            prop_assert!(got <= want + rg.step(bits) * 1e-3 + 1e-5);
        }
    }

    #[test]
    fn out_of_range_values_are_clamped_and_counted(
        r in ranges(),
        which in 0usize..5,
        beyond in prop_oneof![1e-3f32..1e4, Just(f32::INFINITY)],
        above in any::<bool>(),
    ) {
        let field = Field::ALL[which];
        let mut vals = [0.0f32; 5];
        let (rg, bits) = per_range(&r)[which];
        vals[which] = if above { rg.max + beyond } else { rg.min - beyond };
        let c = Command { p: vals[0], v: vals[1], kp: vals[2], kd: vals[3], t: vals[4] };
        let e = encode_command(&c, &r);
        prop_assert!(e.clamps.contains(field));
        prop_assert_eq!(e.clamps.count(), 1);
        let d = per_field(&decode_command(&e.data, &r).unwrap())[which];
        let edge = if above { rg.max } else { rg.min };
        prop_assert!(within_step(d, edge, rg, bits), "{d} vs {edge}");
    }

    #[test]
    fn no_input_overflows_a_field_or_makes_a_special_frame(
        r in ranges(),
        v in proptest::array::uniform5(any_value()),
    ) {
        let c = Command { p: v[0], v: v[1], kp: v[2], kd: v[3], t: v[4] };
        let e = encode_command(&c, &r);
        prop_assert_eq!(Special::from_bytes(&e.data), None);
        // Each field holds exactly the code of its own (clamped) value, so
        // nothing spilled into a neighbour.
        let got = fields(&e.data);
        for (i, ((x, (rg, bits)), code)) in v.iter().zip(per_range(&r)).zip(got).enumerate() {
            let clamped = if x.is_nan() { 0.0f32.clamp(rg.min, rg.max) } else { x.clamp(rg.min, rg.max) };
            let want = float_to_uint(clamped, rg.min, rg.max, bits);
            let want = if e.nudged && i == 3 { want - 1 } else { want };
            prop_assert_eq!(code, want, "field {}", i);
            prop_assert_eq!(e.clamps.contains(Field::ALL[i]), !rg.contains(*x));
            prop_assert_eq!(e.clamps.non_finite(Field::ALL[i]), !x.is_finite());
        }
    }

    #[test]
    fn replies_round_trip_within_one_step(
        (r, p, v, t, id) in ranges().prop_flat_map(|r| (Just(r), inside(r.p), inside(r.v), inside(r.t), any::<u8>())),
        extra in proptest::option::of((any::<u8>(), any::<u8>())),
    ) {
        let reply = Reply { id, p, v, t, extra: extra.map(|(temperature_raw, error)| canbus::protocol::ReplyExtra { temperature_raw, error }) };
        let f = encode_reply(&reply, 0, &r);
        prop_assert_eq!(f.dlc(), if extra.is_some() { 8 } else { 6 });
        match decode_reply_from(f.data(), id, &r) {
            Ok(d) => {
                prop_assert!(within_step(d.p, p, r.p, P_BITS));
                prop_assert!(within_step(d.v, v, r.v, V_BITS));
                prop_assert!(within_step(d.t, t, r.t, T_BITS));
                prop_assert_eq!(d.extra, reply.extra);
            }
            // An 8-byte reply can only be refused when it is a special frame.
            Err(e) => prop_assert!(Special::from_bytes(f.data()).is_some(), "{e}"),
        }
    }

    #[test]
    fn decoders_never_panic_on_any_bytes(
        r in ranges(),
        data in proptest::collection::vec(any::<u8>(), 0..=16),
        id in any::<u8>(),
        can_id in 0u16..=0x7FF,
    ) {
        let n = data.len();
        prop_assert_eq!(decode_command(&data, &r).is_ok(), n == 8);
        let req = decode_request(&data, &r);
        prop_assert_eq!(req.is_ok(), n == 8);
        let reply = decode_reply(&data, &r);
        prop_assert!(reply.is_err() || n == 6 || n == 8);
        let _ = decode_reply_from(&data, id, &r);
        let _ = Special::from_bytes(&data);
        if let Ok(c) = decode_command(&data, &r) {
            // Every decoded command is inside the ranges (nothing clamped)
            // and re-encodes to the same codes, give or take the last bit
            // that f32 rounding can cost.
            let e = encode_command(&c, &r);
            prop_assert!(e.clamps.is_empty(), "{:?} from {:02X?}", e.clamps, data);
            let d8: [u8; 8] = data[..].try_into().unwrap();
            for (a, b) in fields(&e.data).into_iter().zip(fields(&d8)) {
                prop_assert!(a.abs_diff(b) <= 1, "{a} vs {b}");
            }
        }
        if n <= 8 {
            let map = bus_map();
            let f = Frame::new(can_id, &data).unwrap();
            if let Ok((i, rep)) = map.decode_reply(&f) {
                prop_assert_eq!(map.joints[i].can_id, rep.id);
            }
        }
    }
}

fn bus_map() -> &'static BusMap {
    static MAP: std::sync::OnceLock<BusMap> = std::sync::OnceLock::new();
    MAP.get_or_init(|| {
        BusMap::parse(
            include_str!("../../../models/can.toml"),
            "can.toml".as_ref(),
        )
        .unwrap()
    })
}
