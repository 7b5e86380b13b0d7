//! Writing MCAP logs of JSON topics: one schema and channel per
//! [`Topic`], registered when the file is created, then messages by topic
//! name with their sequence numbers.  Every log of the project (plan,
//! simulation, runtime) goes through this, so the files agree on
//! encodings, compression and layout.

use std::collections::BTreeMap;
use std::io::{Seek, Write};

use mcap::records::{MessageHeader, Metadata};
use mcap::{Compression, McapResult, WriteOptions, Writer};
use serde_json::Value;

use crate::topic::Topic;

/// The message encoding of every channel, and its schemas' encoding.
pub const MESSAGE_ENCODING: &str = "json";
pub const SCHEMA_ENCODING: &str = "jsonschema";

struct Channel {
    topic: &'static str,
    id: u16,
    sequence: u32,
}

/// An open log: the mcap writer and its channels.
pub struct McapLog<W: Write + Seek> {
    writer: Writer<W>,
    channels: Vec<Channel>,
    messages: u64,
}

impl<W: Write + Seek> McapLog<W> {
    /// Starts a zstd-compressed, chunked file on `w` (chunks closed at
    /// `chunk_size` bytes, or the mcap crate's default), with `library`
    /// naming the writer, and registers `topics`.
    pub fn create(
        w: W,
        library: &str,
        chunk_size: Option<u64>,
        topics: &[Topic],
    ) -> McapResult<Self> {
        let mut options = WriteOptions::new()
            .compression(Some(Compression::Zstd))
            .library(library);
        if chunk_size.is_some() {
            options = options.chunk_size(chunk_size);
        }
        let mut writer = options.create(w)?;
        let mut channels = Vec::with_capacity(topics.len());
        for t in topics {
            let schema = writer.add_schema(t.schema_name, SCHEMA_ENCODING, t.schema.as_bytes())?;
            let id = writer.add_channel(schema, t.name, MESSAGE_ENCODING, &BTreeMap::new())?;
            channels.push(Channel {
                topic: t.name,
                id,
                sequence: 0,
            });
        }
        Ok(Self {
            writer,
            channels,
            messages: 0,
        })
    }

    /// Writes `msg` on `topic` at log (and publish) time `t_ns`.  A topic
    /// that was not registered is skipped: a writer may leave out topics
    /// it has no data for.
    pub fn put(&mut self, topic: &str, t_ns: u64, msg: &Value) -> McapResult<()> {
        let Some(c) = self.channels.iter_mut().find(|c| c.topic == topic) else {
            return Ok(());
        };
        c.sequence += 1;
        let header = MessageHeader {
            channel_id: c.id,
            sequence: c.sequence,
            log_time: t_ns,
            publish_time: t_ns,
        };
        self.writer
            .write_to_known_channel(&header, msg.to_string().as_bytes())?;
        self.messages += 1;
        Ok(())
    }

    /// A metadata record of string pairs.
    pub fn metadata(&mut self, name: &str, metadata: BTreeMap<String, String>) -> McapResult<()> {
        self.writer.write_metadata(&Metadata {
            name: name.to_string(),
            metadata,
        })
    }

    /// Closes the current chunk and hands it to `W` (crash safety).
    pub fn flush(&mut self) -> McapResult<()> {
        self.writer.flush()
    }

    /// Writes the summary and the end of the file.
    pub fn finish(mut self) -> McapResult<u64> {
        self.writer.finish()?;
        Ok(self.messages)
    }

    /// Messages written so far.
    pub fn messages(&self) -> u64 {
        self.messages
    }
}
