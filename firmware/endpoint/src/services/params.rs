//! The parameter protocol, vehicle side.
//!
//! - `PARAM_REQUEST_LIST` starts a paced download: one `PARAM_VALUE` every `interval`, index 0 to
//!   count − 1, so the link gets a steady stream rather than one burst (at the default 250 µs,
//!   about 150 kB/s, the whole table in 27 ms; a slow radio needs a longer interval); a second
//!   request restarts it. When the endpoint is polled less often than the interval, each poll
//!   sends the values that came due since the last one, at most [`MAX_BURST`] of them.
//! - `PARAM_REQUEST_READ` answers by name, or by index when the index is not −1.
//! - `PARAM_SET` is always answered with a `PARAM_VALUE`: the new value when accepted, the current
//!   value when refused (with a STATUSTEXT naming the allowed range, from the table's refusal).
//!
//! Values are encoded C_CAST style: integers travel as the float of their value, with the
//! parameter's MAVLink type (`MAV_PARAM_TYPE_INT32`), so `PARAM_VALUE.param_value` reads as the
//! number itself (`MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST`).

use cyb_core::time::TimeUs;
use cyb_params::{COUNT, ParamId, ParamTable, ParamType};
use cyb_protocol::dialect::{MavParamType, PARAM_VALUE_DATA};

/// Most values one poll sends of a download.
pub const MAX_BURST: u64 = 8;

/// The paced download in progress.
#[derive(Clone, Copy, Debug, Default)]
pub struct ParamList {
    next: Option<usize>,
    due_us: u64,
    interval_us: u64,
}

/// The MAVLink type of a parameter.
pub fn mav_type(ty: ParamType) -> MavParamType {
    if ty.is_integer() { MavParamType::MAV_PARAM_TYPE_INT32 } else { MavParamType::MAV_PARAM_TYPE_REAL32 }
}

/// The `PARAM_VALUE` of parameter `id`.
pub fn value_of(table: &ParamTable, id: ParamId) -> PARAM_VALUE_DATA {
    let meta = id.meta();
    PARAM_VALUE_DATA {
        param_value: table.get(id),
        param_count: COUNT as u16,
        param_index: id.index() as u16,
        param_id: meta.name.into(),
        param_type: mav_type(meta.ty),
    }
}

impl ParamList {
    /// A download paced at one value every `interval_us`.
    pub fn new(interval_us: u64) -> Self {
        Self { next: None, due_us: 0, interval_us }
    }
    /// (Re)starts the download.
    pub fn start(&mut self, now: TimeUs) {
        self.next = Some(0);
        self.due_us = now.0;
    }
    /// True while values remain to be sent.
    pub fn in_progress(&self) -> bool {
        self.next.is_some()
    }
    /// The next value due at `now`, if any; call again until `None` to send all that are due.
    ///
    /// Values come due every `interval_us` from the start; after a stall the schedule slips so
    /// that no more than [`MAX_BURST`] are due at once.
    pub fn poll(&mut self, now: TimeUs) -> Option<ParamId> {
        let i = self.next?;
        if now.0 < self.due_us {
            return None;
        }
        self.next = (i + 1 < COUNT).then_some(i + 1);
        // This value and at most MAX_BURST − 1 more are due at `now`.
        let earliest = now.0.saturating_sub(self.interval_us * (MAX_BURST - 2));
        self.due_us = (self.due_us + self.interval_us).max(earliest);
        ParamId::from_index(i)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_list_is_paced_and_covers_every_index_once() {
        let mut l = ParamList::new(2000);
        l.start(TimeUs(0));
        let mut got = std::vec::Vec::new();
        let mut t = 0;
        while l.in_progress() {
            if let Some(id) = l.poll(TimeUs(t)) {
                got.push((t, id.index()));
            }
            t += 500;
        }
        assert_eq!(got.len(), COUNT);
        assert!(got.iter().enumerate().all(|(i, &(_, idx))| i == idx));
        assert!(got.windows(2).all(|w| w[1].0 - w[0].0 >= 2000), "paced");
    }

    #[test]
    fn polled_slower_than_the_interval_it_keeps_the_rate_and_bursts_at_most_max_burst() {
        let mut l = ParamList::new(250);
        l.start(TimeUs(0));
        let per_poll = |l: &mut ParamList, t| core::iter::from_fn(|| l.poll(TimeUs(t))).count();
        assert_eq!(per_poll(&mut l, 0), 1);
        assert_eq!(per_poll(&mut l, 1000), 4, "four intervals of 250 µs in a millisecond");
        assert_eq!(per_poll(&mut l, 2000), 4);
        assert_eq!(per_poll(&mut l, 100_000), MAX_BURST as usize, "a stall does not release the backlog");
        assert_eq!(per_poll(&mut l, 100_000), 0);
        assert_eq!(per_poll(&mut l, 101_000), 4);
    }

    #[test]
    fn a_second_request_restarts_the_list() {
        let mut l = ParamList::new(1000);
        l.start(TimeUs(0));
        l.poll(TimeUs(0));
        l.poll(TimeUs(1000));
        l.start(TimeUs(2000));
        assert_eq!(l.poll(TimeUs(2000)).map(|p| p.index()), Some(0));
    }
}
