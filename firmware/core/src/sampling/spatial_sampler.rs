//! The spatial sampler: the reference is the point of the path nearest the vehicle, not the point
//! the clock has reached.
//!
//! Each sample projects the estimated position onto the path, searching trajectory time `τ` only in
//! a bounded window ahead of the last progress:
//!
//! ```text
//! τ ∈ [τ_prev, min(T, τ_prev + r_max Δt)]        (Δt since the last sample; w on the first)
//! ```
//!
//! first on a grid of [`GRID_POINTS`], then by Newton steps on `g(τ) = (p(τ) − p)·ṗ(τ)` (the
//! stationarity of `‖p(τ) − p‖²`, with `g' = ‖ṗ‖² + (p(τ) − p)·p̈`), clamped to the window. So
//! progress is monotone, cannot run ahead faster than `r_max` times real time, and cannot jump to
//! another branch of a self-crossing path (the figure-8's centre) that is further along than the
//! window. Where the reference is slower than `min_speed` (the rest at either end, a hover) the
//! projection is ill-posed (every point is about as near as any other, and a vehicle a centimetre
//! off would drag progress ahead of the plan), so progress follows the clock instead. Progress also
//! stays within `max_lag` of the clock either way, so a vehicle that cannot follow (or a projection
//! that stalls) still reaches the end of the plan, and one that hurries cannot pull the plan ahead;
//! it stops exactly at `T`.

use crate::graph::{Sampler, Trajectory};
use crate::time::TimeUs;
use crate::types::{Reference, VehicleState};

/// Grid points of the coarse search.
pub const GRID_POINTS: usize = 8;
/// Newton refinements after the grid.
const NEWTON_STEPS: usize = 2;

/// The sampler's bounds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialSamplerConfig {
    /// `r_max`: fastest progress, in trajectory seconds per second.
    pub max_rate: f32,
    /// `w`: look-ahead of the first sample after a (re)start [s of trajectory time].
    pub window_s: f32,
    /// Below this reference speed progress follows the clock [m/s].
    pub min_speed_mps: f32,
    /// Largest lag (or lead) of progress against the clock [s].
    pub max_lag_s: f32,
}

impl Default for SpatialSamplerConfig {
    fn default() -> Self {
        Self { max_rate: 2.0, window_s: 0.2, min_speed_mps: 0.1, max_lag_s: 0.5 }
    }
}

/// The spatial sampler (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialSampler {
    config: SpatialSamplerConfig,
    start: TimeUs,
    progress_s: f32,
    last: Option<TimeUs>,
    last_was_sampled: bool,
}

impl SpatialSampler {
    /// A sampler whose trajectory clock starts at `start`.
    pub fn new(config: SpatialSamplerConfig, start: TimeUs) -> Self {
        Self { config, start, progress_s: 0.0, last: None, last_was_sampled: false }
    }
    /// Restarts at `start` with progress `progress_s` already made (a bumpless switch from another
    /// sampler keeps its progress).
    pub fn resume(&mut self, start: TimeUs, progress_s: f32) {
        self.start = start;
        self.progress_s = if progress_s.is_finite() { progress_s.max(0.0) } else { 0.0 };
        self.last = None;
        self.last_was_sampled = false;
    }
    /// Progress along the trajectory [s of trajectory time].
    pub fn progress_s(&self) -> f32 {
        self.progress_s
    }
    /// The time trajectory time zero maps to.
    pub fn start(&self) -> TimeUs {
        self.start
    }

    fn project<T: Trajectory + ?Sized>(&self, trajectory: &T, lo: f32, hi: f32, p: &VehicleState) -> f32 {
        let here = p.position_m;
        let dist2 = |t: f32| (trajectory.evaluate(t).position_m - here).norm_squared();
        let mut best = lo;
        let mut best_d = dist2(lo);
        for i in 1..GRID_POINTS {
            let t = lo + (hi - lo) * (i as f32) / ((GRID_POINTS - 1) as f32);
            let d = dist2(t);
            if d < best_d {
                best = t;
                best_d = d;
            }
        }
        for _ in 0..NEWTON_STEPS {
            let f = trajectory.evaluate(best);
            let e = f.position_m - here;
            let g = e.dot(&f.velocity_mps);
            let g_prime = f.velocity_mps.norm_squared() + e.dot(&f.acceleration_mps2);
            if !(g_prime.is_finite() && g_prime > 1e-6) {
                break;
            }
            let next = (best - g / g_prime).clamp(lo, hi);
            if dist2(next) < best_d {
                best_d = dist2(next);
                best = next;
            } else {
                break;
            }
        }
        best
    }
}

