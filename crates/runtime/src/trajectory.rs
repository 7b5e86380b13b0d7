//! The trajectory file the runtime plays: gaitlog's strict reader of
//! `trajectory.csv` (CONVENTIONS.md), shared with the simulator, does
//! every check that can fail on a bad file before anything touches the
//! bus (a robot must never start on half a file); here the file is also
//! named by its path and the hash of its bytes, for the run's log.

use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

pub use gaitlog::trajectory::{JointTrack, SAMPLE_PERIOD, Trajectory, TrajectoryError};

/// A validated trajectory and the file it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryFile {
    pub path: PathBuf,
    /// SHA-256 of the file's bytes, hex: names the exact plan in the log.
    pub sha256: String,
    pub cycle: Trajectory,
}

impl TrajectoryFile {
    pub fn load(path: &Path) -> Result<Self, TrajectoryError> {
        let bytes = std::fs::read(path).map_err(|source| TrajectoryError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_bytes(&bytes, path)
    }

    /// Parses and validates CSV text; `path` only names the source.
    pub fn parse(text: &str, path: &Path) -> Result<Self, TrajectoryError> {
        Self::from_bytes(text.as_bytes(), path)
    }

    fn from_bytes(bytes: &[u8], path: &Path) -> Result<Self, TrajectoryError> {
        let text = String::from_utf8_lossy(bytes);
        Ok(Self {
            path: path.to_path_buf(),
            sha256: hex(&Sha256::digest(bytes)),
            cycle: Trajectory::parse(&text, &path.display().to_string())?,
        })
    }
}

pub(crate) fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_is_named_by_its_path_and_the_hash_of_its_bytes() {
        let text = "t,a_q,a_v,a_tau\n0,0,0,0\n0.01,0,0,0\n";
        let path = std::env::temp_dir().join(format!("runtime-traj-{}.csv", std::process::id()));
        std::fs::write(&path, text).unwrap();
        let f = TrajectoryFile::load(&path).unwrap();
        std::fs::remove_file(&path).unwrap();
        assert_eq!(f.path, path);
        // What `sha256sum` prints for the same bytes.
        assert_eq!(
            f.sha256,
            "69d1d53b06135a8d35cad15c541a23d1c4272d8552945d393e3192bf7f80ba8f"
        );
        assert_eq!(f.cycle.rows(), 2);
        assert!(f.cycle.closed);
    }

    #[test]
    fn errors_name_the_file() {
        let e = TrajectoryFile::parse("t,a_q\n", Path::new("plans/t.csv")).unwrap_err();
        assert!(e.to_string().starts_with("plans/t.csv: "), "{e}");
        let e = TrajectoryFile::load(Path::new("/nonexistent/t.csv")).unwrap_err();
        assert!(e.to_string().contains("/nonexistent/t.csv"), "{e}");
    }
}
