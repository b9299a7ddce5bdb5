//! The terminal a TUI session holds: raw mode and the alternate screen (restored on a panic too),
//! bracketed paste, a thread reading key presses into a bounded channel, and SIGTERM and SIGHUP
//! watched, so every way out restores the terminal. `cyb tui`, `cyb sim` and `cyb replay` share it.

use super::error::{CliError, CliResult};
use crossterm::event::KeyEvent;
use ratatui::DefaultTerminal;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;
use tokio::signal::unix::{Signal, SignalKind, signal};
use tokio::sync::mpsc;

/// Key presses the reader thread may have queued.
const KEY_QUEUE: usize = 256;

/// An open TUI terminal (module docs).
pub(super) struct TuiTerminal {
    /// Where to draw.
    pub terminal: DefaultTerminal,
    /// Key presses, in order.
    pub keys: mpsc::Receiver<KeyEvent>,
    /// SIGTERM.
    pub term: Signal,
    /// SIGHUP.
    pub hangup: Signal,
    stop: Arc<AtomicBool>,
}

impl TuiTerminal {
    /// Takes the terminal over; an error when there is none or the signals cannot be watched.
    pub fn open() -> CliResult<Self> {
        let signal_err = |e: std::io::Error| CliError::link(format!("cannot watch for signals: {e}"));
        let term = signal(SignalKind::terminate()).map_err(signal_err)?;
        let hangup = signal(SignalKind::hangup()).map_err(signal_err)?;
        let terminal =
            ratatui::try_init().map_err(|e| CliError::input(format!("the TUI needs a terminal: {e}")))?;
        // Pasted text arrives as one paste event, which is ignored, not as key presses that could
        // confirm a dialog.
        let _ = crossterm::execute!(std::io::stdout(), crossterm::event::EnableBracketedPaste);
        let stop = Arc::new(AtomicBool::new(false));
        let (tx, keys) = mpsc::channel(KEY_QUEUE);
        key_reader(tx, stop.clone());
        Ok(Self { terminal, keys, term, hangup, stop })
    }

    /// Gives the terminal back as it was.
    pub fn close(self) {
        self.stop.store(true, Ordering::Relaxed);
        let _ = crossterm::execute!(std::io::stdout(), crossterm::event::DisableBracketedPaste);
        ratatui::restore();
    }
}

/// Reads key presses on a thread until `stop` is set or the channel closes.
fn key_reader(tx: mpsc::Sender<KeyEvent>, stop: Arc<AtomicBool>) {
    std::thread::spawn(move || {
        while !stop.load(Ordering::Relaxed) {
            match crossterm::event::poll(Duration::from_millis(50)) {
                Ok(true) => {
                    if let Ok(crossterm::event::Event::Key(k)) = crossterm::event::read()
                        && tx.blocking_send(k).is_err()
                    {
                        return;
                    }
                }
                Ok(false) => {}
                Err(_) => return,
            }
        }
    });
}
