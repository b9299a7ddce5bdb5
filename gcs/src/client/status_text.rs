//! STATUSTEXT reassembly: a text longer than 50 bytes arrives in chunks with the same non-zero
//! `id` and rising `chunk_seq`, the last one NUL-terminated (MAVLink 2).

use super::subscription::Subscription;
use cyb_protocol::MavMessage;
use cyb_protocol::dialect::{MavSeverity, STATUSTEXT_DATA};
use std::time::Duration;

/// A whole text.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct StatusText {
    /// Severity (0 emergency … 7 debug).
    pub severity: u8,
    /// Its label, e.g. `warning`.
    pub level: &'static str,
    /// The text.
    pub text: String,
}

/// The label of a severity.
pub fn level(s: MavSeverity) -> &'static str {
    match s {
        MavSeverity::MAV_SEVERITY_EMERGENCY => "emergency",
        MavSeverity::MAV_SEVERITY_ALERT => "alert",
        MavSeverity::MAV_SEVERITY_CRITICAL => "critical",
        MavSeverity::MAV_SEVERITY_ERROR => "error",
        MavSeverity::MAV_SEVERITY_WARNING => "warning",
        MavSeverity::MAV_SEVERITY_NOTICE => "notice",
        MavSeverity::MAV_SEVERITY_INFO => "info",
        MavSeverity::MAV_SEVERITY_DEBUG => "debug",
    }
}

/// How long the texts that explain an answer are waited for after it (the vehicle sends a
/// refusal's STATUSTEXT right after the refusal).
pub const TEXT_GRACE: Duration = Duration::from_millis(150);

/// Adds the STATUSTEXTs that arrive on `sub` within [`TEXT_GRACE`] to `into`.
pub async fn collect_texts(sub: &mut Subscription, assembler: &mut Assembler, into: &mut Vec<StatusText>) {
    let grace = tokio::time::Instant::now() + TEXT_GRACE;
    while let Ok(Some(i)) = tokio::time::timeout_at(grace, sub.recv()).await {
        if let MavMessage::STATUSTEXT(t) = i.message {
            into.extend(assembler.push(&t));
        }
    }
}

/// Joins chunks into texts.
#[derive(Debug, Default)]
pub struct Assembler {
    pending: Option<(u16, u8, MavSeverity, Vec<u8>)>,
}

impl Assembler {
    /// Takes a chunk; returns a text once it is whole. A chunk of another id, or one out of
    /// sequence, ends the pending text with what it has.
    pub fn push(&mut self, m: &STATUSTEXT_DATA) -> Option<StatusText> {
        let bytes: &[u8] = &m.text[..];
        let end = bytes.iter().position(|&b| b == 0);
        let part = &bytes[..end.unwrap_or(bytes.len())];
        let last = end.is_some();
        let make = |sev: MavSeverity, text: &[u8]| StatusText {
            severity: sev as u8,
            level: level(sev),
            text: String::from_utf8_lossy(text).into_owned(),
        };
        if m.id == 0 {
            return Some(make(m.severity, part));
        }
        let mut flushed = None;
        match &mut self.pending {
            Some((id, next, _, text)) if *id == m.id && *next == m.chunk_seq => {
                text.extend_from_slice(part);
                *next = next.wrapping_add(1);
            }
            _ => {
                if let Some((_, _, sev, text)) = self.pending.take() {
                    flushed = Some(make(sev, &text));
                }
                self.pending = Some((m.id, m.chunk_seq.wrapping_add(1), m.severity, part.to_vec()));
            }
        }
        if last {
            let (_, _, sev, text) = self.pending.take()?;
            return Some(make(sev, &text));
        }
        flushed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chunk(id: u16, seq: u8, text: &str) -> STATUSTEXT_DATA {
        let mut t = [0u8; 50];
        t[..text.len()].copy_from_slice(text.as_bytes());
        STATUSTEXT_DATA { severity: MavSeverity::MAV_SEVERITY_WARNING, text: t.into(), id, chunk_seq: seq }
    }

    #[test]
    fn single_and_chunked_texts_come_out_whole() {
        let mut a = Assembler::default();
        assert_eq!(a.push(&chunk(0, 0, "arm refused")).unwrap().text, "arm refused");
        let first = "x".repeat(50);
        assert_eq!(a.push(&chunk(7, 0, &first)), None);
        let t = a.push(&chunk(7, 1, "tail")).unwrap();
        assert_eq!(t.text, format!("{first}tail"));
        assert_eq!(t.level, "warning");
    }
}
