//! The unmodelled plant errors of the INDI issue, each with the `cyb-sitl fly` flag that switches it
//! on. The SITL tests and `cyb-robust` fly this one list.

use cyb_sim::PlantErrors;
use nalgebra::Vector3;

/// One plant error and the flag that asks for it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelErrorCase {
    /// The `cyb-sitl fly` flag and value, e.g. `--payload-kg 0.18`.
    pub flag: &'static str,
    /// What the flag sets.
    pub errors: PlantErrors,
}

/// +30 % mass, a 1 cm CoG offset, one rotor 15 % weak, 0.02 N·m of roll and of yaw torque (the
/// issue's), and a ten times larger roll torque.
pub fn model_error_cases() -> [ModelErrorCase; 6] {
    let none = PlantErrors::NONE;
    let mut weak = none;
    weak.rotor_thrust_scale[1] = 0.85;
    [
        ModelErrorCase { flag: "--payload-kg 0.18", errors: PlantErrors { payload_kg: 0.18, ..none } },
        ModelErrorCase {
            flag: "--cog-offset-m 0.01,0,0",
            errors: PlantErrors { cog_offset_m: Vector3::new(0.01, 0.0, 0.0), ..none },
        },
        ModelErrorCase { flag: "--rotor-scale 2=0.85", errors: weak },
        ModelErrorCase { flag: "--torque-disturbance-nm 0.02,0,0", errors: torque(0.02, 0.0) },
        ModelErrorCase { flag: "--torque-disturbance-nm 0,0,0.02", errors: torque(0.0, 0.02) },
        ModelErrorCase { flag: "--torque-disturbance-nm 0.2,0,0", errors: torque(0.2, 0.0) },
    ]
}

/// A constant torque of `x` about body x and `z` about body z [N·m].
fn torque(x: f64, z: f64) -> PlantErrors {
    PlantErrors { torque_disturbance_nm: Vector3::new(x, 0.0, z), ..PlantErrors::NONE }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fly_flags::PlantErrorFlags;
    use cyb_core::vehicle::VehicleParams;

    /// Each case's flag, parsed as `cyb-sitl fly` parses it, asks for exactly that case.
    #[test]
    fn every_flag_parses_to_its_plant_errors() {
        let vehicle = VehicleParams::reference();
        for case in model_error_cases() {
            let (flag, value) = case.flag.split_once(' ').unwrap_or((case.flag, ""));
            let mut flags = PlantErrorFlags::default();
            match flag {
                "--payload-kg" => flags.payload_kg = value.parse().ok(),
                "--cog-offset-m" => flags.cog_offset_m = Some(value.to_string()),
                "--rotor-scale" => flags.rotor_scale.push(value.to_string()),
                "--torque-disturbance-nm" => flags.torque_disturbance_nm = Some(value.to_string()),
                other => panic!("unknown flag {other}"),
            }
            assert_eq!(flags.to_plant_errors(&vehicle), Ok(case.errors), "{}", case.flag);
        }
    }
}
