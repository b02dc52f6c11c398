//! The MCAP writer and a small reader (for tests and for recomputing metrics from a log).

use crate::error::{Result, SimError};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

fn log_err(e: impl std::fmt::Display) -> SimError {
    SimError::Log {
        message: e.to_string(),
    }
}

/// An open MCAP file.
pub struct McapLog {
    writer: Option<mcap::Writer<BufWriter<File>>>,
    path: PathBuf,
    schemas: BTreeMap<String, u16>,
    channels: BTreeMap<String, u16>,
    sequence: u32,
    messages: u64,
}

impl std::fmt::Debug for McapLog {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("McapLog")
            .field("path", &self.path)
            .field("messages", &self.messages)
            .finish()
    }
}

impl McapLog {
    /// Create (truncate) `path`.
    ///
    /// # Errors
    /// [`SimError::Io`] if the file cannot be created.
    pub fn create(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref().to_path_buf();
        let file = File::create(&path).map_err(|e| SimError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        let writer = mcap::WriteOptions::new()
            .compression(None)
            .chunk_size(Some(1 << 20))
            .profile("")
            .library("impedance-sim")
            .create(BufWriter::new(file))
            .map_err(log_err)?;
        Ok(McapLog {
            writer: Some(writer),
            path,
            schemas: BTreeMap::new(),
            channels: BTreeMap::new(),
            sequence: 0,
            messages: 0,
        })
    }

    /// The file's path.
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Messages written so far.
    #[must_use]
    pub fn messages(&self) -> u64 {
        self.messages
    }

    fn channel(&mut self, topic: &str, schema_name: &str, schema: &str) -> Result<u16> {
        if let Some(id) = self.channels.get(topic) {
            return Ok(*id);
        }
        let w = self
            .writer
            .as_mut()
            .ok_or_else(|| log_err("log already finished"))?;
        let sid = match self.schemas.get(schema_name) {
            Some(id) => *id,
            None => {
                let id = w
                    .add_schema(schema_name, "jsonschema", schema.as_bytes())
                    .map_err(log_err)?;
                self.schemas.insert(schema_name.to_string(), id);
                id
            }
        };
        let id = w
            .add_channel(sid, topic, "json", &BTreeMap::new())
            .map_err(log_err)?;
        self.channels.insert(topic.to_string(), id);
        Ok(id)
    }

    /// Write one JSON message on `topic` (schema `schema_name`, JSON Schema `schema`) at
    /// simulated time `t` \[s\].
    ///
    /// # Errors
    /// [`SimError::Log`].
    pub fn write(
        &mut self,
        topic: &str,
        schema_name: &str,
        schema: &str,
        t: f64,
        message: &impl serde::Serialize,
    ) -> Result<()> {
        let id = self.channel(topic, schema_name, schema)?;
        let data = serde_json::to_vec(message).map_err(log_err)?;
        let ns = (t.max(0.0) * 1e9).round() as u64;
        self.sequence = self.sequence.wrapping_add(1);
        let header = mcap::records::MessageHeader {
            channel_id: id,
            sequence: self.sequence,
            log_time: ns,
            publish_time: ns,
        };
        let w = self
            .writer
            .as_mut()
            .ok_or_else(|| log_err("log already finished"))?;
        w.write_to_known_channel(&header, &data).map_err(log_err)?;
        self.messages += 1;
        Ok(())
    }

    /// Write the summary and close the file.
    ///
    /// # Errors
    /// [`SimError::Log`].
    pub fn finish(&mut self) -> Result<()> {
        if let Some(mut w) = self.writer.take() {
            w.finish().map_err(log_err)?;
        }
        Ok(())
    }
}

impl Drop for McapLog {
    fn drop(&mut self) {
        let _ = self.finish();
    }
}

/// One message read back from a log.
#[derive(Debug, Clone, PartialEq)]
pub struct LoggedMessage {
    /// Topic.
    pub topic: String,
    /// Log time \[s\].
    pub time: f64,
    /// The JSON payload.
    pub data: serde_json::Value,
}

/// Read every message of an MCAP file (for tests and metric recomputation).
///
/// # Errors
/// [`SimError::Io`], [`SimError::Log`] for a malformed file.
pub fn read_messages(path: impl AsRef<Path>) -> Result<Vec<LoggedMessage>> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|e| SimError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    let mut out = Vec::new();
    for m in mcap::MessageStream::new(&bytes).map_err(log_err)? {
        let m = m.map_err(log_err)?;
        let data = serde_json::from_slice(&m.data).map_err(log_err)?;
        out.push(LoggedMessage {
            topic: m.channel.topic.clone(),
            time: m.log_time as f64 * 1e-9,
            data,
        });
    }
    Ok(out)
}
