//! Progress of long commands, on stderr: the drivers [`report`] after their steps and the
//! `table` study labels each cell ([`set_label`], [`message`]); what is shown depends on the
//! [`Mode`] the command line [`install`]s:
//!
//! - [`Mode::Bar`] (stderr is a terminal): one line redrawn at most ten times a second —
//!   step, time or load factor, Δt, per cent done and ETA, energy balance error, damaged and
//!   released interface points;
//! - [`Mode::Lines`] (stderr is a file or a pipe): the same text as plain lines, one every
//!   [`LINE_PERIOD`] and one at the end;
//! - [`Mode::Json`] (`--json`): one JSON object a line on stdout for every output step
//!   (an explicit history row, a quasi-static converged step) and for each message;
//! - [`Mode::Off`] (`--quiet`, and the library's default: tests and other callers see nothing).
//!
//! ETA = elapsed × (1 − f)/f with f the fraction done (t/t_end, or the load factor λ of a
//! quasi-static run, which usually stops earlier, at the first failure).

use std::io::{IsTerminal, Write};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use serde::Serialize;

/// Period of the plain progress lines.
pub const LINE_PERIOD: Duration = Duration::from_secs(5);

/// Shortest time between two redraws of the terminal line.
const BAR_PERIOD: Duration = Duration::from_millis(100);

/// How progress is shown.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Mode {
    /// Nothing.
    #[default]
    Off,
    /// One redrawn line (a terminal).
    Bar,
    /// Plain periodic lines.
    Lines,
    /// JSON lines on stdout, one per output step.
    Json,
}

impl Mode {
    /// The mode of the command-line flags: `--json` wins, then `--quiet`; otherwise a bar on
    /// a terminal and plain lines elsewhere.
    pub fn from_flags(quiet: bool, json: bool) -> Self {
        if json {
            Mode::Json
        } else if quiet {
            Mode::Off
        } else if std::io::stderr().is_terminal() {
            Mode::Bar
        } else {
            Mode::Lines
        }
    }
}

/// The state of a run at one step.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Report {
    /// `explicit` or `quasi-static`.
    pub driver: &'static str,
    /// Steps done (converged steps for the quasi-static driver).
    pub step: usize,
    /// Explicit: total steps to the end time.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub steps: Option<usize>,
    /// Explicit: time t (s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time: Option<f64>,
    /// Explicit: time step Δt (s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_step: Option<f64>,
    /// Quasi-static: load factor λ.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub load_factor: Option<f64>,
    /// Load of the first load's set (N).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub load: Option<f64>,
    /// Fraction of the run done, 0 … 1 (t/t_end or λ).
    pub fraction: f64,
    /// Explicit: largest relative energy balance error so far.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub energy_error: Option<f64>,
    /// Interface points with damage > 0.
    pub damaged_points: usize,
    /// Interface points fully released.
    pub released_points: usize,
}

struct State {
    mode: Mode,
    start: Instant,
    last: Option<Instant>,
    label: String,
    drawn: bool,
}

static STATE: Mutex<Option<State>> = Mutex::new(None);

fn with_state(f: impl FnOnce(&mut State)) {
    let mut guard = STATE.lock().unwrap_or_else(|p| p.into_inner());
    if let Some(s) = guard.as_mut()
        && s.mode != Mode::Off
    {
        f(s);
    }
}

/// Show progress in `mode` from now on (the command line calls it once).
pub fn install(mode: Mode) {
    let mut guard = STATE.lock().unwrap_or_else(|p| p.into_inner());
    *guard = Some(State {
        mode,
        start: Instant::now(),
        last: None,
        label: String::new(),
        drawn: false,
    });
}

/// The installed mode.
pub fn mode() -> Mode {
    let guard = STATE.lock().unwrap_or_else(|p| p.into_inner());
    guard.as_ref().map_or(Mode::Off, |s| s.mode)
}

/// The current label (empty if none).
pub fn label() -> String {
    let guard = STATE.lock().unwrap_or_else(|p| p.into_inner());
    guard.as_ref().map_or(String::new(), |s| s.label.clone())
}

/// The label of one run of a study: `outer` (a `table` cell's label, or empty), then `what`.
pub fn run_label(outer: &str, what: &str) -> String {
    if outer.is_empty() {
        what.to_string()
    } else {
        format!("{outer}, {what}")
    }
}

/// Label the reports that follow (a `table` cell) and restart the clock of the ETA.
pub fn set_label(label: &str) {
    with_state(|s| {
        s.label = label.to_string();
        s.start = Instant::now();
        s.last = None;
    });
}

/// True when a [`report`] now would be shown (cheap: callers build their report only then).
pub fn due() -> bool {
    let guard = STATE.lock().unwrap_or_else(|p| p.into_inner());
    guard.as_ref().is_some_and(|s| {
        let now = Instant::now();
        match (s.mode, s.last) {
            (Mode::Bar, Some(t)) => now - t >= BAR_PERIOD,
            (Mode::Lines, Some(t)) => now - t >= LINE_PERIOD,
            (Mode::Lines, None) => now - s.start >= LINE_PERIOD,
            (Mode::Bar, None) => true,
            _ => false,
        }
    })
}

