//! Innovation gating: chi-square quantiles of the normalised innovation squared (NIS).
//!
//! For a consistent filter the NIS `νᵀ S⁻¹ ν` of an `m`-dimensional measurement follows a χ²
//! distribution with `m` degrees of freedom. A measurement whose NIS exceeds the chosen quantile is
//! refused as an outlier.

/// χ² 99 % quantiles for 1..=6 degrees of freedom (index 0 is one dof).
pub const CHI2_99: [f32; 6] = [6.635, 9.210, 11.345, 13.277, 15.086, 16.812];

/// χ² 99.9 % quantiles for 1..=6 degrees of freedom (index 0 is one dof).
pub const CHI2_999: [f32; 6] = [10.828, 13.816, 16.266, 18.467, 20.515, 22.458];

/// The innovation gate of one measurement source.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Gate {
    /// Refuse above the χ² 99 % quantile of the measurement's dof.
    Quantile99,
    /// Refuse above the χ² 99.9 % quantile of the measurement's dof (the default).
    #[default]
    Quantile999,
    /// Refuse above this NIS, whatever the dof.
    Nis(f32),
    /// Accept every finite innovation.
    Off,
}

impl Gate {
    /// The NIS threshold for a measurement with `dof` degrees of freedom. A dof outside `1..=6`
    /// uses the six-dof quantile; a NaN `Nis` threshold refuses everything.
    pub fn threshold(self, dof: usize) -> f32 {
        let i = dof.clamp(1, 6) - 1;
        match self {
            Gate::Quantile99 => CHI2_99.get(i).copied().unwrap_or(CHI2_99[5]),
            Gate::Quantile999 => CHI2_999.get(i).copied().unwrap_or(CHI2_999[5]),
            Gate::Nis(t) => {
                if t.is_nan() {
                    f32::NEG_INFINITY
                } else {
                    t
                }
            }
            Gate::Off => f32::INFINITY,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thresholds_grow_with_dof_and_confidence() {
        for d in 1..6 {
            assert!(Gate::Quantile999.threshold(d + 1) > Gate::Quantile999.threshold(d));
            assert!(Gate::Quantile999.threshold(d) > Gate::Quantile99.threshold(d));
        }
        assert_eq!(Gate::Quantile999.threshold(0), CHI2_999[0]);
        assert_eq!(Gate::Quantile99.threshold(9), CHI2_99[5]);
        assert_eq!(Gate::Off.threshold(3), f32::INFINITY);
    }
}
