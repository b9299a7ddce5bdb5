//! The endpoint against messages as a ground station sends them, without a transport.

use crate::{Endpoint, EndpointConfig, Vehicle};
use cyb_core::frames::Vec3;
use cyb_core::time::TimeUs;
use cyb_core::trajectory::PolySegment;
use cyb_core::types::VehicleState;
use cyb_core::variants::{EstimatorKind, InnerKind, OuterKind};
use cyb_core::vehicle::VehicleParams;
use cyb_params::{COUNT, ParamId, ParamTable};
use cyb_protocol::dialect::*;
use cyb_protocol::trajectory_wire::{WireSegment, crc32_of};
use cyb_protocol::{MavHeader, MavMessage, MessageData};
use std::string::String;
use std::vec::Vec;

const GCS: MavHeader = MavHeader { system_id: 255, component_id: 190, sequence: 0 };

struct Rig {
    e: Endpoint,
    v: Vehicle,
    now: TimeUs,
    sent: Vec<MavMessage>,
}

impl Rig {
    /// A vehicle on the truth estimator, resting on the floor, so it can arm.
    fn new() -> Self {
        Self::with_outer(OuterKind::Geometric)
    }
    /// [`Rig::new`] flying `outer`.
    fn with_outer(outer: OuterKind) -> Self {
        let vehicle = VehicleParams::reference();
        let mut table = ParamTable::new(&vehicle);
        let truth = EstimatorKind::ALL.iter().position(|k| *k == EstimatorKind::Truth).unwrap();
        table.set(ParamId::CtlEstimator, truth as f32).unwrap();
        let outer = OuterKind::ALL.iter().position(|k| *k == outer).unwrap();
        table.set(ParamId::CtlOuter, outer as f32).unwrap();
        let mut r = Self {
            e: Endpoint::new(EndpointConfig::default()),
            v: Vehicle::new(vehicle, table).unwrap(),
            now: TimeUs(0),
            sent: Vec::new(),
        };
        r.truth();
        r
    }
    fn truth(&mut self) {
        let s = VehicleState { time: self.now, ..VehicleState::default() };
        self.v.stack_mut().on_ground_truth(&s);
    }
    fn send(&mut self, m: MavMessage) {
        let sent = &mut self.sent;
        self.e.handle(self.now, &GCS, &m, &mut self.v, &mut |o| sent.push(o.clone()));
    }
    /// Runs `ms` milliseconds of ticks and polls.
    fn run(&mut self, ms: u64) {
        for _ in 0..ms {
            self.now = self.now + cyb_core::time::DurationUs(1000);
            self.truth();
            self.v.tick(self.now);
            let sent = &mut self.sent;
            self.e.poll(self.now, &mut self.v, &mut |o| sent.push(o.clone()));
        }
    }
    fn texts(&self) -> Vec<String> {
        self.sent
            .iter()
            .filter_map(|m| match m {
                MavMessage::STATUSTEXT(t) => Some(String::from(t.text.to_str().unwrap_or(""))),
                _ => None,
            })
            .collect()
    }
    fn take(&mut self) -> Vec<MavMessage> {
        core::mem::take(&mut self.sent)
    }
}

fn set(name: &str, value: f32) -> MavMessage {
    MavMessage::PARAM_SET(PARAM_SET_DATA {
        param_value: value,
        target_system: 1,
        target_component: 1,
        param_id: name.into(),
        param_type: MavParamType::MAV_PARAM_TYPE_REAL32,
    })
}

fn cmd(command: MavCmd, p: [f32; 7], confirmation: u8) -> MavMessage {
    MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
        param1: p[0],
        param2: p[1],
        param3: p[2],
        param4: p[3],
        param5: p[4],
        param6: p[5],
        param7: p[6],
        command,
        target_system: 1,
        target_component: 1,
        confirmation,
    })
}

fn values(sent: &[MavMessage]) -> Vec<PARAM_VALUE_DATA> {
    sent.iter()
        .filter_map(|m| match m {
            MavMessage::PARAM_VALUE(p) => Some(p.clone()),
            _ => None,
        })
        .collect()
}