/// A step's state; shown if it is time to (every step may call it).
pub fn report(r: &Report) {
    with_state(|s| {
        let now = Instant::now();
        let due = match (s.mode, s.last) {
            (Mode::Bar, Some(t)) => now - t >= BAR_PERIOD,
            (Mode::Lines, Some(t)) => now - t >= LINE_PERIOD,
            (Mode::Lines, None) => now - s.start >= LINE_PERIOD,
            (Mode::Bar, None) => true,
            _ => false,
        };
        if due {
            s.last = Some(now);
            draw(s, r);
        }
    });
}

/// An output step's state: a JSON line in [`Mode::Json`], otherwise as [`report`].
pub fn output_step(r: &Report) {
    if mode() == Mode::Json {
        with_state(|s| {
            let mut v = serde_json::to_value(r).unwrap_or_default();
            if !s.label.is_empty() {
                v["label"] = s.label.clone().into();
            }
            v["elapsed_s"] = s.start.elapsed().as_secs_f64().into();
            let mut out = std::io::stdout().lock();
            let _ = writeln!(out, "{v}").and_then(|()| out.flush());
        });
    } else {
        report(r);
    }
}

/// The last state of a run: always shown (the end line), then the terminal line is closed.
pub fn finish(r: &Report) {
    with_state(|s| {
        if s.mode != Mode::Json {
            draw(s, r);
            if s.mode == Mode::Bar {
                eprintln!();
            }
            s.drawn = false;
        }
        s.last = None;
    });
}

/// In [`Mode::Json`], print `summary` as the last JSON line (`{"summary": ...}`) and return
/// true (the caller then prints no text); otherwise false.
pub fn json_summary(summary: &impl Serialize) -> bool {
    if mode() != Mode::Json {
        return false;
    }
    let v = serde_json::json!({ "summary": summary });
    let mut out = std::io::stdout().lock();
    let _ = writeln!(out, "{v}").and_then(|()| out.flush());
    true
}

/// A line of its own (a `table` cell's result): on stderr, or a JSON line in [`Mode::Json`].
pub fn message(text: &str) {
    with_state(|s| {
        if s.mode == Mode::Json {
            let v = serde_json::json!({ "message": text });
            let mut out = std::io::stdout().lock();
            let _ = writeln!(out, "{v}").and_then(|()| out.flush());
        } else {
            if s.drawn {
                eprint!("\r\x1b[K");
                s.drawn = false;
            }
            eprintln!("{text}");
        }
    });
}

fn draw(s: &mut State, r: &Report) {
    let text = line(&s.label, r, s.start.elapsed());
    if s.mode == Mode::Bar {
        eprint!("\r\x1b[K{text}");
        let _ = std::io::stderr().flush();
        s.drawn = true;
    } else {
        eprintln!("{text}");
    }
}

/// The text of one progress line.
pub fn line(label: &str, r: &Report, elapsed: Duration) -> String {
    let mut t = String::new();
    if !label.is_empty() {
        t.push_str(label);
        t.push_str("  ");
    }
    match r.steps {
        Some(n) => t.push_str(&format!("step {}/{n}", r.step)),
        None => t.push_str(&format!("step {}", r.step)),
    }
    if let Some(time) = r.time {
        t.push_str(&format!("  t = {time:.4e} s"));
    }
    if let Some(dt) = r.time_step {
        t.push_str(&format!("  Δt = {dt:.3e} s"));
    }
    if let Some(l) = r.load_factor {
        t.push_str(&format!("  λ = {l:.4}"));
    }
    if let Some(f) = r.load {
        t.push_str(&format!("  F = {f:.4e} N"));
    }
    let f = r.fraction.clamp(0.0, 1.0);
    t.push_str(&format!("  {:.0} %", 100.0 * f));
    let secs = elapsed.as_secs_f64();
    t.push_str(&format!("  elapsed {}", clock(secs)));
    if f > 1e-6 && f < 1.0 {
        t.push_str(&format!("  ETA {}", clock(secs * (1.0 - f) / f)));
    }
    if let Some(e) = r.energy_error {
        t.push_str(&format!("  energy error {e:.2e}"));
    }
    t.push_str(&format!(
        "  damaged {}  released {}",
        r.damaged_points, r.released_points
    ));
    t
}

/// Seconds as `m:ss` or `h:mm:ss`.
fn clock(secs: f64) -> String {
    if !secs.is_finite() || secs > 1e8 {
        return "--".into();
    }
    let s = secs.round() as u64;
    if s >= 3600 {
        format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
    } else {
        format!("{}:{:02}", s / 60, s % 60)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_shows_step_time_eta_and_interface_counts() {
        let r = Report {
            driver: "explicit",
            step: 250,
            steps: Some(1000),
            time: Some(2.5e-5),
            time_step: Some(1e-7),
            fraction: 0.25,
            energy_error: Some(1.5e-4),
            damaged_points: 12,
            released_points: 3,
            ..Default::default()
        };
        let t = line("cell 1/8", &r, Duration::from_secs(10));
        // 10 s for a quarter: 30 s to go.
        for part in [
            "cell 1/8",
            "step 250/1000",
            "t = 2.5000e-5 s",
            "25 %",
            "ETA 0:30",
            "energy error 1.50e-4",
            "damaged 12",
            "released 3",
        ] {
            assert!(t.contains(part), "{part} not in {t}");
        }
        assert_eq!(clock(3725.0), "1:02:05");
    }
}
