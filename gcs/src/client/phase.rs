//! The vehicle's phase, the one word of `cyb status` (`docs/cli.md`), from its heartbeat and its
//! landed state, for the CLI and the TUI alike:
//!
//! | phase | when |
//! |---|---|
//! | `failsafe` | the heartbeat's system status is CRITICAL or EMERGENCY |
//! | `disarmed` | custom mode 0 |
//! | `idle` | armed on the ground |
//! | `takeoff` | taking off |
//! | `hover` | holding a position in the air |
//! | `trajectory` | flying the trajectory (or the transfer to its start) |
//! | `landing` | landing, in the air |
//! | `landed` | landing mode, on the ground (it disarms next) |
//! | `unknown` | no heartbeat yet, or a custom mode the ground station does not know |

use super::link_stats::is_failsafe;
use cyb_core::supervisor::FlightMode;
use cyb_protocol::dialect::{HEARTBEAT_DATA, MavLandedState, MavModeFlag};

/// The vehicle's phase (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// System status CRITICAL or EMERGENCY.
    Failsafe,
    /// Motors stopped.
    Disarmed,
    /// Armed on the ground.
    Idle,
    /// Climbing to the takeoff height.
    Takeoff,
    /// Holding a position in the air.
    Hover,
    /// Flying the trajectory or the transfer to its start.
    Trajectory,
    /// Landing, in the air.
    Landing,
    /// Landing mode, on the ground.
    Landed,
    /// No heartbeat, or an unknown mode.
    Unknown,
}

impl Phase {
    /// The word `cyb status` prints.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Failsafe => "failsafe",
            Phase::Disarmed => "disarmed",
            Phase::Idle => "idle",
            Phase::Takeoff => "takeoff",
            Phase::Hover => "hover",
            Phase::Trajectory => "trajectory",
            Phase::Landing => "landing",
            Phase::Landed => "landed",
            Phase::Unknown => "unknown",
        }
    }
}

/// The flight mode of a heartbeat's custom mode.
pub fn mode(heartbeat: &HEARTBEAT_DATA) -> Option<FlightMode> {
    FlightMode::ALL.get(heartbeat.custom_mode as usize).copied()
}

/// Whether a heartbeat says the vehicle is armed.
pub fn armed(heartbeat: &HEARTBEAT_DATA) -> bool {
    heartbeat.base_mode.contains(MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED)
}

/// The phase of the vehicle (module docs).
pub fn phase(heartbeat: Option<&HEARTBEAT_DATA>, landed: Option<MavLandedState>) -> Phase {
    let Some(h) = heartbeat else {
        return Phase::Unknown;
    };
    if is_failsafe(h) {
        return Phase::Failsafe;
    }
    let on_ground = landed == Some(MavLandedState::MAV_LANDED_STATE_ON_GROUND);
    match mode(h) {
        Some(FlightMode::Disarmed) => Phase::Disarmed,
        Some(FlightMode::Idle) => Phase::Idle,
        Some(FlightMode::Takeoff) => Phase::Takeoff,
        Some(FlightMode::Hold) => Phase::Hover,
        Some(FlightMode::Trajectory) => Phase::Trajectory,
        Some(FlightMode::Land) if on_ground => Phase::Landed,
        Some(FlightMode::Land) => Phase::Landing,
        None => Phase::Unknown,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cyb_protocol::dialect::MavState;

    fn heartbeat(mode: FlightMode, status: MavState) -> HEARTBEAT_DATA {
        let base_mode =
            if mode.is_armed() { MavModeFlag::MAV_MODE_FLAG_SAFETY_ARMED } else { MavModeFlag::empty() };
        HEARTBEAT_DATA { custom_mode: mode as u32, base_mode, system_status: status, ..Default::default() }
    }

    #[test]
    fn the_phase_follows_the_cyb_status_rule() {
        let active = MavState::MAV_STATE_ACTIVE;
        let ground = Some(MavLandedState::MAV_LANDED_STATE_ON_GROUND);
        let air = Some(MavLandedState::MAV_LANDED_STATE_IN_AIR);
        let p = |m, s, l| phase(Some(&heartbeat(m, s)), l).name();
        assert_eq!(p(FlightMode::Hold, active, air), "hover");
        assert_eq!(p(FlightMode::Land, active, air), "landing");
        assert_eq!(p(FlightMode::Land, active, ground), "landed");
        assert_eq!(p(FlightMode::Idle, active, ground), "idle");
        assert_eq!(p(FlightMode::Trajectory, active, air), "trajectory");
        assert_eq!(p(FlightMode::Takeoff, active, air), "takeoff");
        assert_eq!(p(FlightMode::Disarmed, MavState::MAV_STATE_STANDBY, ground), "disarmed");
        assert_eq!(p(FlightMode::Hold, MavState::MAV_STATE_EMERGENCY, air), "failsafe");
        assert_eq!(p(FlightMode::Trajectory, MavState::MAV_STATE_CRITICAL, air), "failsafe");
        assert_eq!(phase(None, ground), Phase::Unknown);
        let strange = HEARTBEAT_DATA { custom_mode: 99, ..Default::default() };
        assert_eq!(phase(Some(&strange), None), Phase::Unknown);
        assert!(armed(&heartbeat(FlightMode::Idle, active)));
        assert!(!armed(&heartbeat(FlightMode::Disarmed, active)));
    }
}
