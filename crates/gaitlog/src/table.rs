//! The numbers of a `trajectory.csv`-style file: a header row of names,
//! then one row of finite numbers per sample, comma-separated, blank lines
//! skipped. Both readers of the crate tokenise through here, the lenient
//! [`GaitSeries`](crate::GaitSeries) and the strict
//! [`Trajectory`](crate::Trajectory). The first reports a [`TableFault`]
//! as it is; the second in its own words, with the file's name.

use thiserror::Error;

/// What the tokeniser found wrong, with the file line (1-based).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TableFault {
    #[error("empty file: no header row")]
    Empty,
    #[error("line {line}: {found} fields where the header has {expected}")]
    FieldCount {
        line: usize,
        found: usize,
        expected: usize,
    },
    #[error("line {line}: column {column}: {value:?} is not a number")]
    NotANumber {
        line: usize,
        column: String,
        value: String,
    },
    #[error("line {line}: column {column} is not a finite number")]
    NotFinite {
        line: usize,
        column: String,
        value: f64,
    },
}

/// The columns of a table, in the header's order, and the file line of
/// each row.
#[derive(Debug)]
pub(crate) struct Table {
    pub names: Vec<String>,
    pub columns: Vec<Vec<f64>>,
    pub lines: Vec<usize>,
}

/// Tokenises `text`. `header` judges the names before any row is read
/// (a bad header is reported as such, not as the first row it spoils) and
/// returns what the caller makes of them; `fault` turns the tokeniser's
/// findings into the caller's error.
pub(crate) fn read_table<H, E>(
    text: &str,
    header: impl FnOnce(&[String]) -> Result<H, E>,
    fault: impl Fn(TableFault) -> E,
) -> Result<(H, Table), E> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty());
    let (_, first) = lines.next().ok_or_else(|| fault(TableFault::Empty))?;
    let names: Vec<String> = first.split(',').map(|c| c.trim().to_string()).collect();
    let judged = header(&names)?;
    let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
    let mut row_lines = Vec::new();
    for (line, row) in lines {
        let fields: Vec<&str> = row.split(',').map(str::trim).collect();
        if fields.len() != names.len() {
            return Err(fault(TableFault::FieldCount {
                line,
                found: fields.len(),
                expected: names.len(),
            }));
        }
        for ((field, name), column) in fields.iter().zip(&names).zip(&mut columns) {
            let value: f64 = field.parse().map_err(|_| {
                fault(TableFault::NotANumber {
                    line,
                    column: name.clone(),
                    value: field.to_string(),
                })
            })?;
            if !value.is_finite() {
                return Err(fault(TableFault::NotFinite {
                    line,
                    column: name.clone(),
                    value,
                }));
            }
            column.push(value);
        }
        row_lines.push(line);
    }
    Ok((
        judged,
        Table {
            names,
            columns,
            lines: row_lines,
        },
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<Table, TableFault> {
        read_table(text, |_| Ok(()), |f| f).map(|((), t)| t)
    }

    #[test]
    fn columns_come_in_the_headers_order_with_their_lines() {
        let t = read("t, a\r\n\n0, 1.5\n  0.01,2\r\n").unwrap();
        assert_eq!(t.names, ["t", "a"]);
        assert_eq!(t.columns, [vec![0.0, 0.01], vec![1.5, 2.0]]);
        assert_eq!(t.lines, [3, 4]);
    }

    #[test]
    fn faults_name_the_line_and_column() {
        assert_eq!(read("\n \n").unwrap_err(), TableFault::Empty);
        assert_eq!(
            read("t,a\n0,1\n0.01\n").unwrap_err(),
            TableFault::FieldCount {
                line: 3,
                found: 1,
                expected: 2
            }
        );
        assert_eq!(
            read("t,a\n0,x\n").unwrap_err(),
            TableFault::NotANumber {
                line: 2,
                column: "a".into(),
                value: "x".into()
            }
        );
        assert!(matches!(
            read("t,a\n0,inf\n").unwrap_err(),
            TableFault::NotFinite { line: 2, ref column, value } if column == "a" && value.is_infinite()
        ));
    }

    #[test]
    fn a_bad_header_is_reported_before_the_rows() {
        let e = read_table(
            "x,a\n0,oops\n",
            |n| Err::<(), _>(n[0].clone()),
            |_| "row".to_string(),
        );
        assert_eq!(e.unwrap_err(), "x");
    }
}