fn acks(sent: &[MavMessage]) -> Vec<(MavCmd, MavResult)> {
    sent.iter()
        .filter_map(|m| match m {
            MavMessage::COMMAND_ACK(a) => Some((a.command, a.result)),
            _ => None,
        })
        .collect()
}

#[test]
fn the_host_sets_a_stream_interval_and_a_bad_one_is_refused() {
    let mut r = Rig::new();
    let beats = |sent: &[MavMessage]| sent.iter().filter(|m| matches!(m, MavMessage::HEARTBEAT(_))).count();
    // The boot's first heartbeats may include one for the mode the vehicle starts in.
    r.run(2000);
    r.take();
    r.run(2000);
    assert_eq!(beats(&r.take()), 2);
    r.e.set_stream_interval(r.now, HEARTBEAT_DATA::ID, 100_000.0).unwrap();
    r.run(2000);
    // One at once, then one every 100 ms (at the end of the window too).
    assert_eq!(beats(&r.take()), 21);
    assert!(r.e.set_stream_interval(r.now, HEARTBEAT_DATA::ID, 10.0).is_err());
    assert!(r.e.set_stream_interval(r.now, 999_999, 100_000.0).is_err());
    r.run(1000);
    assert_eq!(beats(&r.take()), 10, "a refused interval keeps the one before");
}

#[test]
fn an_accepted_set_is_echoed_and_applied_at_the_next_tick() {
    let mut r = Rig::new();
    r.send(set("CTL_INNER", 0.0));
    let v = values(&r.take());
    assert_eq!(v.len(), 1);
    assert_eq!((v[0].param_id.to_str().unwrap(), v[0].param_value), ("CTL_INNER", 0.0));
    assert_eq!(r.v.stack().selection().inner, InnerKind::Indi, "not before the tick");
    r.run(1);
    assert_eq!(r.v.stack().selection().inner, InnerKind::Pid);
}

#[test]
fn a_refused_set_echoes_the_current_value_and_says_the_range() {
    let mut r = Rig::new();
    let before = r.v.params().get(ParamId::IndiRateKx);
    r.send(set("INDI_RATE_K_X", 900.0));
    let v = values(&r.take());
    assert_eq!(v.len(), 1);
    assert_eq!(v[0].param_value, before);
    r.run(2);
    let texts = r.texts();
    assert!(texts.iter().any(|t| t.starts_with("INDI_RATE_K_X = 900: allowed")), "{texts:?}");
    r.send(set("NO_SUCH_PARAM", 1.0));
    assert!(values(&r.take()).is_empty());
    r.run(2);
    assert!(r.texts().iter().any(|t| t.contains("NO_SUCH_PARAM")));
}

#[test]
fn the_list_sends_every_parameter_once_in_order() {
    let mut r = Rig::new();
    r.send(MavMessage::PARAM_REQUEST_LIST(PARAM_REQUEST_LIST_DATA { target_system: 1, target_component: 1 }));
    r.run(COUNT as u64 + 10);
    let v = values(&r.take());
    assert_eq!(v.len(), COUNT);
    assert!(
        v.iter().enumerate().all(|(i, p)| p.param_index as usize == i && p.param_count as usize == COUNT)
    );
}

#[test]
fn a_retried_command_is_answered_without_running_twice() {
    let mut r = Rig::new();
    r.run(10);
    let arm = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    r.send(cmd(MavCmd::MAV_CMD_COMPONENT_ARM_DISARM, arm, 0));
    assert!(r.v.stack().mode().is_armed());
    // The ACK was lost; while the retry is on its way the vehicle disarms by itself (kill from
    // another station). The retry must not arm it again behind the operator's back.
    r.v.stack_mut().kill(r.now);
    r.send(cmd(MavCmd::MAV_CMD_COMPONENT_ARM_DISARM, arm, 1));
    assert_eq!(
        acks(&r.take()).last(),
        Some(&(MavCmd::MAV_CMD_COMPONENT_ARM_DISARM, MavResult::MAV_RESULT_ACCEPTED))
    );
    assert_eq!(r.e.counters().repeated_commands, 1);
    assert!(!r.v.stack().mode().is_armed(), "answered from the cache, not run again");
}

