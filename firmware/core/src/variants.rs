//! Run-time selection among the implementations compiled in.
//!
//! Cargo features choose at build time which implementations exist (`outer-geometric`, `inner-pid`,
//! `estimator-truth`, …). Each node has a *kind* enum that names every implementation the project
//! knows, compiled in or not, so a request for one that is missing can say so, and a *variant* enum
//! that holds only what is compiled in. Dispatch is written once per node, in `as_dyn`/`as_dyn_mut`.

use crate::graph::{Estimator, InnerController, OuterController};
use crate::vehicle::VehicleParams;

/// Why a variant could not be selected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SelectError {
    /// No implementation has this name.
    Unknown,
    /// The implementation exists but this build does not include it.
    NotCompiled,
}

macro_rules! kinds {
    ($(#[$doc:meta])* $kind:ident { $($(#[$vdoc:meta])* $variant:ident = $name:literal, $feature:literal;)* }) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum $kind {
            $($(#[$vdoc])* $variant,)*
        }

        impl $kind {
            /// Every implementation the project knows, compiled in or not.
            pub const ALL: &'static [$kind] = &[$($kind::$variant,)*];

            /// The command-line and protocol name.
            pub const fn name(self) -> &'static str {
                match self {
                    $($kind::$variant => $name,)*
                }
            }

            /// True when this build includes the implementation.
            pub const fn is_compiled(self) -> bool {
                match self {
                    $($kind::$variant => cfg!(feature = $feature),)*
                }
            }

            /// Looks a kind up by name; a known but missing one is [`SelectError::NotCompiled`].
            pub fn from_name(name: &str) -> Result<$kind, SelectError> {
                let kind = Self::ALL.iter().copied().find(|k| k.name() == name).ok_or(SelectError::Unknown)?;
                if kind.is_compiled() { Ok(kind) } else { Err(SelectError::NotCompiled) }
            }

            /// The names of the compiled-in implementations.
            pub fn compiled() -> impl Iterator<Item = $kind> {
                Self::ALL.iter().copied().filter(|k| k.is_compiled())
            }
        }
    };
}

kinds! {
    /// Outer-loop implementations.
    OuterKind {
        /// Geometric SE(3) tracking with flatness feed-forward.
        Geometric = "geometric", "outer-geometric";
        /// Model predictive contour-tracking control.
        Mpctc = "mpctc", "outer-mpctc";
        /// Rigid-body nonlinear MPC.
        Nmpc = "nmpc", "outer-nmpc";
        /// Learned policy.
        Nn = "nn", "outer-nn";
    }
}

kinds! {
    /// Inner-loop implementations.
    InnerKind {
        /// PID body-rate control.
        Pid = "pid", "inner-pid";
        /// Incremental nonlinear dynamic inversion.
        Indi = "indi", "inner-indi";
    }
}

kinds! {
    /// Estimator implementations.
    EstimatorKind {
        /// Pass-through of the simulator's true state (diagnostic).
        Truth = "truth", "estimator-truth";
        /// Error-state Kalman filter.
        Eskf = "eskf", "estimator-eskf";
    }
}

/// The outer controllers compiled in (the MPCs keep their solver's fixed-size plan and
/// linearisation, about 35 kB; the core has no heap, so the enum is as large as its largest variant
/// on purpose).
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)]
pub enum OuterVariant {
    /// See [`crate::control::outer::GeometricController`].
    #[cfg(feature = "outer-geometric")]
    Geometric(crate::control::outer::GeometricController),
    /// MPCTC: [`crate::control::outer::MpcController`] with the contour cost.
    #[cfg(feature = "outer-mpctc")]
    Mpctc(crate::control::outer::MpcController),
    /// The rigid-body NMPC: [`crate::control::outer::MpcController`] with the quadratic cost.
    #[cfg(feature = "outer-nmpc")]
    Nmpc(crate::control::outer::MpcController),
    /// The learned policy: [`crate::control::outer::NnController`] on the baked weights.
    #[cfg(feature = "outer-nn")]
    Nn(crate::control::outer::NnController),
}

