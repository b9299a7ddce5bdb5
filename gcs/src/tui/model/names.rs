//! The words the TUI shows for the wire's enums: the variant's name without its prefix, lower
//! case, as `cyb status` prints them (`CYB_OUTER_CONTROLLER_MPCTC` → `mpctc`). Written out rather
//! than formatted from `Debug`, so rendering allocates nothing for them.

use cyb_protocol::dialect::{
    CybEstimator, CybFallbackReason, CybInnerController, CybOuterController, CybTrajectoryState,
    MavLandedState,
};

/// The outer controller's name.
pub fn outer(c: CybOuterController) -> &'static str {
    match c {
        CybOuterController::CYB_OUTER_CONTROLLER_GEOMETRIC => "geometric",
        CybOuterController::CYB_OUTER_CONTROLLER_MPCTC => "mpctc",
        CybOuterController::CYB_OUTER_CONTROLLER_NMPC => "nmpc",
        CybOuterController::CYB_OUTER_CONTROLLER_NN => "nn",
    }
}

/// The inner controller's name.
pub fn inner(c: CybInnerController) -> &'static str {
    match c {
        CybInnerController::CYB_INNER_CONTROLLER_PID => "pid",
        CybInnerController::CYB_INNER_CONTROLLER_INDI => "indi",
    }
}

/// Why the fallback flies; `none` while the selected controller does.
pub fn fallback(f: CybFallbackReason) -> &'static str {
    match f {
        CybFallbackReason::CYB_FALLBACK_REASON_NONE => "none",
        CybFallbackReason::CYB_FALLBACK_REASON_NON_FINITE => "non_finite",
        CybFallbackReason::CYB_FALLBACK_REASON_DIVERGED => "diverged",
        CybFallbackReason::CYB_FALLBACK_REASON_OVERRUN => "overrun",
        CybFallbackReason::CYB_FALLBACK_REASON_OTHER => "other",
    }
}

/// The estimator's name.
pub fn estimator(e: CybEstimator) -> &'static str {
    match e {
        CybEstimator::CYB_ESTIMATOR_TRUTH => "truth",
        CybEstimator::CYB_ESTIMATOR_ESKF => "eskf",
    }
}

/// The trajectory slot's state.
pub fn trajectory_state(s: CybTrajectoryState) -> &'static str {
    match s {
        CybTrajectoryState::CYB_TRAJECTORY_STATE_NONE => "none",
        CybTrajectoryState::CYB_TRAJECTORY_STATE_LOADED => "loaded",
        CybTrajectoryState::CYB_TRAJECTORY_STATE_ACTIVE => "active",
        CybTrajectoryState::CYB_TRAJECTORY_STATE_FINISHED => "finished",
    }
}

/// The landed state.
pub fn landed_state(s: MavLandedState) -> &'static str {
    match s {
        MavLandedState::MAV_LANDED_STATE_UNDEFINED => "undefined",
        MavLandedState::MAV_LANDED_STATE_ON_GROUND => "on_ground",
        MavLandedState::MAV_LANDED_STATE_IN_AIR => "in_air",
        MavLandedState::MAV_LANDED_STATE_TAKEOFF => "takeoff",
        MavLandedState::MAV_LANDED_STATE_LANDING => "landing",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The `cyb status` rule, to check the written-out names against.
    fn short_name(debug: impl std::fmt::Debug, prefix: &str) -> String {
        let s = format!("{debug:?}");
        s.strip_prefix(prefix).unwrap_or(&s).to_ascii_lowercase()
    }

    #[test]
    fn the_names_are_those_of_cyb_status() {
        use CybFallbackReason as F;
        use CybOuterController as O;
        for o in [
            O::CYB_OUTER_CONTROLLER_GEOMETRIC,
            O::CYB_OUTER_CONTROLLER_MPCTC,
            O::CYB_OUTER_CONTROLLER_NMPC,
            O::CYB_OUTER_CONTROLLER_NN,
        ] {
            assert_eq!(outer(o), short_name(o, "CYB_OUTER_CONTROLLER_"));
        }
        for i in [CybInnerController::CYB_INNER_CONTROLLER_PID, CybInnerController::CYB_INNER_CONTROLLER_INDI]
        {
            assert_eq!(inner(i), short_name(i, "CYB_INNER_CONTROLLER_"));
        }
        for f in [
            F::CYB_FALLBACK_REASON_NONE,
            F::CYB_FALLBACK_REASON_NON_FINITE,
            F::CYB_FALLBACK_REASON_DIVERGED,
            F::CYB_FALLBACK_REASON_OVERRUN,
            F::CYB_FALLBACK_REASON_OTHER,
        ] {
            assert_eq!(fallback(f), short_name(f, "CYB_FALLBACK_REASON_"));
        }
        for e in [CybEstimator::CYB_ESTIMATOR_TRUTH, CybEstimator::CYB_ESTIMATOR_ESKF] {
            assert_eq!(estimator(e), short_name(e, "CYB_ESTIMATOR_"));
        }
        use CybTrajectoryState as S;
        for s in [
            S::CYB_TRAJECTORY_STATE_NONE,
            S::CYB_TRAJECTORY_STATE_LOADED,
            S::CYB_TRAJECTORY_STATE_ACTIVE,
            S::CYB_TRAJECTORY_STATE_FINISHED,
        ] {
            assert_eq!(trajectory_state(s), short_name(s, "CYB_TRAJECTORY_STATE_"));
        }
        use MavLandedState as L;
        for l in [
            L::MAV_LANDED_STATE_UNDEFINED,
            L::MAV_LANDED_STATE_ON_GROUND,
            L::MAV_LANDED_STATE_IN_AIR,
            L::MAV_LANDED_STATE_TAKEOFF,
            L::MAV_LANDED_STATE_LANDING,
        ] {
            assert_eq!(landed_state(l), short_name(l, "MAV_LANDED_STATE_"));
        }
    }
}
