//! The checks both file formats share. Each names `file` and the field in its error.

use crate::error::MissionError;
use crate::mission::{MAX_MISSION_WAYPOINTS, RESERVED_SEGMENTS};
use cyb_core::trajectory::MAX_SEGMENTS;

/// `value`, if finite.
pub(crate) fn finite(file: &str, field: &str, value: f64) -> Result<f64, MissionError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(MissionError::NonFinite { file: file.to_string(), field: field.to_string(), value })
    }
}

/// A list of exactly `expected` entries, or a [`MissionError::CountMismatch`].
pub(crate) fn count(
    file: &str,
    field: &str,
    expected: usize,
    got: usize,
    meaning: &str,
) -> Result<(), MissionError> {
    if expected == got {
        Ok(())
    } else {
        Err(MissionError::CountMismatch {
            file: file.to_string(),
            field: field.to_string(),
            expected,
            got,
            meaning: meaning.to_string(),
        })
    }
}

/// `[x, y, z]` in metres: three finite numbers.
pub(crate) fn position_m(file: &str, field: &str, values: &[f64]) -> Result<[f64; 3], MissionError> {
    count(file, field, 3, values.len(), "[x, y, z] in metres, world ENU")?;
    let mut out = [0.0; 3];
    for (axis, (o, &v)) in out.iter_mut().zip(values).enumerate() {
        *o = finite(file, &format!("{field}[{axis}]"), v)?;
    }
    Ok(out)
}

/// At least one and at most [`MAX_MISSION_WAYPOINTS`] waypoints.
pub(crate) fn waypoint_count(file: &str, field: &str, count: usize) -> Result<(), MissionError> {
    if count == 0 {
        return Err(MissionError::NoWaypoints { file: file.to_string(), field: field.to_string() });
    }
    if count > MAX_MISSION_WAYPOINTS {
        return Err(MissionError::TooManyWaypoints {
            file: file.to_string(),
            field: field.to_string(),
            count,
            max: MAX_MISSION_WAYPOINTS,
            capacity: MAX_SEGMENTS,
            reserved: RESERVED_SEGMENTS,
        });
    }
    Ok(())
}

/// Absolute arrival times: finite, the first > 0, strictly increasing. `field(i)` names entry `i`.
pub(crate) fn arrival_times(
    file: &str,
    field: impl Fn(usize) -> String,
    times: &[f64],
) -> Result<(), MissionError> {
    let mut previous_s = 0.0;
    for (i, &t_s) in times.iter().enumerate() {
        finite(file, &field(i), t_s)?;
        if i == 0 && t_s <= 0.0 {
            return Err(MissionError::FirstTimeNotPositive { file: file.to_string(), field: field(i), t_s });
        }
        if i > 0 && t_s <= previous_s {
            return Err(MissionError::TimeNotIncreasing {
                file: file.to_string(),
                field: field(i),
                t_s,
                previous_s,
            });
        }
        previous_s = t_s;
    }
    Ok(())
}

/// Per-segment durations (finite, > 0) turned into absolute arrival times by a running sum.
pub(crate) fn durations_to_times(
    file: &str,
    field: impl Fn(usize) -> String,
    durations_s: &[f64],
) -> Result<Vec<f64>, MissionError> {
    let mut t_s = 0.0;
    let mut times = Vec::with_capacity(durations_s.len());
    for (i, &d) in durations_s.iter().enumerate() {
        finite(file, &field(i), d)?;
        if d <= 0.0 {
            return Err(MissionError::NonPositiveDuration {
                file: file.to_string(),
                field: field(i),
                duration_s: d,
            });
        }
        t_s += d;
        times.push(t_s);
    }
    Ok(times)
}
