//! Reading a log with Foxglove's own Python reader (PyPI `mcap`), the
//! reference implementation, so that every crate that writes logs can
//! check its files against it the same way.  Where python3 or the
//! package is missing the check is skipped, saying so, unless
//! `REQUIRE_PYTHON_MCAP=1` (as CI sets) makes that an error.

use std::path::Path;
use std::process::Command;

use serde_json::Value;

/// Counts messages and notes schema names per topic, and gathers the
/// metadata records, in Python; every message must decode as JSON.
const SCRIPT: &str = r#"
import json, sys
from mcap.reader import make_reader
with open(sys.argv[1], "rb") as f:
    r = make_reader(f)
    counts, schemas = {}, {}
    for schema, channel, message in r.iter_messages():
        counts[channel.topic] = counts.get(channel.topic, 0) + 1
        schemas[channel.topic] = schema.name
        json.loads(message.data)
    meta = {m.name: dict(m.metadata) for m in r.iter_metadata()}
print(json.dumps({"counts": counts, "schemas": schemas, "meta": meta}))
"#;

/// `{"counts": {topic: n}, "schemas": {topic: name}, "meta": {record:
/// {key: value}}}` as Foxglove's reader sees the file at `path`;
/// `Ok(None)` where the reader is missing and not required; `Err` if the
/// reader fails on the file, or is required and missing.
pub fn read_with_python(path: &Path) -> Result<Option<Value>, String> {
    let probe = Command::new("python3")
        .args(["-c", "import mcap.reader"])
        .output();
    if !probe.as_ref().is_ok_and(|o| o.status.success()) {
        let why = match probe {
            Ok(o) => String::from_utf8_lossy(&o.stderr)
                .lines()
                .last()
                .unwrap_or("")
                .to_string(),
            Err(e) => format!("python3: {e}"),
        };
        if std::env::var("REQUIRE_PYTHON_MCAP").is_ok_and(|v| v == "1") {
            return Err(format!(
                "REQUIRE_PYTHON_MCAP=1 but the Python mcap reader is missing: {why}"
            ));
        }
        eprintln!("python mcap reader test NOT RUN: {why} (pip install mcap)");
        return Ok(None);
    }
    let o = Command::new("python3")
        .arg("-c")
        .arg(SCRIPT)
        .arg(path)
        .output()
        .map_err(|e| format!("python3: {e}"))?;
    if !o.status.success() {
        return Err(format!("python: {}", String::from_utf8_lossy(&o.stderr)));
    }
    serde_json::from_slice(&o.stdout)
        .map(Some)
        .map_err(|e| format!("python's output: {e}"))
}