impl Sampler for SpatialSampler {
    fn restart(&mut self, start: TimeUs) {
        self.resume(start, 0.0);
    }

    fn sample<T: Trajectory + ?Sized>(
        &mut self,
        trajectory: &T,
        now: TimeUs,
        state: &VehicleState,
    ) -> Reference {
        let c = &self.config;
        let end = trajectory.duration_s().max(0.0);
        let dt = self.last.map_or(0.0, |t| now.secs_since(t).max(0.0));
        self.last = Some(now);
        let clock = now.secs_since(self.start).max(0.0);
        let lo = self.progress_s.min(end);
        // The first sample after a (re)start may look a window ahead; later ones only as far as
        // the fastest progress allows since the last.
        let reach = if self.last_was_sampled { c.max_rate * dt } else { c.window_s };
        self.last_was_sampled = true;
        let hi = (lo + reach).min(end);
        let slow = trajectory.evaluate(lo).velocity_mps.norm() < c.min_speed_mps;
        let mut tau = if slow {
            // A rest or a hover: every point is about as near as any other, so the clock decides.
            lo + dt
        } else if state.position_m.is_finite() && hi > lo {
            self.project(trajectory, lo, hi, state)
        } else {
            lo
        };
        // `max`/`min`, not `clamp`: a bad configured lag (negative, NaN) must not panic every tick.
        tau = tau.max(clock - c.max_lag_s).min(clock + c.max_lag_s).max(lo).min(end);
        self.progress_s = tau;
        Reference { time: now, trajectory_time_s: tau, flat: trajectory.evaluate(tau) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::{Vec3, World};
    use crate::types::FlatOutput;

    /// A straight line along x at 2 m/s for 5 s, resting before and after (not smooth: the ends
    /// are only for the end rules).
    struct Line;
    impl Trajectory for Line {
        fn duration_s(&self) -> f32 {
            5.0
        }
        fn evaluate(&self, t: f32) -> FlatOutput {
            let t = t.clamp(0.0, 5.0);
            let moving = t > 0.5 && t < 4.5;
            let x = 2.0 * (t - 0.5).clamp(0.0, 4.0);
            FlatOutput {
                position_m: Vec3::new(x, 0.0, 1.0),
                velocity_mps: Vec3::new(if moving { 2.0 } else { 0.0 }, 0.0, 0.0),
                ..FlatOutput::default()
            }
        }
    }

    /// A circle of radius 1 m, one lap per 2π s, two laps: position repeats after 2π.
    struct Circle;
    impl Trajectory for Circle {
        fn duration_s(&self) -> f32 {
            4.0 * core::f32::consts::PI
        }
        fn evaluate(&self, t: f32) -> FlatOutput {
            let (s, c) = (libm::sinf(t), libm::cosf(t));
            FlatOutput {
                position_m: Vec3::new(c, s, 1.0),
                velocity_mps: Vec3::new(-s, c, 0.0),
                acceleration_mps2: Vec3::new(-c, -s, 0.0),
                ..FlatOutput::default()
            }
        }
    }

    fn at(p: Vec3<World>) -> VehicleState {
        VehicleState { position_m: p, ..VehicleState::default() }
    }

    fn ms(t: u64) -> TimeUs {
        TimeUs(t * 1000)
    }

    #[test]
    fn projects_onto_the_path_and_never_goes_back() {
        let mut s = SpatialSampler::new(SpatialSamplerConfig::default(), ms(0));
        s.resume(ms(0), 1.0);
        // Off the path by 0.3 m at the point of τ = 1.1 (x = 1.2): progress moves there, not to
        // where the clock is.
        let mut r = s.sample(&Line, ms(1000), &at(Vec3::new(1.2, 0.3, 1.0)));
        for t in (1010..=1200).step_by(10) {
            r = s.sample(&Line, ms(t), &at(Vec3::new(1.2, 0.3, 1.0)));
        }
        assert!((r.trajectory_time_s - 1.1).abs() < 1e-3, "{}", r.trajectory_time_s);
        // Moving back along the path does not move progress back.
        let back = s.sample(&Line, ms(1210), &at(Vec3::new(0.2, 0.0, 1.0)));
        assert!((back.trajectory_time_s - 1.1).abs() < 1e-3);
    }

    #[test]
    fn the_window_bounds_how_far_progress_jumps() {
        let mut s = SpatialSampler::new(SpatialSamplerConfig::default(), ms(0));
        s.resume(ms(0), 1.0);
        let _ = s.sample(&Circle, ms(1000), &at(Vec3::new(libm::cosf(1.0), libm::sinf(1.0), 1.0)));
        // 10 ms later the vehicle is reported at the point 3 s ahead: progress moves by at most
        // r_max·Δt, never to it.
        let r = s.sample(&Circle, ms(1010), &at(Vec3::new(libm::cosf(4.0), libm::sinf(4.0), 1.0)));
        assert!(r.trajectory_time_s <= 1.0 + 2.0 * 0.01 + 1e-5, "{}", r.trajectory_time_s);
        // On the second lap the same point is found again, not its first-lap twin.
        let tau = 2.0 * core::f32::consts::PI + 1.0;
        s.resume(ms(0), tau - 0.05);
        let r = s.sample(
            &Circle,
            ms((tau * 1000.0) as u64),
            &at(Vec3::new(libm::cosf(1.0), libm::sinf(1.0), 1.0)),
        );
        assert!((r.trajectory_time_s - tau).abs() < 1e-3, "{}", r.trajectory_time_s);
    }

    #[test]
    fn rest_and_lag_follow_the_clock_and_the_end_is_reached() {
        let mut s = SpatialSampler::new(SpatialSamplerConfig::default(), ms(0));
        // A vehicle that never leaves the start: progress follows the clock through the rest and
        // then trails it by the largest lag.
        let mut last = 0.0;
        for t in (0..=3000).step_by(10) {
            last = s.sample(&Line, ms(t), &at(Vec3::new(0.0, 0.0, 1.0))).trajectory_time_s;
        }
        assert!((last - 2.5).abs() < 0.02, "{last}");
        // Progress stops exactly at the end.
        for t in (3010..=7000).step_by(10) {
            last = s.sample(&Line, ms(t), &at(Vec3::new(8.0, 0.0, 1.0))).trajectory_time_s;
        }
        assert_eq!(last, 5.0);
    }

    #[test]
    fn a_vehicle_ahead_cannot_pull_progress_more_than_the_largest_lag_ahead_of_the_clock() {
        // Progress at 1 s, the vehicle already at the end of the moving part: the projection wants
        // τ = 4.5 and the rate cap alone would allow 1 + 2·t, so the lead cap is what binds.
        let mut s = SpatialSampler::new(SpatialSamplerConfig::default(), ms(0));
        s.resume(ms(0), 1.0);
        let mut last = 0.0;
        for t in (1000..=2500).step_by(10) {
            last = s.sample(&Line, ms(t), &at(Vec3::new(8.0, 0.0, 1.0))).trajectory_time_s;
        }
        assert!((last - 3.0).abs() < 1e-3, "{last}: 0.5 s ahead of the clock at 2.5 s");
    }

    #[test]
    fn a_bad_lag_setting_does_not_panic() {
        let config = SpatialSamplerConfig { max_lag_s: f32::NAN, ..SpatialSamplerConfig::default() };
        let mut s = SpatialSampler::new(config, ms(0));
        let r = s.sample(&Line, ms(10), &at(Vec3::new(0.0, 0.0, 1.0)));
        assert!(r.trajectory_time_s.is_finite());
    }

    #[test]
    fn a_hover_follows_the_clock_even_when_the_vehicle_is_off() {
        // Resting at the start until 0.5 s: a vehicle 5 cm ahead along x does not drag progress.
        let mut s = SpatialSampler::new(SpatialSamplerConfig::default(), ms(0));
        let mut last = 0.0;
        for t in (0..=400).step_by(10) {
            last = s.sample(&Line, ms(t), &at(Vec3::new(0.05, 0.0, 1.0))).trajectory_time_s;
        }
        assert!((last - 0.4).abs() < 1e-3, "{last}");
    }
}
