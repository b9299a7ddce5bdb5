//! Why a flight command (takeoff, start, hold, land, disarm) was refused.

use super::{ArmRefusal, FailsafeAction, FailsafeKind, FlightMode};

/// Why a flight command was refused; its `Display` is the message a user sees.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CommandRefusal {
    /// A pre-arm check failed.
    Arm(ArmRefusal),
    /// The command needs the vehicle armed.
    Disarmed,
    /// The command is not allowed in this mode.
    WrongMode {
        /// The mode the vehicle is in.
        mode: FlightMode,
        /// What the command needs, for the message.
        needs: &'static str,
    },
    /// No trajectory is loaded.
    NoTrajectory,
    /// On the ground, a trajectory must start where the vehicle is.
    StartTooFar {
        /// Distance from the vehicle to the trajectory's start [m].
        distance_m: f32,
        /// The tolerance [m].
        tolerance_m: f32,
    },
    /// The vehicle is in the air; disarming there needs force.
    InAir,
    /// There is no estimate to plan from.
    NoEstimate,
    /// The onboard plan could not be built (a non-finite reference).
    PlanFailed,
    /// The transfer to the trajectory's start would break a limit.
    TransferInfeasible(crate::trajectory::feasibility::Infeasible),
    /// A failsafe is in progress and its condition still holds.
    Failsafe {
        /// A condition that holds.
        kind: FailsafeKind,
        /// What the vehicle is doing about it.
        action: FailsafeAction,
    },
    /// The argument is out of range.
    BadArgument {
        /// Which argument.
        name: &'static str,
        /// Its value.
        value: f32,
        /// What is allowed.
        allowed: &'static str,
    },
}

impl core::fmt::Display for CommandRefusal {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            CommandRefusal::Arm(r) => write!(f, "pre-arm: {r}"),
            CommandRefusal::Disarmed => f.write_str("disarmed: arm first"),
            CommandRefusal::WrongMode { mode, needs } => write!(f, "in {}: needs {needs}", mode.name()),
            CommandRefusal::NoTrajectory => f.write_str("no trajectory loaded: upload one first"),
            CommandRefusal::StartTooFar { distance_m, tolerance_m } => write!(
                f,
                "trajectory starts {distance_m:.2} m from the vehicle (on the ground it must be within {tolerance_m:.2} m): take off first"
            ),
            CommandRefusal::InAir => f.write_str("in the air: land first, or force the disarm"),
            CommandRefusal::NoEstimate => f.write_str("no state estimate"),
            CommandRefusal::PlanFailed => f.write_str("could not plan from the current reference"),
            CommandRefusal::TransferInfeasible(inf) => {
                write!(f, "the transfer to the start is infeasible: {inf}")
            }
            CommandRefusal::Failsafe { kind, action } => {
                write!(
                    f,
                    "failsafe in progress ({}: {}); kill or disarm are allowed",
                    kind.name(),
                    action.name()
                )
            }
            CommandRefusal::BadArgument { name, value, allowed } => {
                write!(f, "{name} = {value}: allowed {allowed}")
            }
        }
    }
}
