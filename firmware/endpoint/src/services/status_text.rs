//! STATUSTEXT: every refusal and every automatic decision is said in words, queued here and sent
//! by the endpoint's poll. The queue is bounded; when it is full the oldest text goes and the loss
//! is counted, so nothing is dropped silently.
//!
//! A text longer than one STATUSTEXT (50 bytes) goes out in chunks, as MAVLink 2 specifies: every
//! chunk carries the same non-zero `id` and its `chunk_seq` from 0, and the last one ends with a
//! NUL (a text of exactly 50·k bytes gets an empty final chunk). A single-chunk text has `id` 0.
//! Chunks break at 50 bytes, where the standard cuts them, even inside a character: the bytes,
//! joined again, are the text.

use core::fmt::Write;
use cyb_protocol::dialect::MavSeverity;

/// Bytes of one STATUSTEXT's `text`.
pub const CHUNK_BYTES: usize = 50;
/// Longest text the queue keeps (three chunks).
pub const TEXT_BYTES: usize = 3 * CHUNK_BYTES;
const QUEUE: usize = 16;

/// One text.
pub type Text = heapless::String<TEXT_BYTES>;

/// Formats `args` into a text, cut at [`TEXT_BYTES`] on a character boundary.
pub fn text(args: core::fmt::Arguments<'_>) -> Text {
    struct Cut(Text);
    impl Write for Cut {
        fn write_str(&mut self, s: &str) -> core::fmt::Result {
            for c in s.chars() {
                if self.0.push(c).is_err() {
                    // Full: stop here, and refuse the rest, so no later, shorter character
                    // lands after a gap.
                    return Err(core::fmt::Error);
                }
            }
            Ok(())
        }
    }
    let mut w = Cut(Text::new());
    let _ = w.write_fmt(args);
    w.0
}

/// One STATUSTEXT's worth: severity, up to 50 bytes, and the chunking fields.
#[derive(Clone, Debug, PartialEq)]
pub struct Chunk {
    /// Severity of the whole text.
    pub severity: MavSeverity,
    /// The bytes of this chunk (NUL-padded).
    pub text: [u8; CHUNK_BYTES],
    /// 0 for a single-chunk text, else the text's id.
    pub id: u16,
    /// Index of this chunk.
    pub chunk_seq: u8,
}

/// The queue of texts waiting to be sent.
#[derive(Clone, Debug, Default)]
pub struct StatusTexts {
    queue: heapless::Deque<(MavSeverity, Text), QUEUE>,
    dropped: u32,
    /// The text being sent in chunks, and the byte offset of the next chunk.
    current: Option<(MavSeverity, Text, usize, u8, u16)>,
    next_id: u16,
}

impl StatusTexts {
    /// Queues a text.
    pub fn push(&mut self, severity: MavSeverity, t: Text) {
        if self.queue.is_full() {
            self.queue.pop_front();
            self.dropped = self.dropped.saturating_add(1);
        }
        let _ = self.queue.push_back((severity, t));
    }
    /// The next chunk to send (module docs).
    pub fn next_chunk(&mut self) -> Option<Chunk> {
        if self.current.is_none() {
            let (severity, t) = self.queue.pop_front()?;
            let id = if t.len() > CHUNK_BYTES {
                self.next_id = self.next_id.wrapping_add(1).max(1);
                self.next_id
            } else {
                0
            };
            self.current = Some((severity, t, 0, 0, id));
        }
        let (severity, t, offset, seq, id) = self.current.as_mut()?;
        let rest = &t.as_bytes()[*offset..];
        let end = rest.len().min(CHUNK_BYTES);
        let mut text = [0u8; CHUNK_BYTES];
        text[..end].copy_from_slice(&rest[..end]);
        let chunk = Chunk { severity: *severity, text, id: *id, chunk_seq: *seq };
        // The last chunk is the one with room for a NUL.
        if end < CHUNK_BYTES || *id == 0 {
            self.current = None;
        } else {
            *offset += end;
            *seq += 1;
        }
        Some(chunk)
    }
    /// Texts lost to a full queue.
    pub fn dropped(&self) -> u32 {
        self.dropped
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_texts_go_in_nul_terminated_chunks_with_one_id() {
        let mut q = StatusTexts::default();
        let long: std::string::String = (0..120).map(|i| char::from(b'a' + (i % 26) as u8)).collect();
        q.push(MavSeverity::MAV_SEVERITY_INFO, text(format_args!("{long}")));
        q.push(MavSeverity::MAV_SEVERITY_INFO, text(format_args!("short")));
        let chunks: std::vec::Vec<Chunk> = core::iter::from_fn(|| q.next_chunk()).collect();
        assert_eq!(chunks.len(), 4);
        assert!(chunks[..3].iter().all(|c| c.id != 0 && c.id == chunks[0].id));
        assert_eq!(chunks.iter().map(|c| c.chunk_seq).collect::<std::vec::Vec<_>>(), [0, 1, 2, 0]);
        let joined: std::vec::Vec<u8> =
            chunks[..3].iter().flat_map(|c| c.text.iter().copied().take_while(|&b| b != 0)).collect();
        assert_eq!(joined, long.as_bytes());
        assert_eq!(chunks[2].text[20], 0, "the last chunk ends with a NUL");
        assert_eq!(chunks[3].id, 0);
        // Exactly 50 bytes: a single chunk (id 0) with no NUL is complete.
        q.push(MavSeverity::MAV_SEVERITY_INFO, text(format_args!("{}", &long[..50])));
        let c = q.next_chunk().unwrap();
        assert_eq!((c.id, c.text[49]), (0, long.as_bytes()[49]));
        assert!(q.next_chunk().is_none());
    }

    #[test]
    fn multi_byte_texts_join_back_and_a_full_queue_counts_what_it_loses() {
        let mut q = StatusTexts::default();
        let s = "→ 3-byte arrows ".repeat(5);
        q.push(MavSeverity::MAV_SEVERITY_INFO, text(format_args!("{s}")));
        let joined: std::vec::Vec<u8> = core::iter::from_fn(|| q.next_chunk())
            .flat_map(|c| c.text.into_iter().take_while(|&b| b != 0))
            .collect();
        assert_eq!(core::str::from_utf8(&joined).unwrap(), text(format_args!("{s}")).as_str());
        let t = text(format_args!("{}", "é".repeat(100)));
        assert!(t.len() <= TEXT_BYTES && t.chars().all(|c| c == 'é'));
        let mut q = StatusTexts::default();
        for i in 0..20 {
            q.push(MavSeverity::MAV_SEVERITY_INFO, text(format_args!("{i}")));
        }
        assert_eq!(q.dropped(), 4);
        let oldest_kept = q.next_chunk().unwrap();
        assert_eq!(&oldest_kept.text[..2], b"4\0");
    }
}
