//! Wall time of the quasi-static driver's phases, for profiling large models: with the
//! environment variable `DELAM_TIMING` set, one line per Newton iteration and per accepted or
//! retried step on stderr, e.g.
//!
//! ```text
//! timing step 11 iteration 3: 612.4 ms = assembly 98.1, factor 402.7, solve 41.0, line search 70.6; peak RSS 742 MB
//! ```
//!
//! (the peak resident set is the process's so far, `VmHWM` of `/proc/self/status`, where the
//! system has one). Without the variable nothing is measured and nothing is printed.

use std::time::Instant;

/// Laps of one iteration or step.
pub(super) struct Laps {
    /// `None` when timing is off.
    clock: Option<Clock>,
}

struct Clock {
    start: Instant,
    last: Instant,
    parts: Vec<(&'static str, f64)>,
}

impl Laps {
    /// Start timing (if `DELAM_TIMING` is set).
    pub fn start() -> Self {
        let clock = std::env::var_os("DELAM_TIMING").map(|_| {
            let now = Instant::now();
            Clock {
                start: now,
                last: now,
                parts: Vec::new(),
            }
        });
        Self { clock }
    }

    /// The time since the last lap (or the start) belongs to `phase`.
    pub fn lap(&mut self, phase: &'static str) {
        if let Some(c) = &mut self.clock {
            let now = Instant::now();
            let ms = (now - c.last).as_secs_f64() * 1e3;
            match c.parts.iter_mut().find(|p| p.0 == phase) {
                Some(p) => p.1 += ms,
                None => c.parts.push((phase, ms)),
            }
            c.last = now;
        }
    }

    /// Print the laps of `what` and start again.
    pub fn report(&mut self, what: std::fmt::Arguments<'_>) {
        let Some(c) = &mut self.clock else {
            return;
        };
        let now = Instant::now();
        let parts: Vec<String> = c
            .parts
            .iter()
            .map(|(p, ms)| format!("{p} {ms:.1}"))
            .collect();
        let peak = peak_rss_mb().map_or(String::new(), |mb| format!("; peak RSS {mb} MB"));
        eprintln!(
            "timing {what}: {:.1} ms = {}{peak}",
            (now - c.start).as_secs_f64() * 1e3,
            parts.join(", ")
        );
        c.start = now;
        c.last = now;
        c.parts.clear();
    }
}

/// The process's peak resident set so far (MB), if the system says.
fn peak_rss_mb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024)
}
