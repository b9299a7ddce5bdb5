//! One TOML value as the `f32` of one parameter, with the vehicle's own per-value check.

use super::error::Problem;
use crate::meta::ParamType;
use crate::refusal::{SetRefused, check_value};
use crate::table::ParamId;
use toml::de::DeValue;

/// The value `value` (written `written` in the file) gives parameter `id`, or why it gives none.
///
/// - A TOML integer or float is a number; a float for an `int`, `bool` or `enum` parameter must be
///   whole (`2.0` is 2, `2.5` is refused). A float is rounded to the nearest `f32` straight from its
///   decimal text, so the shortest round-trip text of an `f32` gives back that `f32` exactly.
/// - `true`/`false` give 1/0 for a `bool` parameter; a string that is one of the labels (`"mpctc"`,
///   `"on"`) gives its index for an `enum` or `bool` parameter.
/// - Anything else is [`Problem::WrongType`]. The number then passes the same check the vehicle
///   applies to a `PARAM_SET` (finite, within range, whole for an integer type).
pub(super) fn param_value(id: ParamId, value: &DeValue<'_>, written: &str) -> Result<f32, Problem> {
    let ty = id.meta().ty;
    let written = || written.to_string();
    let number = match value {
        DeValue::Integer(i) => match i64::from_str_radix(i.as_str(), i.radix()) {
            // Rounds beyond 2²⁴, far outside every range: the range check refuses it either way.
            Ok(n) => n as f32,
            Err(_) => return Err(Problem::OutOfRange { id, written: written() }),
        },
        DeValue::Float(f) => float_value(id, ty, f.as_str(), written)?,
        DeValue::Boolean(b) if ty == ParamType::Bool => f32::from(u8::from(*b)),
        DeValue::String(label) if !ty.labels().is_empty() => {
            match ty.labels().iter().position(|l| l == label) {
                // Exact: the label lists are short.
                Some(index) => index as f32,
                None => return Err(Problem::UnknownLabel { id, label: label.to_string() }),
            }
        }
        other => return Err(Problem::WrongType { id, found: with_article(other) }),
    };
    check_value(id, number).map_err(|refused| match refused {
        SetRefused::NotFinite { .. } => Problem::NotFinite { id, written: written() },
        SetRefused::NotInteger { .. } => Problem::NotWhole { id, written: written() },
        SetRefused::OutOfRange { .. } => Problem::OutOfRange { id, written: written() },
        // `check_value` refuses nothing else; kept in the vehicle's words should that change.
        other => Problem::Refused(other),
    })
}

/// A TOML float's text (`toml` has removed any `_`) as the `f32` of a parameter of type `ty`.
fn float_value(id: ParamId, ty: ParamType, text: &str, written: impl Fn() -> String) -> Result<f32, Problem> {
    // TOML spells the non-finite floats `inf` and `nan`, with an optional sign.
    if text.contains("inf") || text.contains("nan") {
        return Err(Problem::NotFinite { id, written: written() });
    }
    let wide: f64 = text.parse().map_err(|_| Problem::WrongType { id, found: "a malformed float" })?;
    if ty.is_integer() && wide.fract() != 0.0 {
        return Err(Problem::NotWhole { id, written: written() });
    }
    // Straight from the text, not through `f64`: rounding twice could miss the nearest `f32`.
    let narrow: f32 = text.parse().map_err(|_| Problem::WrongType { id, found: "a malformed float" })?;
    if narrow.is_infinite() {
        // A finite literal beyond `f32::MAX`, so beyond every range.
        return Err(Problem::OutOfRange { id, written: written() });
    }
    Ok(narrow)
}

