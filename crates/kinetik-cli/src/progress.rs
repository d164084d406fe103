//! Progress off a terminal: a short line on stderr every few seconds (`kinetik: 12000 of 1000000
//! rows, 42 s`), so a piped or logged run is not silent for its whole length; `--quiet` turns
//! every progress output off. (On a terminal `compare` draws an indicatif bar instead.)

use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

static QUIET: AtomicBool = AtomicBool::new(false);

/// Time between two progress lines: 5 s (`KINETIK_PROGRESS_SECS` overrides it, for tests).
fn every() -> Duration {
    let secs = std::env::var("KINETIK_PROGRESS_SECS").ok().and_then(|v| v.parse::<f64>().ok());
    Duration::from_secs_f64(secs.filter(|s| s.is_finite() && *s >= 0.0).unwrap_or(5.0))
}

/// Silences progress output (`--quiet`).
pub fn set_quiet(q: bool) {
    QUIET.store(q, Ordering::Relaxed);
}

/// Whether `--quiet` was given.
pub fn quiet() -> bool {
    QUIET.load(Ordering::Relaxed)
}

/// Counts work done and prints a line every few seconds while stderr is not a terminal.
pub struct Ticker {
    what: &'static str,
    total: Option<u64>,
    done: u64,
    started: Instant,
    last: Instant,
    every: Duration,
    on: bool,
}

impl Ticker {
    /// A ticker for `total` (if known) units of `what` ("rows", "frames").
    pub fn new(what: &'static str, total: Option<u64>) -> Ticker {
        let now = Instant::now();
        let on = !quiet() && !std::io::stderr().is_terminal();
        Ticker { what, total, done: 0, started: now, last: now, every: every(), on }
    }

    /// Adds `n` units; prints a line if the last was a period ago.
    pub fn add(&mut self, n: u64) {
        self.done += n;
        if self.on && self.last.elapsed() >= self.every {
            self.last = Instant::now();
            let secs = self.started.elapsed().as_secs();
            match self.total {
                Some(t) => eprintln!("kinetik: {} of {t} {}, {secs} s", self.done, self.what),
                None => eprintln!("kinetik: {} {}, {secs} s", self.done, self.what),
            }
        }
    }
}
