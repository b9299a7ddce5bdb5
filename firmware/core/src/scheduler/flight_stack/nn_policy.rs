//! Flying a learned policy other than the baked one: a policy file loaded at run time (the SITL's
//! `--nn-policy`, the training tool's evaluation flights), without rebuilding the firmware.

use super::FlightStack;
use super::outer_job::OuterSlot;
use crate::control::outer::nn::NnPolicy;
use crate::variants::OuterVariant;

/// Why a policy was not installed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PolicyRefused {
    /// The outer loop is not `nn`: select it first.
    NotSelected,
    /// The vehicle is armed: a policy changes only on the ground.
    Armed,
    /// The outer controller is out in a job (`FlightStack::take_outer_job`): try again once it
    /// is back.
    Busy,
}

impl core::fmt::Display for PolicyRefused {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            PolicyRefused::NotSelected => "the outer loop is not nn: select nn first",
            PolicyRefused::Armed => "the vehicle is armed: a policy changes only on the ground",
            PolicyRefused::Busy => "the outer controller is out solving: try again once it is back",
        })
    }
}

impl FlightStack {
    /// Flies `policy` in the `nn` outer loop from now on. Selecting `nn` again later (a switch
    /// away and back) goes back to the baked policy.
    pub fn set_nn_policy(&mut self, policy: NnPolicy) -> Result<(), PolicyRefused> {
        if self.supervisor.mode().is_armed() {
            return Err(PolicyRefused::Armed);
        }
        match &mut self.outer {
            OuterSlot::Here(OuterVariant::Nn(c)) => {
                c.set_policy(policy);
                Ok(())
            }
            OuterSlot::Lent(_) => Err(PolicyRefused::Busy),
            #[allow(unreachable_patterns)] // a build with no other outer loop
            _ => Err(PolicyRefused::NotSelected),
        }
    }
}