#[test]
fn fresh_commands_always_run_arm_disarm_arm() {
    let mut r = Rig::new();
    r.run(10);
    for (p1, armed) in [(1.0, true), (0.0, false), (1.0, true)] {
        r.send(cmd(MavCmd::MAV_CMD_COMPONENT_ARM_DISARM, [p1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], 0));
        assert_eq!(r.v.stack().mode().is_armed(), armed);
    }
    assert_eq!(r.e.counters().repeated_commands, 0);
    // A query answers every time.
    for _ in 0..2 {
        r.send(cmd(MavCmd::MAV_CMD_REQUEST_MESSAGE, [148.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], 1));
        assert!(r.take().iter().any(|m| matches!(m, MavMessage::AUTOPILOT_VERSION(_))));
    }
}

#[test]
fn arming_before_the_estimate_is_denied_with_the_reason() {
    let vehicle = VehicleParams::reference();
    let mut e = Endpoint::new(EndpointConfig::default());
    let mut v = Vehicle::new(vehicle, ParamTable::new(&vehicle)).unwrap();
    let mut sent = Vec::new();
    e.handle(
        TimeUs(0),
        &GCS,
        &cmd(MavCmd::MAV_CMD_COMPONENT_ARM_DISARM, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], 0),
        &mut v,
        &mut |o| sent.push(o.clone()),
    );
    assert_eq!(acks(&sent), [(MavCmd::MAV_CMD_COMPONENT_ARM_DISARM, MavResult::MAV_RESULT_DENIED)]);
    e.poll(TimeUs(1000), &mut v, &mut |o| sent.push(o.clone()));
    let text = sent.iter().find_map(|m| match m {
        MavMessage::STATUSTEXT(t) => Some(String::from(t.text.to_str().unwrap())),
        _ => None,
    });
    assert_eq!(text.as_deref(), Some("arm denied: estimator not ready"));
}

#[test]
fn messages_for_another_vehicle_are_ignored() {
    let mut r = Rig::new();
    let mut m = set("CTL_INNER", 0.0);
    if let MavMessage::PARAM_SET(p) = &mut m {
        p.target_system = 7;
    }
    r.send(m);
    assert!(r.take().is_empty());
    assert_eq!(r.e.counters().not_for_us, 1);
}

#[test]
fn autopilot_version_states_mavlink2_c_cast_and_command_int() {
    let mut r = Rig::new();
    r.send(cmd(MavCmd::MAV_CMD_REQUEST_MESSAGE, [148.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], 0));
    let sent = r.take();
    let caps = sent
        .iter()
        .find_map(|m| match m {
            MavMessage::AUTOPILOT_VERSION(a) => Some(a.capabilities),
            _ => None,
        })
        .expect("AUTOPILOT_VERSION");
    assert!(caps.contains(MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_MAVLINK2));
    assert!(caps.contains(MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST));
    assert!(caps.contains(MavProtocolCapability::MAV_PROTOCOL_CAPABILITY_COMMAND_INT));
    assert_eq!(acks(&sent), [(MavCmd::MAV_CMD_REQUEST_MESSAGE, MavResult::MAV_RESULT_ACCEPTED)]);
}

