//! The live view: a run's log channels served over the Foxglove WebSocket protocol
//! (`foxglove.websocket.v1`) on loopback while the run goes, so Foxglove ("Open connection →
//! Foxglove WebSocket → `ws://127.0.0.1:8765`") watches a running simulation.
//!
//! [`LiveServer::start`] binds the port and accepts clients on a thread of its own; every
//! message a run logs (the same JSON as its MCAP file, see [`crate::log`]) is also
//! [`publish`](LiveServer::publish)ed: channels are advertised as they appear, each client gets
//! the messages of the channels it subscribed to, and, on subscribing, the channel's latest
//! message (so a late client still sees the robot's geometry, sent once at the start). The
//! server also sends the simulated time (the protocol's `time` capability). A slow client
//! loses messages (a bounded queue per client) rather than slowing the run. Runs with a live
//! server are paced to real time ([`crate::runner::RunOptions::live`]).
//!
//! # Limits
//! A slow or hostile client cannot grow the server's memory or threads without bound:
//! * at most [`MAX_CLIENTS`] connections at once, handshaking or served (one thread each);
//!   more are closed as they arrive;
//! * a handshake must complete within [`HANDSHAKE_TIMEOUT`];
//! * a message from a client is at most [`MAX_CLIENT_MESSAGE`] bytes (a larger one ends the
//!   connection before it is buffered);
//! * a client subscribes to advertised channels only, at most [`MAX_SUBSCRIPTIONS`];
//! * the server pings every [`PING_EVERY`]; a client from which nothing (not even the pong
//!   every WebSocket client sends by itself) arrives for [`IDLE_TIMEOUT`] is dropped, and a
//!   write that blocks for that long (a client that stopped reading) drops it too.

use crate::error::{Result, SimError};
use std::collections::HashMap;
use std::io::ErrorKind;
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender, TrySendError};
use std::sync::{Arc, Mutex};
use std::time::Duration;
use tungstenite::{Message, WebSocket};

/// The WebSocket subprotocol of Foxglove's live connections.
pub const SUBPROTOCOL: &str = "foxglove.websocket.v1";

/// Messages a client may have queued before it loses the newest ones.
const QUEUE: usize = 4096;

/// Connections served at once (each holds one thread).
pub const MAX_CLIENTS: usize = 16;

/// Longest a client may take to complete the WebSocket handshake.
pub const HANDSHAKE_TIMEOUT: Duration = Duration::from_secs(5);

/// Largest message a client may send \[bytes\] (a subscribe of a few hundred channels).
pub const MAX_CLIENT_MESSAGE: usize = 64 * 1024;

/// Most subscriptions one client may hold.
pub const MAX_SUBSCRIPTIONS: usize = 1024;

/// How often the server pings each client.
pub const PING_EVERY: Duration = Duration::from_secs(5);

/// Silence (nor even a pong) after which a client is dropped.
pub const IDLE_TIMEOUT: Duration = Duration::from_secs(20);

#[derive(Debug, Clone)]
struct Channel {
    id: u32,
    topic: String,
    schema_name: String,
    schema: String,
}

impl Channel {
    fn advertisement(&self) -> serde_json::Value {
        serde_json::json!({
            "id": self.id, "topic": self.topic, "encoding": "json",
            "schemaName": self.schema_name, "schema": self.schema,
            "schemaEncoding": "jsonschema",
        })
    }
}

enum Outgoing {
    Text(String),
    /// A channel's message: (channel, log time [ns], JSON).
    Data(u32, u64, Arc<Vec<u8>>),
    /// The simulated time [ns].
    Time(u64),
}

#[derive(Default)]
struct State {
    channels: Vec<Channel>,
    by_topic: HashMap<String, u32>,
    latest: HashMap<u32, (u64, Arc<Vec<u8>>)>,
    clients: Vec<SyncSender<Outgoing>>,
    connected: usize,
}

impl State {
    fn broadcast(&mut self, make: impl Fn() -> Outgoing) {
        // A client whose thread ended has dropped its receiver: forget it.
        self.clients
            .retain(|c| !matches!(c.try_send(make()), Err(TrySendError::Disconnected(_))));
    }
}

/// A Foxglove WebSocket server on loopback (see the module notes). Cloning shares it; the
/// server stops when the last clone is dropped.
#[derive(Clone)]
pub struct LiveServer {
    inner: Arc<Inner>,
}

