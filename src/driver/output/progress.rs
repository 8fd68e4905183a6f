//! Per-stage progress driven by simulated time, and the run log `output/<case>/log.txt`.
//!
//! [`StageProgress`] shows an indicatif bar on a terminal; when stderr is not a terminal (CI logs,
//! `2> file`) it prints a plain line at every 10 % of the stage and at least every 30 s instead. The
//! environment variable `UNDEX_PROGRESS` overrides the choice: `bar`, `plain` or `off`.
//!
//! The time left is estimated from the *recent* rate of simulated time per wall second
//! ([`RecentRate`]: the last quarter of the elapsed wall time, at least 3 s), not from the mean
//! since the start: a stage whose time step shrinks (a shock sharpening, a bubble collapsing) runs
//! slower and slower, and a mean-rate estimate then shows a fraction of what remains.
//!
//! [`RunLog`] prints stage messages to stderr (above a running bar, without tearing it) and appends
//! them to the log file with the elapsed wall time.

use super::{OutputError, OutputResult};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::collections::VecDeque;
use std::fmt::Display;
use std::fs::{File, OpenOptions};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::prelude::rust_2021::*;
use std::sync::Mutex;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};
use std::{eprintln, format};

/// Steps of the bar (the stage's fraction of simulated time is shown to 0.1 %).
const STEPS: u64 = 1000;
/// The longest gap between two plain progress lines.
const PLAIN_INTERVAL: Duration = Duration::from_secs(30);
/// The shortest gap between two updates of the bar's message.
const BAR_INTERVAL: Duration = Duration::from_millis(80);

/// The bar of the stage now running, so that [`RunLog`] can print above it.
static ACTIVE_BAR: Mutex<Option<ProgressBar>> = Mutex::new(None);

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProgressMode {
    /// An indicatif bar on stderr (terminals).
    Bar,
    /// A plain line at every 10 % and at least every 30 s (logs).
    Plain,
    /// Nothing.
    Off,
}

impl ProgressMode {
    /// `UNDEX_PROGRESS` (`bar`, `plain`, `off`) if set, otherwise [`Bar`](Self::Bar) when stderr is a
    /// terminal and [`Plain`](Self::Plain) when it is not.
    pub fn from_env() -> Self {
        match std::env::var("UNDEX_PROGRESS").as_deref() {
            Ok("bar") => ProgressMode::Bar,
            Ok("plain") => ProgressMode::Plain,
            Ok("off") => ProgressMode::Off,
            _ if std::io::stderr().is_terminal() => ProgressMode::Bar,
            _ => ProgressMode::Plain,
        }
    }
}

/// Progress of one stage over simulated time 0 → `t_end`.
///
/// ```no_run
/// # use undex::driver::output::StageProgress;
/// let t_end = 0.0434; // [s]
/// let mut p = StageProgress::new("BEM pulsation", t_end);
/// let mut t = 0.0;
/// while t < t_end {
///     t += 1e-5; // one step
///     p.update(t, "R = 0.21 m");
/// }
/// p.finish("jet detected at 43.4 ms");
/// ```
#[derive(Debug)]
pub struct StageProgress {
    name: String,
    t_end: f64,
    mode: ProgressMode,
    bar: Option<ProgressBar>,
    start: Instant,
    last_print: Instant,
    next_decile: u32,
    finished: bool,
    rate: RecentRate,
}

impl StageProgress {
    /// Starts the progress of stage `name` that runs to simulated time `t_end` [s], in the mode
    /// [`ProgressMode::from_env`] picks. A non-positive or non-finite `t_end` shows elapsed time only.
    pub fn new(name: &str, t_end: f64) -> Self {
        Self::with_mode(name, t_end, ProgressMode::from_env())
    }

