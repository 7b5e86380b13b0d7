//! What a log says about its run (MCAP metadata `run`): the program and its
//! version, the exact configuration and trajectory (text and SHA-256), the
//! settings, and the numbers `runtime report` needs (mass, stride, samples
//! per cycle).  Values are strings, as MCAP metadata is; structured ones
//! are JSON.

use std::collections::BTreeMap;
use std::time::{SystemTime, UNIX_EPOCH};

use serde_json::json;
use sha2::{Digest, Sha256};

use crate::app::Prepared;
use crate::trajectory::{SAMPLE_PERIOD, hex};

pub fn run_metadata(p: &Prepared, iface: &str) -> BTreeMap<String, String> {
    let t = &p.trajectory.cycle;
    let joints: Vec<_> = p
        .map
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| {
            json!({
                "name": j.name, "can_id": j.can_id, "master_id": j.master_id,
                "preset": j.preset, "direction": j.direction, "zero_offset": j.zero_offset,
                "gear_ratio": j.gear_ratio, "rated_torque": j.rated_torque,
                "limits": [j.limits.min, j.limits.max], "kp": j.kp, "kd": j.kd,
                "held_at_zero": p.plan.is_held(i),
            })
        })
        .collect();
    let started = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64());
    let mut m = BTreeMap::new();
    let mut put = |k: &str, v: String| {
        m.insert(k.to_string(), v);
    };
    put("program", "runtime".into());
    put("version", env!("CARGO_PKG_VERSION").into());
    put("iface", iface.into());
    put("started_unix_s", format!("{started:.3}"));
    put("config_path", p.config_path.display().to_string());
    put(
        "config_sha256",
        hex(&Sha256::digest(p.config_text.as_bytes())),
    );
    put("config", p.config_text.clone());
    put("trajectory_path", p.trajectory.path.display().to_string());
    put("trajectory_sha256", p.trajectory.sha256.clone());
    put("trajectory_rows", t.rows().to_string());
    put("trajectory_closed", t.closed.to_string());
    put("samples_per_cycle", t.cycle_len().to_string());
    put("cycle_time_s", format!("{}", t.cycle_time()));
    put("period_s", format!("{SAMPLE_PERIOD}"));
    put("cycles", p.settings.cycles.to_string());
    if let Some(s) = t.stride() {
        put("stride_m", format!("{s}"));
    }
    if let Some(mass) = p.mass {
        put("robot_mass_kg", format!("{mass}"));
    }
    if let Some((path, _)) = &p.urdf {
        put("urdf_path", path.display().to_string());
    }
    put(
        "settings",
        serde_json::to_string(&p.settings).unwrap_or_default(),
    );
    put("joints", serde_json::to_string(&joints).unwrap_or_default());
    m
}

/// The total mass of a URDF's links, kg.
pub fn urdf_mass(text: &str) -> Result<f64, String> {
    let robot = urdf_rs::read_from_string(text).map_err(|e| e.to_string())?;
    let m: f64 = robot.links.iter().map(|l| l.inertial.mass.value).sum();
    if m > 0.0 && m.is_finite() {
        Ok(m)
    } else {
        Err(format!("total link mass {m} kg is not positive"))
    }
}

/// `YYYYMMDD-HHMMSS` in UTC, for default file names.
pub fn utc_stamp() -> String {
    let secs = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let (y, mo, d) = civil_from_days((secs / 86_400) as i64);
    let s = secs % 86_400;
    format!(
        "{y:04}{mo:02}{d:02}-{:02}{:02}{:02}",
        s / 3600,
        s % 3600 / 60,
        s % 60
    )
}

/// Proleptic Gregorian date of a day count since 1970-01-01 (the
/// well-known era/day-of-era decomposition).
fn civil_from_days(days: i64) -> (i64, u32, u32) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    let y = yoe + era * 400 + i64::from(m <= 2);
    (y, m, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates() {
        assert_eq!(civil_from_days(0), (1970, 1, 1));
        assert_eq!(civil_from_days(11_016), (2000, 2, 29));
        assert_eq!(civil_from_days(20_000), (2024, 10, 4));
    }

    #[test]
    fn the_reference_biped_weighs_what_the_paper_says() {
        let m = urdf_mass(include_str!("../../../models/biped.urdf")).unwrap();
        // Paper section 4: 18.532 kg.
        assert!((m - 18.532).abs() < 0.01, "{m}");
    }
}
