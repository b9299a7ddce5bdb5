//! Duplicate commands: a ground station that missed our COMMAND_ACK sends the command again (with a
//! higher `confirmation`). The vehicle answers a repeat within [`REPEAT_WINDOW_US`] with the ack
//! the first one got, without executing it again, so every command is idempotent on the wire.

use cyb_core::time::TimeUs;
use cyb_protocol::dialect::{MavCmd, MavResult};

/// How long an executed command is remembered [µs].
pub const REPEAT_WINDOW_US: u64 = 3_000_000;
const SLOTS: usize = 8;

#[derive(Clone, Copy, Debug, PartialEq)]
struct Entry {
    sender: (u8, u8),
    command: MavCmd,
    params: [u32; 7],
    result: MavResult,
    at: TimeUs,
}

/// The remembered commands.
#[derive(Clone, Debug, Default)]
pub struct CommandCache {
    entries: [Option<Entry>; SLOTS],
    next: usize,
}

fn key(params: &[f32; 7]) -> [u32; 7] {
    params.map(f32::to_bits)
}

impl CommandCache {
    /// The result a repeat of this command got, if it is one.
    pub fn repeat_of(
        &self,
        now: TimeUs,
        sender: (u8, u8),
        command: MavCmd,
        params: &[f32; 7],
    ) -> Option<MavResult> {
        let k = key(params);
        self.entries.iter().flatten().find_map(|e| {
            (e.sender == sender
                && e.command == command
                && e.params == k
                && now.0.saturating_sub(e.at.0) <= REPEAT_WINDOW_US)
                .then_some(e.result)
        })
    }

    /// Remembers an executed command and its result.
    pub fn remember(
        &mut self,
        now: TimeUs,
        sender: (u8, u8),
        command: MavCmd,
        params: &[f32; 7],
        result: MavResult,
    ) {
        self.entries[self.next] = Some(Entry { sender, command, params: key(params), result, at: now });
        self.next = (self.next + 1) % SLOTS;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_repeat_in_the_window_is_recognised_and_a_different_one_is_not() {
        let mut c = CommandCache::default();
        let p = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let cmd = MavCmd::MAV_CMD_COMPONENT_ARM_DISARM;
        c.remember(TimeUs(0), (255, 190), cmd, &p, MavResult::MAV_RESULT_ACCEPTED);
        assert_eq!(c.repeat_of(TimeUs(1_000_000), (255, 190), cmd, &p), Some(MavResult::MAV_RESULT_ACCEPTED));
        assert_eq!(c.repeat_of(TimeUs(1_000_000), (255, 191), cmd, &p), None, "another sender");
        let mut q = p;
        q[0] = 0.0;
        assert_eq!(c.repeat_of(TimeUs(1_000_000), (255, 190), cmd, &q), None, "other parameters");
        assert_eq!(c.repeat_of(TimeUs(REPEAT_WINDOW_US + 1), (255, 190), cmd, &p), None, "too late");
    }
}
