//! Reading a runtime log back, whole or damaged.  A log of a killed run
//! ends inside a chunk or a record: the linear reader reads every complete
//! chunk before that point, and `runtime recover` writes them into a new,
//! well-formed file.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use mcap::read::{LinearReader, MessageStream, Options};
use mcap::records::Record;
use serde_json::Value;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum ReadError {
    #[error("cannot read {}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("{} is not an MCAP file: {source}", path.display())]
    NotMcap {
        path: PathBuf,
        #[source]
        source: mcap::McapError,
    },
    #[error("writing {}: {source}", path.display())]
    Write {
        path: PathBuf,
        #[source]
        source: mcap::McapError,
    },
}

/// One message, its JSON decoded (`Value::Null` if it is not JSON).
#[derive(Debug, Clone)]
pub struct LogMessage {
    pub topic: String,
    pub log_time: u64,
    pub json: Value,
}

#[derive(Debug, Clone, Default)]
pub struct LogContents {
    /// Metadata records by name.
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// Messages in file order.
    pub messages: Vec<LogMessage>,
    /// Why reading stopped before the end of a well-formed file, if it did.
    pub damage: Option<String>,
}

impl LogContents {
    pub fn topic<'a>(&'a self, topic: &'a str) -> impl Iterator<Item = &'a LogMessage> + 'a {
        self.messages.iter().filter(move |m| m.topic == topic)
    }

    /// A value of the `run` metadata, parsed.
    pub fn run_value<T: std::str::FromStr>(&self, key: &str) -> Option<T> {
        self.metadata
            .get(crate::log::schema::META_RUN)?
            .get(key)?
            .parse()
            .ok()
    }
}

fn load(path: &Path) -> Result<Vec<u8>, ReadError> {
    std::fs::read(path).map_err(|source| ReadError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Reads everything readable; a damaged tail is reported in `damage`.
pub fn read_log(path: &Path) -> Result<LogContents, ReadError> {
    let buf = load(path)?;
    let not_mcap = |source| ReadError::NotMcap {
        path: path.to_path_buf(),
        source,
    };
    let mut out = LogContents::default();
    let records =
        LinearReader::new_with_options(&buf, Options::IgnoreEndMagic.into()).map_err(not_mcap)?;
    for r in records {
        match r {
            Ok(Record::Metadata(m)) => {
                out.metadata.insert(m.name, m.metadata);
            }
            Ok(_) => {}
            Err(e) => {
                out.damage = Some(e.to_string());
                break;
            }
        }
    }
    let stream =
        MessageStream::new_with_options(&buf, Options::IgnoreEndMagic.into()).map_err(not_mcap)?;
    for m in stream {
        match m {
            Ok(m) => out.messages.push(LogMessage {
                topic: m.channel.topic.clone(),
                log_time: m.log_time,
                json: serde_json::from_slice(&m.data).unwrap_or(Value::Null),
            }),
            Err(e) => {
                out.damage.get_or_insert(e.to_string());
                break;
            }
        }
    }
    // A whole file also reads with the strict reader (both end magics).
    if out.damage.is_none()
        && let Err(e) = MessageStream::new(&buf)
            .and_then(|s| s.map(|m| m.map(|_| ())).collect::<Result<Vec<()>, _>>())
    {
        out.damage = Some(e.to_string());
    }
    Ok(out)
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Recovered {
    pub messages: u64,
    pub metadata: u64,
    pub damage: Option<String>,
}

/// Copies every readable message and metadata record of `input` into a
/// new, complete file `output`.
pub fn recover(input: &Path, output: &Path) -> Result<Recovered, ReadError> {
    let buf = load(input)?;
    let not_mcap = |source| ReadError::NotMcap {
        path: input.to_path_buf(),
        source,
    };
    let werr = |source| ReadError::Write {
        path: output.to_path_buf(),
        source,
    };
    let file = File::create(output).map_err(|source| ReadError::Io {
        path: output.to_path_buf(),
        source,
    })?;
    let mut w = mcap::WriteOptions::new()
        .compression(Some(mcap::Compression::Zstd))
        .create(BufWriter::new(file))
        .map_err(werr)?;
    let mut rec = Recovered {
        messages: 0,
        metadata: 0,
        damage: None,
    };
    let records =
        LinearReader::new_with_options(&buf, Options::IgnoreEndMagic.into()).map_err(not_mcap)?;
    for r in records {
        match r {
            Ok(Record::Metadata(m)) => {
                w.write_metadata(&m).map_err(werr)?;
                rec.metadata += 1;
            }
            Ok(_) => {}
            Err(e) => {
                rec.damage = Some(e.to_string());
                break;
            }
        }
    }
    let stream =
        MessageStream::new_with_options(&buf, Options::IgnoreEndMagic.into()).map_err(not_mcap)?;
    for m in stream {
        match m {
            Ok(m) => {
                w.write(&m).map_err(werr)?;
                rec.messages += 1;
            }
            Err(e) => {
                rec.damage.get_or_insert(e.to_string());
                break;
            }
        }
    }
    w.finish().map_err(werr)?;
    Ok(rec)
}
