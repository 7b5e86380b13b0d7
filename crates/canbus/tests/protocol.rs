//! Exact-byte vectors from the reference formulas, special-frame avoidance
//! and typed errors for bad frames.

use canbus::frame::hex;
use canbus::protocol::{
    ClampCounts, Command, Field, MotorRanges, Range, Reply, Special, decode_command, decode_reply,
    decode_reply_from, encode_command, encode_reply, float_to_uint, preset, uint_to_float,
};
use canbus::{BusMap, DecodeError, Frame};

const MC: MotorRanges = MotorRanges::MINI_CHEETAH;

/// P +/-12.5, V +/-50, KP 0-500, KD 0-5, T +/-18.
fn ak80_9() -> MotorRanges {
    let r = preset("AK80-9-v2").unwrap().ranges;
    assert_eq!(r.v, Range::symmetric(50.0));
    assert_eq!(r.t, Range::symmetric(18.0));
    r
}

fn cmd(p: f32, v: f32, kp: f32, kd: f32, t: f32) -> Command {
    Command { p, v, kp, kd, t }
}

fn encoded(c: Command, r: &MotorRanges) -> String {
    let e = encode_command(&c, r);
    assert!(e.clamps.is_empty() && !e.nudged, "{e:?}");
    hex(&e.data)
}

#[test]
fn mini_cheetah_all_zero() {
    assert_eq!(encoded(Command::ZERO, &MC), "7F FF 7F F0 00 00 07 FF");
}

#[test]
fn ak80_9_ranges_vector() {
    assert_eq!(
        encoded(cmd(1.0, 0.5, 20.0, 0.5, 1.0), &ak80_9()),
        "8A 3C 81 30 A3 19 98 71"
    );
}

/// -1.5708 is the literal, not pi/2: the vector depends on it.
#[allow(clippy::approx_constant)]
#[test]
fn mini_cheetah_vector() {
    assert_eq!(
        encoded(cmd(-1.5708, -2.0, 5.0, 1.0, 0.25), &MC),
        "6F E9 7C 00 28 33 38 1B"
    );
}

#[test]
fn reply_vector_both_ways() {
    let r = Reply {
        id: 1,
        p: 1.0,
        v: -2.0,
        t: 0.5,
        extra: None,
    };
    let f = encode_reply(&r, 0, &MC);
    assert_eq!(
        (f.id(), hex(f.data())),
        (0, "01 8A 3C 7C 08 38".to_string())
    );
    let back = decode_reply(f.data(), &MC).unwrap();
    assert_eq!(back.id, 1);
    assert!((back.p - 1.0).abs() <= MC.p.step(16));
    assert!((back.v + 2.0).abs() <= MC.v.step(12));
    assert!((back.t - 0.5).abs() <= MC.t.step(12));
    assert_eq!(back.extra, None);
}

#[test]
fn eight_byte_reply_carries_temperature_and_error() {
    let mut data = [0x01, 0x8A, 0x3C, 0x7C, 0x08, 0x38, 0x41, 0x03].to_vec();
    let r = decode_reply(&data, &MC).unwrap();
    let e = r.extra.unwrap();
    assert_eq!((e.temperature_raw, e.error), (0x41, 3));
    let again = encode_reply(&r, 0, &MC);
    assert_eq!(again.data(), &data[..]);
    data.truncate(6);
    assert_eq!(decode_reply(&data, &MC).unwrap().extra, None);
}

#[test]
fn decoded_command_matches_the_firmware_formula() {
    let c = decode_command(&[0x7F, 0xFF, 0x7F, 0xF0, 0x00, 0x00, 0x07, 0xFF], &MC).unwrap();
    assert_eq!(c.p, uint_to_float(0x7FFF, -12.5, 12.5, 16));
    assert_eq!(c.kp, 0.0);
    assert_eq!(c.t, uint_to_float(0x7FF, -18.0, 18.0, 12));
}

