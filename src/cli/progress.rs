//! The progress of a run: a bar on a terminal, timestamped log lines otherwise, the reasons
//! with `--explain`, and the message on an interrupt.

use super::INTERRUPTED;
use indicatif::{ProgressBar, ProgressStyle};
use slabtrack::exec::Event;
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// Counts of a run, for the progress lines and the message on an interrupt.
#[derive(Debug, Default)]
struct Counts {
    total: usize,
    /// Cases taken from the cache.
    cached: usize,
    /// Cases computed by this run (ok or failed).
    computed: usize,
    failed: usize,
    running: usize,
    started: Option<Instant>,
    last_log: Option<Instant>,
}

impl Counts {
    fn done(&self) -> usize {
        self.cached + self.computed
    }

    /// Remaining time from the rate of the cases this run computed (cases in parallel
    /// included); `None` before the first finishes.
    fn eta(&self) -> Option<Duration> {
        let elapsed = self.started?.elapsed();
        (self.computed > 0)
            .then(|| elapsed.mul_f64(self.total.saturating_sub(self.done()) as f64 / self.computed as f64))
    }
}

/// A duration as `1h02m`, `3m05s` or `12s`.
fn short(d: Duration) -> String {
    let s = d.as_secs();
    match s {
        0..60 => format!("{s}s"),
        60..3600 => format!("{}m{:02}s", s / 60, s % 60),
        _ => format!("{}h{:02}m", s / 3600, (s % 3600) / 60),
    }
}

/// The time now in UTC, ISO 8601 (`2026-12-16T09:41:07Z`), for log lines and the report.
pub fn timestamp() -> String {
    chrono::Utc::now().format("%Y-%m-%dT%H:%M:%SZ").to_string()
}

/// time and ETA), nothing with --quiet (but for warnings); with --explain, why each case runs.
pub struct Progress {
    bar: Option<ProgressBar>,
    log: bool,
    explain: bool,
    state: Arc<Mutex<Counts>>,
}

impl Progress {
    pub fn new(quiet: bool, explain: bool) -> Self {
        let tty = std::io::stderr().is_terminal();
        Progress { bar: None, log: !quiet && !tty, explain, state: Arc::default() }.with_bar(!quiet && tty)
    }
    fn with_bar(mut self, on: bool) -> Self {
        if on {
            let bar = ProgressBar::new(0);
            bar.set_style(
                ProgressStyle::with_template("{bar:40} {pos}/{len} cases  {msg}  ETA {eta}").expect("valid template"),
            );
            bar.enable_steady_tick(Duration::from_millis(200));
            self.bar = Some(bar);
        }
        self
    }
    /// A line on stderr, above the bar if there is one.
    fn line(&self, line: String) {
        match &self.bar {
            Some(b) => b.println(line),
            None => tell!("{line}"),
        }
    }
    fn log_line(&self, s: &Counts) {
        let eta = s.eta().map_or("ETA unknown".to_string(), |d| format!("ETA {}", short(d)));
        let elapsed = s.started.map_or(Duration::ZERO, |t| t.elapsed());
        tell!(
            "{} study: {}/{} done ({} cached, {} failed, {} running), {} elapsed, {eta}",
            timestamp(),
            s.done(),
            s.total,
            s.cached,
            s.failed,
            s.running,
            short(elapsed)
        );
    }
    pub fn event(&self, e: Event) {
        let mut s = self.state.lock().expect("progress lock");
        match e {
            Event::Planned { case, reason } => {
                if self.explain {
                    let line = format!("case {:>4} {}: {}", case.index, case.id, reason.describe());
                    match &self.bar {
                        Some(b) => b.suspend(|| say!("{line}")),
                        None => say!("{line}"),
                    }
                }
                return;
            }
            Event::Warning(w) => {
                self.line(format!("warning: {w}"));
                return;
            }
            Event::Start { total, cached } => {
                (s.total, s.cached, s.started) = (total, cached, Some(Instant::now()));
                if let Some(b) = &self.bar {
                    b.set_length(total as u64);
                    b.set_position(cached as u64);
                }
                if self.log {
                    tell!("{} study: {total} case(s), {cached} cached, {} to run", timestamp(), total - cached);
                    s.last_log = Some(Instant::now());
                }
            }
            Event::Began { .. } => {
                s.running += 1;
                return;
            }
            Event::Finished { case, error, .. } => {
                s.computed += 1;
                s.running = s.running.saturating_sub(1);
                if let Some(err) = error {
                    s.failed += 1;
                    if self.bar.is_some() || self.log {
                        self.line(format!("case {} ({}) failed: {err}", case.index, case.id));
                    }
                }
            }
        }
        if let Some(b) = &self.bar {
            b.set_position(s.done() as u64);
            b.set_message(format!("{} cached, {} failed", s.cached, s.failed));
        } else if self.log && (s.last_log.is_none_or(|t| t.elapsed() > Duration::from_secs(10)) || s.done() == s.total)
        {
            s.last_log = Some(Instant::now());
            self.log_line(&s);
        }
    }
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }

    /// On SIGINT, SIGTERM (Slurm's `scancel`, a time limit) or SIGHUP: says what is kept and
    /// how to resume, then exits with 130. Every finished case is already in the cache (stored
    /// atomically); the cases still running are lost, and no tables are written.
    pub fn exit_on_interrupt(&self, out_dir: PathBuf, rerun: String) {
        let state = Arc::clone(&self.state);
        let bar = self.bar.clone();
        let handler = move || {
            if let Some(b) = &bar {
                b.finish_and_clear();
            }
            let s = state.lock().unwrap_or_else(|e| e.into_inner());
            tell!(
                "{} interrupted: {} of {} case(s) are done and kept in the cache of {} ({} computed now, {} from \
                 before; {} failed); {} running case(s) lost; the tables are not updated. Run `{rerun}` to resume: \
                 it computes only what is missing.",
                timestamp(),
                s.done(),
                s.total,
                out_dir.display(),
                s.computed,
                s.cached,
                s.failed,
                s.running,
            );
            std::process::exit(INTERRUPTED.into());
        };
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        match signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) {
            Ok(mut signals) => {
                std::thread::spawn(move || {
                    if signals.forever().next().is_some() {
                        handler();
                    }
                });
            }
            Err(e) => tell!("warning: cannot catch interrupts ({e}); an interrupted run still resumes from its cache"),
        }
    }
}
