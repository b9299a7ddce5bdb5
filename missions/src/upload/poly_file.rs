//! The polynomial trajectory file (TOML): the core's [`PolySegment`]s written out as they are.
//!
//! ```toml
//! format_version = 1
//! name = "hop"              # optional
//! frame = "enu"             # required; the only frame for now: world ENU (x east, y north, z up) [m],
//!                           # yaw [rad] from east, counter-clockwise (the core's frames)
//!
//! [[segment]]               # zero or more, flown back to back from t = 0
//! duration_s = 2.0          # h [s], finite and > 0
//! x = [0.0, 0.0, 0.0, 0.0, 2.1875, -2.625, 1.09375, -0.15625]  # c_0 … c_7 [m/s^k]: 0 → 1 m
//! y = [0.0]                 # up to 8 coefficients; missing high ones are 0
//! z = [1.0]
//! yaw = [0.0]
//! ```
//!
//! Each axis of a segment is `p(τ) = Σ_k c_k τ^k` in *local* time `τ ∈ [0, h]` (seconds from the
//! segment's start), as in [`cyb_core::trajectory`]. Every key is required except `name`; unknown keys
//! are refused, so a misspelt key is not silently dropped. Values are read as `f64` and must be
//! finite and representable as `f32` (the vehicle's type); integers are read as numbers.
//!
//! [`to_poly_toml`] writes each `f32` in the shortest form that reads back to the same bits, so
//! write → read is exact. Whether the segments join up or are flyable is not this file's business:
//! that is [`check_for_upload`](super::check_for_upload).

use crate::format::toml_text::{one_line, quoted};
use cyb_core::trajectory::{AXES, MAX_COEFFS, PolySegment};
use serde::Deserialize;
use std::fmt::Write;
use thiserror::Error;

/// The only `format_version` this crate reads and writes.
pub const POLY_FORMAT_VERSION: i64 = 1;

/// The only frame accepted for now.
pub const POLY_FRAME: &str = "enu";

/// Names of the coefficient arrays, in the core's axis order.
const AXIS_KEYS: [&str; AXES] = ["x", "y", "z", "yaw"];

/// A polynomial trajectory file that could not be read. Every message starts with the file's display
/// name and names the segment and field it is about.
#[derive(Debug, Error, PartialEq)]
pub enum PolyFileError {
    /// Not valid TOML, or a key of the wrong type, missing or unknown.
    #[error("{file}: malformed polynomial trajectory file: {message}")]
    MalformedToml {
        /// Display name of the file.
        file: String,
        /// The parser's message, with line and column.
        message: String,
    },
    /// A `format_version` other than [`POLY_FORMAT_VERSION`].
    #[error("{file}: format_version = {got}: only {POLY_FORMAT_VERSION} is supported")]
    UnsupportedVersion {
        /// Display name of the file.
        file: String,
        /// The version found.
        got: i64,
    },
    /// A `frame` other than [`POLY_FRAME`].
    #[error(
        "{file}: frame = \"{got}\": only \"enu\" is supported for now (world ENU: x east, y north, z up, metres; yaw from east, counter-clockwise, radians)"
    )]
    UnsupportedFrame {
        /// Display name of the file.
        file: String,
        /// The frame found.
        got: String,
    },
    /// More than [`MAX_COEFFS`] coefficients on an axis.
    #[error(
        "{file}: segment[{segment}].{axis}: {count} coefficients, at most {MAX_COEFFS} (ascending powers of τ, degree ≤ 7)"
    )]
    TooManyCoefficients {
        /// Display name of the file.
        file: String,
        /// Segment index.
        segment: usize,
        /// `x`, `y`, `z` or `yaw`.
        axis: &'static str,
        /// Coefficients found.
        count: usize,
    },
    /// A duration that is not > 0 (or that is 0 once rounded to `f32`).
    #[error("{file}: segment[{segment}].duration_s = {duration_s}: must be > 0 s")]
    NonPositiveDuration {
        /// Display name of the file.
        file: String,
        /// Segment index.
        segment: usize,
        /// The duration as written [s].
        duration_s: f64,
    },
    /// NaN or infinity.
    #[error("{file}: segment[{segment}].{field} = {value}: must be a finite number")]
    NonFinite {
        /// Display name of the file.
        file: String,
        /// Segment index.
        segment: usize,
        /// `duration_s` or an indexed coefficient, e.g. `x[3]`.
        field: String,
        /// The value as read.
        value: f64,
    },
    /// A finite number too large for `f32`.
    #[error("{file}: segment[{segment}].{field} = {value:e}: outside the f32 range (±{max:e})", max = f32::MAX)]
    OutOfF32Range {
        /// Display name of the file.
        file: String,
        /// Segment index.
        segment: usize,
        /// `duration_s` or an indexed coefficient, e.g. `x[3]`.
        field: String,
        /// The value as read.
        value: f64,
    },
}

