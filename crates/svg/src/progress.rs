//! A progress bar on standard error for the command-line tools (feature `progress`): drawn
//! only when standard error is a terminal and the work has gone on for over a second, so a
//! quick command, a pipe or a CI log sees nothing.

use std::io::IsTerminal as _;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// How long work runs before its bar appears, unless `SHAPEMORPH_PROGRESS_DELAY_MS` says.
pub const PROGRESS_DELAY: Duration = Duration::from_secs(1);

/// A progress bar over `len` steps that stays hidden until the work has run for
/// [`PROGRESS_DELAY`] (or `SHAPEMORPH_PROGRESS_DELAY_MS` milliseconds) and then shows on
/// standard error when that is a terminal; cleared when finished or dropped.
///
/// ```
/// use shapemorph_svg::Progress;
/// let mut p = Progress::new(3, "frames");
/// for _ in 0..3 {
///     p.inc(1); // hidden here: a doc test's standard error is not a terminal
/// }
/// assert_eq!(p.position(), 3);
/// p.finish();
/// ```
#[derive(Debug)]
pub struct Progress {
    bar: ProgressBar,
    start: Instant,
    delay: Duration,
    terminal: bool,
    shown: bool,
}

impl Progress {
    /// A hidden bar over `len` steps, labelled `what`.
    #[must_use]
    pub fn new(len: u64, what: &str) -> Progress {
        let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::hidden());
        let style = ProgressStyle::with_template(
            "{prefix} [{bar:30}] {pos}/{len} {msg} ({elapsed}, about {eta} left)",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ");
        bar.set_style(style);
        bar.set_prefix(what.to_owned());
        let delay = std::env::var("SHAPEMORPH_PROGRESS_DELAY_MS")
            .ok()
            .and_then(|v| v.parse::<u64>().ok())
            .map_or(PROGRESS_DELAY, Duration::from_millis);
        Progress {
            bar,
            start: Instant::now(),
            delay,
            terminal: std::io::stderr().is_terminal(),
            shown: false,
        }
    }

    /// Shows the bar once the work has run long enough, on a terminal.
    fn reveal(&mut self) {
        if !self.shown && self.terminal && self.start.elapsed() >= self.delay {
            self.bar
                .set_draw_target(ProgressDrawTarget::stderr_with_hz(10));
            self.shown = true;
        }
    }

    /// `n` more steps done.
    pub fn inc(&mut self, n: u64) {
        self.reveal();
        self.bar.inc(n);
    }

    /// Says what is being done now (after the count).
    pub fn set_message(&mut self, msg: &str) {
        self.reveal();
        self.bar.set_message(msg.to_owned());
    }

    /// The steps done so far.
    #[must_use]
    pub fn position(&self) -> u64 {
        self.bar.position()
    }

    /// Clears the bar (also done on drop).
    pub fn finish(self) {
        self.bar.finish_and_clear();
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}