#[test]
fn an_upload_through_the_endpoint_replaces_the_loaded_trajectory_in_one_step() {
    let mut r = Rig::new();
    let segs: Vec<WireSegment> = (0..3)
        .map(|i| WireSegment::from_segment(&PolySegment::hold(Vec3::new(0.0, 0.0, 0.0), 0.0, 1.0 + i as f32)))
        .collect();
    r.send(MavMessage::CYB_TRAJECTORY_BEGIN(CYB_TRAJECTORY_BEGIN_DATA {
        target_system: 1,
        target_component: 1,
        trajectory_id: 9,
        segment_count: 3,
        crc32: crc32_of(segs.iter().copied()),
        flags: CybTrajectoryFlags::empty(),
    }));
    for i in 0..3u16 {
        assert!(r.v.stack().trajectory().is_none(), "nothing loaded before the last segment");
        let requested =
            r.take().iter().any(|m| matches!(m, MavMessage::CYB_TRAJECTORY_REQUEST_SEGMENT(q) if q.seq == i));
        assert!(requested, "segment {i} requested");
        r.send(MavMessage::CYB_TRAJECTORY_SEGMENT(segs[i as usize].to_message(1, 1, 9, i)));
    }
    assert!(r.v.stack().trajectory().is_none(), "checked for feasibility over the next polls first");
    r.run(5);
    let ack = r.take().into_iter().find_map(|m| match m {
        MavMessage::CYB_TRAJECTORY_ACK(a) => Some(a),
        _ => None,
    });
    assert_eq!(ack.unwrap().result, CybTrajectoryResult::CYB_TRAJECTORY_RESULT_ACCEPTED);
    assert_eq!(r.v.stack().trajectory().unwrap().len(), 3);
}

#[test]
fn a_controller_fallback_is_said_and_shows_in_the_status() {
    let mut r = Rig::new();
    // A coefficient that overflows f32 a few seconds in: the geometric controller's inputs go
    // non-finite, and the stack flies its levelling fallback.
    let mut seg = PolySegment::hold(Vec3::zeros(), 0.0, 10.0);
    seg.coeffs[0][7] = 3.0e38;
    let t = cyb_core::trajectory::PiecewisePolynomial::from_segments(&[seg]).unwrap();
    // It leaves any fence, so the fence is off here.
    r.v.params_mut().set(ParamId::GfAction, 0.0).unwrap();
    r.run(10);
    r.v.stack_mut().load_trajectory(&t).unwrap();
    r.v.stack_mut().arm(r.now).unwrap();
    r.v.stack_mut().start_trajectory(r.now).unwrap();
    let mut texts = std::vec::Vec::new();
    for _ in 0..600 {
        r.run(5);
        texts.extend(r.texts());
        if r.v.stack().counters().outer_fallbacks > 0 {
            break;
        }
    }
    assert!(r.v.stack().counters().outer_fallbacks > 0);
    r.run(2);
    texts.extend(r.texts());
    assert!(texts.iter().any(|t| t == "geometric failed: flying the levelling fallback"), "{texts:?}");
    r.send(cmd(MavCmd::MAV_CMD_REQUEST_MESSAGE, [51010.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], 0));
    let status = r.take().into_iter().rev().find_map(|m| match m {
        MavMessage::CYB_CONTROLLER_STATUS(s) => Some(s),
        _ => None,
    });
    let s = status.unwrap();
    assert_eq!(s.fallback, CybFallbackReason::CYB_FALLBACK_REASON_NON_FINITE);
    assert!(s.fallback_count > 0);
    // It keeps failing: the outer-failure failsafe would land, but with no usable reference to
    // plan a landing from, the vehicle descends on attitude alone (the STATUSTEXT comes in chunks).
    r.run(500);
    let texts = r.texts();
    assert!(texts.iter().any(|t| t == "failsafe: outer loop failed 25 steps in a row: des"), "{texts:?}");
    assert_eq!(r.v.stack().mode(), cyb_core::supervisor::FlightMode::Land);
    assert!(r.v.stack().descending_blind());
}

#[test]
fn mission_lists_are_empty_and_timesync_requests_are_answered() {
    let mut r = Rig::new();
    r.run(5);
    r.send(MavMessage::MISSION_REQUEST_LIST(MISSION_REQUEST_LIST_DATA {
        target_system: 1,
        target_component: 1,
        mission_type: MavMissionType::MAV_MISSION_TYPE_FENCE,
    }));
    let count = r.take().into_iter().find_map(|m| match m {
        MavMessage::MISSION_COUNT(c) => Some(c),
        _ => None,
    });
    let c = count.expect("MISSION_COUNT");
    assert_eq!((c.count, c.mission_type, c.target_system), (0, MavMissionType::MAV_MISSION_TYPE_FENCE, 255));
    r.send(MavMessage::TIMESYNC(TIMESYNC_DATA { tc1: 0, ts1: 42, target_system: 1, target_component: 1 }));
    let sync: Vec<TIMESYNC_DATA> = r
        .take()
        .into_iter()
        .filter_map(|m| match m {
            MavMessage::TIMESYNC(t) => Some(t),
            _ => None,
        })
        .collect();
    assert_eq!(sync.len(), 1);
    assert_eq!((sync[0].tc1, sync[0].ts1), (r.now.0 as i64 * 1000, 42));
    // A response (tc1 ≠ 0) is not answered again.
    r.send(MavMessage::TIMESYNC(TIMESYNC_DATA { tc1: 5, ts1: 42, target_system: 1, target_component: 1 }));
    assert!(r.take().is_empty());
}

