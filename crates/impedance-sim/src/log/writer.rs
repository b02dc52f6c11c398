//! The MCAP writer and a small reader (for tests and for recomputing metrics from a log).

use crate::error::{Result, SimError};
use serde_json::Value;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

fn log_err(e: impl std::fmt::Display) -> SimError {
    SimError::Log {
        message: e.to_string(),
    }
}

/// An open MCAP log, written to a temporary file beside its path and renamed onto the path
/// when it is finished, so a reader never sees a torn file and two runs writing the same path
/// do not corrupt it (the last one to finish wins). A killed run leaves the temporary file
/// (`<name>.partial-<pid>-<n>`), whose complete chunks [`read_log`] recovers.
pub struct McapLog {
    writer: Option<mcap::Writer<BufWriter<File>>>,
    /// Also (or only, without a file) send every message to a live view.
    live: Option<crate::live::LiveServer>,
    /// Record only these topics (all when `None`).
    topics: Option<super::TopicFilter>,
    finished: bool,
    path: PathBuf,
    partial: PathBuf,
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
    /// Start a log that [`finish`](Self::finish) moves onto `path` (replacing it).
    ///
    /// # Errors
    /// [`SimError::Io`] if the file cannot be created.
    pub fn create(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref().to_path_buf();
        let partial = partial_path(&path)?;
        let file = File::create_new(&partial).map_err(|e| SimError::Io {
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
            live: None,
            topics: None,
            finished: false,
            path,
            partial,
            schemas: BTreeMap::new(),
            channels: BTreeMap::new(),
            sequence: 0,
            messages: 0,
        })
    }

    /// A log without a file: every message goes to the live view `live` only.
    #[must_use]
    pub fn live_only(live: crate::live::LiveServer) -> Self {
        McapLog {
            writer: None,
            live: Some(live),
            topics: None,
            finished: false,
            path: PathBuf::new(),
            partial: PathBuf::new(),
            schemas: BTreeMap::new(),
            channels: BTreeMap::new(),
            sequence: 0,
            messages: 0,
        }
    }

    /// Also send every message to the live view `live`.
    #[must_use]
    pub fn with_live(mut self, live: Option<crate::live::LiveServer>) -> Self {
        self.live = live;
        self
    }

    /// Record only the topics `topics` names (and those below them), in the file and the
    /// live view alike; `None` records every topic.
    #[must_use]
    pub fn with_topics(mut self, topics: Option<super::TopicFilter>) -> Self {
        self.topics = topics;
        self
    }

    /// Whether a message on `topic` is recorded ([`write`](Self::write) skips the others
    /// before encoding them; a caller may skip building one).
    #[must_use]
    pub fn wants(&self, topic: &str) -> bool {
        self.topics.as_ref().is_none_or(|f| f.wants(topic))
    }

    /// The live view this log feeds, if any.
    #[must_use]
    pub fn live(&self) -> Option<&crate::live::LiveServer> {
        self.live.as_ref()
    }

