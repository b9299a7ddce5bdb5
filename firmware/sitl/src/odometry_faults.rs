//! Faults injected into the position source before it reaches the flight stack: a dropout window and
//! periodic outliers. They exercise the estimator's covariance growth, re-acquisition and gating.

use cyb_core::frames::Vec3;
use cyb_core::time::TimeUs;
use cyb_core::types::Odometry;

/// What to do to the odometry stream. Times are sim seconds since boot.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct OdometryFaults {
    /// Drop every fix sampled in `[start_s, start_s + duration_s)`.
    pub dropout: Option<(f64, f64)>,
    /// Every this many seconds, one fix is displaced by [`outlier_offset_m`](Self::outlier_offset_m).
    pub outlier_period_s: Option<f64>,
    /// Displacement of an outlier, world east [m].
    pub outlier_offset_m: f32,
}

/// What became of one fix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Injected {
    /// Passed through unchanged.
    Unchanged(Odometry),
    /// Passed through displaced.
    Outlier(Odometry),
    /// Dropped.
    Dropped,
}

/// Applies [`OdometryFaults`] to a stream, remembering when the last outlier was made.
#[derive(Clone, Debug, Default)]
pub struct OdometryFaultInjector {
    faults: OdometryFaults,
    next_outlier: Option<TimeUs>,
    /// Fixes dropped so far.
    pub dropped: u32,
    /// Outliers made so far.
    pub outliers: u32,
}

impl OdometryFaultInjector {
    /// An injector for `faults`; the first outlier comes one period after boot.
    pub fn new(faults: OdometryFaults) -> Self {
        let next_outlier = faults.outlier_period_s.map(TimeUs::from_secs_f64);
        Self { faults, next_outlier, dropped: 0, outliers: 0 }
    }

    /// Passes, displaces or drops one fix.
    pub fn apply(&mut self, fix: &Odometry) -> Injected {
        let t = fix.time.as_secs_f64();
        if let Some((start, duration)) = self.faults.dropout
            && t >= start
            && t < start + duration
        {
            self.dropped += 1;
            return Injected::Dropped;
        }
        if let (Some(next), Some(period)) = (self.next_outlier, self.faults.outlier_period_s)
            && fix.time >= next
        {
            self.next_outlier = Some(next + cyb_core::time::DurationUs((period * 1e6) as i64));
            self.outliers += 1;
            let mut out = *fix;
            out.position_m += Vec3::new(self.faults.outlier_offset_m, 0.0, 0.0);
            return Injected::Outlier(out);
        }
        Injected::Unchanged(*fix)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fix(t_s: f64) -> Odometry {
        Odometry { time: TimeUs::from_secs_f64(t_s), ..Odometry::default() }
    }

    #[test]
    fn dropout_window_and_outlier_period() {
        let mut inj = OdometryFaultInjector::new(OdometryFaults {
            dropout: Some((1.0, 0.5)),
            outlier_period_s: Some(2.0),
            outlier_offset_m: 1.0,
        });
        let mut outliers = Vec::new();
        for k in 0..500 {
            let t = k as f64 * 0.01;
            match inj.apply(&fix(t)) {
                Injected::Dropped => assert!((1.0..1.5).contains(&t), "dropped at {t}"),
                Injected::Outlier(o) => {
                    assert_eq!(o.position_m.x(), 1.0);
                    outliers.push(t);
                }
                Injected::Unchanged(_) => {}
            }
        }
        assert_eq!(inj.dropped, 50);
        assert_eq!(outliers.len(), 2, "{outliers:?}");
        assert!((outliers[0] - 2.0).abs() < 0.011 && (outliers[1] - 4.0).abs() < 0.011, "{outliers:?}");
    }
}
