//! STATUSTEXT: every refusal and every automatic decision is said in words, queued here and sent
//! by the endpoint's poll. The queue is bounded; when it is full the oldest text goes and the loss
//! is counted, so nothing is dropped silently.

use core::fmt::Write;
use cyb_protocol::dialect::MavSeverity;

/// Longest text MAVLink carries in one STATUSTEXT.
pub const TEXT_BYTES: usize = 50;
const QUEUE: usize = 16;

/// One text.
pub type Text = heapless::String<TEXT_BYTES>;

/// Formats `args` into a text, cut at 50 bytes on a character boundary.
pub fn text(args: core::fmt::Arguments<'_>) -> Text {
    struct Cut(Text);
    impl Write for Cut {
        fn write_str(&mut self, s: &str) -> core::fmt::Result {
            for c in s.chars() {
                if self.0.push(c).is_err() {
                    break;
                }
            }
            Ok(())
        }
    }
    let mut w = Cut(Text::new());
    let _ = w.write_fmt(args);
    w.0
}

/// The queue of texts waiting to be sent.
#[derive(Clone, Debug, Default)]
pub struct StatusTexts {
    queue: heapless::Deque<(MavSeverity, Text), QUEUE>,
    dropped: u32,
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
    /// The next text to send.
    pub fn pop(&mut self) -> Option<(MavSeverity, Text)> {
        self.queue.pop_front()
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
    fn long_texts_are_cut_and_a_full_queue_counts_what_it_loses() {
        let t = text(format_args!("{}", "é".repeat(40)));
        assert!(t.len() <= TEXT_BYTES && t.chars().all(|c| c == 'é'));
        let mut q = StatusTexts::default();
        for i in 0..20 {
            q.push(MavSeverity::MAV_SEVERITY_INFO, text(format_args!("{i}")));
        }
        assert_eq!(q.dropped(), 4);
        assert_eq!(q.pop().unwrap().1.as_str(), "4");
    }
}
