//! Where the CLI writes: data to stdout (human lines, or JSON with `--json`), notes, progress and
//! errors to stderr. `--quiet` leaves only the data and errors. Colours only on a terminal, and
//! never with `NO_COLOR` set; progress bars only on a terminal.

use super::error::CliError;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::{IsTerminal, Write};
use std::time::Duration;

/// The CLI's writer (module docs).
#[derive(Debug)]
pub struct Output {
    /// JSON on stdout.
    pub json: bool,
    /// A JSON document went out already (a failure's is then not printed: that one says `ok`).
    json_printed: std::cell::Cell<bool>,
    quiet: bool,
    color_out: bool,
    color_err: bool,
}

/// Writes a line to stdout; a reader that went away (`cyb … | head`) is not an error.
fn stdout_line(s: &str) {
    let mut out = std::io::stdout().lock();
    let _ = writeln!(out, "{s}");
}

/// A colour for a word.
#[derive(Clone, Copy)]
pub enum Tone {
    /// Success.
    Good,
    /// Attention.
    Warn,
    /// Failure.
    Bad,
    /// Secondary text.
    Dim,
}

impl Output {
    /// A writer for these flags.
    pub fn new(json: bool, quiet: bool) -> Self {
        let colors = std::env::var_os("NO_COLOR").is_none();
        Self {
            json,
            json_printed: std::cell::Cell::new(false),
            quiet,
            color_out: colors && std::io::stdout().is_terminal(),
            color_err: colors && std::io::stderr().is_terminal(),
        }
    }

    fn paint(on: bool, tone: Tone, s: &str) -> String {
        if !on {
            return s.to_string();
        }
        let code = match tone {
            Tone::Good => "32",
            Tone::Warn => "33",
            Tone::Bad => "31",
            Tone::Dim => "2",
        };
        format!("\x1b[{code}m{s}\x1b[0m")
    }

    /// `s` in `tone` when stdout is a terminal.
    pub fn tone(&self, tone: Tone, s: &str) -> String {
        Self::paint(self.color_out, tone, s)
    }

    /// A line of data on stdout (not with `--json`).
    pub fn line(&self, s: impl AsRef<str>) {
        if !self.json {
            stdout_line(s.as_ref());
        }
    }

    /// A JSON document on stdout (only with `--json`).
    pub fn json_value(&self, v: &serde_json::Value) {
        if self.json {
            self.json_printed.set(true);
            stdout_line(&v.to_string());
        }
    }

    /// A note on stderr (not with `--quiet` or `--json`).
    pub fn note(&self, s: impl AsRef<str>) {
        if !self.quiet && !self.json {
            eprintln!("{}", s.as_ref());
        }
    }

    /// A warning on stderr (not with `--quiet`).
    pub fn warn(&self, s: impl AsRef<str>) {
        if !self.quiet {
            eprintln!("{} {}", Self::paint(self.color_err, Tone::Warn, "warning:"), s.as_ref());
        }
    }

    /// The error, on stderr, and with `--json` also as `{"ok": false, "error": …}` on stdout unless
    /// the command printed its own result (with `"ok": false`) already.
    pub fn error(&self, e: &CliError) {
        eprintln!("{} {}", Self::paint(self.color_err, Tone::Bad, "cyb: error:"), e.message);
        if self.json && !self.json_printed.get() {
            let v = serde_json::json!({
                "ok": false,
                "error": { "kind": e.failure.name(), "message": e.message, "exit_code": e.failure.code() },
            });
            stdout_line(&v.to_string());
        }
    }

    fn target(&self) -> ProgressDrawTarget {
        if self.quiet || self.json || !std::io::stderr().is_terminal() {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        }
    }

    /// A progress bar of `len` steps on stderr (hidden off a terminal).
    pub fn bar(&self, len: u64, what: &str) -> ProgressBar {
        let bar = ProgressBar::with_draw_target(Some(len), self.target());
        let style = ProgressStyle::with_template("{msg:>12} [{bar:30}] {pos}/{len} {elapsed_precise}")
            .map(|s| s.progress_chars("=> "))
            .unwrap_or_else(|_| ProgressStyle::default_bar()); // the template is a literal
        bar.set_style(style);
        bar.set_message(what.to_string());
        bar
    }

    /// A spinner on stderr (hidden off a terminal).
    pub fn spinner(&self, what: &str) -> ProgressBar {
        let s = ProgressBar::with_draw_target(None, self.target());
        s.set_message(what.to_string());
        s.enable_steady_tick(Duration::from_millis(100));
        s
    }
}
