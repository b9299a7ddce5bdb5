//! The text form of a fault, as `cyb-sitl --fault SPEC` takes it:
//!
//! ```text
//! SPEC     = KIND [":" INSTANCE [":" MAGNITUDE]] ["@" START ["+" DURATION]]
//! KIND     = dropout | stuck | bias | motor | gnss-jump | link-loss | gust
//! START    = seconds of sim time since boot, or "now" (the default)
//! DURATION = seconds (omitted: until cleared)
//! ```
//!
//! | kind | INSTANCE | MAGNITUDE |
//! |---|---|---|
//! | `dropout`, `stuck` | sensor: `imu`, `position` (also `mocap`, `gnss`), `baro`, `mag`, `esc`, `battery`, or its number 0–5 | — |
//! | `bias` | sensor, as above | offset (unit per sensor, [`SensorId::bias_unit`]) |
//! | `motor` | motor 1…n | efficiency 0 (dead) to 1, default 0 |
//! | `gnss-jump` | axis: `east`, `north`, `up` or 0–2 | offset [m] |
//! | `link-loss` | — | — |
//! | `gust` | axis, as above | speed [m/s], signed |
//!
//! Examples: `motor:2:0@5+3` (motor 2 dead from 5 s for 3 s), `dropout:imu@now+0.5`,
//! `gnss-jump:east:5@6`, `bias:baro:-2@4+10`, `link-loss@10+6`, `gust:north:8@5+2`.
//!
//! Every error names the spec and says what is allowed. A spec is turned into a [`Fault`] (and so
//! range-checked) by [`FaultSpec::to_fault`].

use crate::faults::{Fault, FaultError, FaultKind, SensorId};
use cyb_core::time::TimeUs;

/// When a fault starts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FaultStart {
    /// When it is injected.
    Now,
    /// At this sim time since boot [s].
    At(f64),
}

/// A parsed spec, not yet placed in time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaultSpec {
    /// What fails.
    pub kind: FaultKind,
    /// Which (the sensor, motor or axis number).
    pub instance: u8,
    /// How much.
    pub magnitude: f64,
    /// When it starts.
    pub start: FaultStart,
    /// How long [s]; `None` until cleared.
    pub duration_s: Option<f64>,
}

const KINDS: &str = "dropout, stuck, bias, motor, gnss-jump, link-loss, gust";
const GRAMMAR: &str = "KIND[:INSTANCE[:MAGNITUDE]][@START[+DURATION]], e.g. motor:2:0@5+3";

impl FaultSpec {
    /// Parses `text` (module docs give the grammar).
    pub fn parse(text: &str) -> Result<Self, FaultError> {
        let bad = |why: String| FaultError(format!("fault '{text}': {why}"));
        let (body, timing) = match text.split_once('@') {
            Some((b, t)) => (b, Some(t)),
            None => (text, None),
        };
        let mut fields = body.split(':').map(str::trim);
        let kind_name = fields.next().unwrap_or_default();
        let kind = FaultKind::ALL
            .into_iter()
            .find(|k| k.name() == kind_name || (kind_name == "jump" && *k == FaultKind::GnssJump))
            .ok_or_else(|| bad(format!("unknown kind '{kind_name}'; kinds are {KINDS} ({GRAMMAR})")))?;
        let instance_text = fields.next();
        let magnitude_text = fields.next();
        if let Some(extra) = fields.next() {
            return Err(bad(format!("unexpected field '{extra}' ({GRAMMAR})")));
        }
        let instance = match (kind, instance_text) {
            (FaultKind::LinkLoss, None) => 0,
            (FaultKind::LinkLoss, Some(t)) => {
                return Err(bad(format!("link-loss takes no instance, got '{t}'")));
            }
            (k, None) => return Err(bad(format!("{} needs an instance: {}", k.name(), instance_help(k)))),
            (k, Some(t)) => parse_instance(k, t).ok_or_else(|| {
                bad(format!("'{t}' is not an instance of {}: {}", k.name(), instance_help(k)))
            })?,
        };
        let magnitude = match (kind, magnitude_text) {
            (FaultKind::SensorDropout | FaultKind::SensorStuck | FaultKind::LinkLoss, Some(t)) => {
                return Err(bad(format!("{} takes no magnitude, got '{t}'", kind.name())));
            }
            (FaultKind::SensorDropout | FaultKind::SensorStuck | FaultKind::LinkLoss, None) => 0.0,
            (FaultKind::Motor, None) => 0.0,
            (k, None) => return Err(bad(format!("{} needs a magnitude: {}", k.name(), magnitude_help(k)))),
            (k, Some(t)) => t
                .parse::<f64>()
                .ok()
                .filter(|m| m.is_finite())
                .ok_or_else(|| bad(format!("magnitude '{t}' is not a number: {}", magnitude_help(k))))?,
        };
        let (start, duration_s) = match timing {
            None => (FaultStart::Now, None),
            Some(t) => {
                let (start_text, duration_text) = match t.split_once('+') {
                    Some((s, d)) => (s.trim(), Some(d.trim())),
                    None => (t.trim(), None),
                };
                let start = if start_text == "now" {
                    FaultStart::Now
                } else {
                    match start_text.parse::<f64>() {
                        Ok(s) if s.is_finite() && (0.0..=1e6).contains(&s) => FaultStart::At(s),
                        _ => {
                            return Err(bad(format!(
                                "start '{start_text}' must be 'now' or seconds from 0 to 1e6"
                            )));
                        }
                    }
                };
                let duration_s = match duration_text {
                    None => None,
                    Some(d) => match d.parse::<f64>() {
                        Ok(v) if v.is_finite() && v > 0.0 && v <= 1e6 => Some(v),
                        _ => {
                            return Err(bad(format!(
                                "duration '{d}' must be seconds above 0 (omit '+DURATION' for until cleared)"
                            )));
                        }
                    },
                };
                (start, duration_s)
            }
        };
        Ok(Self { kind, instance, magnitude, start, duration_s })
    }

