//! The live server against hostile clients on loopback: half-open connections, too many
//! clients, an oversized frame, subscriptions to channels never advertised and more of them
//! than a client may hold. Every count stays bounded; the server keeps serving a well-behaved
//! client. (Waits are polls bounded by a count that only guards a hang; nothing is timed.)

use impedance_sim::live::{LiveServer, MAX_CLIENTS, MAX_SUBSCRIPTIONS};
use std::collections::HashSet;
use std::io::Write;
use std::net::TcpStream;
use std::time::Duration;
use tungstenite::client::IntoClientRequest;
use tungstenite::{Message, WebSocket};

type Client = WebSocket<tungstenite::stream::MaybeTlsStream<TcpStream>>;

fn connect(server: &LiveServer) -> tungstenite::Result<Client> {
    let mut req = server.url().into_client_request().unwrap();
    req.headers_mut().insert(
        "Sec-WebSocket-Protocol",
        "foxglove.websocket.v1".parse().unwrap(),
    );
    let (ws, _) = tungstenite::connect(req)?;
    Ok(ws)
}

/// Reads of `ws` give up after 200 ms (WouldBlock) from now on.
fn with_timeout(ws: &Client) {
    if let tungstenite::stream::MaybeTlsStream::Plain(s) = ws.get_ref() {
        s.set_read_timeout(Some(Duration::from_millis(200)))
            .unwrap();
    }
}

/// Polls of [`eventually`] before it gives up: a guard against a hung server (over two
/// minutes, far beyond any of the server's own timeouts), not a measure of its speed.
const POLLS: usize = 6000;

/// Poll `cond` (every 20 ms, at most [`POLLS`] times); whether it held.
fn eventually(mut cond: impl FnMut() -> bool) -> bool {
    for _ in 0..POLLS {
        if cond() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    cond()
}

fn rss_kib() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

#[test]
fn half_open_connections_are_bounded_and_time_out() {
    let server = LiveServer::start(0).unwrap();
    // Three times the limit of connections that never send a byte.
    let idle: Vec<TcpStream> = (0..3 * MAX_CLIENTS)
        .filter_map(|_| TcpStream::connect(server.addr()).ok())
        .collect();
    assert!(!idle.is_empty());
    std::thread::sleep(Duration::from_millis(300));
    assert!(
        server.connections() <= MAX_CLIENTS,
        "{} connections hold a thread",
        server.connections()
    );
    // A slow client trickling its request does not extend the handshake past its limit.
    let mut slow = TcpStream::connect(server.addr()).unwrap();
    let _ = slow.write_all(b"GET / HTTP/1.1\r\n");
    assert!(
        eventually(|| server.connections() == 0),
        "{} half-open connections still hold a thread",
        server.connections()
    );
    drop(idle);
    // And the server still serves.
    let mut ws = connect(&server).unwrap();
    let info = ws.read().unwrap();
    assert!(info.to_text().unwrap().contains("serverInfo"));
}

#[test]
fn clients_beyond_the_limit_are_closed() {
    let server = LiveServer::start(0).unwrap();
    let clients: Vec<Client> = (0..MAX_CLIENTS)
        .map(|_| connect(&server).unwrap())
        .collect();
    assert!(eventually(|| server.clients() == MAX_CLIENTS));
    // One more: closed before or right after its handshake, never served.
    let extra = connect(&server);
    if let Ok(mut ws) = extra {
        assert!(ws.read().is_err(), "a client beyond the limit was served");
    }
    assert!(server.connections() <= MAX_CLIENTS);
    drop(clients);
    assert!(eventually(|| server.clients() == 0));
    assert!(
        connect(&server).is_ok(),
        "the server refuses clients after the crowd left"
    );
}

#[test]
fn an_oversized_frame_ends_the_connection_without_growing_the_server() {
    let server = LiveServer::start(0).unwrap();
    server.publish("/a", "A", "{}", 0, b"{}");
    let before = rss_kib();
    // Four clients, each one 9.2 MB subscribe frame (which grew the server by ≈ 220 MB each).
    let big = format!(
        "{{\"op\":\"subscribe\",\"subscriptions\":[{}]}}",
        (0..300_000)
            .map(|i| format!("{{\"id\":{i},\"channelId\":{i}}}"))
            .collect::<Vec<_>>()
            .join(",")
    );
    assert!(big.len() > 9_000_000);
    for _ in 0..4 {
        let mut ws = connect(&server).unwrap();
        with_timeout(&ws);
        let _ = ws.send(Message::text(big.clone()));
        // The server closes on it (reads of at most 200 ms each; the count guards a hang).
        let mut closed = false;
        for _ in 0..POLLS {
            match ws.read() {
                Ok(Message::Close(_)) | Err(tungstenite::Error::ConnectionClosed) => {
                    closed = true;
                    break;
                }
                Err(tungstenite::Error::Io(e))
                    if matches!(
                        e.kind(),
                        std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                    ) => {}
                Err(_) => {
                    closed = true;
                    break;
                }
                Ok(_) => {}
            }
        }
        assert!(closed, "the server kept a client that sent a 9 MB frame");
    }
    assert!(eventually(|| server.connections() == 0));
    if let (Some(a), Some(b)) = (before, rss_kib()) {
        // The frames themselves are the test's (≈ 9 MB each, freed); the server buffers at
        // most 64 KiB of each.
        assert!(b < a + 64 * 1024, "RSS grew from {a} KiB to {b} KiB");
    }
}

#[test]
fn subscriptions_are_to_advertised_channels_and_bounded() {
    let server = LiveServer::start(0).unwrap();
    let n = MAX_SUBSCRIPTIONS + 100;
    for k in 0..n {
        server.publish(&format!("/c{k}"), "C", "{}", 0, b"{}");
    }
    let mut ws = connect(&server).unwrap();
    // serverInfo, then the advertisement of every channel.
    let mut ids = Vec::new();
    while ids.len() < n {
        let m = ws.read().unwrap();
        let v: serde_json::Value = serde_json::from_str(m.to_text().unwrap()).unwrap();
        if v["op"] == "advertise" {
            ids.extend(
                v["channels"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|c| c["id"].as_u64().unwrap()),
            );
        }
    }
    // Every advertised channel and as many that never were, in frames under the limit.
    let all: Vec<u64> = ids
        .iter()
        .copied()
        .chain((1..=n as u64).map(|i| 1_000_000 + i))
        .collect();
    for chunk in all.chunks(500) {
        let subs: Vec<_> = chunk
            .iter()
            .map(|c| serde_json::json!({"id": c, "channelId": c}))
            .collect();
        let msg = serde_json::json!({"op": "subscribe", "subscriptions": subs});
        ws.send(Message::text(msg.to_string())).unwrap();
    }
    for k in 0..n {
        server.publish(&format!("/c{k}"), "C", "{}", 1, b"{\"x\":1}");
    }
    with_timeout(&ws);
    // Data frames: op 1, subscription id (u32), time (u64), payload.
    let mut seen = HashSet::new();
    let mut reads = 0;
    let mut quiet = 0;
    while quiet < 5 && reads < 10 * POLLS {
        reads += 1;
        match ws.read() {
            Ok(Message::Binary(b)) if b.first() == Some(&1) => {
                seen.insert(u32::from_le_bytes(b[1..5].try_into().unwrap()));
                quiet = 0;
            }
            Ok(_) => {}
            Err(_) => quiet += 1,
        }
    }
    assert_eq!(seen.len(), MAX_SUBSCRIPTIONS, "subscriptions honoured");
    assert!(
        seen.iter().all(|s| u64::from(*s) <= n as u64),
        "an unadvertised channel was served"
    );
}
