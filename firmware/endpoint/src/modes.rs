//! Flight modes on the wire: HEARTBEAT's custom mode is the [`FlightMode`] index, and the modes a
//! user can ask for map to MAVLink's standard modes (AVAILABLE_MODES / CURRENT_MODE /
//! MAV_CMD_DO_SET_STANDARD_MODE).
//!
//! | custom | mode | standard mode | selectable |
//! |---|---|---|---|
//! | 0 | disarmed | NON_STANDARD | no |
//! | 1 | idle | NON_STANDARD | no |
//! | 2 | takeoff | TAKEOFF | yes |
//! | 3 | hold | POSITION_HOLD | yes |
//! | 4 | trajectory | MISSION | yes |
//! | 5 | land | LAND | yes |

use cyb_core::supervisor::FlightMode;
use cyb_protocol::dialect::{MavModeProperty, MavStandardMode};

/// HEARTBEAT's custom mode of `mode`.
pub fn custom_mode(mode: FlightMode) -> u32 {
    FlightMode::ALL.iter().position(|m| *m == mode).unwrap_or(0) as u32
}

/// The mode of a custom mode number.
pub fn from_custom(custom: u32) -> Option<FlightMode> {
    FlightMode::ALL.get(custom as usize).copied()
}

/// The standard mode of `mode`.
pub fn standard_mode(mode: FlightMode) -> MavStandardMode {
    match mode {
        FlightMode::Disarmed | FlightMode::Idle => MavStandardMode::MAV_STANDARD_MODE_NON_STANDARD,
        FlightMode::Takeoff => MavStandardMode::MAV_STANDARD_MODE_TAKEOFF,
        FlightMode::Hold => MavStandardMode::MAV_STANDARD_MODE_POSITION_HOLD,
        FlightMode::Trajectory => MavStandardMode::MAV_STANDARD_MODE_MISSION,
        FlightMode::Land => MavStandardMode::MAV_STANDARD_MODE_LAND,
    }
}

/// The mode a standard mode asks for, if it is one this vehicle has.
pub fn from_standard(standard: MavStandardMode) -> Option<FlightMode> {
    FlightMode::ALL.iter().copied().find(|m| {
        standard != MavStandardMode::MAV_STANDARD_MODE_NON_STANDARD && standard_mode(*m) == standard
    })
}

/// AVAILABLE_MODES' properties of `mode`.
pub fn properties(mode: FlightMode) -> MavModeProperty {
    match mode {
        FlightMode::Disarmed | FlightMode::Idle => MavModeProperty::MAV_MODE_PROPERTY_NOT_USER_SELECTABLE,
        _ => MavModeProperty::MAV_MODE_PROPERTY_AUTO_MODE,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn custom_and_standard_modes_round_trip() {
        for m in FlightMode::ALL {
            assert_eq!(from_custom(custom_mode(m)), Some(m));
            if standard_mode(m) != MavStandardMode::MAV_STANDARD_MODE_NON_STANDARD {
                assert_eq!(from_standard(standard_mode(m)), Some(m));
            }
        }
        assert_eq!(from_standard(MavStandardMode::MAV_STANDARD_MODE_NON_STANDARD), None);
        assert_eq!(from_standard(MavStandardMode::MAV_STANDARD_MODE_ORBIT), None);
    }
}
