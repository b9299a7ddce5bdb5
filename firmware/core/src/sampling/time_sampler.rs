//! The time sampler: the reference is the trajectory at `t = now − start`, whatever the vehicle does.
//!
//! `trajectory_time_s = (now − start)` in seconds, zero before `start`; the trajectory clamps it to its
//! own duration, so after the end the reference holds the end point.

use crate::graph::{Sampler, Trajectory};
use crate::time::TimeUs;
use crate::types::{Reference, VehicleState};

/// Samples a trajectory by elapsed time since [`restart`](Sampler::restart).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct TimeSampler {
    start: TimeUs,
}

impl TimeSampler {
    /// A sampler whose trajectory clock starts at `start`.
    pub const fn new(start: TimeUs) -> Self {
        Self { start }
    }

    /// The time trajectory time zero maps to.
    pub const fn start(&self) -> TimeUs {
        self.start
    }
}

impl Sampler for TimeSampler {
    fn restart(&mut self, start: TimeUs) {
        self.start = start;
    }

    fn sample<T: Trajectory + ?Sized>(
        &mut self,
        trajectory: &T,
        now: TimeUs,
        _state: &VehicleState,
    ) -> Reference {
        let trajectory_time_s = now.secs_since(self.start);
        Reference { time: now, trajectory_time_s, flat: trajectory.evaluate(trajectory_time_s) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::Vec3;
    use crate::trajectory::{PiecewisePolynomial, PolySegment};
    use approx::assert_relative_eq;

    fn ramp() -> PiecewisePolynomial {
        let mut seg = PolySegment::hold(Vec3::new(0.0, 0.0, 1.0), 0.0, 2.0);
        seg.coeffs[0][1] = 1.5; // x = 1.5 t
        PiecewisePolynomial::from_segments(&[seg]).unwrap()
    }

    #[test]
    fn trajectory_time_is_elapsed_time_since_restart() {
        let traj = ramp();
        let mut sampler = TimeSampler::default();
        sampler.restart(TimeUs(3_000_000));
        assert_eq!(sampler.start(), TimeUs(3_000_000));
        let r = sampler.sample(&traj, TimeUs(4_000_000), &VehicleState::default());
        assert_eq!(r.time, TimeUs(4_000_000));
        assert_relative_eq!(r.trajectory_time_s, 1.0);
        assert_relative_eq!(r.flat.position_m.x(), 1.5);
        assert_relative_eq!(r.flat.velocity_mps.x(), 1.5);
    }

    #[test]
    fn before_start_is_time_zero_and_after_the_end_holds_the_end() {
        let traj = ramp();
        let mut sampler = TimeSampler::new(TimeUs(1_000_000));
        let early = sampler.sample(&traj, TimeUs(10), &VehicleState::default());
        assert_eq!(early.trajectory_time_s, 0.0);
        assert_eq!(early.flat.position_m.x(), 0.0);
        let late = sampler.sample(&traj, TimeUs(9_000_000), &VehicleState::default());
        assert_relative_eq!(late.trajectory_time_s, 8.0);
        assert_relative_eq!(late.flat.position_m.x(), 3.0);
    }
}
