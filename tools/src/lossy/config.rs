//! The impairment settings and what each flag may hold.
//!
//! Every number the proxy takes is checked against an [`Allowed`] range before use, both when it
//! comes from the command line ([`Allowed::parse`], a clap value parser) and when a caller builds an
//! [`ImpairmentConfig`] in code ([`ImpairmentConfig::validate`]). A rejected value becomes a
//! [`ConfigError`] (or clap's usage error, exit code 2) that names the flag, the value and the range.

use std::fmt;

/// The longest time a millisecond flag may hold: one hour, far beyond any link a test models, and far
/// enough from `Duration` overflow that due times can never saturate.
pub const MAX_TIME_MS: f64 = 3_600_000.0;

/// The longest time a second flag may hold (about 31.7 years), so it always fits a `Duration`.
pub const MAX_TIME_S: f64 = 1e9;

/// The range a numeric flag must lie in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Allowed {
    /// A probability: finite and in `[0, 1]`.
    Probability,
    /// A time in milliseconds: finite and in `[0, MAX_TIME_MS]`.
    Milliseconds,
    /// A time in seconds: finite and in `[0, MAX_TIME_S]`.
    Seconds,
    /// A period in seconds: finite and in `(0, MAX_TIME_S]`.
    PositiveSeconds,
}

impl Allowed {
    /// Whether `value` lies in this range (NaN and infinities never do).
    pub fn admits(self, value: f64) -> bool {
        match self {
            Allowed::Probability => (0.0..=1.0).contains(&value),
            Allowed::Milliseconds => (0.0..=MAX_TIME_MS).contains(&value),
            Allowed::Seconds => (0.0..=MAX_TIME_S).contains(&value),
            Allowed::PositiveSeconds => value > 0.0 && value <= MAX_TIME_S,
        }
    }

    /// What this range allows, in words, for error messages.
    pub fn describe(self) -> &'static str {
        match self {
            Allowed::Probability => "a probability: a finite number in [0, 1]",
            Allowed::Milliseconds => "a time in milliseconds: a finite number in [0, 3600000]",
            Allowed::Seconds => "a time in seconds: a finite number in [0, 1e9]",
            Allowed::PositiveSeconds => "a period in seconds: a finite number in (0, 1e9]",
        }
    }

    /// Parses `text` as a number in this range; the error says what is allowed (clap adds the flag
    /// and the value to it).
    pub fn parse(self, text: &str) -> Result<f64, String> {
        let value: f64 =
            text.trim().parse().map_err(|_| format!("not a number; must be {}", self.describe()))?;
        if self.admits(value) { Ok(value) } else { Err(format!("out of range; must be {}", self.describe())) }
    }

    /// Checks `value` of `flag`, naming both in the error.
    pub fn check(self, flag: &'static str, value: f64) -> Result<f64, ConfigError> {
        if self.admits(value) { Ok(value) } else { Err(ConfigError { flag, value, allowed: self }) }
    }
}

/// Clap value parser for `--drop`, `--duplicate`, `--reorder` and `--bit-flip`.
pub fn parse_probability(text: &str) -> Result<f64, String> {
    Allowed::Probability.parse(text)
}

/// Clap value parser for `--delay-ms`, `--jitter-ms` and `--reorder-ms`.
pub fn parse_milliseconds(text: &str) -> Result<f64, String> {
    Allowed::Milliseconds.parse(text)
}

/// Clap value parser for `--duration-s`.
pub fn parse_seconds(text: &str) -> Result<f64, String> {
    Allowed::Seconds.parse(text)
}

/// Clap value parser for `--stats-every-s`.
pub fn parse_positive_seconds(text: &str) -> Result<f64, String> {
    Allowed::PositiveSeconds.parse(text)
}

/// A flag value outside its range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConfigError {
    /// The flag, with its dashes (`--drop`).
    pub flag: &'static str,
    /// The rejected value.
    pub value: f64,
    /// The range it had to lie in.
    pub allowed: Allowed,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {} is not allowed; must be {}", self.flag, self.value, self.allowed.describe())
    }
}

impl std::error::Error for ConfigError {}