struct Inner {
    addr: SocketAddr,
    state: Arc<Mutex<State>>,
    stop: Arc<AtomicBool>,
    /// Connections with a thread now (handshaking or served).
    threads: Arc<AtomicUsize>,
}

impl Drop for Inner {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
    }
}

impl std::fmt::Debug for LiveServer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LiveServer")
            .field("addr", &self.inner.addr)
            .finish()
    }
}

fn io_err(what: &str, e: impl std::fmt::Display) -> SimError {
    SimError::Io {
        path: what.to_string(),
        message: e.to_string(),
    }
}

impl LiveServer {
    /// Serve on `127.0.0.1:port` (`0`: a free port, see [`addr`](Self::addr)).
    ///
    /// # Errors
    /// [`SimError::Io`] when the port cannot be bound.
    pub fn start(port: u16) -> Result<Self> {
        let what = format!("127.0.0.1:{port}");
        let listener = TcpListener::bind(("127.0.0.1", port)).map_err(|e| io_err(&what, e))?;
        listener
            .set_nonblocking(true)
            .map_err(|e| io_err(&what, e))?;
        let addr = listener.local_addr().map_err(|e| io_err(&what, e))?;
        let state = Arc::new(Mutex::new(State::default()));
        let stop = Arc::new(AtomicBool::new(false));
        let threads = Arc::new(AtomicUsize::new(0));
        let (s, st, th) = (state.clone(), stop.clone(), threads.clone());
        std::thread::Builder::new()
            .name("impedance-live".into())
            .spawn(move || accept_loop(&listener, &s, &st, &th))
            .map_err(|e| io_err(&what, e))?;
        Ok(LiveServer {
            inner: Arc::new(Inner {
                addr,
                state,
                stop,
                threads,
            }),
        })
    }

    /// The address served.
    #[must_use]
    pub fn addr(&self) -> SocketAddr {
        self.inner.addr
    }

    /// `ws://127.0.0.1:<port>`.
    #[must_use]
    pub fn url(&self) -> String {
        format!("ws://{}", self.inner.addr)
    }

    /// Clients connected now.
    #[must_use]
    pub fn clients(&self) -> usize {
        self.inner.state.lock().map_or(0, |s| s.connected)
    }

    /// Connections holding a thread now (handshaking or served; at most [`MAX_CLIENTS`]).
    #[must_use]
    pub fn connections(&self) -> usize {
        self.inner.threads.load(Ordering::SeqCst)
    }

    /// Send one logged message (`data`: its JSON) on `topic` to the clients subscribed to it,
    /// advertising the channel first if it is new.
    pub fn publish(&self, topic: &str, schema_name: &str, schema: &str, t_ns: u64, data: &[u8]) {
        let Ok(mut s) = self.inner.state.lock() else {
            return;
        };
        let id = match s.by_topic.get(topic) {
            Some(id) => *id,
            None => {
                let c = Channel {
                    id: s.channels.len() as u32 + 1,
                    topic: topic.to_string(),
                    schema_name: schema_name.to_string(),
                    schema: schema.to_string(),
                };
                let text = serde_json::json!({"op": "advertise", "channels": [c.advertisement()]})
                    .to_string();
                s.broadcast(|| Outgoing::Text(text.clone()));
                s.by_topic.insert(topic.to_string(), c.id);
                let id = c.id;
                s.channels.push(c);
                id
            }
        };
        let data = Arc::new(data.to_vec());
        s.latest.insert(id, (t_ns, data.clone()));
        s.broadcast(|| Outgoing::Data(id, t_ns, data.clone()));
    }

    /// Tell the clients the simulated time \[s\].
    pub fn set_time(&self, t: f64) {
        if let Ok(mut s) = self.inner.state.lock() {
            let ns = (t.max(0.0) * 1e9).round() as u64;
            s.broadcast(|| Outgoing::Time(ns));
        }
    }
}

/// Counts a connection's thread while it lives.
struct Slot(Arc<AtomicUsize>);

impl Drop for Slot {
    fn drop(&mut self) {
        self.0.fetch_sub(1, Ordering::SeqCst);
    }
}

