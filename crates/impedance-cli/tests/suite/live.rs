//! `impedance run <scenario> --live`: a WebSocket client speaking Foxglove's protocol connects,
//! gets the server info and the advertised channels, subscribes, and receives the run's
//! messages (the robot's geometry latched from the start, `/tf`, the joint states) and the
//! simulated time, while the run goes in real time.

use serde_json::Value;
use std::collections::HashMap;
use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use tungstenite::client::IntoClientRequest;
use tungstenite::Message;

#[test]
fn a_foxglove_client_watches_a_live_run() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_impedance"))
        .args([
            "run",
            "kinova-wall",
            "--live-port",
            "0",
            "--duration",
            "1.5",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut err = BufReader::new(child.stderr.take().unwrap());
    let mut line = String::new();
    err.read_line(&mut line).unwrap();
    let url = line
        .split_whitespace()
        .find(|w| w.starts_with("ws://"))
        .unwrap_or_else(|| panic!("no URL in `{line}`"))
        .to_string();
    let mut req = url.as_str().into_client_request().unwrap();
    req.headers_mut().insert(
        "Sec-WebSocket-Protocol",
        "foxglove.websocket.v1".parse().unwrap(),
    );
    let (mut ws, resp) = tungstenite::connect(req).unwrap();
    assert_eq!(
        resp.headers()["Sec-WebSocket-Protocol"],
        "foxglove.websocket.v1"
    );
    let text = |m: Message| -> Value { serde_json::from_str(m.to_text().unwrap()).unwrap() };
    let info = text(ws.read().unwrap());
    assert_eq!(info["op"], "serverInfo");
    assert!(info["capabilities"]
        .as_array()
        .unwrap()
        .contains(&"time".into()));
    // Channel id → (topic, schema name); subscription id = channel id here.
    let mut channels: HashMap<u64, (String, String)> = HashMap::new();
    let mut received: HashMap<String, Vec<Value>> = HashMap::new();
    let mut times = Vec::new();
    loop {
        let m = match ws.read() {
            Ok(m) => m,
            Err(_) => break, // the run ended and the server went away
        };
        match m {
            Message::Text(_) => {
                let v = text(m);
                assert_eq!(v["op"], "advertise", "{v}");
                let mut subs = Vec::new();
                for c in v["channels"].as_array().unwrap() {
                    let id = c["id"].as_u64().unwrap();
                    assert_eq!(c["encoding"], "json");
                    assert_eq!(c["schemaEncoding"], "jsonschema");
                    serde_json::from_str::<Value>(c["schema"].as_str().unwrap()).unwrap();
                    channels.insert(
                        id,
                        (
                            c["topic"].as_str().unwrap().to_string(),
                            c["schemaName"].as_str().unwrap().to_string(),
                        ),
                    );
                    subs.push(serde_json::json!({"id": id, "channelId": id}));
                }
                if !subs.is_empty() {
                    let s = serde_json::json!({"op": "subscribe", "subscriptions": subs});
                    ws.send(Message::text(s.to_string())).unwrap();
                }
            }
            Message::Binary(b) => match b[0] {
                1 => {
                    let sub = u32::from_le_bytes(b[1..5].try_into().unwrap()) as u64;
                    let (topic, _) = &channels[&sub];
                    let v: Value = serde_json::from_slice(&b[13..]).unwrap();
                    received.entry(topic.clone()).or_default().push(v);
                }
                2 => times.push(u64::from_le_bytes(b[1..9].try_into().unwrap())),
                op => panic!("unknown opcode {op}"),
            },
            Message::Close(_) => break,
            _ => {}
        }
    }
    let status = child.wait().unwrap();
    assert!(status.success(), "{status}");
    let schema = |topic: &str| {
        channels
            .values()
            .find(|(t, _)| t == topic)
            .map(|(_, s)| s.as_str())
    };
    assert_eq!(schema("/tf"), Some("foxglove.FrameTransforms"));
    assert_eq!(schema("/scene/robot"), Some("foxglove.SceneUpdate"));
    assert_eq!(schema("/ee/pose"), Some("foxglove.PoseInFrame"));
    // Sent once at t = 0, before the client subscribed: delivered as the channel's latest.
    assert_eq!(received["/scene/robot"].len(), 1);
    assert!(
        received["/scene/robot"][0]["entities"]
            .as_array()
            .unwrap()
            .len()
            >= 7
    );
    assert!(received["/tf"].len() > 50, "{}", received["/tf"].len());
    assert!(received["/joint_states"].len() > 500);
    let last = received["/joint_states"].last().unwrap()["t"]
        .as_f64()
        .unwrap();
    assert!((last - 1.5).abs() < 1e-6, "{last}");
    assert!(times.windows(2).all(|w| w[0] <= w[1]));
    assert!(*times.last().unwrap() >= 1_400_000_000);
}
