//! The live view (feature `live`): the Foxglove SDK's WebSocket server on the loopback, fed by a
//! real condition of the pilot study while it runs, read by WebSocket clients of our own that
//! speak the Foxglove WebSocket protocol from its specification (JSON text frames; binary
//! frames `0x01` message data: u32 subscription id, u64 log time, payload; `0x02` time: u64).
//!
//! The run goes in phases of simulated time (250 steps). At a phase's step the run waits until
//! the client connected throughout has received everything sent so far (its queue on the server
//! never overflows, so its counts are exact), every other client that reads has caught up with
//! the time, and every client has done its part of the phase (connect, subscribe, unsubscribe,
//! stall, drop, send garbage); the server works on what they sent while the run goes on.
//! Nothing depends on the machine's speed: every wait has a generous guard that only fails a
//! test that would hang.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests unwrap: a failure is the test failing

use dhm::coupled::{CoupledError, CoupledSim};
use dhm::record::mcap::{frame_transforms, scene_update, SIGNALS_SCHEMA, TOPIC_SCENE, TOPIC_SIGNALS, TOPIC_TF};
use dhm::record::{LiveOptions, LiveView, Recorder};
use dhm::scenario::{Condition, Scenario};
use dhm::study::{run_condition, run_condition_observed, write_condition_outputs, RunObserver};
use foxglove::messages::{FrameTransforms, SceneUpdate};
use foxglove::Decode;
use rand::{RngCore, SeedableRng};
use std::collections::BTreeMap;
use std::io::Read;
use std::net::{Shutdown, TcpStream};
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::sync::Arc;
use std::time::{Duration, Instant};
use tungstenite::client::IntoClientRequest;
use tungstenite::{Message, WebSocket};

/// The failure guard of every wait: far beyond what any wait takes on a busy machine.
const GUARD: Duration = Duration::from_secs(120);
/// Steps between two phases.
const STEPS_PER_PHASE: usize = 250;
/// The scene is sampled every this many steps (100 Hz at the scenario's 1 ms).
const SCENE_EVERY: usize = 10;
const TOPICS: [&str; 3] = [TOPIC_SIGNALS, TOPIC_TF, TOPIC_SCENE];

fn u32_le(b: &[u8]) -> u32 {
    u32::from_le_bytes(b[..4].try_into().unwrap())
}

fn u64_le(b: &[u8]) -> u64 {
    u64::from_le_bytes(b[..8].try_into().unwrap())
}

/// A log time (ns) as the files and the server stamp simulated time `t` (s).
fn nanos(t: f64) -> u64 {
    if t.is_finite() && t > 0.0 {
        (t * 1e9).round() as u64
    } else {
        0
    }
}

/// Waits until `done()`, calling `between()` meanwhile; panics after [`GUARD`] naming `what`.
fn wait_until(what: &str, mut done: impl FnMut() -> bool, mut between: impl FnMut()) {
    let start = Instant::now();
    while !done() {
        assert!(start.elapsed() < GUARD, "no progress in {GUARD:?}: {what}");
        between();
    }
}

/// The `/signals` payload decoded from its wire format without the schema: fields 1, 2, … of
/// wire type 1 (64 bits), each a double.
fn decode_signals(mut b: &[u8]) -> Vec<f64> {
    let mut values = Vec::new();
    while !b.is_empty() {
        let (mut key, mut shift) = (0u64, 0);
        loop {
            let byte = b[0];
            b = &b[1..];
            key |= u64::from(byte & 0x7f) << shift;
            shift += 7;
            if byte & 0x80 == 0 {
                break;
            }
        }
        assert_eq!(key & 7, 1, "wire type of a double");
        assert_eq!(key >> 3, values.len() as u64 + 1, "fields in order");
        values.push(f64::from_le_bytes(b[..8].try_into().unwrap()));
        b = &b[8..];
    }
    values
}

/// A Foxglove WebSocket client on a TCP stream.
struct Client {
    ws: WebSocket<TcpStream>,
    capabilities: Vec<String>,
    /// Topic → (server channel id, message encoding, schema name, schema encoding), of the
    /// channels advertised and not withdrawn.
    channels: BTreeMap<String, (u64, String, String, String)>,
    /// Every topic advertised, with its channel as `channels`.
    advertised: BTreeMap<String, (u64, String, String, String)>,
    /// Subscriptions held: id → topic.
    subs: BTreeMap<u32, String>,
    /// Every subscription id this client used, with its topic and the messages that came for it.
    ever: BTreeMap<u32, (String, usize)>,
    next_sub: u32,
    /// Status messages received: (level, message).
    statuses: Vec<(u64, String)>,
    /// Message data received, if kept: (topic, log time, payload).
    data: Vec<(String, u64, Vec<u8>)>,
    keep_data: bool,
    /// Per topic: messages received and the largest log time.
    counts: BTreeMap<String, (usize, u64)>,
    /// Time messages received.
    times: Vec<u64>,
    /// The server's close frame arrived.
    closed_by_server: bool,
    /// Where to publish the last time message received, if anywhere.
    time_slot: Option<Arc<AtomicU64>>,
}