/// The last CYB_CONTROLLER_STATUS in `sent`.
fn last_controller_status(sent: &[MavMessage]) -> Option<CYB_CONTROLLER_STATUS_DATA> {
    sent.iter().rev().find_map(|m| match m {
        MavMessage::CYB_CONTROLLER_STATUS(s) => Some(s.clone()),
        _ => None,
    })
}

/// Arms, takes off and flies `ms` milliseconds of the climb (the truth estimator keeps the vehicle
/// on the floor, which the outer loop does not know: it flies the takeoff plan all the same).
fn take_off(r: &mut Rig, ms: u64) {
    r.run(10);
    r.v.stack_mut().arm(r.now).unwrap();
    r.v.stack_mut().takeoff(r.now, Some(1.0)).unwrap();
    r.run(ms);
    assert!(r.v.stack().mode().is_flying());
}

#[test]
fn the_controller_status_carries_the_mpc_solver_figures() {
    for outer in [OuterKind::Mpctc, OuterKind::Nmpc] {
        let mut r = Rig::with_outer(outer);
        assert_eq!(r.v.stack().selection().outer, outer);
        take_off(&mut r, 300);
        let s = last_controller_status(&r.take()).expect("CYB_CONTROLLER_STATUS streams");
        assert_eq!(s.fallback, CybFallbackReason::CYB_FALLBACK_REASON_NONE, "{outer:?}");
        assert!(s.iterations >= 1, "{outer:?}: {s:?}");
        assert!(s.kkt.is_finite() && s.kkt >= 0.0, "{outer:?}: {s:?}");
        assert!(s.cost.is_finite() && s.cost >= 0.0, "{outer:?}: {s:?}");
        let d = r.v.stack().outer_diagnostics().unwrap();
        assert_eq!(s.solve_time_us, d.solve_time_us, "MPC_SOLVE_US = 0 by default");
        // A tuned solve time shows up at once (the next tick applies the table).
        r.send(set("MPC_SOLVE_US", 2500.0));
        r.send(set("MPC_ITER", 2.0));
        r.run(100);
        let s = last_controller_status(&r.take()).unwrap();
        assert_eq!(s.solve_time_us, 2500, "{outer:?}");
        assert!((1..=2).contains(&s.iterations), "{outer:?}: {s:?}");
    }
}

#[test]
fn without_a_solver_the_status_says_none() {
    let mut r = Rig::new();
    take_off(&mut r, 300);
    assert!(r.v.stack().outer_diagnostics().is_none());
    let s = last_controller_status(&r.take()).expect("CYB_CONTROLLER_STATUS streams");
    assert_eq!(s.outer, CybOuterController::CYB_OUTER_CONTROLLER_GEOMETRIC);
    assert_eq!((s.solve_time_us, s.iterations), (0, 0));
    assert!(s.kkt.is_nan() && s.cost.is_nan(), "{s:?}");
}

#[test]
fn every_mpc_parameter_at_its_bounds_is_accepted_by_the_flying_mpc() {
    use crate::vehicle::Applied;
    let mut r = Rig::with_outer(OuterKind::Mpctc);
    take_off(&mut r, 50);
    let mpc = || ParamId::ALL.into_iter().filter(|id| id.name().starts_with("MPC_"));
    for id in mpc() {
        let m = id.meta();
        for v in [m.min, m.max, r.v.params().default_value(id)] {
            r.v.params_mut().set(id, v).unwrap();
            let applied = r.v.apply_params();
            assert!(
                matches!(applied, Applied::Retuned | Applied::Unchanged),
                "{} = {v}: {applied:?}",
                m.name
            );
            r.run(20);
        }
    }
    assert_eq!(r.v.stack().config().mpc, r.v.params().snapshot().mpc_tuning());
    assert_eq!(r.v.stack().selection().outer, OuterKind::Mpctc);
}

