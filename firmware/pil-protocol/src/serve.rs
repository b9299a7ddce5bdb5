//! The stack's side of a [`Step`] and a [`Summary`]: what one physics step does to a
//! [`FlightStack`] and what is read back off it.
//!
//! The firmware answers [`Request::Step`](crate::Request::Step) with [`step`], and the host's
//! in-process SITL runs the very same function on its own stack, so the two differ only in where
//! the code runs. Order within a step: every sample in turn, then the arm and trajectory start
//! when asked, then the tick at [`Step::time_us`]; everything in the reply is read after the tick.

use crate::{
    ERROR_STATE_DIM, Estimate, Failsafe, IndiCounts, MAX_FAILSAFES, MpcStatus, Step, StepReply, Summary,
    quat, v3,
};
use cyb_core::control::mpc::SolveStatus;
use cyb_core::control::outer::GeometricGains;
use cyb_core::scheduler::{ActivePlan, FlightStack};
use cyb_core::supervisor::FlightMode;
use cyb_core::supervisor::failsafe::{FailsafeAction, FailsafeKind};
use cyb_core::time::TimeUs;
use cyb_core::variants::{EstimatorVariant, InnerVariant, OuterVariant};

/// Runs one physics step on `stack` (module docs).
pub fn step(stack: &mut FlightStack, step: &Step) -> StepReply {
    let now = TimeUs(step.time_us);
    for s in &step.samples {
        s.apply(now, stack);
    }
    let started = step.arm_and_start.then(|| stack.arm(now).is_ok() && stack.start_trajectory(now).is_ok());
    let commands = stack.tick(now);
    let (estimate, covariance) = estimate(stack, step.covariance);
    StepReply {
        time_us: commands.time.0,
        throttle: commands.throttle,
        armed: commands.armed,
        started,
        mode: mode_index(stack.mode()),
        estimate,
        covariance,
        tracking_error_m: tracking_error_m(stack),
        mpc: mpc_status(stack),
    }
}

/// The index of `mode` in [`FlightMode::ALL`].
pub fn mode_index(mode: FlightMode) -> u8 {
    FlightMode::ALL.iter().position(|m| *m == mode).unwrap_or(0) as u8
}

/// The estimate with the ESKF's biases, and its covariance when asked for and the ESKF flies.
fn estimate(
    stack: &FlightStack,
    covariance: bool,
) -> (Option<Estimate>, Option<[[f32; ERROR_STATE_DIM]; ERROR_STATE_DIM]>) {
    let Some(s) = stack.state() else { return (None, None) };
    let mut e = Estimate {
        position_m: v3(&s.position_m),
        velocity_mps: v3(&s.velocity_mps),
        attitude: quat(&s.attitude),
        accel_bias_mps2: [0.0; 3],
        gyro_bias_radps: [0.0; 3],
    };
    let mut p = None;
    if let EstimatorVariant::Eskf(eskf) = stack.estimator() {
        e.accel_bias_mps2 = v3(&eskf.accel_bias_mps2());
        e.gyro_bias_radps = v3(&eskf.gyro_bias_radps());
        if covariance {
            let c = eskf.covariance();
            let mut m = [[0.0; ERROR_STATE_DIM]; ERROR_STATE_DIM];
            for (r, row) in m.iter_mut().enumerate() {
                for (k, x) in row.iter_mut().enumerate() {
                    *x = c[(r, k)];
                }
            }
            p = Some(m);
        }
    }
    (Some(e), p)
}

/// The controllers' tracking error now, as CYB_CONTROLLER_STATUS carries it (the estimate's
/// distance to the reference [m]), while the loaded trajectory flies; `None` otherwise.
pub fn tracking_error_m(stack: &FlightStack) -> Option<f32> {
    let flying_it = stack.mode() == FlightMode::Trajectory && stack.plan_progress().0 == ActivePlan::Loaded;
    let s = stack.state().filter(|_| flying_it)?;
    Some((s.position_m - stack.reference().flat.position_m).norm())
}

/// The MPC outer loop's last solve, when an MPC flies.
fn mpc_status(stack: &FlightStack) -> Option<MpcStatus> {
    let c = match stack.outer()? {
        OuterVariant::Mpctc(c) | OuterVariant::Nmpc(c) => c,
        _ => return None,
    };
    let r = c.report();
    let status = match r.status {
        SolveStatus::Converged => 0,
        SolveStatus::IterationLimit => 1,
        SolveStatus::Diverged => 2,
        SolveStatus::NonFinite => 3,
        SolveStatus::Singular => 4,
    };
    Some(MpcStatus { solves: c.problem().solves, status, iterations: r.iterations, cost: r.cost, kkt: r.kkt })
}

/// What the report reads off `stack` at the end of a flight.
pub fn summary(stack: &FlightStack) -> Summary {
    let gains = stack.geometric_gains();
    let gain_set = if gains == GeometricGains::default() {
        0
    } else if gains == GeometricGains::agile() {
        1
    } else {
        2
    };
    let indi = match stack.inner() {
        InnerVariant::Indi(c) => {
            let s = c.status();
            Some(IndiCounts {
                ticks: s.ticks,
                model_ticks: s.model_ticks,
                ground_ticks: s.ground_ticks,
                overruns: s.overruns,
                clipped_increments: s.clipped_increments,
                clipped_thrust: s.clipped_thrust,
            })
        }
        _ => None,
    };
    let c = stack.counters();
    let mut failsafes = heapless::Vec::<Failsafe, MAX_FAILSAFES>::new();
    for e in stack.failsafe_history() {
        let f = Failsafe {
            time_us: e.time.0,
            kind: FailsafeKind::ALL.iter().position(|k| *k == e.kind).unwrap_or(0) as u8,
            action: action_index(e.action),
            value: e.value,
        };
        // The stack keeps fewer than MAX_FAILSAFES; a longer history would keep its oldest.
        let _ = failsafes.push(f);
    }
    Summary {
        completed_flights: stack.completed_flights(),
        mode: mode_index(stack.mode()),
        gain_set,
        indi,
        odometry: [c.odometry.applied, c.odometry.rejected, c.odometry.ignored, c.odometry.not_initialised],
        baro: [c.baro.applied, c.baro.rejected],
        mag: [c.mag.applied, c.mag.rejected],
        outer_fallbacks: c.outer_fallbacks,
        inner_fallbacks: c.inner_fallbacks,
        saturated_allocations: c.saturated_allocations,
        failsafes,
    }
}

/// The wire index of a failsafe action ([`Failsafe::action`]).
pub fn action_index(a: FailsafeAction) -> u8 {
    match a {
        FailsafeAction::None => 0,
        FailsafeAction::Hold => 1,
        FailsafeAction::Land => 2,
        FailsafeAction::Descend => 3,
        FailsafeAction::Disarm => 4,
    }
}

/// The failsafe action of a wire index.
pub fn action_of(index: u8) -> Option<FailsafeAction> {
    [
        FailsafeAction::None,
        FailsafeAction::Hold,
        FailsafeAction::Land,
        FailsafeAction::Descend,
        FailsafeAction::Disarm,
    ]
    .get(usize::from(index))
    .copied()
}