impl Client {
    /// The WebSocket handshake with the `foxglove.sdk.v1` subprotocol on `stream`, then reads
    /// until the three channels of the run are advertised.
    fn handshake(stream: TcpStream, keep_data: bool) -> Client {
        let port = stream.peer_addr().unwrap().port();
        let mut req = format!("ws://127.0.0.1:{port}").into_client_request().unwrap();
        req.headers_mut().insert("Sec-WebSocket-Protocol", "foxglove.sdk.v1".parse().unwrap());
        stream.set_read_timeout(Some(GUARD)).unwrap();
        let (ws, _resp) = tungstenite::client(req, stream).expect("WebSocket handshake");
        ws.get_ref().set_read_timeout(Some(Duration::from_millis(20))).unwrap();
        let mut c = Client {
            ws,
            capabilities: Vec::new(),
            channels: BTreeMap::new(),
            advertised: BTreeMap::new(),
            subs: BTreeMap::new(),
            ever: BTreeMap::new(),
            next_sub: 1,
            statuses: Vec::new(),
            data: Vec::new(),
            keep_data,
            counts: BTreeMap::new(),
            times: Vec::new(),
            closed_by_server: false,
            time_slot: None,
        };
        c.pump_until("the run's channels are advertised", |c| c.channels.len() == 3);
        c
    }

    fn connect(port: u16, keep_data: bool) -> Client {
        Client::handshake(TcpStream::connect(("127.0.0.1", port)).expect("connect to the live server"), keep_data)
    }

    /// Reads one message (or nothing for 20 ms). An error is the connection's end.
    fn pump(&mut self) -> Result<(), tungstenite::Error> {
        let msg = match self.ws.read() {
            Ok(m) => m,
            Err(tungstenite::Error::Io(e)) if matches!(e.kind(), std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut) => return Ok(()),
            Err(e) => return Err(e),
        };
        match msg {
            Message::Text(text) => {
                let v: serde_json::Value = serde_json::from_str(&text).expect("JSON text frame");
                match v["op"].as_str() {
                    Some("serverInfo") => {
                        self.capabilities = v["capabilities"].as_array().unwrap().iter().map(|c| c.as_str().unwrap().to_string()).collect();
                    }
                    Some("advertise") => {
                        for c in v["channels"].as_array().unwrap() {
                            let s = |k: &str| c[k].as_str().unwrap_or("").to_string();
                            let channel = (c["id"].as_u64().unwrap(), s("encoding"), s("schemaName"), s("schemaEncoding"));
                            self.advertised.insert(s("topic"), channel.clone());
                            self.channels.insert(s("topic"), channel);
                        }
                    }
                    Some("unadvertise") => {
                        let gone: Vec<u64> = v["channelIds"].as_array().unwrap().iter().map(|i| i.as_u64().unwrap()).collect();
                        self.channels.retain(|_, c| !gone.contains(&c.0));
                    }
                    Some("status") => self.statuses.push((v["level"].as_u64().unwrap(), v["message"].as_str().unwrap().to_string())),
                    _ => {}
                }
            }
            Message::Binary(b) => match b[0] {
                0x01 => {
                    let sub = u32_le(&b[1..]);
                    let (topic, n) = self.ever.get_mut(&sub).unwrap_or_else(|| panic!("message for subscription {sub}, never made"));
                    *n += 1;
                    let log_time = u64_le(&b[5..]);
                    let (count, last) = self.counts.entry(topic.clone()).or_default();
                    assert!(log_time >= *last, "{topic}: log times run forward");
                    (*count, *last) = (*count + 1, log_time);
                    if self.keep_data {
                        self.data.push((topic.clone(), log_time, b[13..].to_vec()));
                    }
                }
                0x02 => {
                    self.times.push(u64_le(&b[1..]));
                    if let Some(slot) = &self.time_slot {
                        slot.store(u64_le(&b[1..]), Ordering::SeqCst);
                    }
                }
                other => panic!("unexpected binary opcode {other}"),
            },
            Message::Close(_) => self.closed_by_server = true,
            _ => {}
        }
        Ok(())
    }

    /// Reads until `done`; the connection ending first fails the test.
    fn pump_until(&mut self, what: &str, mut done: impl FnMut(&Client) -> bool) {
        let start = Instant::now();
        while !done(self) {
            assert!(start.elapsed() < GUARD, "no progress in {GUARD:?}: {what}");
            if let Err(e) = self.pump() {
                panic!("connection ended ({e}) while waiting until {what}");
            }
        }
    }

    /// Reads until the connection ends (the server closed it, or answered a close).
    fn pump_to_end(&mut self) {
        let start = Instant::now();
        while self.pump().is_ok() {
            assert!(start.elapsed() < GUARD, "the connection did not end in {GUARD:?}");
        }
    }

    fn send_text(&mut self, text: String) {
        self.ws.send(Message::Text(text.into())).expect("send");
    }

    fn channel_id(&self, topic: &str) -> u64 {
        self.channels[topic].0
    }

    /// Subscribes to `topic` under a new subscription id, then makes sure the server holds it.
    fn subscribe(&mut self, topic: &str) {
        let id = self.next_sub;
        self.next_sub += 1;
        self.send_text(serde_json::json!({"op": "subscribe", "subscriptions": [{"id": id, "channelId": self.channel_id(topic)}]}).to_string());
        self.subs.insert(id, topic.to_string());
        self.ever.insert(id, (topic.to_string(), 0));
        self.confirm_subscriptions();
    }