    /// The spec of a dialect request: it starts now; `duration_s` of 0 (or less, or not finite)
    /// means until cleared.
    pub fn from_wire(kind: u8, instance: u8, magnitude: f32, duration_s: f32) -> Result<Self, FaultError> {
        let kind = FaultKind::from_u8(kind).ok_or_else(|| {
            FaultError(format!("fault kind {kind} does not exist; kinds are 0 to 6 ({KINDS})"))
        })?;
        let duration_s = (duration_s.is_finite() && duration_s > 0.0).then_some(f64::from(duration_s));
        Ok(Self { kind, instance, magnitude: f64::from(magnitude), start: FaultStart::Now, duration_s })
    }

    /// The fault this spec asks for when injected at `now`, checked for `rotor_count` rotors.
    pub fn to_fault(&self, now: TimeUs, rotor_count: usize) -> Result<Fault, FaultError> {
        let start = match self.start {
            FaultStart::Now => now,
            FaultStart::At(s) => TimeUs::from_secs_f64(s),
        };
        let end = self.duration_s.map(|d| TimeUs(start.0.saturating_add((d * 1e6).round().max(1.0) as u64)));
        let fault = Fault { kind: self.kind, instance: self.instance, magnitude: self.magnitude, start, end };
        fault.validate(rotor_count)?;
        Ok(fault)
    }
}

fn parse_instance(kind: FaultKind, t: &str) -> Option<u8> {
    let number = t.parse::<u8>().ok();
    match kind {
        k if k.is_sensor_fault() => match t {
            "mocap" | "gnss" => Some(SensorId::Position as u8),
            _ => SensorId::ALL.iter().find(|s| s.name() == t).map(|s| *s as u8).or(number),
        },
        FaultKind::GnssJump | FaultKind::WindGust => match t {
            "east" => Some(0),
            "north" => Some(1),
            "up" => Some(2),
            _ => number,
        },
        _ => number,
    }
}

fn instance_help(kind: FaultKind) -> &'static str {
    match kind {
        k if k.is_sensor_fault() => {
            "a sensor, imu, position (mocap, gnss), baro, mag, esc or battery (0 to 5)"
        }
        FaultKind::Motor => "a motor number from 1 (motor 1 = rotor index 0)",
        FaultKind::GnssJump | FaultKind::WindGust => "an axis, east, north or up (0 to 2)",
        _ => "none",
    }
}