/// How one direction of the link is impaired. Both directions use the same settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpairmentConfig {
    /// Probability in `[0, 1]` that a datagram is dropped (`--drop`).
    pub drop_p: f64,
    /// Probability in `[0, 1]` that a datagram that is not dropped is delivered twice (`--duplicate`).
    pub duplicate_p: f64,
    /// Probability in `[0, 1]` that a datagram that is not dropped is held back by `reorder_ms`
    /// (`--reorder`), so later datagrams overtake it.
    pub reorder_p: f64,
    /// Extra hold-back of a reordered datagram [ms] (`--reorder-ms`).
    pub reorder_ms: f64,
    /// Fixed one-way delay of every datagram [ms] (`--delay-ms`).
    pub delay_ms: f64,
    /// Upper bound of the uniform extra delay drawn per copy, in `[0, jitter_ms)` [ms] (`--jitter-ms`).
    pub jitter_ms: f64,
    /// Probability in `[0, 1]` that a byte gets one of its bits inverted (`--bit-flip`; the bit
    /// error rate is a eighth of it).
    pub bit_flip_p: f64,
}

impl ImpairmentConfig {
    /// No impairment: every datagram is delivered once, in order, on arrival.
    pub const NONE: ImpairmentConfig = ImpairmentConfig {
        drop_p: 0.0,
        duplicate_p: 0.0,
        reorder_p: 0.0,
        reorder_ms: 20.0,
        delay_ms: 0.0,
        jitter_ms: 0.0,
        bit_flip_p: 0.0,
    };

    /// Checks every field against its flag's range; the first bad one is the error.
    pub fn validate(&self) -> Result<(), ConfigError> {
        Allowed::Probability.check("--drop", self.drop_p)?;
        Allowed::Probability.check("--duplicate", self.duplicate_p)?;
        Allowed::Probability.check("--reorder", self.reorder_p)?;
        Allowed::Milliseconds.check("--reorder-ms", self.reorder_ms)?;
        Allowed::Milliseconds.check("--delay-ms", self.delay_ms)?;
        Allowed::Milliseconds.check("--jitter-ms", self.jitter_ms)?;
        Allowed::Probability.check("--bit-flip", self.bit_flip_p)?;
        Ok(())
    }
}

impl Default for ImpairmentConfig {
    fn default() -> Self {
        ImpairmentConfig::NONE
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn probabilities_outside_the_unit_interval_are_rejected() {
        for good in ["0", "1", "0.5", " 0.25 ", "1e-3"] {
            assert!(parse_probability(good).is_ok(), "{good}");
        }
        for bad in ["-0.1", "1.0001", "nan", "NaN", "inf", "-inf", "abc", ""] {
            let e = parse_probability(bad).unwrap_err();
            assert!(e.contains("[0, 1]"), "{bad}: {e}");
        }
    }

    #[test]
    fn times_must_be_finite_and_not_negative() {
        assert_eq!(parse_milliseconds("0"), Ok(0.0));
        assert_eq!(parse_milliseconds("20.5"), Ok(20.5));
        for bad in ["-1", "nan", "inf", "3600001", "x"] {
            assert!(parse_milliseconds(bad).is_err(), "{bad}");
        }
        assert_eq!(parse_seconds("0"), Ok(0.0));
        assert!(parse_seconds("-0.5").is_err());
        assert!(parse_positive_seconds("0").is_err());
        assert_eq!(parse_positive_seconds("0.5"), Ok(0.5));
    }

    #[test]
    fn validate_names_the_first_bad_field() {
        assert!(ImpairmentConfig::NONE.validate().is_ok());
        let bad = ImpairmentConfig { duplicate_p: 2.0, jitter_ms: f64::NAN, ..ImpairmentConfig::NONE };
        let e = bad.validate().unwrap_err();
        assert_eq!(e.flag, "--duplicate");
        assert_eq!(e.allowed, Allowed::Probability);
        let text = e.to_string();
        assert!(text.contains("--duplicate 2") && text.contains("[0, 1]"), "{text}");
        let bad = ImpairmentConfig { delay_ms: -3.0, ..ImpairmentConfig::NONE };
        assert_eq!(bad.validate().unwrap_err().flag, "--delay-ms");
        let bad = ImpairmentConfig { bit_flip_p: 1.5, ..ImpairmentConfig::NONE };
        assert_eq!(bad.validate().unwrap_err().flag, "--bit-flip");
    }
}
