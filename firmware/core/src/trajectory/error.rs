//! Why a trajectory refused a segment or a sample.

use core::fmt;

/// A segment or sample that a trajectory would not take. The trajectory is unchanged after an error.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TrajectoryError {
    /// The fixed storage is full.
    CapacityFull {
        /// How many entries the trajectory holds at most.
        capacity: usize,
    },
    /// A segment duration that is not finite or not positive, or that makes the total not finite.
    InvalidDuration {
        /// Index the segment would have had.
        index: usize,
        /// The offending duration [s].
        duration_s: f32,
    },
    /// A polynomial coefficient that is NaN or infinite.
    NonFiniteCoefficient {
        /// Index the segment would have had.
        index: usize,
        /// Axis: 0 = x, 1 = y, 2 = z, 3 = yaw.
        axis: usize,
        /// Power of τ the coefficient multiplies.
        power: usize,
    },
    /// A sample whose time is not after the previous sample's (or is negative or not finite).
    TimeNotIncreasing {
        /// Index the sample would have had.
        index: usize,
        /// The offending time [s].
        t_s: f32,
        /// Time of the previous sample [s] (0 for the first sample).
        previous_s: f32,
    },
    /// A sample with a NaN or infinite value.
    NonFiniteSample {
        /// Index the sample would have had.
        index: usize,
    },
}

impl fmt::Display for TrajectoryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::CapacityFull { capacity } => {
                write!(f, "trajectory is full: it holds at most {capacity} entries")
            }
            Self::InvalidDuration { index, duration_s } => write!(
                f,
                "segment {index}: duration must be finite and > 0 s (and keep the total finite), got {duration_s} s"
            ),
            Self::NonFiniteCoefficient { index, axis, power } => {
                let name = ["x", "y", "z", "yaw"].get(axis).copied().unwrap_or("?");
                write!(f, "segment {index}: coefficient of τ^{power} on axis {name} must be finite")
            }
            Self::TimeNotIncreasing { index, t_s, previous_s } => write!(
                f,
                "sample {index}: time must be finite, ≥ 0 s and strictly increase (got {t_s} s after {previous_s} s)"
            ),
            Self::NonFiniteSample { index } => write!(f, "sample {index}: every value must be finite"),
        }
    }
}

impl core::error::Error for TrajectoryError {}