    /// As [`new`](Self::new) in a given mode.
    pub fn with_mode(name: &str, t_end: f64, mode: ProgressMode) -> Self {
        let now = Instant::now();
        let bar = (mode == ProgressMode::Bar).then(|| {
            let bar = ProgressBar::with_draw_target(Some(STEPS), ProgressDrawTarget::stderr_with_hz(10));
            let style = ProgressStyle::with_template(
                "{prefix:>16.bold} [{bar:32.cyan/blue}] {percent:>3}% {elapsed:>4} {wide_msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
            bar.set_style(style);
            bar.set_prefix(name.to_string());
            if let Ok(mut active) = ACTIVE_BAR.lock() {
                *active = Some(bar.clone());
            }
            bar
        });
        if mode == ProgressMode::Plain {
            eprintln!("[{name}] started, simulated time 0 → {}", fmt_time(t_end));
        }
        StageProgress {
            name: name.to_string(),
            t_end,
            mode,
            bar,
            start: now,
            last_print: now - BAR_INTERVAL,
            next_decile: 1,
            finished: false,
            rate: RecentRate::new(),
        }
    }

    /// Reports simulated time `t` [s] with a short status (`extra`, may be empty). Cheap enough to call
    /// every step: the bar is redrawn at most ~12 times a second and plain lines come at every 10 %.
    pub fn update(&mut self, t: f64, extra: impl Display) {
        let frac = self.fraction(t);
        if self.mode != ProgressMode::Off {
            self.rate.push(self.start.elapsed().as_secs_f64(), t);
        }
        match self.mode {
            ProgressMode::Off => {}
            ProgressMode::Bar => {
                let now = Instant::now();
                if now.duration_since(self.last_print) < BAR_INTERVAL {
                    return;
                }
                self.last_print = now;
                if let Some(bar) = &self.bar {
                    bar.set_position((frac * STEPS as f64) as u64);
                    let eta = self.eta_text(t, "(eta ", ") ");
                    bar.set_message(format!("{eta}t = {} {extra}", fmt_time(t)));
                }
            }
            ProgressMode::Plain => {
                let decile = (frac * 10.0).floor() as u32;
                let now = Instant::now();
                if decile >= self.next_decile || now.duration_since(self.last_print) >= PLAIN_INTERVAL {
                    self.next_decile = decile + 1;
                    self.last_print = now;
                    let elapsed = self.start.elapsed().as_secs_f64();
                    let eta = self.eta_text(t, ", ", " left");
                    eprintln!(
                        "[{}] {:>3.0} %  t = {}  ({elapsed:.1} s elapsed{eta})  {extra}",
                        self.name,
                        100.0 * frac,
                        fmt_time(t)
                    );
                }
            }
        }
    }

    /// Moves the end of the stage to simulated time `t_end` [s] (e.g. a stage that ends on an event,
    /// once a better estimate of when is known). The bar's fraction and the time left follow it; a
    /// non-positive or non-finite `t_end` is ignored.
    pub fn set_end(&mut self, t_end: f64) {
        if t_end > 0.0 && t_end.is_finite() {
            self.t_end = t_end;
        }
    }

    /// Ends the stage with a closing message; returns the stage's wall time.
    pub fn finish(mut self, msg: impl Display) -> Duration {
        self.close(&format!("{msg}"))
    }

    /// The wall time since the stage started.
    pub fn elapsed(&self) -> Duration {
        self.start.elapsed()
    }

    /// The time left at the recent rate, as `{before}~12 s{after}`, or "" when it is not known yet.
    fn eta_text(&self, t: f64, before: &str, after: &str) -> String {
        match self.rate.remaining_s(t, self.t_end) {
            Some(left) => format!("{before}~{}{after}", fmt_wall(left)),
            None => String::new(),
        }
    }

    fn fraction(&self, t: f64) -> f64 {
        if self.t_end > 0.0 && self.t_end.is_finite() && t.is_finite() {
            (t / self.t_end).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    fn close(&mut self, msg: &str) -> Duration {
        let elapsed = self.start.elapsed();
        if self.finished {
            return elapsed;
        }
        self.finished = true;
        if let Some(bar) = self.bar.take() {
            // Cleared and replaced by a plain line: a finished indicatif bar leaves the cursor on its
            // own line, where the next output would continue.
            bar.finish_and_clear();
            if let Ok(mut active) = ACTIVE_BAR.lock() {
                *active = None;
            }
        }
        if self.mode != ProgressMode::Off {
            eprintln!("[{}] done in {:.1} s  {msg}", self.name, elapsed.as_secs_f64());
        }
        elapsed
    }
}

impl Drop for StageProgress {
    fn drop(&mut self) {
        if !self.finished {
            self.close("(stopped)");
        }
    }
}

/// The recent rate of simulated time per wall second, for the time left of a stage.
///
/// Samples `(wall, t)` are kept at least [`RecentRate::SPACING_S`] apart; the rate is taken over the
/// last quarter of the elapsed wall time (at least [`RecentRate::MIN_WINDOW_S`]), so that it follows
/// a time step that shrinks as the stage goes on.
#[derive(Debug, Clone, Default)]
pub struct RecentRate {
    samples: VecDeque<(f64, f64)>,
}

impl RecentRate {
    /// The least wall time between two kept samples [s].
    pub const SPACING_S: f64 = 0.1;
    /// The shortest window the rate is taken over [s].
    pub const MIN_WINDOW_S: f64 = 3.0;
    /// The window as a fraction of the elapsed wall time.
    pub const WINDOW_FRACTION: f64 = 0.25;
    const MAX_SAMPLES: usize = 4096;

    /// No samples yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Records simulated time `t` [s] at wall time `wall` [s since the stage started].
    pub fn push(&mut self, wall: f64, t: f64) {
        if !(wall.is_finite() && t.is_finite()) {
            return;
        }
        if let Some(&(w_last, _)) = self.samples.back() {
            if wall - w_last < Self::SPACING_S {
                return;
            }
        }
        if self.samples.len() == Self::MAX_SAMPLES {
            // Thin the history by half (every other sample), keeping its span.
            let kept: VecDeque<_> = self.samples.iter().copied().step_by(2).collect();
            self.samples = kept;
        }
        self.samples.push_back((wall, t));
    }

    /// Wall seconds left to reach `t_end` from `t` at the recent rate, or `None` before a window's
    /// worth of samples exists or while simulated time does not advance.
    pub fn remaining_s(&self, t: f64, t_end: f64) -> Option<f64> {
        let &(w_now, t_now) = self.samples.back()?;
        let window = (Self::WINDOW_FRACTION * w_now).max(Self::MIN_WINDOW_S);
        let start = w_now - window;
        // The newest sample at or before the window's start (the window spans at least `window`).
        let &(w0, t0) = self.samples.iter().rev().find(|&&(w, _)| w <= start)?;
        let rate = (t_now - t0) / (w_now - w0);
        let left = (t_end - t.max(t_now)) / rate;
        (rate > 0.0 && left.is_finite()).then_some(left.max(0.0))
    }
}

/// A wall-time span for people: `45 s`, `12 min`, `2.3 h`.
pub fn fmt_wall(s: f64) -> String {
    if s < 90.0 {
        format!("{s:.0} s")
    } else if s < 5400.0 {
        format!("{:.0} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

/// The run log: stage messages on stderr and appended to a file (normally `output/<case>/log.txt`),
/// each line stamped with the wall time since the log was opened.
///
/// ```no_run
/// # use undex::driver::output::RunLog;
/// # fn main() -> Result<(), undex::driver::output::OutputError> {
/// let log = RunLog::open("output/near_wall/log.txt")?;
/// log.log("SPH → BEM", format_args!("t = {:.3} ms, V0 = {:.4e} m³, P0 = {:.4e} Pa", 0.267, 2.3e-5, 1.2e8))?;
/// # Ok(()) }
/// ```
#[derive(Debug)]
pub struct RunLog {
    path: PathBuf,
    file: Mutex<File>,
    start: Instant,
    echo: bool,
}

impl RunLog {
    /// Opens `path` for appending (creating it and its directory) and writes a `run started` line
    /// with the UTC date and time.
    pub fn open(path: impl AsRef<Path>) -> OutputResult<Self> {
        let path = path.as_ref().to_path_buf();
        if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
            super::create_dir_all(dir)?;
        }
        let mut file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .map_err(|e| OutputError::io("open", &path, e))?;
        writeln!(file, "=== run started {} ===", utc_now()).map_err(|e| OutputError::io("write", &path, e))?;
        Ok(RunLog {
            path,
            file: Mutex::new(file),
            start: Instant::now(),
            echo: true,
        })
    }

    /// Whether lines are also printed to stderr (default `true`).
    pub fn set_echo(&mut self, echo: bool) {
        self.echo = echo;
    }

    /// Logs `msg` for `stage`: `[  12.3 s] stage: msg`, printed to stderr (above the running progress
    /// bar, if any) and appended to the file at once.
    pub fn log(&self, stage: &str, msg: impl Display) -> OutputResult<()> {
        let line = format!("[{:>8.1} s] {stage}: {msg}", self.start.elapsed().as_secs_f64());
        if self.echo {
            let bar = ACTIVE_BAR.lock().ok().and_then(|b| b.clone());
            match bar {
                Some(bar) if !bar.is_hidden() => bar.println(&line),
                _ => eprintln!("{line}"),
            }
        }
        let mut file = self.file.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
        writeln!(file, "{line}").map_err(|e| OutputError::io("write", &self.path, e))
    }

    /// The log file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// A simulated time [s] in a readable unit: `812 ns`, `12.3 µs`, `43.40 ms`, `1.234 s`.
pub fn fmt_time(t: f64) -> String {
    let a = t.abs();
    if !t.is_finite() {
        format!("{t}")
    } else if a == 0.0 {
        "0 s".to_string()
    } else if a < 1e-6 {
        format!("{:.0} ns", t * 1e9)
    } else if a < 1e-3 {
        format!("{:.1} µs", t * 1e6)
    } else if a < 1.0 {
        format!("{:.2} ms", t * 1e3)
    } else {
        format!("{t:.3} s")
    }
}

/// The current UTC time as `YYYY-MM-DD HH:MM:SS UTC`.
fn utc_now() -> String {
    let secs = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    utc_from_unix(secs)
}

/// `YYYY-MM-DD HH:MM:SS UTC` of a Unix time (proleptic Gregorian calendar; H. Hinnant's
/// `civil_from_days` algorithm).
fn utc_from_unix(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}-{m:02}-{d:02} {:02}:{:02}:{:02} UTC",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utc_dates() {
        assert_eq!(utc_from_unix(0), "1970-01-01 00:00:00 UTC");
        // 2000-03-01 (after a leap day of a 400-year leap year) and 2024-12-31 23:59:59.
        assert_eq!(utc_from_unix(951_868_800), "2000-03-01 00:00:00 UTC");
        assert_eq!(utc_from_unix(1_735_689_599), "2024-12-31 23:59:59 UTC");
    }

    #[test]
    fn time_units() {
        assert_eq!(fmt_time(0.0434), "43.40 ms");
        assert_eq!(fmt_time(2.67e-4), "267.0 µs");
        assert_eq!(fmt_time(1.5), "1.500 s");
        assert_eq!(fmt_time(0.0), "0 s");
    }

    /// A stage whose simulated-time rate falls by 6× halfway through (its time step shrinks): the
    /// recent-rate estimate of the time left must match the exact time left (computed here from the
    /// two rates) once a window has passed, where the mean-rate estimate shows a fraction of it.
    #[test]
    fn time_left_follows_a_shrinking_step() {
        let (t_end, r1, r2) = (1.0, 0.05, 0.05 / 6.0); // [s], [s/s] before and after halfway
        let w_half = 0.5 / r1; // wall time at halfway: 10 s
        let t_of = |w: f64| if w <= w_half { r1 * w } else { 0.5 + r2 * (w - w_half) };
        let mut rate = RecentRate::new();
        let w_check = w_half + 8.0; // 8 s after the slow-down (window there: max(3, 4.5) s)
        let mut w = 0.0;
        while w <= w_check + 1e-9 {
            rate.push(w, t_of(w));
            w += 0.05;
        }
        let t = t_of(w_check);
        let exact = (t_end - t) / r2;
        let recent = rate.remaining_s(t, t_end).unwrap();
        let mean = w_check * (t_end - t) / t;
        std::println!("time left: exact {exact:.1} s, recent rate {recent:.1} s, mean rate {mean:.1} s");
        assert!(
            (recent - exact).abs() < 0.02 * exact,
            "recent {recent} vs exact {exact}"
        );
        assert!(
            mean < 0.5 * exact,
            "the mean-rate estimate was expected to fail here: {mean}"
        );
        // Nothing known before a window exists, nor when time does not advance.
        let mut fresh = RecentRate::new();
        fresh.push(0.0, 0.0);
        fresh.push(1.0, 0.1);
        assert_eq!(fresh.remaining_s(0.1, 1.0), None);
        let mut stuck = RecentRate::new();
        for k in 0..100 {
            stuck.push(k as f64 * 0.1, 0.3);
        }
        assert_eq!(stuck.remaining_s(0.3, 1.0), None);
    }

    #[test]
    fn wall_spans() {
        assert_eq!(fmt_wall(45.2), "45 s");
        assert_eq!(fmt_wall(720.0), "12 min");
        assert_eq!(fmt_wall(8280.0), "2.3 h");
    }

    #[test]
    fn plain_progress_and_log_file() {
        let dir = std::env::temp_dir().join("undex_progress_unit");
        let _ = std::fs::remove_dir_all(&dir);
        let log = RunLog::open(dir.join("log.txt")).unwrap();
        let mut p = StageProgress::with_mode("test stage", 1e-3, ProgressMode::Plain);
        for k in 0..=100 {
            p.update(k as f64 * 1e-5, "");
        }
        assert_eq!(p.next_decile, 11);
        log.log("test stage", "hand-off V0 = 1.0e-5 m³").unwrap();
        p.finish("ok");
        let text = std::fs::read_to_string(dir.join("log.txt")).unwrap();
        std::println!("{text}");
        assert!(text.starts_with("=== run started "));
        assert!(text
            .lines()
            .nth(1)
            .unwrap()
            .ends_with("test stage: hand-off V0 = 1.0e-5 m³"));
    }
}
