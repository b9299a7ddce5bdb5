//! The trajectory and sampler contracts: *what* to fly is kept apart from *which point* to fly to now.

use crate::time::TimeUs;
use crate::types::{FlatOutput, Reference, VehicleState};

/// A trajectory: flat outputs as a function of trajectory time `t ∈ [0, duration_s]`.
pub trait Trajectory {
    /// Length of the trajectory [s].
    fn duration_s(&self) -> f32;
    /// The flat output at trajectory time `t_s`; `t_s` outside `[0, duration_s]` is clamped (so the
    /// result holds the end points with zero derivatives beyond them, for rest-to-rest trajectories).
    fn evaluate(&self, t_s: f32) -> FlatOutput;
}

/// A reference sampler: picks the point of a trajectory that the controller should track now.
pub trait Sampler {
    /// Restarts the trajectory clock at `start`.
    fn restart(&mut self, start: TimeUs);
    /// The reference for `now`, given the current estimate (a spatial sampler projects it onto the path).
    fn sample<T: Trajectory + ?Sized>(
        &mut self,
        trajectory: &T,
        now: TimeUs,
        state: &VehicleState,
    ) -> Reference;
}
