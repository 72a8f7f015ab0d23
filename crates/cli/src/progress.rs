//! Feedback on long runs: progress bars and spinners on stderr.
//!
//! Nothing is drawn unless stderr is a terminal, the command was not run with `--quiet` or
//! `--json` ([`init`]), and the work has lasted longer than [`SHOW_AFTER`]: short runs, pipes,
//! files and the tests that parse stderr never see a bar.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::{IsTerminal, Read};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{RecvTimeoutError, Sender, channel};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// Work shorter than this never shows a bar.
pub const SHOW_AFTER: Duration = Duration::from_millis(500);

/// How often a spinner redraws.
const SPIN_EVERY: Duration = Duration::from_millis(100);

/// Set once from the command line: `--quiet` or `--json`.
static QUIET: AtomicBool = AtomicBool::new(false);

/// Sets the output mode of the process: `quiet` (from `--quiet` or `--json`) hides every bar
/// and spinner, and the commands print no human summary under `--quiet`.
pub fn init(quiet: bool) {
    QUIET.store(quiet, Ordering::Relaxed);
}

/// True when the command runs with `--quiet` or `--json`.
pub fn quiet() -> bool {
    QUIET.load(Ordering::Relaxed)
}

/// True when feedback may be drawn at all.
fn wanted() -> bool {
    !quiet() && std::io::stderr().is_terminal()
}

/// What a [`Bar`] counts.
#[derive(Debug, Clone, Copy)]
pub enum Unit {
    /// Bytes of a file read.
    Bytes,
    /// Interpolation cycles sampled.
    Samples,
}

/// A bar over a known amount of work, drawn once the work has lasted [`SHOW_AFTER`]; cleared
/// when dropped. A no-op when feedback is not [`wanted`].
pub struct Bar {
    bar: Option<ProgressBar>,
    start: Instant,
    shown: bool,
}

impl Bar {
    /// A bar over `total` units of work, labelled `what`.
    pub fn new(total: u64, what: &str, unit: Unit) -> Bar {
        let bar = wanted().then(|| {
            let template = match unit {
                Unit::Bytes => "{msg} [{bar:40}] {bytes}/{total_bytes} ({eta})",
                Unit::Samples => "{msg} [{bar:40}] {pos}/{len} samples ({eta})",
            };
            let style = ProgressStyle::with_template(template)
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> ");
            let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden())
                .with_style(style);
            bar.set_message(what.to_owned());
            bar
        });
        Bar {
            bar,
            start: Instant::now(),
            shown: false,
        }
    }

    /// Moves the bar by `n` units.
    pub fn inc(&mut self, n: u64) {
        if let Some(bar) = &self.bar {
            if !self.shown && self.start.elapsed() > SHOW_AFTER {
                bar.set_draw_target(ProgressDrawTarget::stderr());
                self.shown = true;
            }
            bar.inc(n);
        }
    }
}

impl Drop for Bar {
    fn drop(&mut self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// A reader that moves a [`Bar`] by the bytes read through it.
pub struct Tracked<R> {
    inner: R,
    bar: Bar,
}

impl<R> Tracked<R> {
    /// Wraps `inner`, reporting to `bar`.
    pub fn new(inner: R, bar: Bar) -> Tracked<R> {
        Tracked { inner, bar }
    }
}

impl<R: Read> Read for Tracked<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.bar.inc(n as u64);
        Ok(n)
    }
}

/// A spinner for work whose progress cannot be counted (planning, verifying): a thread draws
/// it once the work has lasted [`SHOW_AFTER`]; dropping the value stops and clears it.
pub struct Busy {
    stop: Option<Sender<()>>,
    thread: Option<JoinHandle<()>>,
}

/// Starts a spinner labelled `what` (nothing when feedback is not [`wanted`]).
pub fn busy(what: &str) -> Busy {
    if !wanted() {
        return Busy {
            stop: None,
            thread: None,
        };
    }
    let (stop, stopped) = channel::<()>();
    let what = what.to_owned();
    let thread = std::thread::spawn(move || {
        if stopped.recv_timeout(SHOW_AFTER) != Err(RecvTimeoutError::Timeout) {
            return;
        }
        let spinner = ProgressBar::new_spinner();
        spinner.set_message(what);
        spinner.enable_steady_tick(SPIN_EVERY);
        let _ = stopped.recv();
        spinner.finish_and_clear();
    });
    Busy {
        stop: Some(stop),
        thread: Some(thread),
    }
}

impl Drop for Busy {
    fn drop(&mut self) {
        drop(self.stop.take());
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
