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

use crate::error::{Result, SimError};
use std::collections::HashMap;
use std::io::ErrorKind;
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender, TrySendError};
use std::sync::{Arc, Mutex};
use std::time::Duration;
use tungstenite::{Message, WebSocket};

/// The WebSocket subprotocol of Foxglove's live connections.
pub const SUBPROTOCOL: &str = "foxglove.websocket.v1";

/// Messages a client may have queued before it loses the newest ones.
const QUEUE: usize = 4096;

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
        let (s, st) = (state.clone(), stop.clone());
        std::thread::Builder::new()
            .name("impedance-live".into())
            .spawn(move || accept_loop(&listener, &s, &st))
            .map_err(|e| io_err(&what, e))?;
        Ok(LiveServer {
            inner: Arc::new(Inner { addr, state, stop }),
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

fn accept_loop(listener: &TcpListener, state: &Arc<Mutex<State>>, stop: &Arc<AtomicBool>) {
    while !stop.load(Ordering::SeqCst) {
        match listener.accept() {
            Ok((stream, _)) => {
                let (s, st) = (state.clone(), stop.clone());
                let _ = std::thread::Builder::new()
                    .name("impedance-live-client".into())
                    .spawn(move || {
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

fn handshake(stream: TcpStream) -> std::result::Result<WebSocket<TcpStream>, String> {
    use tungstenite::handshake::server::{ErrorResponse, Request, Response};
    stream.set_nonblocking(false).map_err(|e| e.to_string())?;
    stream
        .set_read_timeout(Some(Duration::from_secs(5)))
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
    let ws = tungstenite::accept_hdr(stream, callback).map_err(|e| e.to_string())?;
    ws.get_ref()
        .set_read_timeout(Some(Duration::from_millis(5)))
        .map_err(|e| e.to_string())?;
    Ok(ws)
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
    ws: &mut WebSocket<TcpStream>,
    rx: &Receiver<Outgoing>,
    state: &Arc<Mutex<State>>,
    stop: &Arc<AtomicBool>,
    advertised: String,
) -> std::result::Result<(), String> {
    ws.send(Message::text(advertised))
        .map_err(|e| e.to_string())?;
    // Subscription id per channel id.
    let mut subscribed: HashMap<u32, u32> = HashMap::new();
    while !stop.load(Ordering::SeqCst) {
        match ws.read() {
            Ok(Message::Text(text)) => {
                let Ok(v) = serde_json::from_str::<serde_json::Value>(text.as_str()) else {
                    continue;
                };
                match v["op"].as_str() {
                    Some("subscribe") => {
                        for sub in v["subscriptions"].as_array().into_iter().flatten() {
                            let (Some(id), Some(ch)) =
                                (sub["id"].as_u64(), sub["channelId"].as_u64())
                            else {
                                continue;
                            };
                            subscribed.insert(ch as u32, id as u32);
                            let latest = state
                                .lock()
                                .ok()
                                .and_then(|s| s.latest.get(&(ch as u32)).cloned());
                            if let Some((t, data)) = latest {
                                let frame = data_frame(
                                    1,
                                    &[&(id as u32).to_le_bytes(), &t.to_le_bytes(), &data],
                                );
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
