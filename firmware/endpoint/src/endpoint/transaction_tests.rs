//! Parameter transactions through the endpoint, as ground stations send them.

use crate::{Endpoint, EndpointConfig, Vehicle};
use cyb_core::time::TimeUs;
use cyb_core::vehicle::VehicleParams;
use cyb_params::{ParamId, ParamTable};
use cyb_protocol::dialect::*;
use cyb_protocol::{MavHeader, MavMessage};
use std::string::String;
use std::vec::Vec;

const GCS: MavHeader = MavHeader { system_id: 255, component_id: 190, sequence: 0 };
const OTHER: MavHeader = MavHeader { system_id: 254, component_id: 190, sequence: 0 };

struct Rig {
    e: Endpoint,
    v: Vehicle,
    now: TimeUs,
    sent: Vec<MavMessage>,
}

impl Rig {
    fn new() -> Self {
        let vehicle = VehicleParams::reference();
        let table = ParamTable::new(&vehicle);
        Self {
            e: Endpoint::new(EndpointConfig::default()),
            v: Vehicle::new(vehicle, table).unwrap(),
            now: TimeUs(0),
            sent: Vec::new(),
        }
    }
    fn send_from(&mut self, h: &MavHeader, m: MavMessage) {
        let sent = &mut self.sent;
        self.e.handle(self.now, h, &m, &mut self.v, &mut |o| sent.push(o.clone()));
    }
    /// Sends MAV_CMD_PARAM_TRANSACTION `action` from `h` and returns the ACK's result.
    fn transaction(&mut self, h: &MavHeader, action: f32, confirmation: u8) -> MavResult {
        self.send_from(
            h,
            MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
                param1: action,
                command: MavCmd::MAV_CMD_PARAM_TRANSACTION,
                target_system: 1,
                target_component: 1,
                confirmation,
                ..COMMAND_LONG_DATA::default()
            }),
        );
        self.sent
            .iter()
            .rev()
            .find_map(|m| match m {
                MavMessage::COMMAND_ACK(a) if a.command == MavCmd::MAV_CMD_PARAM_TRANSACTION => {
                    Some(a.result)
                }
                _ => None,
            })
            .unwrap()
    }
    /// Sends PARAM_SET from `h` and returns the echo's value.
    fn set_from(&mut self, h: &MavHeader, name: &str, value: f32) -> f32 {
        self.send_from(
            h,
            MavMessage::PARAM_SET(PARAM_SET_DATA {
                param_value: value,
                target_system: 1,
                target_component: 1,
                param_id: name.into(),
                param_type: MavParamType::MAV_PARAM_TYPE_REAL32,
            }),
        );
        match self.sent.last() {
            Some(MavMessage::PARAM_VALUE(p)) => p.param_value,
            other => panic!("no echo: {other:?}"),
        }
    }
    fn read(&mut self, name: &str) -> f32 {
        self.send_from(
            &GCS,
            MavMessage::PARAM_REQUEST_READ(PARAM_REQUEST_READ_DATA {
                param_index: -1,
                target_system: 1,
                target_component: 1,
                param_id: name.into(),
            }),
        );
        match self.sent.last() {
            Some(MavMessage::PARAM_VALUE(p)) => p.param_value,
            other => panic!("no value: {other:?}"),
        }
    }
    /// Polls for `ms` milliseconds and returns every STATUSTEXT said, chunks joined (the texts
    /// go out in order, one chunk per poll).
    fn texts_after(&mut self, ms: u64) -> String {
        for _ in 0..ms {
            self.now = TimeUs(self.now.0 + 1000);
            let sent = &mut self.sent;
            self.e.poll(self.now, &mut self.v, &mut |o| sent.push(o.clone()));
        }
        self.sent
            .drain(..)
            .filter_map(|m| match m {
                MavMessage::STATUSTEXT(t) => Some(String::from(t.text.to_str().unwrap_or(""))),
                _ => None,
            })
            .collect::<Vec<_>>()
            .join("")
    }
}

const START: f32 = 0.0;
const COMMIT: f32 = 1.0;
const CANCEL: f32 = 2.0;
const OK: MavResult = MavResult::MAV_RESULT_ACCEPTED;

