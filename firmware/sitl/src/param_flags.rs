//! `cyb-sitl fly --param NAME=VALUE` (repeatable) and `--mpc-solve-us US`: parameter assignments
//! applied to the vehicle's parameter table with the table's own checks, and the configurations
//! the flight is built with.
//!
//! A value is read as a parameter file (and `cyb params set`) reads it: a number, `true`/`false`,
//! or one of the labels of a bool or enum parameter (`MPC_DRAG=off`). The table then checks it as
//! the vehicle checks a `PARAM_SET`: within range, whole for an integer type, and valid together
//! with the other values. The stack configuration is the table's over the fly mode's own settings,
//! so with no assignment it is exactly what `fly` flew without parameters. Every error is one line
//! naming the flag, the assignment and what is allowed.

use cyb_core::estimation::EskfConfig;
use cyb_core::scheduler::StackConfig;
use cyb_core::vehicle::VehicleParams;
use cyb_params::file::{self, Problem};
use cyb_params::{ParamId, ParamTable, SetRefused};

/// One assignment from the command line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Assignment {
    /// The flag as written, for messages: `--param 'MPC_HORIZON=10'`, `--mpc-solve-us 800`.
    shown: String,
    name: String,
    value: String,
}

impl Assignment {
    /// `--param NAME=VALUE`.
    pub fn param(text: &str) -> Result<Self, String> {
        let shown = format!("--param '{text}'");
        match text.split_once('=') {
            Some((name, value)) if !name.trim().is_empty() && !value.trim().is_empty() => {
                Ok(Self { shown, name: name.trim().to_string(), value: value.trim().to_string() })
            }
            _ => Err(format!("{shown}: expected NAME=VALUE, e.g. MPC_HORIZON=10")),
        }
    }

    /// `--mpc-solve-us US`, the same as `--param MPC_SOLVE_US=US`.
    pub fn mpc_solve_us(us: &str) -> Self {
        let name = ParamId::MpcSolveUs.name().to_string();
        Self { shown: format!("--mpc-solve-us {us}"), name, value: us.trim().to_string() }
    }

    /// The parameter and the value it names, checked on their own.
    fn resolve(&self) -> Result<(ParamId, f32), String> {
        let fail = |problem: &dyn std::fmt::Display| format!("{}: {problem}", self.shown);
        let odd = |c: char| c == '"' || c == '\\' || c.is_control();
        let plain = |s: &str| !s.chars().any(odd);
        if !plain(&self.name) {
            return Err(fail(&SetRefused::unknown_name(&self.name)));
        }
        // As TOML: a number or a boolean as it is; anything else (a label) as a string.
        let line = |value: &str| file::parse(&format!("\"{}\" = {value}", self.name), "");
        let bare = if plain(&self.value) { Some(line(&self.value)) } else { None };
        let parsed = match bare {
            Some(Err(e)) if e.errors().iter().any(|e| matches!(e.problem, Problem::Toml { .. })) => None,
            other => other,
        };
        let parsed = parsed.unwrap_or_else(|| {
            let label: String = self.value.chars().filter(|&c| !odd(c)).collect();
            line(&format!("\"{label}\""))
        });
        match parsed {
            Ok(f) => match f.entries().first() {
                Some(e) => Ok((e.id, e.value)),
                None => Err(fail(&"nothing to set")),
            },
            Err(e) => Err(fail(&e.errors()[0].problem)),
        }
    }
}

/// What the assignments give a `fly` run.
#[derive(Clone, Debug, PartialEq)]
pub struct FlyParams {
    /// The table's stack configuration over the base: the fields no parameter holds are the base's.
    pub stack: StackConfig,
    /// The ESKF configuration (`EKF_*`; the fields no parameter holds as `EskfConfig::default()`).
    pub eskf: EskfConfig,
    /// The table the configurations came from (for the log's parameter snapshot).
    pub table: ParamTable,
}