    fn unsubscribe(&mut self, topic: &str) {
        let ids: Vec<u32> = self.subs.iter().filter(|(_, t)| t.as_str() == topic).map(|(&id, _)| id).collect();
        self.send_text(serde_json::json!({"op": "unsubscribe", "subscriptionIds": ids}).to_string());
        self.subs.retain(|id, _| !ids.contains(id));
    }

    /// Subscribes once more, under fresh ids, to every channel it holds: the server, handling a
    /// client's messages in order, answers each with a warning that it is already subscribed,
    /// so the subscriptions are in place when the warnings are here.
    fn confirm_subscriptions(&mut self) {
        let channels: Vec<u64> = self.subs.values().map(|t| self.channel_id(t)).collect();
        let before = self.statuses.len();
        let subs: Vec<_> = channels
            .iter()
            .map(|ch| {
                self.next_sub += 1;
                serde_json::json!({"id": self.next_sub - 1, "channelId": ch})
            })
            .collect();
        self.send_text(serde_json::json!({"op": "subscribe", "subscriptions": subs}).to_string());
        self.pump_until("the subscriptions are confirmed", |c| c.statuses.len() >= before + channels.len());
        for (ch, (level, msg)) in channels.iter().zip(&self.statuses[before..]) {
            assert_eq!((*level, msg.as_str()), (1, format!("Client is already subscribed to channel: {ch}; ignoring subscription").as_str()));
        }
    }

    /// Messages received on the subscriptions held.
    fn received_on_held(&self, topic: &str) -> usize {
        self.subs.iter().filter(|(_, t)| t.as_str() == topic).map(|(id, _)| self.ever[id].1).sum()
    }
}

/// Where the run and its clients stand.
struct Stage {
    /// Phases the run has reached (1: before the first step; k: after step (k − 1) × 250).
    reached: AtomicUsize,
    /// Per scripted client: the phase up to which it has done its part.
    acked: Vec<AtomicUsize>,
    /// Messages the client connected throughout has received: /signals, /tf, time.
    good: [AtomicUsize; 3],
    /// Per scripted client: the last time message it received while it reads, or `u64::MAX`
    /// (not connected, stalled, closing, or no time message yet since it connected).
    times: Vec<Arc<AtomicU64>>,
    /// The server is stopped (the clients left connected may then read to their end).
    stopped: AtomicBool,
}

impl Stage {
    fn phase(&self) -> usize {
        self.reached.load(Ordering::SeqCst)
    }

    /// Waits until the server is stopped, longer than the test waits for the stop.
    fn wait_for_stop(&self) {
        let start = Instant::now();
        while !self.stopped.load(Ordering::SeqCst) {
            assert!(start.elapsed() < 3 * GUARD, "the server was not stopped");
            std::thread::sleep(Duration::from_millis(1));
        }
    }

    fn ack(&self, client: usize, phase: usize) {
        self.acked[client].store(phase, Ordering::SeqCst);
    }

    /// The run reaches `phase` and waits until every client has done its part of it.
    fn advance(&self, phase: usize) {
        self.reached.store(phase, Ordering::SeqCst);
        for (i, a) in self.acked.iter().enumerate() {
            wait_until(
                &format!("client {i} does its part of phase {phase}"),
                || a.load(Ordering::SeqCst) >= phase,
                || std::thread::sleep(Duration::from_millis(1)),
            );
        }
    }
}

/// The live view watching the run, and the phases.
struct Gate<'a> {
    live: &'a mut LiveView,
    stage: &'a Stage,
}

impl RunObserver for Gate<'_> {
    fn started(&mut self, c: &Condition, rec: &Recorder) -> Result<(), CoupledError> {
        self.live.started(c, rec)?;
        self.stage.advance(1);
        Ok(())
    }
    fn stepped(&mut self, sim: &mut CoupledSim, rec: &Recorder, i: usize, n: usize) -> Result<(), CoupledError> {
        self.live.stepped(sim, rec, i, n)?;
        if i.is_multiple_of(STEPS_PER_PHASE) {
            // Unthinned: one /signals and one time message per step, one /tf per scene sample.
            let want = [i, rec.scene_len(), i];
            for (k, got) in self.stage.good.iter().enumerate() {
                wait_until(
                    &format!("the client connected throughout receives {} messages ({k})", want[k]),
                    || got.load(Ordering::SeqCst) >= want[k],
                    || std::thread::sleep(Duration::from_millis(1)),
                );
            }
            // And every other client that reads has caught up with the time of this step, so
            // no client's queues fill for lag alone.
            let t = nanos(rec.row(rec.len() - 1)[0]);
            for (k, slot) in self.stage.times.iter().enumerate() {
                wait_until(&format!("client {k} catches up"), || slot.load(Ordering::SeqCst) >= t, || std::thread::sleep(Duration::from_millis(1)));
            }
            self.stage.advance(1 + i / STEPS_PER_PHASE);
        }
        Ok(())
    }
}