fn accept_loop(
    listener: &TcpListener,
    state: &Arc<Mutex<State>>,
    stop: &Arc<AtomicBool>,
    threads: &Arc<AtomicUsize>,
) {
    while !stop.load(Ordering::SeqCst) {
        match listener.accept() {
            Ok((stream, _)) => {
                if threads.fetch_add(1, Ordering::SeqCst) >= MAX_CLIENTS {
                    // Full: closed at once (dropping the stream), no thread started.
                    threads.fetch_sub(1, Ordering::SeqCst);
                    continue;
                }
                let slot = Slot(threads.clone());
                let (s, st) = (state.clone(), stop.clone());
                let _ = std::thread::Builder::new()
                    .name("impedance-live-client".into())
                    .spawn(move || {
                        let _slot = slot;
                        // A client that fails the handshake or hangs up just ends its thread.
                        let _ = serve_client(stream, &s, &st);
                    });
            }
            Err(e) if e.kind() == ErrorKind::WouldBlock => {
                std::thread::sleep(Duration::from_millis(20));
            }
            Err(_) => std::thread::sleep(Duration::from_millis(100)),
        }
    }
}

fn handshake(stream: TcpStream) -> std::result::Result<WebSocket<Deadline>, String> {
    use tungstenite::handshake::server::{ErrorResponse, Request, Response};
    use tungstenite::protocol::WebSocketConfig;
    stream.set_nonblocking(false).map_err(|e| e.to_string())?;
    // The whole handshake within HANDSHAKE_TIMEOUT: every read waits at most what is left.
    let deadline = std::time::Instant::now() + HANDSHAKE_TIMEOUT;
    let stream = Deadline {
        stream,
        deadline: Some(deadline),
    };
    stream
        .stream
        .set_write_timeout(Some(IDLE_TIMEOUT))
        .map_err(|e| e.to_string())?;
    let callback =
        |req: &Request, mut resp: Response| -> std::result::Result<Response, ErrorResponse> {
            let offered = req
                .headers()
                .get_all("Sec-WebSocket-Protocol")
                .iter()
                .filter_map(|v| v.to_str().ok())
                .flat_map(|v| v.split(','))
                .any(|p| p.trim() == SUBPROTOCOL);
            if offered {
                resp.headers_mut().insert(
                    "Sec-WebSocket-Protocol",
                    tungstenite::http::HeaderValue::from_static(SUBPROTOCOL),
                );
            }
            Ok(resp)
        };
    let config = WebSocketConfig::default()
        .max_message_size(Some(MAX_CLIENT_MESSAGE))
        .max_frame_size(Some(MAX_CLIENT_MESSAGE))
        .read_buffer_size(16 * 1024);
    let ws = tungstenite::accept_hdr_with_config(stream, callback, Some(config))
        .map_err(|e| e.to_string())?;
    let mut ws = ws;
    ws.get_mut().deadline = None;
    ws.get_ref()
        .stream
        .set_read_timeout(Some(Duration::from_millis(5)))
        .map_err(|e| e.to_string())?;
    Ok(ws)
}

/// A client's socket; during the handshake its reads give up at `deadline` (a read timeout
/// alone restarts with every byte a slow client trickles in).
struct Deadline {
    stream: TcpStream,
    deadline: Option<std::time::Instant>,
}

impl std::io::Read for Deadline {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if let Some(deadline) = self.deadline {
            let left = deadline
                .checked_duration_since(std::time::Instant::now())
                .filter(|d| !d.is_zero())
                .ok_or_else(|| {
                    std::io::Error::new(ErrorKind::TimedOut, "the handshake took too long")
                })?;
            self.stream.set_read_timeout(Some(left))?;
        }
        self.stream.read(buf)
    }
}

impl std::io::Write for Deadline {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.stream.write(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.stream.flush()
    }
}

fn data_frame(op: u8, fields: &[&[u8]]) -> Vec<u8> {
    let mut v = vec![op];
    fields.iter().for_each(|f| v.extend_from_slice(f));
    v
}

