//! The message log: the vehicle's STATUSTEXTs, reassembled from their chunks, and the ground
//! station's own notes (the answers to what the operator asked), newest last, bounded.

use super::ring::Ring;
use crate::client::status_text::{Assembler, StatusText, level};
use cyb_protocol::dialect::{MavSeverity, STATUSTEXT_DATA};
use std::time::Instant;

/// Lines the log keeps.
pub const LOG_CAPACITY: usize = 1000;

/// Who wrote a line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// The vehicle (STATUSTEXT).
    Vehicle,
    /// This ground station.
    Ground,
}

/// One line of the log.
#[derive(Clone, Debug, PartialEq)]
pub struct LogLine {
    /// When it arrived (or was written).
    pub at: Instant,
    /// Who wrote it.
    pub source: Source,
    /// Its severity (0 emergency … 7 debug), label and text.
    pub text: StatusText,
}

/// The log (module docs).
#[derive(Debug)]
pub struct MessageLog {
    lines: Ring<LogLine>,
    assembler: Assembler,
}

impl Default for MessageLog {
    fn default() -> Self {
        Self { lines: Ring::with_capacity(LOG_CAPACITY), assembler: Assembler::default() }
    }
}

impl MessageLog {
    /// Takes a STATUSTEXT chunk; a text joins the log once it is whole.
    pub fn vehicle_chunk(&mut self, chunk: &STATUSTEXT_DATA, at: Instant) {
        if let Some(text) = self.assembler.push(chunk) {
            self.lines.push(LogLine { at, source: Source::Vehicle, text });
        }
    }

    /// Adds a line of the ground station's.
    pub fn note(&mut self, at: Instant, severity: MavSeverity, text: impl Into<String>) {
        let text = StatusText { severity: severity as u8, level: level(severity), text: text.into() };
        self.lines.push(LogLine { at, source: Source::Ground, text });
    }

    /// The lines, oldest first.
    pub fn lines(&self) -> &Ring<LogLine> {
        &self.lines
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chunk(id: u16, seq: u8, text: &str, severity: MavSeverity) -> STATUSTEXT_DATA {
        let mut t = [0u8; 50];
        t[..text.len()].copy_from_slice(text.as_bytes());
        STATUSTEXT_DATA { severity, text: t.into(), id, chunk_seq: seq }
    }

    #[test]
    fn chunks_become_one_line_and_the_log_is_bounded() {
        let now = Instant::now();
        let mut log = MessageLog::default();
        let first = "y".repeat(50);
        log.vehicle_chunk(&chunk(3, 0, &first, MavSeverity::MAV_SEVERITY_ERROR), now);
        assert!(log.lines().is_empty(), "half a text is not a line");
        log.vehicle_chunk(&chunk(3, 1, "end", MavSeverity::MAV_SEVERITY_ERROR), now);
        let l = log.lines().last().unwrap();
        assert_eq!((l.source, l.text.level, l.text.text.len()), (Source::Vehicle, "error", 53));
        for i in 0..LOG_CAPACITY + 5 {
            log.note(now, MavSeverity::MAV_SEVERITY_INFO, format!("n{i}"));
        }
        assert_eq!(log.lines().len(), LOG_CAPACITY);
        assert_eq!(log.lines().last().unwrap().text.text, format!("n{}", LOG_CAPACITY + 4));
        assert_eq!(log.lines().last().unwrap().source, Source::Ground);
    }
}