/// What a client does at a phase.
#[derive(Debug, Clone, Copy)]
enum Act {
    /// Connects and subscribes to these topics.
    Connect(&'static [&'static str]),
    Subscribe(&'static str),
    Unsubscribe(&'static str),
    UnsubscribeAll,
    /// Stops reading (the server's queue for it fills).
    Stall,
    /// TCP close without a close frame: FIN.
    Fin,
    /// TCP close without a close frame: RST (SO_LINGER 0).
    Rst,
    /// Close frame, then reads until the connection ends.
    Polite,
}

const ALL: &[&str] = &TOPICS;

/// Ten clients that subscribe, unsubscribe and drop mid-run: (phase, act), in phase order.
fn churn_scripts() -> Vec<Vec<(usize, Act)>> {
    use Act::*;
    vec![
        vec![(1, Connect(ALL)), (3, Unsubscribe(TOPIC_SIGNALS)), (5, Subscribe(TOPIC_SIGNALS)), (7, Fin)],
        vec![(1, Connect(ALL)), (4, Rst)],
        vec![(2, Connect(ALL)), (3, UnsubscribeAll), (4, Polite)],
        vec![(2, Connect(&[TOPIC_TF])), (4, Subscribe(TOPIC_SCENE)), (6, UnsubscribeAll), (8, Subscribe(TOPIC_SIGNALS)), (10, Rst)],
        vec![(3, Connect(ALL)), (4, Stall), (6, Rst)],
        vec![(3, Connect(ALL)), (5, Polite), (6, Connect(ALL)), (9, Fin)],
        vec![(4, Connect(ALL)), (5, Fin), (7, Connect(&[TOPIC_SIGNALS])), (11, Polite)],
        vec![(5, Connect(ALL)), (6, Unsubscribe(TOPIC_TF)), (7, Subscribe(TOPIC_TF)), (8, Unsubscribe(TOPIC_TF)), (9, Subscribe(TOPIC_TF)), (12, Rst)],
        vec![(6, Connect(ALL)), (6, Unsubscribe(TOPIC_SIGNALS)), (8, Polite)],
        vec![(7, Connect(ALL)), (8, Stall), (10, Fin)],
    ]
}

/// Plays a churning client's script; returns the messages it received.
fn churner(port: u16, stage: &Stage, me: usize, script: &[(usize, Act)]) -> usize {
    let mut client: Option<Client> = None;
    let mut stalled = false;
    let mut received = 0;
    stage.ack(me, script[0].0 - 1);
    for (j, &(phase, act)) in script.iter().enumerate() {
        wait_until(
            &format!("phase {phase}"),
            || stage.phase() >= phase,
            || match client.as_mut() {
                Some(c) if !stalled => c.pump().unwrap_or_else(|e| panic!("client {me}: the server dropped it ({e})")),
                _ => std::thread::sleep(Duration::from_millis(1)),
            },
        );
        if let Some(c) = client.as_mut().filter(|_| !stalled) {
            // Served while connected: what it held through the steps before this phase came.
            for topic in [TOPIC_SIGNALS, TOPIC_TF] {
                if c.subs.values().any(|t| t == topic) && script[..j].last().is_some_and(|&(p, _)| p < phase) {
                    c.pump_until(&format!("client {me} receives {topic}"), |c| c.received_on_held(topic) > 0);
                }
            }
        }
        match act {
            Act::Connect(topics) => {
                let mut c = Client::connect(port, false);
                for t in topics {
                    c.subscribe(t);
                }
                c.time_slot = Some(stage.times[me].clone());
                (client, stalled) = (Some(c), false);
            }
            Act::Subscribe(t) => client.as_mut().unwrap().subscribe(t),
            Act::Unsubscribe(t) => client.as_mut().unwrap().unsubscribe(t),
            Act::UnsubscribeAll => {
                let c = client.as_mut().unwrap();
                for t in TOPICS {
                    c.unsubscribe(t);
                }
            }
            Act::Stall => {
                stalled = true;
                client.as_mut().unwrap().time_slot = None;
                stage.times[me].store(u64::MAX, Ordering::SeqCst);
            }
            Act::Fin | Act::Rst | Act::Polite => {
                let mut c = client.take().unwrap();
                c.time_slot = None;
                stage.times[me].store(u64::MAX, Ordering::SeqCst);
                received += c.counts.values().map(|x| x.0).sum::<usize>();
                match act {
                    Act::Fin => c.ws.get_ref().shutdown(Shutdown::Both).unwrap(),
                    Act::Rst => socket2::SockRef::from(c.ws.get_ref()).set_linger(Some(Duration::ZERO)).unwrap(),
                    _ => {
                        c.ws.close(None).unwrap();
                        c.pump_to_end();
                    }
                }
            }
        }
        stage.ack(me, script.get(j + 1).map_or(usize::MAX, |n| n.0 - 1));
    }
    assert!(client.is_none(), "client {me} drops before the run ends");
    received
}

/// A garbage message, the status it earns (its level and the start of its text) or none.
type Garbage = (Message, Option<(u64, &'static str)>);

/// The client that sends malformed and oversized messages. Returns the statuses it received.
fn malformed(port: u16, stage: &Stage, me: usize) -> Vec<(u64, String)> {
    const MB4: usize = 4 << 20;
    const INVALID: (u64, &str) = (2, "Invalid message: ");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut garbage = |n: usize| {
        let mut b = vec![0u8; n];
        rng.fill_bytes(&mut b);
        b
    };
    let wait_phase = |c: &mut Client, phase: usize| {
        wait_until(&format!("phase {phase}"), || stage.phase() >= phase, || c.pump().expect("the server keeps serving the client that sent garbage"))
    };
    stage.ack(me, 0);
    wait_until("phase 1", || stage.phase() >= 1, || std::thread::sleep(Duration::from_millis(1)));
    let mut c = Client::connect(port, false);
    c.subscribe(TOPIC_SIGNALS);
    c.time_slot = Some(stage.times[me].clone());
    let (tf, scene) = (c.channel_id(TOPIC_TF), c.channel_id(TOPIC_SCENE));
    stage.ack(me, 2);

    // Text: each answered in turn, while the run waits.
    wait_phase(&mut c, 3);
    let sub = |subs: serde_json::Value| Message::Text(serde_json::json!({"op": "subscribe", "subscriptions": subs}).to_string().into());
    let texts: Vec<Garbage> = vec![
        (Message::Text("this is not JSON {".into()), Some(INVALID)),
        (Message::Text(r#"{"op":"noSuchOperation","x":1}"#.into()), Some(INVALID)),
        (Message::Text(r#"{"op":"subscribe"}"#.into()), Some(INVALID)),
        (sub(serde_json::json!([{"id": "seven", "channelId": tf}])), Some(INVALID)),
        (sub(serde_json::json!([{"id": 900, "channelId": 4_000_000_000u64}])), Some((2, "Unknown channel ID: 4000000000"))),
        // The first of two with one id subscribes (to /tf), the second is refused.
        (sub(serde_json::json!([{"id": 901, "channelId": tf}, {"id": 901, "channelId": scene}])), Some((2, "Subscription ID was already used: 901"))),
        (sub(serde_json::json!([{"id": 1, "channelId": scene}])), Some((2, "Subscription ID was already used: 1"))),
        (Message::Text(r#"{"op":"unsubscribe","subscriptionIds":[777777, 901, 901]}"#.into()), None),
        (Message::Text(r#"{"op":"getParameters","parameterNames":["x"]}"#.into()), Some((2, "Server does not support parameters capability"))),
        // Several MB: cut-off JSON, and valid JSON the server has no capability for.
        (Message::Text(format!(r#"{{"op":"subscribe","subscriptions":[{}"#, r#"{"id":5,"channelId":5},"#.repeat(MB4 / 24)).into()), Some(INVALID)),
        (
            Message::Text(
                serde_json::json!({"op": "advertise", "channels": [{"id": 1, "topic": "x".repeat(MB4), "encoding": "json", "schemaName": "x"}]})
                    .to_string()
                    .into(),
            ),
            Some((2, "Server does not support clientPublish capability")),
        ),
    ];
    c.ever.insert(901, (TOPIC_TF.to_string(), 0));
    for (msg, want) in texts {
        let before = c.statuses.len();
        c.ws.send(msg).expect("send");
        if let Some((level, text)) = want {
            c.pump_until("the status for a malformed message", |c| c.statuses.len() > before);
            let (l, m) = &c.statuses[before];
            assert!(*l == level && m.starts_with(text), "got ({l}, {m}), want ({level}, {text}…)");
        }
    }
    let signals_before = c.received_on_held(TOPIC_SIGNALS);
    stage.ack(me, 4);

    // Binary, sent at once while the run goes on; the statuses are read back at the next phase.
    wait_phase(&mut c, 5);
    c.pump_until("served after the malformed text", |c| c.received_on_held(TOPIC_SIGNALS) > signals_before);
    let statuses_before = c.statuses.len();
    let with_opcode = |op: u8, mut rest: Vec<u8>| {
        rest.insert(0, op);
        Message::Binary(rest.into())
    };
    let mut big_data = vec![0x39, 0x30, 0, 0];
    big_data.extend(garbage(MB4));
    let binaries: Vec<Garbage> = vec![
        (with_opcode(0xab, garbage(64)), Some((2, "Invalid message: Unknown binary opcode 171"))),
        (with_opcode(0x01, Vec::new()), Some((2, "Invalid message: Buffer too short"))),
        (Message::Binary(Vec::new().into()), None),
        (with_opcode(0x01, big_data), Some((2, "Unknown channel ID: 12345"))),
        (with_opcode(0xff, garbage(MB4)), Some((2, "Invalid message: Unknown binary opcode 255"))),
        (Message::Text(r#"{"op":"getParameters","parameterNames":[]}"#.into()), Some((2, "Server does not support parameters capability"))),
    ];
    let wants: Vec<_> = binaries.iter().filter_map(|g| g.1).collect();
    for (msg, _) in binaries {
        c.ws.send(msg).expect("send");
    }
    let signals_before = c.received_on_held(TOPIC_SIGNALS);
    stage.ack(me, 6);

    wait_phase(&mut c, 7);
    c.pump_until("the statuses for the binary garbage", |c| c.statuses.len() >= statuses_before + wants.len());
    for ((l, m), (level, text)) in c.statuses[statuses_before..].iter().zip(&wants) {
        assert!(l == level && m.starts_with(text), "got ({l}, {m}), want ({level}, {text}…)");
    }
    assert_eq!(c.statuses.len(), statuses_before + wants.len(), "{:?}", &c.statuses[statuses_before..]);
    c.pump_until("served after the binary garbage", |c| c.received_on_held(TOPIC_SIGNALS) > signals_before);
    // A frame beyond the server's 16 MiB limit: the server drops this client.
    c.time_slot = None;
    stage.times[me].store(u64::MAX, Ordering::SeqCst);
    let _ = c.ws.send(Message::Binary(vec![0xab; 17 << 20].into()));
    c.pump_to_end();
    stage.ack(me, usize::MAX);
    c.statuses
}

/// The client connected throughout: subscribes to everything before the first step and reads
/// until the server closes the connection.
fn good(port: u16, stage: &Stage, me: usize) -> Client {
    stage.ack(me, 0);
    wait_until("phase 1", || stage.phase() >= 1, || std::thread::sleep(Duration::from_millis(1)));
    let mut c = Client::connect(port, true);
    for t in TOPICS {
        c.subscribe(t);
    }
    let statuses = c.statuses.len();
    stage.ack(me, usize::MAX);
    // To the connection's end: the server's close when it stops (the counts checked after
    // the run show that it did not end early).
    while c.pump().is_ok() {
        let n = |t: &str| c.counts.get(t).map_or(0, |x| x.0);
        for (a, v) in stage.good.iter().zip([n(TOPIC_SIGNALS), n(TOPIC_TF), c.times.len()]) {
            a.store(v, Ordering::SeqCst);
        }
    }
    assert_eq!(c.statuses[statuses..], [], "no status for a client that behaves");
    c
}

/// A client whose socket holds little and that stops reading once subscribed; after the server
/// stopped, reads its socket to the end. Returns the bytes it read then.
fn stalled(port: u16, stage: &Stage, me: usize) -> usize {
    stage.ack(me, 0);
    wait_until("phase 1", || stage.phase() >= 1, || std::thread::sleep(Duration::from_millis(1)));
    let mut c = connect_small_buffer(port);
    stage.ack(me, usize::MAX);
    stage.wait_for_stop();
    read_to_end(c.ws.get_mut())
}

/// Connects with a 4 KiB receive buffer (set before connecting, so that the TCP window stays
/// small) and subscribes to every channel: once it stops reading, the server's socket fills.
fn connect_small_buffer(port: u16) -> Client {
    use socket2::{Domain, Socket, Type};
    let socket = Socket::new(Domain::IPV4, Type::STREAM, None).unwrap();
    socket.set_recv_buffer_size(4096).unwrap();
    socket.connect(&std::net::SocketAddr::from(([127, 0, 0, 1], port)).into()).unwrap();
    let mut c = Client::handshake(socket.into(), false);
    for t in TOPICS {
        c.subscribe(t);
    }
    c
}

/// Reads a socket until the peer closes it (end of stream or reset); returns the bytes read.
fn read_to_end(s: &mut TcpStream) -> usize {
    s.set_read_timeout(Some(GUARD)).unwrap();
    let mut buf = vec![0u8; 1 << 16];
    let mut n = 0;
    loop {
        match s.read(&mut buf) {
            Ok(0) => return n,
            Ok(k) => n += k,
            Err(e) if e.kind() == std::io::ErrorKind::ConnectionReset => return n,
            Err(e) => panic!("reading to the end: {e}"),
        }
    }
}

/// A TCP connection that never starts the WebSocket handshake; after the server stopped, reads
/// to its end.
fn half_open(port: u16, stage: &Stage, me: usize) -> usize {
    stage.ack(me, 0);
    wait_until("phase 1", || stage.phase() >= 1, || std::thread::sleep(Duration::from_millis(1)));
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    stage.ack(me, usize::MAX);
    stage.wait_for_stop();
    read_to_end(&mut s)
}

fn scenario(duration_s: f64) -> Scenario {
    let text = dhm::scenario::PAPER_TOML.replace("duration_s = 10.0", &format!("duration_s = {duration_s:?}"));
    Scenario::from_toml_str(&text).expect("valid scenario")
}

/// The rows and scene samples the live view sends of `rec` unthinned: every row to /signals
/// and as the time, every scene sample to /tf, and the bodies to /scene at the first sample
/// and then once `period` has passed since the last sent.
fn check_stream(c: &Client, rec: &Recorder, period: f64) {
    let of = |topic: &'static str| c.data.iter().filter(move |d| d.0 == topic);
    let signals: Vec<_> = of(TOPIC_SIGNALS).collect();
    assert_eq!(signals.len(), rec.len(), "every row");
    for (i, (_, log_time, payload)) in signals.iter().enumerate() {
        let row = rec.row(i);
        assert_eq!(*log_time, nanos(row[0]));
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&decode_signals(payload)), bits(row), "row {i} decoded bit for bit");
    }
    assert_eq!(c.times, (0..rec.len()).map(|i| nanos(rec.row(i)[0])).collect::<Vec<_>>(), "the time of every row");
    let tf: Vec<_> = of(TOPIC_TF).collect();
    assert_eq!(tf.len(), rec.scene_len(), "every scene sample");
    let mut scene_times = Vec::new();
    let mut next = f64::NEG_INFINITY;
    for (j, (_, log_time, payload)) in tf.iter().enumerate() {
        let (t, poses) = rec.scene_sample(j);
        assert_eq!(*log_time, nanos(t));
        assert_eq!(FrameTransforms::decode(&payload[..]).expect("FrameTransforms"), frame_transforms(rec.frames(), poses, t), "sample {j}");
        if t >= next {
            scene_times.push(t);
            next = t + period;
        }
    }
    let scene: Vec<_> = of(TOPIC_SCENE).collect();
    assert_eq!(scene.iter().map(|d| d.1).collect::<Vec<_>>(), scene_times.iter().map(|&t| nanos(t)).collect::<Vec<_>>());
    for ((_, _, payload), &t) in scene.iter().zip(&scene_times) {
        assert_eq!(SceneUpdate::decode(&payload[..]).expect("SceneUpdate"), scene_update(rec.primitives(), t));
    }
}

#[test]
fn the_live_view_survives_its_clients_and_leaves_the_run_and_its_files_as_without_it() {
    let s = scenario(5.0);
    let condition = &s.conditions[0];
    let n = s.n_steps();
    assert_eq!(n % STEPS_PER_PHASE, 0);
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("live");
    let (with_dir, without_dir) = (out.join("with_clients"), out.join("without_live_view"));
    let _ = std::fs::remove_dir_all(&out);

    let scene_period_s = 0.5;
    let opts = LiveOptions { port: 0, signal_period_s: 0.0, tf_period_s: 0.0, scene_period_s, speed: 0.0 };
    let mut live = LiveView::start(opts).expect("server starts");
    let addr = live.local_addr();
    assert!(addr.ip().is_loopback(), "{addr}");
    let port = addr.port();
    let scripts = churn_scripts();
    assert_eq!(scripts.len(), 10);
    let (bad, well, stall, half) = (10, 11, 12, 13);
    let stage = Stage {
        reached: AtomicUsize::new(0),
        acked: (0..14).map(|_| AtomicUsize::new(0)).collect(),
        good: Default::default(),
        times: (0..14).map(|_| Arc::new(AtomicU64::new(u64::MAX))).collect(),
        stopped: AtomicBool::new(false),
    };

    let (reference, run, churned, bad_statuses, good_client, stalled_read, half_read) = std::thread::scope(|sc| {
        // The same condition without the live view and without clients, alongside.
        let reference = sc.spawn(|| run_condition(&s, condition, SCENE_EVERY, &mut |_, _| {}).expect("condition runs"));
        let stage = &stage;
        let churners: Vec<_> = scripts.iter().enumerate().map(|(i, script)| sc.spawn(move || churner(port, stage, i, script))).collect();
        let bad = sc.spawn(move || malformed(port, stage, bad));
        let good = sc.spawn(move || good(port, stage, well));
        let stall = sc.spawn(move || stalled(port, stage, stall));
        let half = sc.spawn(move || half_open(port, stage, half));

        let mut gate = Gate { live: &mut live, stage };
        let run = run_condition_observed(&s, condition, SCENE_EVERY, &mut gate).expect("condition runs with the live view");
        assert!(run.failure.is_none(), "{:?}", run.failure);
        assert_eq!(stage.phase(), 1 + n / STEPS_PER_PHASE, "every phase reached");
        let churned: Vec<usize> = churners.into_iter().map(|h| h.join().expect("churning client")).collect();
        let bad_statuses = bad.join().expect("malformed client");
        // The ten and the malformed client are gone: left are the one connected throughout and
        // the stalled one (unless the server dropped it for its full queue).
        wait_until("the dropped clients leave the server", || live.client_count() <= 2, || std::thread::sleep(Duration::from_millis(5)));
        assert!(live.client_count() >= 1, "the client connected throughout is still served");
        // Stopping returns with a stalled and a half-open connection still there.
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            live.stop();
            tx.send(()).unwrap();
        });
        let stopped = rx.recv_timeout(GUARD);
        stage.stopped.store(true, Ordering::SeqCst);
        stopped.expect("the server stops with a stalled and a half-open client connected");
        let good_client = good.join().expect("client connected throughout");
        (reference.join().expect("reference run"), run, churned, bad_statuses, good_client, stall.join().expect("stalled"), half.join().expect("half-open"))
    });

    // Every churning client was served while it held subscriptions; the malformed client got a
    // status for each of its messages but two (the unsubscribe and the empty frame).
    assert!(churned.iter().all(|&k| k > 0), "{churned:?}");
    assert_eq!(bad_statuses.len(), 1 + 10 + 5, "{bad_statuses:?}");
    // The server closed the connections left: the stalled one with data it never read, the
    // half-open one without a byte.
    assert!(stalled_read > 0);
    assert_eq!(half_read, 0);

    // The client connected throughout: the advertisement, then every message sent, decoded.
    let g = &good_client;
    assert!(g.capabilities.iter().any(|c| c == "time"), "{:?}", g.capabilities);
    let adv = |t: &str| g.advertised.get(t).map(|c| (c.1.clone(), c.2.clone(), c.3.clone())).unwrap_or_default();
    assert_eq!(adv(TOPIC_SIGNALS), ("protobuf".into(), SIGNALS_SCHEMA.into(), "protobuf".into()));
    assert_eq!(adv(TOPIC_TF), ("protobuf".into(), "foxglove.FrameTransforms".into(), "protobuf".into()));
    assert_eq!(adv(TOPIC_SCENE), ("protobuf".into(), "foxglove.SceneUpdate".into(), "protobuf".into()));
    assert!(g.closed_by_server, "the server closes the connection when it stops");
    check_stream(g, &run.recorder, scene_period_s);
    assert_eq!(run.recorder.len(), n);

    // The files: bit for bit those of the run without the live view.
    let (csv_a, mcap_a) = write_condition_outputs(&with_dir, &s, &run).expect("outputs");
    let (csv_b, mcap_b) = write_condition_outputs(&without_dir, &s, &reference).expect("outputs");
    for (a, b) in [(csv_a, csv_b), (mcap_a, mcap_b)] {
        let (x, y) = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
        assert!(x.len() > 10_000, "{}: {} bytes", a.display(), x.len());
        assert!(x == y, "{} and {} differ", a.display(), b.display());
    }
}

/// A client that stops reading for most of an unpaced run (4000 steps) with the default
/// thinning: when it reads again it is still served, to the run's end, without a status. (The
/// server drops data a client has no room for; a client whose queue of protocol messages, the
/// time among them, fills would be disconnected.)
#[test]
fn a_client_that_pauses_reading_is_served_when_it_reads_again() {
    /// Connects the client once the run's channels exist, lets it read again after step
    /// `resume_after`.
    struct Pause<'a> {
        live: &'a mut LiveView,
        resume_after: usize,
        client: mpsc::Sender<Client>,
        resumed: &'a AtomicBool,
    }
    impl RunObserver for Pause<'_> {
        fn started(&mut self, c: &Condition, rec: &Recorder) -> Result<(), CoupledError> {
            self.live.started(c, rec)?;
            self.client.send(connect_small_buffer(self.live.local_addr().port())).unwrap();
            Ok(())
        }
        fn stepped(&mut self, sim: &mut CoupledSim, rec: &Recorder, i: usize, n: usize) -> Result<(), CoupledError> {
            self.resumed.fetch_or(i == self.resume_after, Ordering::SeqCst);
            self.live.stepped(sim, rec, i, n)
        }
    }
    let s = scenario(5.0);
    let n = s.n_steps();
    let mut live = LiveView::start(LiveOptions { port: 0, speed: 0.0, ..LiveOptions::default() }).expect("server starts");
    let resumed = AtomicBool::new(false);
    let (tx, rx) = mpsc::channel();
    let (run, c, statuses) = std::thread::scope(|sc| {
        let resumed = &resumed;
        let reader = sc.spawn(move || {
            let mut c: Client = rx.recv_timeout(GUARD).expect("the client connects");
            let statuses = c.statuses.len();
            wait_until("the run resumes the client", || resumed.load(Ordering::SeqCst), || std::thread::sleep(Duration::from_millis(1)));
            // What is sent after the resume comes, up to the run's last rows.
            let last = nanos(0.001 * (n - 100) as f64);
            c.pump_until("/signals at the run's end", |c| c.counts.get(TOPIC_SIGNALS).is_some_and(|x| x.1 >= last));
            (c, statuses)
        });
        let mut obs = Pause { live: &mut live, resume_after: 4 * n / 5, client: tx, resumed };
        let run = run_condition_observed(&s, &s.conditions[0], SCENE_EVERY, &mut obs).expect("condition runs");
        let (c, statuses) = reader.join().expect("paused client");
        (run, c, statuses)
    });
    drop(live);
    assert!(run.failure.is_none());
    assert_eq!(c.statuses[statuses..], [], "no status: the server did not disconnect the client");
}

#[test]
fn a_port_in_use_is_an_error_before_anything_runs() {
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let port = taken.local_addr().unwrap().port();
    let e = LiveView::start(LiveOptions { port, ..LiveOptions::default() }).err().expect("the port is taken");
    let msg = e.to_string();
    assert!(msg.contains(&format!("127.0.0.1:{port}")), "{msg}");
    let e = LiveView::start(LiveOptions { port: 0, speed: f64::NAN, ..LiveOptions::default() }).err().expect("NaN speed");
    assert!(e.to_string().contains("speed"), "{e}");
}

#[test]
fn a_live_view_dropped_without_stop_frees_its_port() {
    let live = LiveView::start(LiveOptions { port: 0, ..LiveOptions::default() }).expect("server starts");
    let port = live.local_addr().port();
    drop(live);
    // The listener closes on the server's own threads, soon after.
    let mut again = None;
    wait_until(
        "the port is free again",
        || {
            again = LiveView::start(LiveOptions { port, ..LiveOptions::default() }).ok();
            again.is_some()
        },
        || std::thread::sleep(Duration::from_millis(10)),
    );
}