fn serve_client(
    stream: TcpStream,
    state: &Arc<Mutex<State>>,
    stop: &Arc<AtomicBool>,
) -> std::result::Result<(), String> {
    let mut ws = handshake(stream)?;
    let (tx, rx): (SyncSender<Outgoing>, Receiver<Outgoing>) = sync_channel(QUEUE);
    let info = serde_json::json!({
        "op": "serverInfo", "name": "impedance", "capabilities": ["time"],
        "supportedEncodings": [], "metadata": {}, "sessionId": format!("{}", std::process::id()),
    });
    ws.send(Message::text(info.to_string()))
        .map_err(|e| e.to_string())?;
    let advertised = {
        let mut s = state.lock().map_err(|_| "poisoned")?;
        s.clients.push(tx);
        s.connected += 1;
        let channels: Vec<_> = s.channels.iter().map(Channel::advertisement).collect();
        serde_json::json!({"op": "advertise", "channels": channels}).to_string()
    };
    let result = client_loop(&mut ws, &rx, state, stop, advertised);
    if let Ok(mut s) = state.lock() {
        s.connected -= 1;
    }
    let _ = ws.close(None);
    result
}

fn client_loop(
    ws: &mut WebSocket<Deadline>,
    rx: &Receiver<Outgoing>,
    state: &Arc<Mutex<State>>,
    stop: &Arc<AtomicBool>,
    advertised: String,
) -> std::result::Result<(), String> {
    ws.send(Message::text(advertised))
        .map_err(|e| e.to_string())?;
    // Subscription id per channel id.
    let mut subscribed: HashMap<u32, u32> = HashMap::new();
    let (mut heard, mut pinged) = (std::time::Instant::now(), std::time::Instant::now());
    while !stop.load(Ordering::SeqCst) {
        if heard.elapsed() > IDLE_TIMEOUT {
            return Err("the client went silent".into());
        }
        if pinged.elapsed() >= PING_EVERY {
            ws.send(Message::Ping(Vec::new().into()))
                .map_err(|e| e.to_string())?;
            pinged = std::time::Instant::now();
        }
        let read = ws.read();
        if read.is_ok() {
            heard = std::time::Instant::now();
        }
        match read {
            Ok(Message::Text(text)) => {
                let Ok(v) = serde_json::from_str::<serde_json::Value>(text.as_str()) else {
                    continue;
                };
                match v["op"].as_str() {
                    Some("subscribe") => {
                        for sub in v["subscriptions"].as_array().into_iter().flatten() {
                            let (Some(id), Some(ch)) = (
                                sub["id"].as_u64().and_then(|x| u32::try_from(x).ok()),
                                sub["channelId"]
                                    .as_u64()
                                    .and_then(|x| u32::try_from(x).ok()),
                            ) else {
                                continue;
                            };
                            // Advertised channels only, and a bounded number of them.
                            let known = state
                                .lock()
                                .is_ok_and(|s| (1..=s.channels.len() as u32).contains(&ch));
                            if !known
                                || (subscribed.len() >= MAX_SUBSCRIPTIONS
                                    && !subscribed.contains_key(&ch))
                            {
                                continue;
                            }
                            subscribed.insert(ch, id);
                            let latest = state.lock().ok().and_then(|s| s.latest.get(&ch).cloned());
                            if let Some((t, data)) = latest {
                                let frame =
                                    data_frame(1, &[&id.to_le_bytes(), &t.to_le_bytes(), &data]);
                                ws.send(Message::binary(frame)).map_err(|e| e.to_string())?;
                            }
                        }
                    }
                    Some("unsubscribe") => {
                        for id in v["subscriptionIds"].as_array().into_iter().flatten() {
                            subscribed.retain(|_, s| Some(u64::from(*s)) != id.as_u64());
                        }
                    }
                    _ => {}
                }
            }
            Ok(Message::Close(_)) => return Ok(()),
            Ok(_) => {}
            Err(tungstenite::Error::Io(e))
                if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {}
            Err(e) => return Err(e.to_string()),
        }
        // Everything queued since the last read.
        let mut sent = false;
        while let Ok(out) = rx.try_recv() {
            let msg = match out {
                Outgoing::Text(t) => Message::text(t),
                Outgoing::Data(ch, t, data) => match subscribed.get(&ch) {
                    Some(sub) => Message::binary(data_frame(
                        1,
                        &[&sub.to_le_bytes(), &t.to_le_bytes(), &data],
                    )),
                    None => continue,
                },
                Outgoing::Time(t) => Message::binary(data_frame(2, &[&t.to_le_bytes()])),
            };
            ws.write(msg).map_err(|e| e.to_string())?;
            sent = true;
        }
        if sent {
            ws.flush().map_err(|e| e.to_string())?;
        }
    }
    Ok(())
}