/// Why `fly` does not read `id`, for the parameters it has another way to set or no use for.
fn not_read_by_fly(id: ParamId) -> Option<&'static str> {
    use ParamId as P;
    match id {
        P::CtlOuter | P::CtlInner | P::CtlEstimator => Some("use --outer, --inner and --estimator"),
        P::FsLinkTimeout | P::FsLinkAction => Some("fly has no ground link"),
        P::TrjThrustFrac | P::TrjMaxTilt | P::TrjRateFrac => Some("they check uploaded trajectories only"),
        _ => None,
    }
}

/// Builds the parameter table for `vehicle`, applies `assignments` with the table's checks, and
/// returns the configurations it gives: the stack's over `base` (the fly mode's own settings), and
/// the ESKF's.
///
/// The values are set in the order given; one the table refuses with the others is retried after
/// the rest, pass after pass, as long as a pass accepts something (lowering `LOOP_INNER_HZ` needs
/// `INDI_SYNC_HZ` lowered first). A parameter given twice is refused, and so is one `fly` does not
/// read. With no assignment the result is `base` and `EskfConfig::default()`.
pub fn apply_params(
    vehicle: &VehicleParams,
    base: StackConfig,
    assignments: &[Assignment],
) -> Result<FlyParams, String> {
    let mut pending: Vec<(&Assignment, ParamId, f32)> = Vec::new();
    for a in assignments {
        let (id, value) = a.resolve()?;
        if let Some(why) = not_read_by_fly(id) {
            return Err(format!("{}: cyb-sitl fly does not read {} ({why})", a.shown, id.name()));
        }
        if let Some((first, ..)) = pending.iter().find(|(_, other, _)| *other == id) {
            return Err(format!(
                "{}: {} is already set by {}; give each parameter once",
                a.shown,
                id.name(),
                first.shown
            ));
        }
        pending.push((a, id, value));
    }
    let mut table = ParamTable::new(vehicle);
    while !pending.is_empty() {
        let offered = pending.len();
        let mut refused = Vec::new();
        for (a, id, value) in pending {
            if let Err(e) = table.set(id, value) {
                refused.push((a, id, value, e));
            }
        }
        if let Some((a, .., e)) = refused.first()
            && refused.len() == offered
        {
            return Err(format!("{}: {e}", a.shown));
        }
        pending = refused.into_iter().map(|(a, id, value, _)| (a, id, value)).collect();
    }
    let snap = table.snapshot();
    // The table refuses any set that breaks a configuration, so this cannot fail.
    let stack = snap.stack_config_over(base).map_err(|e| format!("parameters: {e}"))?;
    Ok(FlyParams { stack, eskf: snap.eskf_config(), table })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(texts: &[&str]) -> Result<Vec<Assignment>, String> {
        texts.iter().map(|t| Assignment::param(t)).collect()
    }

    fn apply(texts: &[&str]) -> Result<FlyParams, String> {
        apply_params(&VehicleParams::reference(), StackConfig::default(), &params(texts)?)
    }

    #[test]
    fn no_assignment_leaves_the_fly_defaults_exactly() {
        let got = apply(&[]).unwrap();
        assert_eq!(got.stack, StackConfig::default());
        assert_eq!(got.eskf, EskfConfig::default());
        // The fly mode's own settings, which no parameter holds, survive.
        let base = StackConfig { emulate_solve_delay: true, ..StackConfig::default() };
        let got = apply_params(&VehicleParams::reference(), base, &[]).unwrap();
        assert_eq!(got.stack, base);
    }

    #[test]
    fn assignments_land_in_the_configurations() {
        let base = StackConfig { emulate_solve_delay: true, ..StackConfig::default() };
        let a =
            params(&["MPC_W_CONTOUR=350", "MPC_DRAG=off", "MPC_HORIZON = 12", "EKF_GATE_MOCAP=off"]).unwrap();
        let mut all = a.clone();
        all.push(Assignment::mpc_solve_us("4000"));
        let got = apply_params(&VehicleParams::reference(), base, &all).unwrap();
        assert_eq!(got.stack.mpc.weights.contour, 350.0);
        assert!(!got.stack.mpc.drag);
        assert_eq!((got.stack.mpc.horizon, got.stack.mpc.solve_delay_us), (12, 4000));
        assert!(got.stack.emulate_solve_delay, "kept from the base");
        assert_eq!(got.eskf.gates.mocap, cyb_core::estimation::eskf::Gate::Off);
        assert!(apply(&["MPC_DRAG=true"]).unwrap().stack.mpc.drag);
        assert_eq!(apply(&["MPC_W_LAG=1e2"]).unwrap().stack.mpc.weights.lag, 100.0);
    }

    #[test]
    fn values_are_checked_together_in_either_order() {
        for pair in [["LOOP_INNER_HZ=250", "INDI_SYNC_HZ=100"], ["INDI_SYNC_HZ=100", "LOOP_INNER_HZ=250"]] {
            let got = apply(&pair).unwrap();
            assert_eq!((got.stack.inner_rate_hz, got.stack.inner.indi.sync_cutoff_hz), (250.0, 100.0));
        }
        // 200 Hz is not below 0.45 × 250 Hz, whichever is set first.
        for pair in [["LOOP_INNER_HZ=250", "INDI_SYNC_HZ=200"], ["INDI_SYNC_HZ=200", "LOOP_INNER_HZ=250"]] {
            let e = apply(&pair).unwrap_err();
            assert!(e.starts_with(&format!("--param '{}': ", pair[1])), "{e}");
            assert!(e.contains("the INDI configuration would be invalid"), "{e}");
        }
    }

    #[test]
    fn bad_assignments_name_the_flag_the_parameter_the_value_and_the_range() {
        let e = apply(&["NO_SUCH=1"]).unwrap_err();
        assert_eq!(e, "--param 'NO_SUCH=1': no parameter is named 'NO_SUCH'");
        let e = apply(&["MPC_HORIZN=5"]).unwrap_err();
        assert!(e.contains("did you mean MPC_HORIZON?"), "{e}");
        let e = apply(&["MPC_HORIZON=99"]).unwrap_err();
        assert_eq!(e, "--param 'MPC_HORIZON=99': MPC_HORIZON = 99: allowed 1 … 20 stages");
        let e = apply(&["MPC_HORIZON=2.5"]).unwrap_err();
        assert!(e.contains("must be a whole number") && e.contains("1 … 20"), "{e}");
        let e = apply(&["MPC_W_LAG=lots"]).unwrap_err();
        assert!(e.starts_with("--param 'MPC_W_LAG=lots': MPC_W_LAG:") && e.contains("0 … 10000 1/m²"), "{e}");
        let e = apply(&["MPC_DRAG=maybe"]).unwrap_err();
        assert!(e.contains("MPC_DRAG = \"maybe\"") && e.contains("0 (off) or 1 (on)"), "{e}");
        let e = apply(&["MPC_REG=nan"]).unwrap_err();
        assert!(e.contains("not a finite number"), "{e}");
        let e = apply_params(
            &VehicleParams::reference(),
            StackConfig::default(),
            &[Assignment::mpc_solve_us("-5")],
        )
        .unwrap_err();
        assert_eq!(e, "--mpc-solve-us -5: MPC_SOLVE_US = -5: allowed 0 … 50000 µs");
        for text in ["MPC_HORIZON", "=3", "MPC_HORIZON="] {
            assert!(Assignment::param(text).unwrap_err().contains("expected NAME=VALUE"), "{text}");
        }
    }

    #[test]
    fn a_parameter_twice_or_one_fly_does_not_read_is_refused() {
        let mut a = params(&["MPC_SOLVE_US=100"]).unwrap();
        a.push(Assignment::mpc_solve_us("200"));
        let e = apply_params(&VehicleParams::reference(), StackConfig::default(), &a).unwrap_err();
        assert!(e.starts_with("--mpc-solve-us 200: MPC_SOLVE_US is already set by --param"), "{e}");
        let e = apply(&["CTL_OUTER=mpctc"]).unwrap_err();
        assert!(e.contains("does not read CTL_OUTER") && e.contains("--outer"), "{e}");
        assert!(apply(&["TRJ_MAX_TILT=30"]).unwrap_err().contains("does not read TRJ_MAX_TILT"));
    }
}