    /// The file's path (empty for a live-only log).
    #[must_use]
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Messages written so far (on the topics recorded).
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
            .ok_or_else(|| log_err("the log has no file"))?;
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
    /// simulated time `t` \[s\]; nothing for a topic the log does not record
    /// ([`with_topics`](Self::with_topics)).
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
        if self.finished {
            return Err(log_err("log already finished"));
        }
        if !self.wants(topic) {
            return Ok(());
        }
        let data = serde_json::to_vec(message).map_err(log_err)?;
        let ns = (t.max(0.0) * 1e9).round() as u64;
        if let Some(live) = &self.live {
            live.publish(topic, schema_name, schema, ns, &data);
        }
        if self.writer.is_some() {
            let id = self.channel(topic, schema_name, schema)?;
            self.sequence = self.sequence.wrapping_add(1);
            let header = mcap::records::MessageHeader {
                channel_id: id,
                sequence: self.sequence,
                log_time: ns,
                publish_time: ns,
            };
            if let Some(w) = self.writer.as_mut() {
                w.write_to_known_channel(&header, &data).map_err(log_err)?;
            }
        }
        self.messages += 1;
        Ok(())
    }

    /// Write the summary, flush, and rename the file onto its path.
    ///
    /// # Errors
    /// [`SimError::Log`] (the temporary file is kept for [`read_log`] to recover), and
    /// [`SimError::Io`] if the rename fails.
    pub fn finish(&mut self) -> Result<()> {
        self.finished = true;
        let Some(mut w) = self.writer.take() else {
            return Ok(());
        };
        w.finish().map_err(log_err)?;
        let file = w
            .into_inner()
            .into_inner()
            .map_err(|e| log_err(e.error()))?;
        file.sync_all().map_err(log_err)?;
        drop(file);
        std::fs::rename(&self.partial, &self.path).map_err(|e| SimError::Io {
            path: self.path.display().to_string(),
            message: e.to_string(),
        })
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

/// What [`read_log`] read: the messages, and, for a file that ends early (a killed run),
/// what was recovered.
#[derive(Debug, Clone, PartialEq)]
pub struct LogContents {
    /// Every message of every complete chunk, in file order.
    pub messages: Vec<LoggedMessage>,
    /// `None` for a complete file; for a truncated or damaged one, why reading stopped.
    pub truncated: Option<String>,
    /// Size of the file \[bytes\].
    pub bytes: u64,
}

impl LogContents {
    /// One line on what was recovered from a truncated file (`None` if it was complete).
    #[must_use]
    pub fn recovery_note(&self) -> Option<String> {
        self.truncated.as_ref().map(|why| {
            format!(
                "the log is truncated ({why}): recovered {} messages of every complete chunk in {} bytes",
                self.messages.len(),
                self.bytes
            )
        })
    }
}

/// Refuse to write over `path` when it exists and is not a regular file (a FIFO would block
/// the writer, a device would be overwritten): what a log or a table replaces is a file.
///
/// # Errors
/// [`SimError::Io`].
pub fn check_replaceable(path: &Path) -> Result<()> {
    if path.as_os_str().is_empty() {
        return Err(SimError::Io {
            path: String::new(),
            message: "an empty path: give a file name".into(),
        });
    }
    match std::fs::metadata(path) {
        Ok(meta) if !meta.is_file() => Err(SimError::Io {
            path: path.display().to_string(),
            message: "exists and is not a regular file (a log replaces a file)".into(),
        }),
        _ => Ok(()),
    }
}

/// Write `bytes` to `path` whole or not at all: beside it under a temporary name, then
/// renamed onto it (never a torn file; never a FIFO or a device, see [`check_replaceable`]).
///
/// # Errors
/// [`SimError::Io`].
pub fn replace_file(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |e: std::io::Error| SimError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let tmp = partial_path(path)?;
    let written = std::fs::write(&tmp, bytes).and_then(|()| std::fs::rename(&tmp, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written.map_err(io)
}

/// The temporary file beside `path` to write before renaming onto it ([`partial_name`]),
/// after [`check_replaceable`].
fn partial_path(path: &Path) -> Result<PathBuf> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    check_replaceable(path)?;
    let name = path
        .file_name()
        .ok_or_else(|| SimError::Io {
            path: path.display().to_string(),
            message: "not a file name".into(),
        })?
        .to_string_lossy()
        .into_owned();
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    Ok(path.with_file_name(partial_name(&name, std::process::id(), n)))
}

/// Longest file name most file systems take \[bytes\].
const NAME_MAX: usize = 255;

/// The temporary name beside a log `name`: `<name>.partial-<pid>-<n>`, with `name` cut (on a
/// character boundary) so that the whole fits in [`NAME_MAX`] bytes — a log whose own name
/// fits can always be written.
fn partial_name(name: &str, pid: u32, n: u64) -> String {
    let suffix = format!(".partial-{pid}-{n}");
    let mut keep = name.len().min(NAME_MAX.saturating_sub(suffix.len()));
    while !name.is_char_boundary(keep) {
        keep -= 1;
    }
    format!("{}{suffix}", &name[..keep])
}

/// Read an MCAP log written by the simulator, recovering what a killed run left: reading
/// stops at the first incomplete or damaged record (or a message that is not a JSON object)
/// and keeps every message before it. Only a regular file is opened (a FIFO or a device
/// would block or never end).
///
/// # Errors
/// [`SimError::Io`] (also for a path that is not a regular file); [`SimError::Log`] when not
/// even the file's header is readable.
pub fn read_log(path: impl AsRef<Path>) -> Result<LogContents> {
    let path = path.as_ref();
    let io = |message: String| SimError::Io {
        path: path.display().to_string(),
        message,
    };
    let meta = std::fs::metadata(path).map_err(|e| io(e.to_string()))?;
    if !meta.is_file() {
        return Err(io("not a regular file (a log is a file)".into()));
    }
    let bytes = std::fs::read(path).map_err(|e| io(e.to_string()))?;
    let mut messages = Vec::new();
    // The mcap crate's reader panics on some damaged records (a record length near 2⁶⁴):
    // such a panic is caught here and reported as the damage it is.
    let read = crate::quiet_panic::catch(|| read_records(&bytes, &mut messages));
    let mut truncated = match read {
        Ok(r) => r?,
        Err(what) => Some(format!("a damaged record (the MCAP reader failed: {what})")),
    };
    if truncated.is_none() && !bytes.ends_with(mcap::MAGIC) {
        truncated = Some("the file ends before its footer".into());
    }
    Ok(LogContents {
        messages,
        truncated,
        bytes: bytes.len() as u64,
    })
}

/// The messages of `bytes` into `messages`, up to the first damaged one; why reading
/// stopped early, if it did.
fn read_records(bytes: &[u8], messages: &mut Vec<LoggedMessage>) -> Result<Option<String>> {
    let mut truncated = None;
    let stream =
        mcap::MessageStream::new_with_options(bytes, mcap::read::Options::IgnoreEndMagic.into())
            .map_err(log_err)?;
    for m in stream {
        let m = match m {
            Ok(m) => m,
            Err(e) => {
                truncated = Some(e.to_string());
                break;
            }
        };
        let data: Value = match serde_json::from_slice(&m.data) {
            Ok(d) => d,
            Err(e) => {
                truncated = Some(format!("a message is not JSON: {e}"));
                break;
            }
        };
        if !data.is_object() {
            truncated = Some(format!(
                "a message on `{}` is not a JSON object",
                m.channel.topic
            ));
            break;
        }
        messages.push(LoggedMessage {
            topic: m.channel.topic.clone(),
            time: m.log_time as f64 * 1e-9,
            data,
        });
    }
    Ok(truncated)
}

/// Every message of a complete MCAP log (for tests and metric recomputation).
///
/// # Errors
/// As [`read_log`], and [`SimError::Log`] for a truncated file (use [`read_log`] to recover
/// one).
pub fn read_messages(path: impl AsRef<Path>) -> Result<Vec<LoggedMessage>> {
    let contents = read_log(path)?;
    match contents.recovery_note() {
        Some(note) => Err(log_err(note)),
        None => Ok(contents.messages),
    }
}