#[test]
fn a_base_config_keeps_what_the_table_does_not_hold_across_retunes() {
    let vehicle = VehicleParams::reference();
    let base = cyb_core::scheduler::StackConfig { emulate_solve_delay: true, ..Default::default() };
    let mut v = Vehicle::with_base_config(vehicle, ParamTable::new(&vehicle), base).unwrap();
    assert!(v.stack().config().emulate_solve_delay);
    v.params_mut().set(ParamId::MpcWContour, 300.0).unwrap();
    v.tick(TimeUs(1000));
    assert_eq!(v.stack().config().mpc.weights.contour, 300.0);
    assert!(v.stack().config().emulate_solve_delay);
}

#[test]
fn a_stack_built_elsewhere_flies_as_built_until_its_table_changes() {
    use crate::vehicle::Applied;
    use cyb_core::scheduler::{FlightStack, Selection, StackConfig};
    let vehicle = VehicleParams::reference();
    let table = ParamTable::new(&vehicle);
    // A weight no parameter default gives: the host's own configuration.
    let mut config = StackConfig::default();
    config.mpc.weights.contour = 1234.0;
    let selection =
        Selection { outer: OuterKind::Geometric, inner: InnerKind::Indi, estimator: EstimatorKind::Eskf };
    let stack = FlightStack::new(vehicle, config, selection).unwrap();
    let mut v = Vehicle::from_stack(stack, table, StackConfig::default());
    for t in 1..=50 {
        assert_eq!(v.tick(TimeUs(t * 1000)).1, Applied::Unchanged);
    }
    assert_eq!(v.stack().config().mpc.weights.contour, 1234.0, "not overwritten by the table's default");
    v.params_mut().set(ParamId::MpcWContour, 300.0).unwrap();
    assert_eq!(v.tick(TimeUs(51_000)).1, Applied::Retuned);
    assert_eq!(v.stack().config().mpc.weights.contour, 300.0);
}

#[test]
fn fault_injection_is_refused_as_unsupported_by_the_firmware() {
    let mut r = Rig::new();
    r.send(MavMessage::CYB_FAULT_INJECT(CYB_FAULT_INJECT_DATA {
        target_system: 1,
        target_component: 1,
        kind: CybFaultKind::CYB_FAULT_KIND_MOTOR,
        instance: 1,
        ..Default::default()
    }));
    let replies: Vec<_> = r
        .take()
        .into_iter()
        .filter_map(|m| match m {
            MavMessage::CYB_FAULT_STATUS(s) => Some(s),
            _ => None,
        })
        .collect();
    assert_eq!(replies.len(), 1);
    assert_eq!(replies[0].result, CybFaultResult::CYB_FAULT_RESULT_UNSUPPORTED);
    assert_eq!((replies[0].target_system, replies[0].target_component), (255, 190));
}

#[test]
fn the_battery_is_reported_while_its_samples_are_fresh() {
    let mut r = Rig::new();
    let sample = |t: TimeUs| cyb_core::types::BatterySample {
        time: t,
        voltage_v: 24.3,
        current_a: 8.5,
        consumed_mah: 130.0,
    };
    r.v.stack_mut().on_battery(&sample(r.now));
    r.run(2100);
    let sys: Vec<_> = r
        .take()
        .into_iter()
        .filter_map(|m| match m {
            MavMessage::SYS_STATUS(s) => Some(s),
            _ => None,
        })
        .collect();
    // The first SYS_STATUS (at boot) has the fresh sample; the one 2 s later (over 1 s old) none.
    let first = sys.first().expect("a SYS_STATUS");
    assert_eq!((first.voltage_battery, first.current_battery), (24300, 850));
    // 130 of 1300 mAh drawn: 90 %; 24.3 V over 6 cells is 4.05 V, 88.75 % on the curve, which wins.
    assert_eq!(first.battery_remaining, 89);
    let last = sys.last().unwrap();
    assert_eq!((last.voltage_battery, last.battery_remaining), (u16::MAX, -1));
}

