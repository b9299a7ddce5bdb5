//! The values of the enum parameters: the table's own choices ([`GeoGainSet`], [`LinkLossAction`],
//! [`FenceAction`], [`GateChoice`]) and the labels of the core's kind lists, in the core's order, so that the stored
//! integer is the index into `OuterKind::ALL`, `InnerKind::ALL` or `EstimatorKind::ALL`.

use cyb_core::estimation::eskf::Gate;
use cyb_core::variants::{EstimatorKind, InnerKind, OuterKind};

labelled_enum! {
    /// Which geometric gains the outer loop flies on (`GEO_GAIN_SET`).
    pub enum GeoGainSet {
        /// `GeometricGains::matched_to(inner)`.
        Matched = "matched", "the set matched to the inner loop: agile over INDI, standard over PID";
        /// `GeometricGains::default()`.
        Standard = "standard", "the standard set (`GeometricGains::default()`)";
        /// `GeometricGains::agile()`.
        Agile = "agile", "the agile set (`GeometricGains::agile()`)";
        /// The `GEO_*` values of the table.
        Custom = "custom", "the GEO_* values of this table";
    }
}

labelled_enum! {
    /// What to do when the ground link is lost (`FS_LINK_ACTION`).
    pub enum LinkLossAction {
        /// Carry on.
        None = "none", "carry on with the current plan";
        /// Hover where the link was lost.
        Hold = "hold", "hover in place";
        /// Land where the link was lost.
        Land = "land", "land in place";
    }
}

impl LinkLossAction {
    /// The failsafe action it stands for.
    pub fn action(self) -> cyb_core::supervisor::FailsafeAction {
        use cyb_core::supervisor::FailsafeAction as A;
        match self {
            LinkLossAction::None => A::None,
            LinkLossAction::Hold => A::Hold,
            LinkLossAction::Land => A::Land,
        }
    }
}

labelled_enum! {
    /// What to do when the vehicle leaves the geofence (`GF_ACTION`).
    pub enum FenceAction {
        /// No fence.
        None = "none", "no fence: breaches are not checked";
        /// Hover where it stops.
        Hold = "hold", "brake and hover where the vehicle stops";
        /// Land where it stops.
        Land = "land", "brake and land where the vehicle stops";
        /// Stop the motors.
        Kill = "kill", "stop the motors (the vehicle falls)";
    }
}

impl FenceAction {
    /// The failsafe action it stands for.
    pub fn action(self) -> cyb_core::supervisor::FailsafeAction {
        use cyb_core::supervisor::FailsafeAction as A;
        match self {
            FenceAction::None => A::None,
            FenceAction::Hold => A::Hold,
            FenceAction::Land => A::Land,
            FenceAction::Kill => A::Disarm,
        }
    }
}

labelled_enum! {
    /// The innovation gate of one ESKF measurement source (`EKF_GATE_*`), with `EKF_NIS_*` the
    /// threshold of [`GateChoice::Nis`].
    pub enum GateChoice {
        /// `Gate::Quantile99`.
        Chi2q99 = "chi2_99", "refuse above the χ² 99 % quantile of the measurement's dof";
        /// `Gate::Quantile999`.
        Chi2q999 = "chi2_999", "refuse above the χ² 99.9 % quantile of the measurement's dof";
        /// `Gate::Nis(threshold)`.
        Nis = "nis", "refuse above the EKF_NIS_* threshold, whatever the dof";
        /// `Gate::Off`.
        Off = "off", "accept every finite innovation";
    }
}

impl GateChoice {
    /// The core's gate, with `nis_threshold` used by [`GateChoice::Nis`].
    pub fn to_gate(self, nis_threshold: f32) -> Gate {
        match self {
            GateChoice::Chi2q99 => Gate::Quantile99,
            GateChoice::Chi2q999 => Gate::Quantile999,
            GateChoice::Nis => Gate::Nis(nis_threshold),
            GateChoice::Off => Gate::Off,
        }
    }

    /// The choice that gives `gate`.
    pub fn of(gate: Gate) -> Self {
        match gate {
            Gate::Quantile99 => GateChoice::Chi2q99,
            Gate::Quantile999 => GateChoice::Chi2q999,
            Gate::Nis(_) => GateChoice::Nis,
            Gate::Off => GateChoice::Off,
        }
    }
}

/// The labels of a core kind list, in its `ALL` order (a `const` loop: the core's `name` is `const`).
macro_rules! kind_labels {
    ($kind:ty) => {{
        const N: usize = <$kind>::ALL.len();
        let mut labels = [""; N];
        let mut i = 0;
        while i < N {
            labels[i] = <$kind>::ALL[i].name();
            i += 1;
        }
        labels
    }};
}

/// `OuterKind::ALL` by name: the values of `CTL_OUTER`.
pub const OUTER_LABELS: [&str; OuterKind::ALL.len()] = kind_labels!(OuterKind);
/// `InnerKind::ALL` by name: the values of `CTL_INNER`.
pub const INNER_LABELS: [&str; InnerKind::ALL.len()] = kind_labels!(InnerKind);
/// `EstimatorKind::ALL` by name: the values of `CTL_ESTIMATOR`.
pub const ESTIMATOR_LABELS: [&str; EstimatorKind::ALL.len()] = kind_labels!(EstimatorKind);

/// The index of `kind` in `all`, as a parameter value (0 if absent, which the kind lists rule out).
pub(crate) fn kind_index<K: PartialEq>(all: &[K], kind: K) -> f32 {
    all.iter().position(|k| *k == kind).unwrap_or(0) as f32
}

/// A bool as a parameter value.
pub(crate) fn flag(on: bool) -> f32 {
    if on { 1.0 } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kind_labels_follow_the_core_order() {
        for (i, k) in OuterKind::ALL.iter().enumerate() {
            assert_eq!(OUTER_LABELS[i], k.name());
        }
        assert_eq!(OUTER_LABELS, ["geometric", "mpctc", "nmpc", "nn"]);
        assert_eq!(INNER_LABELS, ["pid", "indi"]);
        assert_eq!(ESTIMATOR_LABELS, ["truth", "eskf"]);
        assert_eq!(kind_index(InnerKind::ALL, InnerKind::Indi), 1.0);
    }

    #[test]
    fn gate_choices_round_trip() {
        for g in [Gate::Quantile99, Gate::Quantile999, Gate::Nis(7.5), Gate::Off] {
            assert_eq!(GateChoice::of(g).to_gate(7.5), g);
        }
        assert_eq!(GateChoice::from_index(1), Some(GateChoice::Chi2q999));
        assert_eq!(GateChoice::from_index(4), None);
        assert_eq!(GeoGainSet::LABELS, ["matched", "standard", "agile", "custom"]);
    }
}
