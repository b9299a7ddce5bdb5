//! Duplicate commands: a ground station that missed our COMMAND_ACK sends the command again with a
//! higher `confirmation`. The vehicle answers such a retry of the sender's *last* command, within
//! [`REPEAT_WINDOW_US`], with the ACK the first one got, without executing it again.
//!
//! Only accepted commands that change something are remembered: a refusal is evaluated afresh (the
//! vehicle may be ready now), and a query (REQUEST_MESSAGE, GET_MESSAGE_INTERVAL) must answer again.
//! A different command from the same sender forgets its last one, so arm, disarm, arm runs three
//! times.

use cyb_core::time::TimeUs;
use cyb_protocol::dialect::{MavCmd, MavResult};

/// How long an executed command is remembered [µs]: longer than the ground station's whole retry
/// span (24 attempts × 0.4 s = 9.6 s, `cyb` `client::commands`), so a retry whose ACK was lost
/// until the last attempt is still answered rather than run again.
pub const REPEAT_WINDOW_US: u64 = 10_000_000;
const SLOTS: usize = 8;

#[derive(Clone, Copy, Debug, PartialEq)]
struct Entry {
    sender: (u8, u8),
    command: MavCmd,
    params: [u32; 7],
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
    /// True when this is a retry of the sender's last command, which was accepted (only accepted
    /// commands are remembered, so the first ACK was ACCEPTED).
    pub fn is_retry(&self, now: TimeUs, sender: (u8, u8), command: MavCmd, params: &[f32; 7]) -> bool {
        let k = key(params);
        self.entries.iter().flatten().any(|e| {
            e.sender == sender
                && e.command == command
                && e.params == k
                && now.0.saturating_sub(e.at.0) <= REPEAT_WINDOW_US
        })
    }

    /// Records an executed command: the sender's last one is forgotten, and this one remembered
    /// when it was accepted and is not a query (module docs).
    #[allow(deprecated)]
    pub fn remember(
        &mut self,
        now: TimeUs,
        sender: (u8, u8),
        command: MavCmd,
        params: &[f32; 7],
        result: MavResult,
    ) {
        for e in self.entries.iter_mut() {
            if e.is_some_and(|e| e.sender == sender) {
                *e = None;
            }
        }
        let query = matches!(
            command,
            MavCmd::MAV_CMD_REQUEST_MESSAGE
                | MavCmd::MAV_CMD_GET_MESSAGE_INTERVAL
                | MavCmd::MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES
        );
        if result != MavResult::MAV_RESULT_ACCEPTED || query {
            return;
        }
        self.entries[self.next] = Some(Entry { sender, command, params: key(params), at: now });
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
        assert!(c.is_retry(TimeUs(1_000_000), (255, 190), cmd, &p));
        assert!(!c.is_retry(TimeUs(1_000_000), (255, 191), cmd, &p), "another sender");
        let mut q = p;
        q[0] = 0.0;
        assert!(!c.is_retry(TimeUs(1_000_000), (255, 190), cmd, &q), "other parameters");
        assert!(!c.is_retry(TimeUs(REPEAT_WINDOW_US + 1), (255, 190), cmd, &p), "too late");
    }

    #[test]
    fn refusals_queries_and_superseded_commands_are_not_remembered() {
        let mut c = CommandCache::default();
        let p = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let arm = MavCmd::MAV_CMD_COMPONENT_ARM_DISARM;
        c.remember(TimeUs(0), (255, 190), arm, &p, MavResult::MAV_RESULT_DENIED);
        assert!(!c.is_retry(TimeUs(1), (255, 190), arm, &p), "a refusal is evaluated again");
        c.remember(
            TimeUs(0),
            (255, 190),
            MavCmd::MAV_CMD_REQUEST_MESSAGE,
            &p,
            MavResult::MAV_RESULT_ACCEPTED,
        );
        assert!(!c.is_retry(TimeUs(1), (255, 190), MavCmd::MAV_CMD_REQUEST_MESSAGE, &p));
        c.remember(TimeUs(0), (255, 190), arm, &p, MavResult::MAV_RESULT_ACCEPTED);
        c.remember(TimeUs(1), (255, 190), MavCmd::MAV_CMD_NAV_LAND, &p, MavResult::MAV_RESULT_ACCEPTED);
        assert!(!c.is_retry(TimeUs(2), (255, 190), arm, &p), "not the sender's last command");
    }
}
