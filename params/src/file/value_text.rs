//! [`value_to_string`]: a parameter's value as a parameter file, the CLI and the diff write it.

use crate::meta::ParamType;
use crate::table::ParamId;

/// `value` of `id` as text that is also a TOML value of the right kind.
///
/// - An `int`, `bool` or `enum` parameter holding a whole number is written as a TOML integer
///   without a fraction: `250`, `1`.
/// - A `float` parameter is written as the shortest decimal that parses back to exactly the same
///   `f32`, always as a TOML float: `100.0`, `0.0025`, `1e-6`, `3.1415927`. For every finite `f32`
///   `v`, `value_to_string(id, v).parse::<f32>() == Ok(v)`, bit for bit.
/// - A value that breaks its type (a fraction in an integer parameter, which the table never holds)
///   is written as a float, so that a file rendered from it is refused when read, not rounded.
/// - NaN and the infinities are written `nan`, `inf`, `-inf` (valid TOML, refused when parsed).
pub fn value_to_string(id: ParamId, value: f32) -> String {
    let whole = value.is_finite() && value.trunc() == value && value.abs() < 1e15;
    if id.meta().ty != ParamType::Float && whole {
        // Exact: `value` is whole and well inside the range of `i64`.
        return format!("{}", value as i64);
    }
    float_to_string(value)
}

/// The shortest round-trip decimal of `value` as a TOML float (with a `.` or an exponent).
fn float_to_string(value: f32) -> String {
    if value.is_nan() {
        return "nan".to_string();
    }
    if value.is_infinite() {
        return if value > 0.0 { "inf" } else { "-inf" }.to_string();
    }
    // `Debug` writes the shortest digits that round-trip, with `.0` on a whole number and an
    // exponent (`1e-6`, `1e20`) for very small and very large magnitudes: both are TOML floats.
    let text = format!("{value:?}");
    if text.contains(['.', 'e']) { text } else { format!("{text}.0") }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ParamId as P;

    #[test]
    fn integers_have_no_fraction_and_floats_always_have_one() {
        assert_eq!(value_to_string(P::LoopInnerHz, 1000.0), "1000");
        assert_eq!(value_to_string(P::CtlOuter, 0.0), "0");
        assert_eq!(value_to_string(P::IndiSpinUp, 1.0), "1");
        assert_eq!(value_to_string(P::IndiRateKx, 100.0), "100.0");
        assert_eq!(value_to_string(P::IndiActLead, 0.0025), "0.0025");
        assert_eq!(value_to_string(P::AllocEps, 1e-6), "1e-6");
        assert_eq!(value_to_string(P::GeoTiltMax, core::f32::consts::PI), "3.1415927");
        assert_eq!(value_to_string(P::MpcHorizon, 2.5), "2.5");
        assert_eq!(value_to_string(P::IndiRateKx, f32::NAN), "nan");
        assert_eq!(value_to_string(P::IndiRateKx, f32::NEG_INFINITY), "-inf");
    }

    #[test]
    fn floats_round_trip_bit_for_bit() {
        let mut bits = 1u32;
        for _ in 0..100_000 {
            // A multiplicative walk over the bit patterns: every magnitude, subnormals included.
            bits = bits.wrapping_mul(2_654_435_761).wrapping_add(12_345);
            let v = f32::from_bits(bits);
            if !v.is_finite() {
                continue;
            }
            let text = value_to_string(P::IndiRateKx, v);
            assert_eq!(text.parse::<f32>().map(f32::to_bits), Ok(v.to_bits()), "{v:e} → {text}");
        }
    }
}
