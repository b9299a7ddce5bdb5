//! The deterministic flight-stack scheduler that both the SITL and a board drive.
//!
//! The host calls the sensor callbacks (`on_imu`, `on_odometry`, …) as samples arrive and
//! [`FlightStack::tick`] with the current time at least as often as the fastest loop rate. The stack
//! runs each loop whose deadline has passed, in graph order: estimator state → sampler → outer →
//! inner → allocation. Deadlines are integer microseconds, so a run is reproducible bit for bit.

mod attitude_only;
mod counters;
mod flight_stack;

pub use counters::{OutcomeCounts, StackCounters};
#[cfg(feature = "outer-nn")]
pub use flight_stack::PolicyRefused;
pub use flight_stack::{
    ActivePlan, FAILSAFE_HISTORY, FlightStack, LoadRefused, OuterJob, Selection, SolvedOuterJob, StackConfig,
    StackError,
};