#[test]
fn staged_sets_are_echoed_reads_show_live_and_the_commit_applies_all_once() {
    let mut r = Rig::new();
    assert_eq!(r.transaction(&GCS, START, 0), OK);
    assert!(r.texts_after(5).contains("staged until commit"));
    assert_eq!(r.set_from(&GCS, "INDI_RATE_K_X", 100.0), 100.0, "the echo is the staged value");
    assert_eq!(r.set_from(&GCS, "PID_RATE_P_X", 12.0), 12.0);
    assert_eq!(r.read("INDI_RATE_K_X"), 120.0, "a read is live");
    assert_eq!(r.v.params().version(), 0);
    assert_eq!(r.transaction(&GCS, COMMIT, 0), OK);
    assert_eq!((r.read("INDI_RATE_K_X"), r.read("PID_RATE_P_X")), (100.0, 12.0));
    assert_eq!(r.v.params().version(), 1, "one version step");
    assert!(r.texts_after(5).contains("committed: 2 changed"));
    // The ACK was lost: the repeat, with and without confirmation, is accepted and does nothing.
    assert_eq!(r.transaction(&GCS, COMMIT, 1), OK);
    assert_eq!(r.transaction(&GCS, COMMIT, 0), OK);
    assert_eq!(r.v.params().version(), 1);
}

#[test]
fn a_conflict_refuses_every_value_and_names_the_parameter() {
    let mut r = Rig::new();
    r.set_from(&GCS, "INDI_SYNC_HZ", 200.0);
    let before = r.v.params().clone();
    assert_eq!(r.transaction(&GCS, START, 0), OK);
    r.set_from(&GCS, "PID_RATE_P_X", 12.0);
    r.set_from(&GCS, "LOOP_INNER_HZ", 250.0);
    assert_eq!(r.transaction(&GCS, COMMIT, 0), MavResult::MAV_RESULT_DENIED);
    assert_eq!(r.v.params(), &before);
    let texts = r.texts_after(10);
    assert!(texts.contains("nothing applied: INDI_SYNC_HZ"), "{texts:?}");
}

#[test]
fn an_invalid_staged_value_is_refused_and_the_echo_shows_what_is_staged() {
    let mut r = Rig::new();
    r.transaction(&GCS, START, 0);
    assert_eq!(r.set_from(&GCS, "INDI_RATE_K_X", 900.0), 120.0, "nothing staged: the live value");
    assert_eq!(r.set_from(&GCS, "INDI_RATE_K_X", 100.0), 100.0);
    assert_eq!(r.set_from(&GCS, "INDI_RATE_K_X", 900.0), 100.0, "the staged value stays");
    assert!(r.texts_after(10).contains("allowed 1 … 200"));
}

#[test]
fn cancel_and_the_timeout_leave_the_live_table() {
    let mut r = Rig::new();
    let before = r.v.params().clone();
    r.transaction(&GCS, START, 0);
    r.set_from(&GCS, "PID_RATE_P_X", 12.0);
    assert_eq!(r.transaction(&GCS, CANCEL, 0), OK);
    assert_eq!(r.transaction(&GCS, COMMIT, 0), MavResult::MAV_RESULT_DENIED, "nothing open");
    assert_eq!(r.v.params(), &before);
    r.transaction(&GCS, START, 0);
    r.set_from(&GCS, "PID_RATE_P_X", 12.0);
    r.texts_after(9_000);
    r.set_from(&OTHER, "PID_RATE_P_Y", 11.0);
    let texts = r.texts_after(1_100);
    assert!(texts.contains("timed out: 1 staged dropped"), "{texts:?}");
    assert_eq!(r.transaction(&GCS, COMMIT, 0), MavResult::MAV_RESULT_DENIED);
    assert_eq!(r.read("PID_RATE_P_X"), before.get(ParamId::PidRatePx));
    assert_eq!(r.read("PID_RATE_P_Y"), 11.0, "another peer's set is live");
}

#[test]
fn another_peer_is_refused_while_one_is_open_and_a_repeated_start_keeps_it() {
    let mut r = Rig::new();
    r.transaction(&GCS, START, 0);
    r.set_from(&GCS, "PID_RATE_P_X", 12.0);
    assert_eq!(r.transaction(&OTHER, START, 0), MavResult::MAV_RESULT_TEMPORARILY_REJECTED);
    assert!(r.texts_after(10).contains("busy: 255/190"));
    assert_eq!(r.transaction(&GCS, START, 1), OK);
    assert_eq!(r.transaction(&GCS, START, 0), OK);
    assert_eq!(r.transaction(&GCS, COMMIT, 0), OK);
    assert_eq!(r.read("PID_RATE_P_X"), 12.0, "what was staged before the repeats was kept");
    assert_eq!(r.transaction(&OTHER, START, 0), OK, "free again");
}
