//! The MCAP file: one schema and one channel per topic (ROS 2 message
//! encoding: `ros2msg` schemas, `cdr` payloads), uncompressed chunks
//! written out whole so that a killed run leaves a file readable up to its
//! last chunk.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use mcap::records::MessageHeader;
use snn_nav_msgs::RosMessage;

use crate::schema::{self, SchemaError};

/// Size of a chunk: once the messages of the open chunk reach it, the
/// chunk is finished and flushed to the OS; also the most a killed run
/// loses.
pub const CHUNK_BYTES: u64 = 512 * 1024;

/// A recording failed.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The file could not be created.
    #[error("cannot create the recording {path}: {source}")]
    Create {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Writing the file failed.
    #[error("writing the recording {path}: {message}")]
    Write {
        /// The file.
        path: PathBuf,
        /// mcap's message.
        message: String,
    },
    /// A message type has no `.msg` definition.
    #[error("recording {topic}: {source}")]
    Schema {
        /// The topic.
        topic: String,
        /// The missing definition.
        source: SchemaError,
    },
    /// A message could not be serialised.
    #[error("recording {topic}: {message}")]
    Encode {
        /// The topic.
        topic: String,
        /// The CDR error.
        message: String,
    },
    /// A DDS subscription could not be made.
    #[error("recording: {0}")]
    Subscribe(String),
    /// The live view could not be served.
    #[error("{0}")]
    Live(String),
    /// The recorder's thread is gone.
    #[error("the recorder's thread stopped")]
    Stopped,
}

/// An open MCAP file in ROS 2 message encoding.
pub struct McapFile {
    path: PathBuf,
    writer: mcap::Writer<BufWriter<File>>,
    sequence: u32,
    since_flush: u64,
}

impl McapFile {
    /// Creates (or truncates) `path`.
    pub fn create(path: &Path) -> Result<Self, RecordError> {
        let file = File::create(path).map_err(|source| RecordError::Create {
            path: path.into(),
            source,
        })?;
        let writer = mcap::WriteOptions::new()
            .compression(None)
            .chunk_size(None)
            .profile("ros2")
            .library(concat!("snn-nav-record ", env!("CARGO_PKG_VERSION")))
            .create(BufWriter::with_capacity(1 << 20, file))
            .map_err(|e| RecordError::Write {
                path: path.into(),
                message: e.to_string(),
            })?;
        Ok(Self {
            path: path.into(),
            writer,
            sequence: 0,
            since_flush: 0,
        })
    }

    fn error(&self, e: mcap::McapError) -> RecordError {
        RecordError::Write {
            path: self.path.clone(),
            message: e.to_string(),
        }
    }

    /// Adds the channel `topic` of message type `T` and returns its id.
    pub fn channel<T: RosMessage>(&mut self, topic: &str) -> Result<u16, RecordError> {
        self.channel_of(topic, T::PACKAGE, T::NAME)
    }

    /// Adds the channel `topic` of message type `package/msg/name`.
    pub fn channel_of(
        &mut self,
        topic: &str,
        package: &str,
        name: &str,
    ) -> Result<u16, RecordError> {
        let text = schema::ros2msg(package, name).map_err(|source| RecordError::Schema {
            topic: topic.into(),
            source,
        })?;
        let sid = self
            .writer
            .add_schema(&format!("{package}/msg/{name}"), "ros2msg", text.as_bytes())
            .map_err(|e| self.error(e))?;
        self.writer
            .add_channel(sid, topic, "cdr", &BTreeMap::new())
            .map_err(|e| self.error(e))
    }

    /// Writes one CDR payload (encapsulation header included) on `channel`
    /// at `time_ns` (log and publish time).
    pub fn write(&mut self, channel: u16, time_ns: u64, cdr: &[u8]) -> Result<(), RecordError> {
        self.sequence = self.sequence.wrapping_add(1);
        let header = MessageHeader {
            channel_id: channel,
            sequence: self.sequence,
            log_time: time_ns,
            publish_time: time_ns,
        };
        self.writer
            .write_to_known_channel(&header, cdr)
            .map_err(|e| self.error(e))?;
        // Bytes of the open chunk (payload and the 22-byte message record).
        self.since_flush += cdr.len() as u64 + 22;
        if self.since_flush >= CHUNK_BYTES {
            self.flush()?;
        }
        Ok(())
    }

    /// Finishes the current chunk and hands it to the OS.
    pub fn flush(&mut self) -> Result<(), RecordError> {
        self.since_flush = 0;
        self.writer.flush().map_err(|e| self.error(e))
    }

    /// Writes the summary and footer; returns the message count.
    pub fn finish(mut self) -> Result<u64, RecordError> {
        let summary = self.writer.finish().map_err(|e| self.error(e))?;
        Ok(summary.stats.map_or(0, |s| s.message_count))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unwritable_path_is_an_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("no-such-dir/run.mcap");
        let e = McapFile::create(&path).err().expect("an error").to_string();
        assert!(e.contains("no-such-dir/run.mcap"), "{e}");
    }
}
