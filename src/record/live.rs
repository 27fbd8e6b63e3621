//! The connection to a live Rerun viewer (`--connect`, `--spawn`), bounded in time.
//!
//! Rerun's own [`GrpcSink`] can block its caller forever: while it is still connecting
//! (nothing listening on the port, or a spawned viewer that died at start) its queue of
//! 100 messages fills and `send` then waits for a connection that never comes, and
//! dropping it flushes with no time limit. In one multi-sink with the .rrd file that
//! stalled the file too: the run hung with no output, its .rrd left `.partial` (issue 22).
//!
//! [`LiveSink`] stands between the recording stream and the gRPC sink. `send` only queues
//! (it never blocks), and a thread of its own hands the queue to the gRPC sink once it is
//! connected. The live stream fails — its messages are dropped, the files are still
//! written — when the viewer is not connected within [`CONNECT_TIMEOUT`], when the
//! connection closes (the viewer exited), on SIGINT/SIGTERM ([`crate::interrupt`]), or
//! when the viewer has not taken the whole run [`DELIVERY_TIMEOUT`] after its last
//! message. [`LiveHandle::finish`] waits for one of these, so the command ends within
//! `max(CONNECT_TIMEOUT, run) + DELIVERY_TIMEOUT` whatever the viewer does.

use ::rerun::external::re_log_types::LogMsg;
use ::rerun::sink::{GrpcSink, GrpcSinkConnectionState, LogSink, SinkFlushError};
use std::collections::VecDeque;
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

/// How long the live viewer has to accept the connection, from the start of the
/// recording: Rerun's own `connect_timeout_on_flush`, the 5 s docs/recordings.md promises.
pub const CONNECT_TIMEOUT: Duration = Duration::from_secs(5);

/// How long a connected viewer has, after the run's last message, to take what is still
/// queued for it. Measured: a local `rerun --serve-grpc` takes the default whirl command's
/// stream (3.7 MB) in well under a second, so 10 s only ends a viewer that stopped reading
/// (a stopped or hung process).
pub const DELIVERY_TIMEOUT: Duration = Duration::from_secs(10);

/// How often the waiting threads look at the connection and at the interrupt flag.
const POLL: Duration = Duration::from_millis(20);

/// What the forwarding thread and the recording share.
struct Shared {
    state: Mutex<State>,
    changed: Condvar,
}

#[derive(Default)]
struct State {
    /// Messages not yet handed to the gRPC sink.
    queue: VecDeque<LogMsg>,
    /// The recording sent its last message.
    closed: bool,
    /// How the live stream ended: `Some(Ok)` delivered, `Some(Err(why))` abandoned.
    outcome: Option<Result<(), String>>,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, State> {
        self.state
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// End the live stream with `outcome` (the first one stays) and drop what is queued.
    fn end(&self, outcome: Result<(), String>) {
        let mut state = self.lock();
        state.queue.clear();
        state.outcome.get_or_insert(outcome);
        self.changed.notify_all();
    }
}

/// The recording stream's sink for a live viewer: queues every message for the thread
/// that forwards them ([`LiveSink::connect`]); never blocks.
pub struct LiveSink(Arc<Shared>);

/// The recording's side of a [`LiveSink`]: ends it and says how it went.
pub struct LiveHandle {
    shared: Arc<Shared>,
    url: String,
}

impl LiveSink {
    /// Start connecting to the viewer at `url` (a Rerun proxy URL, already checked) and
    /// forwarding to it on a thread of its own.
    pub fn connect(
        uri: ::rerun::external::re_uri::ProxyUri,
        url: &str,
    ) -> std::io::Result<(Self, LiveHandle)> {
        let shared = Arc::new(Shared {
            state: Mutex::new(State::default()),
            changed: Condvar::new(),
        });
        let grpc = GrpcSink::new(uri);
        let thread_shared = Arc::clone(&shared);
        let thread_url = url.to_string();
        std::thread::Builder::new()
            .name("webdyn-live-viewer".into())
            .spawn(move || forward(grpc, &thread_url, &thread_shared))?;
        Ok((
            Self(Arc::clone(&shared)),
            LiveHandle {
                shared,
                url: url.to_string(),
            },
        ))
    }
}

impl LogSink for LiveSink {
    fn send(&self, message: LogMsg) {
        let mut state = self.0.lock();
        if state.outcome.is_none() {
            state.queue.push_back(message);
            self.0.changed.notify_all();
        }
    }

    fn send_all(&self, messages: Vec<LogMsg>) {
        let mut state = self.0.lock();
        if state.outcome.is_none() {
            state.queue.extend(messages);
            self.0.changed.notify_all();
        }
    }