/// The inner controllers compiled in (INDI's sync filter and effectiveness make it the larger; the
/// core has no heap, so the enum is as large as its largest variant on purpose).
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)]
pub enum InnerVariant {
    /// See [`crate::control::inner::PidRateController`].
    #[cfg(feature = "inner-pid")]
    Pid(crate::control::inner::PidRateController),
    /// See [`crate::control::inner::IndiController`].
    #[cfg(feature = "inner-indi")]
    Indi(crate::control::inner::IndiController),
}

/// The estimators compiled in.
///
/// The variants differ a lot in size (the ESKF keeps ~56 kB of history); only one estimator exists
/// per vehicle and the core has no heap, so the enum is as large as the largest on purpose.
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)]
pub enum EstimatorVariant {
    /// See [`crate::estimation::TruthEstimator`].
    #[cfg(feature = "estimator-truth")]
    Truth(crate::estimation::TruthEstimator),
    /// See [`crate::estimation::Eskf`].
    #[cfg(feature = "estimator-eskf")]
    Eskf(crate::estimation::Eskf),
}

impl OuterVariant {
    /// An instance of `kind` whose geometric part uses `gains` and whose MPC part uses `mpc`, or
    /// `None` if it is not compiled in or refuses the tuning.
    pub fn with_tuning(
        kind: OuterKind,
        vehicle: &VehicleParams,
        gains: crate::control::outer::GeometricGains,
        mpc: &crate::control::outer::MpcTuning,
    ) -> Option<Self> {
        let _ = (vehicle, gains, mpc);
        match kind {
            #[cfg(feature = "outer-geometric")]
            OuterKind::Geometric => Some(OuterVariant::Geometric(
                crate::control::outer::GeometricController::new(*vehicle, gains),
            )),
            #[cfg(feature = "outer-mpctc")]
            OuterKind::Mpctc => crate::control::outer::MpcController::new(
                *vehicle,
                *mpc,
                crate::control::mpc::PositionCost::Contour,
            )
            .ok()
            .map(OuterVariant::Mpctc),
            #[cfg(feature = "outer-nmpc")]
            OuterKind::Nmpc => crate::control::outer::MpcController::new(
                *vehicle,
                *mpc,
                crate::control::mpc::PositionCost::Quadratic,
            )
            .ok()
            .map(OuterVariant::Nmpc),
            // The baked policy is checked at build time, so only a damaged tensor refuses here.
            #[cfg(feature = "outer-nn")]
            OuterKind::Nn => {
                crate::control::outer::NnController::baked(*vehicle, gains).ok().map(OuterVariant::Nn)
            }
            #[allow(unreachable_patterns)] // a build without every variant
            _ => None,
        }
    }

