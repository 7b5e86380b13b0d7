//! `trajectory.csv` text into a [`GaitSeries`].  Every problem is found
//! here, with the line and column at fault, so that no figure or log is
//! drawn from half a file.

use std::path::Path;

use crate::error::SeriesError;
use crate::series::{GaitSeries, check_times};
use crate::table::{Table, read_table};

impl GaitSeries {
    /// Parses the conventions' CSV: a header row with `t` first, then one
    /// row of numbers per sample.  Blank lines are skipped.
    pub fn from_csv(text: &str) -> Result<Self, SeriesError> {
        let ((), table) = read_table(
            text,
            |names| match names[0].as_str() {
                "t" => Ok(()),
                found => Err(SeriesError::FirstColumn {
                    found: found.to_string(),
                }),
            },
            SeriesError::from,
        )?;
        let Table {
            names,
            mut columns,
            lines,
        } = table;
        let t = columns.remove(0);
        if t.len() < 2 {
            return Err(SeriesError::TooShort { rows: t.len() });
        }
        check_times(&t, |i| lines[i])?;
        let named = names.into_iter().skip(1).zip(columns).collect();
        GaitSeries::from_columns(t, named)
    }

    /// Reads and parses a `trajectory.csv` file.
    pub fn read_csv(path: &Path) -> Result<Self, SeriesError> {
        let text = std::fs::read_to_string(path).map_err(|source| SeriesError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_csv(&text).map_err(|e| SeriesError::InFile {
            path: path.to_path_buf(),
            source: Box::new(e),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "t,base_x,left_knee_q,left_knee_v,left_knee_tau\n\
                        0.00,0.0,0.1,0,1\n0.01,0.002,0.2,0,1\n0.02,0.004,0.1,0,1\n";

    #[test]
    fn a_good_file_reads_by_column() {
        let s = GaitSeries::from_csv(GOOD).unwrap();
        assert_eq!(s.len(), 3);
        assert_eq!(s.column("left_knee_q"), Some(&[0.1, 0.2, 0.1][..]));
        assert_eq!(s.joint_names(), ["left_knee"]);
        // The last row repeats the first: the file spans one period.
        assert!((s.period - 0.02).abs() < 1e-12);
        assert!((s.stride - 0.004).abs() < 1e-12);
    }

    #[test]
    fn malformed_files_say_where() {
        let cases = [
            ("", "empty"),
            ("x,base_x\n0,0\n", "first column"),
            ("t,a,a\n0,1,1\n0.01,1,1\n", "twice"),
            ("t,a\n0,1\n0.01\n", "line 3: 1 fields"),
            ("t,a\n0,1\n0.01,abc\n", "line 3: column a: \"abc\""),
            ("t,a\n0,1\n0.01,NaN\n", "line 3"),
            ("t,a\n0,1\n0,2\n", "line 3: time 0"),
            ("t,a\n0,1\n", "at least two"),
            (
                "t,,a\n0,1,2\n0.01,1,2\n",
                "column 2 of the header has no name",
            ),
        ];
        for (text, want) in cases {
            let e = GaitSeries::from_csv(text).unwrap_err().to_string();
            assert!(e.contains(want), "{text:?}: {e}");
        }
    }
}