    fn flush_blocking(&self, _timeout: Duration) -> Result<(), SinkFlushError> {
        // The recording stream's flush must not wait on the viewer: the wait, bounded, is
        // `LiveHandle::finish`, after the files are written.
        Ok(())
    }
}

impl LiveHandle {
    /// After the recording's last message: wait until the viewer has taken everything, or
    /// the live stream failed, at most `CONNECT_TIMEOUT + DELIVERY_TIMEOUT`, and less on
    /// SIGINT/SIGTERM. `Err` says why the viewer did not get the whole run.
    pub fn finish(self) -> Result<(), String> {
        let deadline = Instant::now() + CONNECT_TIMEOUT + DELIVERY_TIMEOUT;
        let mut state = self.shared.lock();
        state.closed = true;
        self.shared.changed.notify_all();
        loop {
            if let Some(outcome) = state.outcome.clone() {
                return outcome;
            }
            if crate::interrupt::requested() {
                drop(state);
                self.shared
                    .end(Err("interrupted before the viewer had the whole run".into()));
                return self.shared.lock().outcome.clone().unwrap_or(Ok(()));
            }
            if Instant::now() >= deadline {
                drop(state);
                self.shared.end(Err(format!(
                    "the viewer at {} did not take the run within {} s",
                    self.url,
                    (CONNECT_TIMEOUT + DELIVERY_TIMEOUT).as_secs()
                )));
                return self.shared.lock().outcome.clone().unwrap_or(Ok(()));
            }
            state = self
                .shared
                .changed
                .wait_timeout(state, POLL)
                .unwrap_or_else(|poisoned| poisoned.into_inner())
                .0;
        }
    }
}

/// Why the connection is not (or no longer) usable, if it is not.
fn broken(grpc: &GrpcSink, url: &str, started: Instant) -> Option<String> {
    match grpc.status() {
        GrpcSinkConnectionState::Connected => None,
        GrpcSinkConnectionState::Connecting { .. } => {
            (started.elapsed() > CONNECT_TIMEOUT).then(|| {
                format!(
                    "no Rerun viewer at {url}: not connected after {} s",
                    CONNECT_TIMEOUT.as_secs()
                )
            })
        }
        GrpcSinkConnectionState::Disconnected(Ok(())) => {
            Some(format!("the viewer at {url} closed the connection"))
        }
        GrpcSinkConnectionState::Disconnected(Err(e)) => Some(format!(
            "the connection to the viewer at {url} broke ({e}); did the viewer exit?"
        )),
    }
}

/// The forwarding thread: wait for the connection, then hand the queue to `grpc` until
/// the recording is closed and everything is flushed, or the stream fails.
///
/// On failure `grpc` is leaked, not dropped: its `Drop` flushes with no time limit, which
/// never returns while it is still connecting. Its thread keeps retrying until the
/// process exits (a command exits right after).
fn forward(grpc: GrpcSink, url: &str, shared: &Shared) {
    let started = Instant::now();
    let fail = |grpc: GrpcSink, why: String| {
        shared.end(Err(why));
        std::mem::forget(grpc);
    };
    // Connecting: the queue waits here, not in the gRPC sink's bounded channel.
    loop {
        if crate::interrupt::requested() {
            return fail(grpc, "interrupted while connecting to the viewer".into());
        }
        match grpc.status() {
            GrpcSinkConnectionState::Connected => break,
            _ => {
                if let Some(why) = broken(&grpc, url, started) {
                    return fail(grpc, why);
                }
            }
        }
        std::thread::sleep(POLL);
    }
    loop {
        let (batch, closed) = {
            let mut state = shared.lock();
            while state.queue.is_empty() && !state.closed && state.outcome.is_none() {
                state = shared
                    .changed
                    .wait_timeout(state, POLL * 5)
                    .unwrap_or_else(|poisoned| poisoned.into_inner())
                    .0;
            }
            if state.outcome.is_some() {
                // Abandoned by `LiveHandle::finish` (deadline or interrupt).
                drop(state);
                std::mem::forget(grpc);
                return;
            }
            (std::mem::take(&mut state.queue), state.closed)
        };
        let empty = batch.is_empty();
        for message in batch {
            // Blocks while the viewer's channel is full (backpressure); returns at once
            // once the connection is gone.
            grpc.send(message);
        }
        if let Some(why) = broken(&grpc, url, started) {
            return fail(grpc, why);
        }
        if empty && closed {
            break;
        }
    }
    match grpc.flush_blocking(DELIVERY_TIMEOUT) {
        Ok(()) => {
            shared.end(Ok(()));
            // Connected and flushed: dropping closes the stream at once.
            drop(grpc);
        }
        Err(e) => fail(
            grpc,
            format!("the viewer at {url} did not take the run: {e}"),
        ),
    }
}

/// `--realtime`: the live stream paced at simulated time, for watching a run as it
/// happens (one simulated second per wall-clock second, from the start of the recording).
/// Unpaced, a recording is sent as fast as it is made (the reference at once, the engine
/// as it runs).
pub struct Pace {
    start: Option<Instant>,
    /// The live stream paced for: once it has ended (failed), pacing has no one to serve.
    live: Option<Arc<Shared>>,
}

/// How often a paced stream sends what the clock has reached: 10 updates a second, each
/// of 0.1 s of simulated time (20 logged samples at the default 200 Hz).
pub const PACE_TICK: Duration = Duration::from_millis(100);

impl Pace {
    /// Paced from now for the viewer of `live` when `realtime`, else unpaced.
    pub fn new(realtime: bool, live: Option<&LiveHandle>) -> Self {
        Self {
            start: realtime.then(Instant::now),
            live: live.map(|handle| Arc::clone(&handle.shared)),
        }
    }

    /// Whether the stream is paced.
    pub fn paced(&self) -> bool {
        self.start.is_some()
    }

    /// Whether pacing is over: SIGINT/SIGTERM came, or the live stream ended.
    fn stopped(&self) -> bool {
        crate::interrupt::requested()
            || self
                .live
                .as_ref()
                .is_none_or(|shared| shared.lock().outcome.is_some())
    }

    /// The simulated time, s, up to which samples may be sent now, for a run starting at
    /// `t0`, s: unbounded when unpaced, once SIGINT/SIGTERM came or once the live stream
    /// failed (the rest is then sent at once, so the files are finished without waiting
    /// for the clock).
    pub fn limit(&self, t0: f64) -> f64 {
        match self.start {
            Some(start) if !self.stopped() => t0 + start.elapsed().as_secs_f64(),
            _ => f64::INFINITY,
        }
    }

    /// Wait for the next tick of a paced stream (at once when unpaced or stopped).
    pub fn wait(&self) {
        if self.start.is_some() && !self.stopped() {
            std::thread::sleep(PACE_TICK);
        }
    }
}