fn magnitude_help(kind: FaultKind) -> &'static str {
    match kind {
        FaultKind::SensorBias => {
            "the offset (imu rad/s on gyro x, position m east, baro m, mag gauss on x, esc rad/s, battery V)"
        }
        FaultKind::Motor => "the efficiency, 0 (dead) to 1",
        FaultKind::GnssJump => "the offset in metres",
        FaultKind::WindGust => "the speed in m/s",
        _ => "none",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_form_of_the_grammar() {
        let s = FaultSpec::parse("motor:2:0.0@5.0+3.0").unwrap();
        assert_eq!((s.kind, s.instance, s.magnitude), (FaultKind::Motor, 2, 0.0));
        assert_eq!((s.start, s.duration_s), (FaultStart::At(5.0), Some(3.0)));
        let f = s.to_fault(TimeUs(0), 4).unwrap();
        assert_eq!((f.start, f.end), (TimeUs(5_000_000), Some(TimeUs(8_000_000))));
        let s = FaultSpec::parse("dropout:gnss@now+0.5").unwrap();
        assert_eq!((s.kind, s.instance), (FaultKind::SensorDropout, SensorId::Position as u8));
        let f = s.to_fault(TimeUs(2_000_000), 4).unwrap();
        assert_eq!((f.start, f.end), (TimeUs(2_000_000), Some(TimeUs(2_500_000))));
        let s = FaultSpec::parse("link-loss").unwrap();
        assert_eq!((s.kind, s.start, s.duration_s), (FaultKind::LinkLoss, FaultStart::Now, None));
        let s = FaultSpec::parse("gust:north:-8@5").unwrap();
        assert_eq!((s.instance, s.magnitude, s.duration_s), (1, -8.0, None));
        let s = FaultSpec::parse("jump:2:3").unwrap();
        assert_eq!((s.kind, s.instance, s.magnitude), (FaultKind::GnssJump, 2, 3.0));
        let s = FaultSpec::parse("bias:battery:-1.5").unwrap();
        assert_eq!((s.instance, s.magnitude), (SensorId::Battery as u8, -1.5));
        assert_eq!(FaultSpec::parse("motor:1").unwrap().magnitude, 0.0);
    }

    #[test]
    fn bad_specs_name_the_spec_and_what_is_allowed() {
        let e = |t: &str| FaultSpec::parse(t).unwrap_err().to_string();
        let msg = e("melt:1");
        assert!(
            msg.contains("fault 'melt:1'") && msg.contains("gnss-jump") && msg.contains("KIND[:"),
            "{msg}"
        );
        let msg = e("dropout:lidar");
        assert!(msg.contains("'lidar'") && msg.contains("baro"), "{msg}");
        assert!(e("dropout").contains("needs an instance"));
        assert!(e("dropout:imu:3").contains("takes no magnitude"));
        assert!(e("bias:imu").contains("needs a magnitude"));
        assert!(e("bias:imu:x").contains("'x' is not a number"));
        assert!(e("motor:2:0@-1").contains("start '-1'"));
        assert!(e("motor:2:0@1+0").contains("duration '0'"));
        assert!(e("link-loss:1").contains("no instance"));
        assert!(e("motor:2:0:9").contains("unexpected field '9'"));
        // Ranges are the fault's own.
        let range = |t: &str| FaultSpec::parse(t).unwrap().to_fault(TimeUs(0), 4).unwrap_err().to_string();
        assert!(range("motor:5:0").contains("motors are 1 to 4"), "{}", range("motor:5:0"));
        assert!(range("motor:0:0").contains("motor 0 does not exist"));
        assert!(range("motor:2:1.5").contains("0 (dead) to 1"));
        assert!(range("gust:east:100").contains("±30"));
        assert!(range("dropout:9").contains("sensor 9 does not exist"));
    }

    #[test]
    fn wire_requests_start_now_and_zero_duration_is_until_cleared() {
        let s = FaultSpec::from_wire(3, 2, 0.5, 0.0).unwrap();
        assert_eq!((s.kind, s.start, s.duration_s), (FaultKind::Motor, FaultStart::Now, None));
        assert_eq!(FaultSpec::from_wire(6, 0, 5.0, 2.0).unwrap().duration_s, Some(2.0));
        assert!(FaultSpec::from_wire(7, 0, 0.0, 0.0).unwrap_err().to_string().contains("kind 7"));
    }
}