/// An ODOMETRY fix of the vehicle at (north 1, east 2, down -0.5) m, facing north, from a MoCap
/// system, stamped "on arrival".
fn mocap_odometry(estimator_type: MavEstimatorType) -> MavMessage {
    let mut pose_covariance = [0.0; 21];
    pose_covariance[0] = f32::NAN;
    MavMessage::ODOMETRY(ODOMETRY_DATA {
        time_usec: 0,
        x: 1.0,
        y: 2.0,
        z: -0.5,
        q: [1.0, 0.0, 0.0, 0.0],
        pose_covariance,
        frame_id: MavFrame::MAV_FRAME_LOCAL_NED,
        child_frame_id: MavFrame::MAV_FRAME_BODY_FRD,
        estimator_type,
        ..ODOMETRY_DATA::default()
    })
}

/// On a board nothing but MAVLink brings a position: MoCap fixes sent as ODOMETRY at 100 Hz
/// initialise the ESKF and hold its estimate at the fix, converted to the ENU world; the
/// vehicle's own telemetry type is refused, and said once for a stream of them.
#[test]
fn mocap_over_odometry_is_fused_by_the_eskf_in_the_enu_world() {
    let vehicle = VehicleParams::reference();
    let table = ParamTable::new(&vehicle);
    let mut e = Endpoint::new(EndpointConfig::default());
    let mut v = Vehicle::new(vehicle, table).unwrap();
    assert_eq!(v.stack().selection().estimator, EstimatorKind::Eskf);
    let mut sent = Vec::new();
    for k in 1..=2000u64 {
        let now = TimeUs(k * 1000);
        v.stack_mut().on_imu(&cyb_core::types::ImuSample {
            time: now,
            gyro_radps: Vec3::zeros(),
            accel_mps2: Vec3::new(0.0, 0.0, cyb_core::vehicle::GRAVITY_MPS2),
        });
        if k % 10 == 0 {
            let m = mocap_odometry(MavEstimatorType::MAV_ESTIMATOR_TYPE_MOCAP);
            e.handle(now, &GCS, &m, &mut v, &mut |o| sent.push(o.clone()));
        }
        v.tick(now);
    }
    assert_eq!(e.counters().external_fixes, 200);
    let s = v.stack().state().expect("an estimate");
    let err_m = (s.position_m - Vec3::new(2.0, 1.0, 0.5)).norm();
    assert!(err_m < 0.01, "{err_m} m from the fix: {:?}", s.position_m);
    assert!((s.attitude.yaw_rad() - core::f32::consts::FRAC_PI_2).abs() < 0.02, "{}", s.attitude.yaw_rad());
    // The first fixes arrive while the ESKF still levels itself on the IMU.
    let o = v.stack().counters().odometry;
    assert!(o.applied >= 150 && o.applied + o.not_initialised == 200, "{o:?}");

    let now = TimeUs(2_001_000);
    for _ in 0..3 {
        let m = mocap_odometry(MavEstimatorType::MAV_ESTIMATOR_TYPE_NAIVE);
        e.handle(now, &GCS, &m, &mut v, &mut |o| sent.push(o.clone()));
    }
    for ms in 0..100 {
        e.poll(now + cyb_core::time::DurationUs(ms * 1000), &mut v, &mut |o| sent.push(o.clone()));
    }
    assert_eq!(e.counters().external_fixes_refused, 3);
    // Long texts go out in chunks of 50 bytes: joined, the reason is said once.
    let said: String = sent
        .iter()
        .filter_map(|m| match m {
            MavMessage::STATUSTEXT(t) => t.text.to_str().ok().map(String::from),
            _ => None,
        })
        .collect();
    assert_eq!(said.matches("external pose refused").count(), 1, "{said}");
    assert!(said.contains("estimator_type must be MOCAP, VISION or VIO"), "{said}");
}