/// A polynomial trajectory file, read.
#[derive(Clone, Debug, PartialEq)]
pub struct PolyFile {
    /// The optional `name`.
    pub name: Option<String>,
    /// The segments in order (possibly none, possibly more than the vehicle holds).
    pub segments: Vec<PolySegment>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    format_version: i64,
    name: Option<String>,
    frame: String,
    #[serde(default)]
    segment: Vec<RawSegment>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSegment {
    duration_s: f64,
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    yaw: Vec<f64>,
}

/// Parses a polynomial trajectory file (module docs). `file` is the display name for errors.
pub fn parse_poly_toml(text: &str, file: &str) -> Result<Vec<PolySegment>, PolyFileError> {
    parse_poly_file(text, file).map(|f| f.segments)
}

/// [`parse_poly_toml`], keeping the file's `name` too.
pub fn parse_poly_file(text: &str, file: &str) -> Result<PolyFile, PolyFileError> {
    let raw: RawFile = toml::from_str(text)
        .map_err(|e| PolyFileError::MalformedToml { file: file.to_string(), message: one_line(text, &e) })?;
    if raw.format_version != POLY_FORMAT_VERSION {
        return Err(PolyFileError::UnsupportedVersion { file: file.to_string(), got: raw.format_version });
    }
    if raw.frame != POLY_FRAME {
        return Err(PolyFileError::UnsupportedFrame { file: file.to_string(), got: raw.frame });
    }
    let segments = raw
        .segment
        .iter()
        .enumerate()
        .map(|(index, s)| segment(file, index, s))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(PolyFile { name: raw.name, segments })
}

/// One `[[segment]]` table, checked and converted to `f32`.
fn segment(file: &str, index: usize, raw: &RawSegment) -> Result<PolySegment, PolyFileError> {
    let duration_s = to_f32(file, index, || "duration_s".to_string(), raw.duration_s)?;
    if duration_s <= 0.0 {
        return Err(PolyFileError::NonPositiveDuration {
            file: file.to_string(),
            segment: index,
            duration_s: raw.duration_s,
        });
    }
    let mut coeffs = [[0.0f32; MAX_COEFFS]; AXES];
    for ((row, axis), values) in coeffs.iter_mut().zip(AXIS_KEYS).zip([&raw.x, &raw.y, &raw.z, &raw.yaw]) {
        if values.len() > MAX_COEFFS {
            return Err(PolyFileError::TooManyCoefficients {
                file: file.to_string(),
                segment: index,
                axis,
                count: values.len(),
            });
        }
        for (k, (c, &v)) in row.iter_mut().zip(values).enumerate() {
            *c = to_f32(file, index, || format!("{axis}[{k}]"), v)?;
        }
    }
    Ok(PolySegment { duration_s, coeffs })
}

/// `value` as `f32`, if finite and within the `f32` range; `field()` names it in the error.
fn to_f32(file: &str, segment: usize, field: impl Fn() -> String, value: f64) -> Result<f32, PolyFileError> {
    if !value.is_finite() {
        let (file, field) = (file.to_string(), field());
        return Err(PolyFileError::NonFinite { file, segment, field, value });
    }
    let narrowed = value as f32;
    if !narrowed.is_finite() {
        let (file, field) = (file.to_string(), field());
        return Err(PolyFileError::OutOfF32Range { file, segment, field, value });
    }
    Ok(narrowed)
}

/// Writes `segments` as a polynomial trajectory file (module docs), with `name` if given. Trailing
/// zero coefficients are left out; every other `f32` reads back to the same bits. Non-finite values
/// are written as TOML's `nan`/`inf`, which [`parse_poly_toml`] then refuses by name.
pub fn to_poly_toml(segments: &[PolySegment], name: Option<&str>) -> String {
    let mut out = String::new();
    // `write!` into a String cannot fail.
    let _ = writeln!(out, "format_version = {POLY_FORMAT_VERSION}");
    if let Some(name) = name {
        let _ = writeln!(out, "name = {}", quoted(name));
    }
    let _ = writeln!(
        out,
        "frame = \"{POLY_FRAME}\" # world ENU (x east, y north, z up) [m], yaw [rad] from east, CCW"
    );
    for s in segments {
        out.push_str("\n[[segment]]\n");
        let _ = writeln!(out, "duration_s = {}", number(s.duration_s));
        for (axis, row) in AXIS_KEYS.iter().zip(&s.coeffs) {
            // Only +0.0 is dropped: a trailing −0.0 would read back as +0.0.
            let len = row.iter().rposition(|c| c.to_bits() != 0).map_or(1, |i| i + 1);
            let values: Vec<String> = row[..len].iter().map(|&c| number(c)).collect();
            let _ = writeln!(out, "{axis} = [{}]", values.join(", "));
        }
    }
    out
}

/// A TOML float that reads back (through `f64`, as [`parse_poly_toml`] reads it) to the same `f32`.
///
/// The shortest `f32` form (`0.1`) is used when the decimal → `f64` → `f32` double rounding gives
/// `x` back, which is almost always; otherwise the exact `f64` value of `x`, which always does.
fn number(x: f32) -> String {
    if x.is_nan() {
        return "nan".to_string();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.to_string();
    }
    let short = format!("{x:?}");
    match short.parse::<f64>() {
        Ok(v) if (v as f32).to_bits() == x.to_bits() => short,
        _ => format!("{:?}", f64::from(x)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str = "t.toml";

    fn header() -> String {
        "format_version = 1\nframe = \"enu\"\n".to_string()
    }

    fn with_segment(body: &str) -> String {
        format!("{}\n[[segment]]\n{body}\n", header())
    }

    const GOOD_SEGMENT: &str = "duration_s = 1.5\nx = [1.0, 2.0]\ny = []\nz = [1]\nyaw = [0.25]";

    #[test]
    fn a_segment_reads_with_missing_high_coefficients_zero() {
        let segs = parse_poly_toml(&with_segment(GOOD_SEGMENT), FILE).unwrap();
        assert_eq!(segs.len(), 1);
        assert_eq!(segs[0].duration_s, 1.5);
        assert_eq!(segs[0].coeffs[0], [1.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(segs[0].coeffs[1], [0.0; MAX_COEFFS]);
        assert_eq!(segs[0].coeffs[2][0], 1.0);
        assert_eq!(segs[0].coeffs[3][0], 0.25);
    }

    #[test]
    fn awkward_f32_values_round_trip_bit_for_bit() {
        let values = [
            0.1f32,
            -0.0,
            f32::MIN_POSITIVE,
            1e-45,
            f32::MAX,
            f32::MIN,
            16_777_217.0,
            std::f32::consts::PI,
            -1.234_567_9e-7,
            3.0e38,
            // One of the two f32s (±) whose shortest form double-rounds through f64 to a neighbour.
            f32::from_bits(363_742_205),
        ];
        for (i, &v) in values.iter().enumerate() {
            let mut s = PolySegment::hold(cyb_core::frames::Vec3::zeros(), 0.0, 0.3);
            s.coeffs[i % AXES][i % MAX_COEFFS] = v;
            let text = to_poly_toml(&[s], None);
            let back = parse_poly_toml(&text, FILE).unwrap();
            assert_eq!(back[0].coeffs[i % AXES][i % MAX_COEFFS].to_bits(), v.to_bits(), "{v:e}: {text}");
            assert_eq!(back[0].duration_s.to_bits(), 0.3f32.to_bits());
        }
    }

    #[test]
    fn the_double_rounding_case_is_written_exactly() {
        let x = f32::from_bits(363_742_205);
        assert_eq!(format!("{x:?}"), "7.038531e-26");
        assert_ne!(("7.038531e-26".parse::<f64>().unwrap() as f32).to_bits(), x.to_bits());
        assert_eq!((number(x).parse::<f64>().unwrap() as f32).to_bits(), x.to_bits());
        assert_eq!(number(0.1), "0.1");
    }

    #[test]
    fn version_and_frame_are_checked() {
        let e = parse_poly_toml("format_version = 2\nframe = \"enu\"\n", FILE).unwrap_err();
        assert_eq!(e.to_string(), "t.toml: format_version = 2: only 1 is supported");
        let e = parse_poly_toml("format_version = 1\nframe = \"ned\"\n", FILE).unwrap_err().to_string();
        assert!(e.starts_with("t.toml: frame = \"ned\": only \"enu\" is supported for now"), "{e}");
        let e = parse_poly_toml("format_version = 1\n", FILE).unwrap_err().to_string();
        assert!(e.contains("t.toml") && e.contains("frame"), "{e}");
    }

    #[test]
    fn a_value_beyond_f32_is_refused() {
        let text = with_segment("duration_s = 1.0\nx = [0.0, 1e39]\ny = []\nz = []\nyaw = []");
        let e = parse_poly_toml(&text, FILE).unwrap_err().to_string();
        assert!(e.starts_with("t.toml: segment[0].x[1] = 1e39: outside the f32 range"), "{e}");
    }

    #[test]
    fn a_duration_that_rounds_to_zero_in_f32_is_refused() {
        let text = with_segment("duration_s = 1e-50\nx = []\ny = []\nz = []\nyaw = []");
        let e = parse_poly_toml(&text, FILE).unwrap_err();
        assert!(matches!(e, PolyFileError::NonPositiveDuration { segment: 0, .. }), "{e}");
    }
}