/// The one region of the command space that packs to `FF..FF Fx`.
#[test]
fn no_command_is_a_special_frame() {
    let r = MC;
    for code in [0xFFC, 0xFFD, 0xFFE] {
        // The middle of the torque code's interval.
        let t = uint_to_float(code, r.t.min, r.t.max, 12) + r.t.step(12) / 2.0;
        assert_eq!(float_to_uint(t, r.t.min, r.t.max, 12), code);
        let c = cmd(r.p.max, r.v.max, r.kp.max, r.kd.max, t);
        let e = encode_command(&c, &r);
        assert!(e.nudged, "code {code:#x} should have been nudged");
        assert_eq!(Special::from_bytes(&e.data), None, "{}", hex(&e.data));
        // Only kd changed, by one step.
        let d = decode_command(&e.data, &r).unwrap();
        assert_eq!(d.p, r.p.max);
        assert!((d.kd - (r.kd.max - r.kd.step(12))).abs() < 1e-6);
        assert_eq!(hex(&e.data[5..7]), format!("FF E{:X}", code >> 8));
    }
    // Next to it nothing is changed.
    let t = r.t.max;
    let e = encode_command(&cmd(r.p.max, r.v.max, r.kp.max, r.kd.max, t), &r);
    assert!(!e.nudged);
    assert_eq!(hex(&e.data), "FF FF FF FF FF FF FF FF");
}

#[test]
fn clamps_are_counted_per_field() {
    let mut counts = ClampCounts::default();
    let e = encode_command(&cmd(100.0, -100.0, 600.0, -1.0, 0.0), &MC);
    let fields: Vec<Field> = e.clamps.fields().collect();
    assert_eq!(fields, [Field::P, Field::V, Field::Kp, Field::Kd]);
    counts.record(&e);
    let e = encode_command(&cmd(f32::NAN, 0.0, 0.0, 0.0, f32::INFINITY), &MC);
    assert!(e.clamps.non_finite(Field::P) && e.clamps.non_finite(Field::T));
    assert_eq!(e.clamps.count(), 2);
    counts.record(&e);
    assert_eq!(
        (counts.p, counts.v, counts.kp, counts.kd, counts.t),
        (2, 1, 1, 1, 1)
    );
    assert_eq!((counts.total(), counts.non_finite), (6, 1));
    // Clamped to the edges (NaN to zero: the middle of p).
    let d = decode_command(&e.data, &MC).unwrap();
    assert_eq!(d.t, MC.t.max);
    assert!(d.p.abs() <= MC.p.step(16));
}

#[test]
fn bad_frames_give_typed_errors() {
    assert_eq!(
        decode_command(&[0; 7], &MC),
        Err(DecodeError::WrongDlc {
            frame: "command",
            got: 7,
            expected: "8"
        })
    );
    for n in [0, 1, 5, 7] {
        assert!(matches!(
            decode_reply(&vec![0; n], &MC),
            Err(DecodeError::WrongDlc { got, .. }) if got == n
        ));
    }
    assert_eq!(
        decode_reply_from(&[2, 0, 0, 0, 0, 0], 1, &MC),
        Err(DecodeError::IdMismatch {
            expected: 1,
            got: 2
        })
    );
    assert!(matches!(
        decode_reply(&Special::EnterMotorMode.bytes(), &MC),
        Err(DecodeError::Garbage { .. })
    ));
}

#[test]
fn bus_map_names_the_problem_with_a_reply() {
    let map = BusMap::parse(
        include_str!("../../../models/can.toml"),
        "can.toml".as_ref(),
    )
    .unwrap();
    let ok = Frame::new(0, &[3, 0x80, 0, 0x80, 0x08, 0]).unwrap();
    let (i, r) = map.decode_reply(&ok).unwrap();
    assert_eq!((map.joints[i].name.as_str(), r.id), ("left_hip_pitch", 3));
    let e = map.decode_reply(&Frame::new(0x21, &[3, 0, 0, 0, 0, 0]).unwrap());
    assert_eq!(e, Err(DecodeError::UnexpectedCanId { can_id: 0x21 }));
    let e = map.decode_reply(&Frame::new(0, &[42, 0, 0, 0, 0, 0]).unwrap());
    assert_eq!(e, Err(DecodeError::UnknownMotor { id: 42 }));
    let e = map.decode_reply(&Frame::new(0, &[]).unwrap());
    assert!(matches!(e, Err(DecodeError::WrongDlc { got: 0, .. })));
    let e = map.decode_reply(&Frame::new(0, &[3, 0, 0]).unwrap());
    assert!(matches!(e, Err(DecodeError::WrongDlc { got: 3, .. })));
}

/// Values where the firmware's f32 arithmetic, in its order (multiply,
/// then divide), gives another code than f64 or than dividing first.
#[test]
fn single_precision_in_firmware_order() {
    // f64 would give 1968; (x - min) / span * top would give 7567 and 1737.
    assert_eq!(float_to_uint(-11.748875, -12.5, 12.5, 16), 1969);
    assert_eq!(float_to_uint(-9.613375, -12.5, 12.5, 16), 7566);
    assert_eq!(float_to_uint(-2.7208796, -18.0, 18.0, 12), 1738);
}
