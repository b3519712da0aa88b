//! The live view: the Foxglove SDK's WebSocket server on the loopback, fed while a run goes
//! through the same [`LogChannels`] as the MCAP files (feature `live`).
//!
//! Open Foxglove, *Open connection* → *Foxglove WebSocket* → `ws://127.0.0.1:8765` (the port is
//! [`LiveOptions::port`]). The server advertises `/tf`, `/scene` and `/signals` with the same
//! protobuf schemas as the files and broadcasts the simulated time (the `Time` capability), so
//! the 3D panel and the plots follow the run. A new run (the next condition) starts a new
//! session: the app drops what it had and starts over at time zero.
//!
//! The stream is thinned — the newest recorded row every [`LiveOptions::signal_period_s`], the
//! newest scene sample every [`LiveOptions::tf_period_s`] of simulated time — and paced to
//! [`LiveOptions::speed`] × real time; the file written at the end keeps every sample. The server
//! binds 127.0.0.1 only: nothing is served beyond the machine.
//!
//! A client cannot hold up the run: the server queues what it sends per client and drops the
//! oldest data when a client falls behind (the SDK's server; a client whose queue of protocol
//! messages fills is disconnected). Stopping the server (or dropping the [`LiveView`]) closes
//! every connection, also one that stopped reading or never finished its handshake.

use super::mcap::LogChannels;
use super::{RecordError, Recorder};
use foxglove::websocket::Capability;
use foxglove::{Context, WebSocketServer, WebSocketServerHandle};
use std::future::Future;
use std::net::SocketAddr;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// How long stopping waits for the clients' connections to close before it cuts them.
const STOP_GRACE: Duration = Duration::from_secs(2);

/// How the live view serves a run.
#[derive(Debug, Clone, PartialEq)]
pub struct LiveOptions {
    /// TCP port on 127.0.0.1 (0: any free port, see [`LiveView::local_addr`]). Default 8765,
    /// Foxglove's default.
    pub port: u16,
    /// Simulated time between two `/signals` messages (s); 0 sends every row. Default 0.01
    /// (100 Hz, what a plot panel draws smoothly).
    pub signal_period_s: f64,
    /// Simulated time between two `/tf` messages (s); 0 sends every scene sample. Default
    /// 1/30 s.
    pub tf_period_s: f64,
    /// Simulated time between two `/scene` messages (s): a client that connects late gets the
    /// bodies within this time. Default 1.
    pub scene_period_s: f64,
    /// Pace: simulated seconds per wall-clock second; 0 runs as fast as it can. Default 1.
    pub speed: f64,
}

impl Default for LiveOptions {
    fn default() -> Self {
        Self { port: 8765, signal_period_s: 0.01, tf_period_s: 1.0 / 30.0, scene_period_s: 1.0, speed: 1.0 }
    }
}

/// The live server and where the current run's stream stands. Dropping it stops the server
/// ([`LiveView::stop`]).
pub struct LiveView {
    ctx: Arc<Context>,
    server: Option<WebSocketServerHandle>,
    addr: SocketAddr,
    opts: LiveOptions,
    channels: Option<(Vec<String>, LogChannels)>,
    /// Rows and scene samples of the recorder already looked at.
    rows_seen: usize,
    scene_seen: usize,
    next_signal_s: f64,
    next_tf_s: f64,
    next_scene_s: f64,
    /// The wall clock at the run's start (the pace: simulated time t is due at wall0 + t/speed).
    wall0: Instant,
}