    /// An instance of `kind` on the standard gains and tuning, or `None` if it is not compiled in.
    pub fn new(kind: OuterKind, vehicle: &VehicleParams) -> Option<Self> {
        Self::with_tuning(kind, vehicle, Default::default(), &Default::default())
    }
    /// Replaces the geometric gains, keeping the controller's state (only the geometric controller
    /// has them).
    pub fn set_geometric_gains(&mut self, gains: crate::control::outer::GeometricGains) {
        let _ = gains;
        match *self {
            #[cfg(feature = "outer-geometric")]
            OuterVariant::Geometric(ref mut c) => c.set_gains(gains),
            #[cfg(feature = "outer-nn")]
            OuterVariant::Nn(ref mut c) => c.set_geometric_gains(gains),
            #[allow(unreachable_patterns)]
            _ => {}
        }
    }
    /// Applies an MPC tuning in place (only the MPCs have one); `Err` names the refused field and
    /// nothing changes.
    pub fn set_mpc_tuning(&mut self, mpc: &crate::control::outer::MpcTuning) -> Result<(), &'static str> {
        let _ = mpc;
        match *self {
            #[cfg(feature = "outer-mpctc")]
            OuterVariant::Mpctc(ref mut c) => c.set_tuning(*mpc),
            #[cfg(feature = "outer-nmpc")]
            OuterVariant::Nmpc(ref mut c) => c.set_tuning(*mpc),
            #[allow(unreachable_patterns)]
            _ => Ok(()),
        }
    }
    /// Which kind this is.
    pub fn kind(&self) -> OuterKind {
        match *self {
            #[cfg(feature = "outer-geometric")]
            OuterVariant::Geometric(_) => OuterKind::Geometric,
            #[cfg(feature = "outer-mpctc")]
            OuterVariant::Mpctc(_) => OuterKind::Mpctc,
            #[cfg(feature = "outer-nmpc")]
            OuterVariant::Nmpc(_) => OuterKind::Nmpc,
            #[cfg(feature = "outer-nn")]
            OuterVariant::Nn(_) => OuterKind::Nn,
        }
    }
    /// The controller behind the trait.
    pub fn as_dyn_mut(&mut self) -> &mut dyn OuterController {
        match *self {
            #[cfg(feature = "outer-geometric")]
            OuterVariant::Geometric(ref mut c) => c,
            #[cfg(feature = "outer-mpctc")]
            OuterVariant::Mpctc(ref mut c) => c,
            #[cfg(feature = "outer-nmpc")]
            OuterVariant::Nmpc(ref mut c) => c,
            #[cfg(feature = "outer-nn")]
            OuterVariant::Nn(ref mut c) => c,
        }
    }
    /// The controller behind the trait, read-only.
    pub fn as_dyn(&self) -> &dyn OuterController {
        match *self {
            #[cfg(feature = "outer-geometric")]
            OuterVariant::Geometric(ref c) => c,
            #[cfg(feature = "outer-mpctc")]
            OuterVariant::Mpctc(ref c) => c,
            #[cfg(feature = "outer-nmpc")]
            OuterVariant::Nmpc(ref c) => c,
            #[cfg(feature = "outer-nn")]
            OuterVariant::Nn(ref c) => c,
        }
    }
}

/// The tunings of every inner loop, whichever flies (switching keeps each one's tuning).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct InnerTuning {
    /// PID gains.
    #[cfg(feature = "inner-pid")]
    pub pid: crate::control::inner::PidGains,
    /// INDI parameters (`sample_rate_hz` is overridden by the loop rate).
    #[cfg(feature = "inner-indi")]
    pub indi: crate::control::inner::IndiConfig,
}

impl InnerVariant {
    /// A default-tuned instance of `kind` for a loop run at `rate_hz` (INDI designs its sync filter
    /// for it), or `None` if it is not compiled in or refuses the vehicle or the rate.
    pub fn new(kind: InnerKind, vehicle: &VehicleParams, rate_hz: f32) -> Option<Self> {
        Self::with_tuning(kind, vehicle, rate_hz, &InnerTuning::default())
    }

    /// An instance of `kind` tuned by `tuning`, or `None` if it is not compiled in or refuses the
    /// vehicle, the rate or the tuning.
    pub fn with_tuning(
        kind: InnerKind,
        vehicle: &VehicleParams,
        rate_hz: f32,
        tuning: &InnerTuning,
    ) -> Option<Self> {
        let _ = (vehicle, rate_hz, tuning);
        match kind {
            #[cfg(feature = "inner-pid")]
            InnerKind::Pid => {
                Some(InnerVariant::Pid(crate::control::inner::PidRateController::new(vehicle, tuning.pid)))
            }
            #[cfg(feature = "inner-indi")]
            InnerKind::Indi => {
                let config = crate::control::inner::IndiConfig { sample_rate_hz: rate_hz, ..tuning.indi };
                crate::control::inner::IndiController::new(vehicle, config).ok().map(InnerVariant::Indi)
            }
            #[allow(unreachable_patterns)] // every kind is compiled in on a full build
            _ => None,
        }
    }