/// The kind of a TOML value that no parameter takes as it is, with its article.
fn with_article(value: &DeValue<'_>) -> &'static str {
    match value {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a date-time",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ParamId as P;

    /// The value of `text`, a TOML value, for `id`.
    fn value(id: ParamId, text: &str) -> Result<f32, Problem> {
        let parsed = DeValue::parse(text).unwrap();
        param_value(id, parsed.get_ref(), text)
    }

    #[test]
    fn numbers_booleans_and_labels_are_accepted_where_they_fit() {
        assert_eq!(value(P::IndiRateKx, "100"), Ok(100.0));
        assert_eq!(value(P::IndiRateKx, "1_00.5"), Ok(100.5));
        assert_eq!(value(P::AllocEps, "1e-6"), Ok(1e-6));
        assert_eq!(value(P::LoopInnerHz, "1000.0"), Ok(1000.0));
        assert_eq!(value(P::LoopInnerHz, "0x3E8"), Ok(1000.0));
        assert_eq!(value(P::IndiSpinUp, "true"), Ok(1.0));
        assert_eq!(value(P::IndiSpinUp, "false"), Ok(0.0));
        assert_eq!(value(P::IndiSpinUp, "\"on\""), Ok(1.0));
        assert_eq!(value(P::CtlOuter, "\"mpctc\""), Ok(1.0));
        assert_eq!(value(P::CtlOuter, "3"), Ok(3.0));
        let v = value(P::IndiActLead, "-0.0").unwrap();
        assert!(v == 0.0 && v.is_sign_positive(), "stored as the vehicle stores it");
    }

    #[test]
    fn the_nearest_f32_comes_from_the_decimal_text() {
        // Just above the midpoint 1 + 2⁻²⁴ between the f32s 1 and 1 + 2⁻²³. Through f64 it would land
        // on the midpoint itself and round to even, 1; the nearest f32 is the upper neighbour.
        let text = "1.0000000596046447753906250000000001";
        assert_eq!(text.parse::<f64>().unwrap() as f32, 1.0);
        assert_eq!(value(P::IndiRateKx, text), Ok(1.0 + f32::EPSILON));
    }

    #[test]
    fn each_kind_of_bad_value_is_told_apart() {
        let found = |id, text| match value(id, text) {
            Err(Problem::WrongType { found, .. }) => found,
            other => panic!("{text}: {other:?}"),
        };
        assert_eq!(found(P::IndiRateKx, "\"fast\""), "a string");
        assert_eq!(found(P::IndiRateKx, "true"), "a boolean");
        assert_eq!(found(P::IndiRateKx, "[1, 2]"), "an array");
        assert_eq!(found(P::IndiRateKx, "{ x = 1 }"), "a table");
        assert_eq!(found(P::IndiRateKx, "1979-05-27"), "a date-time");
        assert_eq!(found(P::LoopInnerHz, "\"fast\""), "a string");
        let written = |text: &str| text.to_string();
        assert_eq!(
            value(P::MpcHorizon, "2.5"),
            Err(Problem::NotWhole { id: P::MpcHorizon, written: written("2.5") })
        );
        assert_eq!(
            value(P::IndiRateKx, "nan"),
            Err(Problem::NotFinite { id: P::IndiRateKx, written: written("nan") })
        );
        assert_eq!(
            value(P::IndiRateKx, "-inf"),
            Err(Problem::NotFinite { id: P::IndiRateKx, written: written("-inf") })
        );
        assert_eq!(
            value(P::IndiRateKx, "900"),
            Err(Problem::OutOfRange { id: P::IndiRateKx, written: written("900") })
        );
        assert_eq!(
            value(P::IndiRateKx, "1e39"),
            Err(Problem::OutOfRange { id: P::IndiRateKx, written: written("1e39") })
        );
        let huge = "99999999999999999999";
        assert_eq!(
            value(P::LoopInnerHz, huge),
            Err(Problem::OutOfRange { id: P::LoopInnerHz, written: written(huge) })
        );
        assert_eq!(
            value(P::IndiSpinUp, "2"),
            Err(Problem::OutOfRange { id: P::IndiSpinUp, written: written("2") })
        );
        assert_eq!(
            value(P::CtlOuter, "\"fast\""),
            Err(Problem::UnknownLabel { id: P::CtlOuter, label: written("fast") })
        );
    }
}