impl LiveView {
    /// Starts the server on 127.0.0.1:`opts.port`. A port already in use, or options that are
    /// not finite and non-negative, give an error before anything runs.
    pub fn start(opts: LiveOptions) -> Result<LiveView, RecordError> {
        let bad = |key: &str, v: f64| RecordError::Live(format!("{key} = {v}: must be finite and >= 0"));
        for (key, v) in
            [("signal_period_s", opts.signal_period_s), ("tf_period_s", opts.tf_period_s), ("scene_period_s", opts.scene_period_s), ("speed", opts.speed)]
        {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(key, v));
            }
        }
        let ctx = Context::new();
        let server = WebSocketServer::new()
            .name(format!("dhm {}", env!("CARGO_PKG_VERSION")))
            .bind("127.0.0.1", opts.port)
            .capabilities([Capability::Time])
            .context(&ctx)
            .start_blocking()
            .map_err(|e| RecordError::Live(format!("starting the server on 127.0.0.1:{}: {e}", opts.port)))?;
        let addr = SocketAddr::from(([127, 0, 0, 1], server.port()));
        Ok(LiveView {
            ctx,
            server: Some(server),
            addr,
            opts,
            channels: None,
            rows_seen: 0,
            scene_seen: 0,
            next_signal_s: 0.0,
            next_tf_s: 0.0,
            next_scene_s: 0.0,
            wall0: Instant::now(),
        })
    }

    /// The address the server listens on (loopback).
    pub fn local_addr(&self) -> SocketAddr {
        self.addr
    }

    /// Number of connected clients.
    pub fn client_count(&self) -> usize {
        self.server.as_ref().map_or(0, |s| s.client_count())
    }

    /// Starts streaming a new run recorded in `rec` (named `session` for the app): a new
    /// session, the channels for `rec`'s signals (kept when they are the previous run's).
    pub fn begin(&mut self, session: &str, rec: &Recorder) -> Result<(), RecordError> {
        if self.channels.as_ref().is_none_or(|(names, _)| names.as_slice() != rec.channels()) {
            if let Some((_, old)) = self.channels.take() {
                old.close();
            }
            self.channels = Some((rec.channels().to_vec(), LogChannels::new(&self.ctx, rec.channels())?));
        }
        if let Some(s) = &self.server {
            s.clear_session(Some(session.to_string()));
        }
        (self.rows_seen, self.scene_seen) = (rec.len(), rec.scene_len());
        (self.next_signal_s, self.next_tf_s, self.next_scene_s) = (f64::NEG_INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY);
        self.wall0 = Instant::now();
        Ok(())
    }

    /// Sends what `rec` recorded since the last call that is due (thinned, module doc), the
    /// simulated time, then waits to keep the pace. Call after every step.
    pub fn update(&mut self, rec: &Recorder) -> Result<(), RecordError> {
        let Some((_, ch)) = self.channels.as_mut() else {
            return Err(RecordError::Live("update before begin".into()));
        };
        let mut t_now = None;
        if rec.len() > self.rows_seen {
            let row = rec.row(rec.len() - 1);
            self.rows_seen = rec.len();
            t_now = Some(row[0]);
            if row[0] >= self.next_signal_s {
                ch.log_signals(row)?;
                self.next_signal_s = row[0] + self.opts.signal_period_s;
            }
        }
        if rec.scene_len() > self.scene_seen {
            let (t, poses) = rec.scene_sample(rec.scene_len() - 1);
            self.scene_seen = rec.scene_len();
            if t >= self.next_scene_s {
                ch.log_scene(rec.primitives(), t);
                self.next_scene_s = t + self.opts.scene_period_s;
            }
            if t >= self.next_tf_s {
                ch.log_transforms(rec.frames(), poses, t);
                self.next_tf_s = t + self.opts.tf_period_s;
            }
        }
        if let (Some(t), Some(s)) = (t_now, &self.server) {
            s.broadcast_time(if t.is_finite() && t > 0.0 { (t * 1e9).round() as u64 } else { 0 });
            if self.opts.speed > 0.0 {
                let due = Duration::from_secs_f64((t.max(0.0) / self.opts.speed).min(1e9));
                if let Some(wait) = due.checked_sub(self.wall0.elapsed()) {
                    std::thread::sleep(wait);
                }
            }
        }
        Ok(())
    }

    /// Stops the server: sends every client a close frame and waits up to 2 s for the
    /// connections to close, then cuts those left (a client that does not read, a connection
    /// that never finished its handshake).
    pub fn stop(mut self) {
        self.shutdown();
    }

    fn shutdown(&mut self) {
        if let Some((_, ch)) = self.channels.take() {
            ch.close();
        }
        if let Some(s) = self.server.take() {
            // The SDK's shutdown waits for every connection's task, and a task that writes to a
            // client that does not read, or awaits a handshake that never comes, waits forever.
            // Dropping the shutdown handle aborts the tasks left, which closes their sockets.
            poll_for(s.stop().wait(), STOP_GRACE);
        }
    }
}

impl Drop for LiveView {
    /// The SDK's server runs on when its handle is dropped (its port bound); this stops it.
    fn drop(&mut self) {
        self.shutdown();
    }
}

/// Polls `fut` on this thread until it completes or `limit` has passed, then drops it. The
/// future needs no runtime of its own (the SDK's tasks run on the SDK's).
fn poll_for(fut: impl Future<Output = ()>, limit: Duration) {
    struct Unpark(std::thread::Thread);
    impl std::task::Wake for Unpark {
        fn wake(self: Arc<Self>) {
            self.0.unpark();
        }
    }
    let waker = std::task::Waker::from(Arc::new(Unpark(std::thread::current())));
    let mut cx = std::task::Context::from_waker(&waker);
    let mut fut = std::pin::pin!(fut);
    let end = Instant::now() + limit;
    loop {
        if fut.as_mut().poll(&mut cx).is_ready() {
            return;
        }
        let left = end.saturating_duration_since(Instant::now());
        if left.is_zero() {
            return;
        }
        std::thread::park_timeout(left);
    }
}