    /// Applies `tuning` to the controller in place, keeping its state; `Err` names the refused
    /// field and nothing changes.
    pub fn retune(&mut self, tuning: &InnerTuning) -> Result<(), &'static str> {
        let _ = tuning;
        match *self {
            #[cfg(feature = "inner-pid")]
            InnerVariant::Pid(ref mut c) => {
                c.set_gains(tuning.pid);
                Ok(())
            }
            #[cfg(feature = "inner-indi")]
            InnerVariant::Indi(ref mut c) => {
                let config = crate::control::inner::IndiConfig {
                    sample_rate_hz: c.config().sample_rate_hz,
                    ..tuning.indi
                };
                c.set_config(config).map_err(|e| e.field)
            }
        }
    }
    /// Which kind this is.
    pub fn kind(&self) -> InnerKind {
        match *self {
            #[cfg(feature = "inner-pid")]
            InnerVariant::Pid(_) => InnerKind::Pid,
            #[cfg(feature = "inner-indi")]
            InnerVariant::Indi(_) => InnerKind::Indi,
        }
    }
    /// The controller behind the trait.
    pub fn as_dyn_mut(&mut self) -> &mut dyn InnerController {
        match *self {
            #[cfg(feature = "inner-pid")]
            InnerVariant::Pid(ref mut c) => c,
            #[cfg(feature = "inner-indi")]
            InnerVariant::Indi(ref mut c) => c,
        }
    }
}

impl EstimatorVariant {
    /// A default-tuned instance of `kind`, or `None` if it is not compiled in.
    pub fn new(kind: EstimatorKind, vehicle: &VehicleParams) -> Option<Self> {
        let _ = vehicle;
        match kind {
            #[cfg(feature = "estimator-truth")]
            EstimatorKind::Truth => Some(EstimatorVariant::Truth(crate::estimation::TruthEstimator::new())),
            #[cfg(feature = "estimator-eskf")]
            EstimatorKind::Eskf => {
                Some(EstimatorVariant::Eskf(crate::estimation::Eskf::new(Default::default())))
            }
            #[allow(unreachable_patterns)] // every kind is compiled in on a full build
            _ => None,
        }
    }
    /// Which kind this is.
    pub fn kind(&self) -> EstimatorKind {
        match *self {
            #[cfg(feature = "estimator-truth")]
            EstimatorVariant::Truth(_) => EstimatorKind::Truth,
            #[cfg(feature = "estimator-eskf")]
            EstimatorVariant::Eskf(_) => EstimatorKind::Eskf,
        }
    }
    /// The estimator behind the trait.
    pub fn as_dyn(&self) -> &dyn Estimator {
        match *self {
            #[cfg(feature = "estimator-truth")]
            EstimatorVariant::Truth(ref e) => e,
            #[cfg(feature = "estimator-eskf")]
            EstimatorVariant::Eskf(ref e) => e,
        }
    }
    /// The estimator behind the trait, mutably.
    pub fn as_dyn_mut(&mut self) -> &mut dyn Estimator {
        match *self {
            #[cfg(feature = "estimator-truth")]
            EstimatorVariant::Truth(ref mut e) => e,
            #[cfg(feature = "estimator-eskf")]
            EstimatorVariant::Eskf(ref mut e) => e,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_resolve_and_missing_ones_say_so() {
        assert_eq!(OuterKind::from_name("geometric"), Ok(OuterKind::Geometric));
        assert_eq!(OuterKind::from_name("mpctc").is_ok(), cfg!(feature = "outer-mpctc"));
        let nn = OuterKind::from_name("nn");
        assert_eq!(
            nn,
            if cfg!(feature = "outer-nn") { Ok(OuterKind::Nn) } else { Err(SelectError::NotCompiled) }
        );
        assert_eq!(EstimatorKind::from_name("eskf").is_ok(), cfg!(feature = "estimator-eskf"));
        assert_eq!(OuterKind::from_name("lqr"), Err(SelectError::Unknown));
        assert_eq!(InnerKind::from_name("pid"), Ok(InnerKind::Pid));
        assert!(EstimatorKind::compiled().any(|k| k == EstimatorKind::Truth));
    }
}
