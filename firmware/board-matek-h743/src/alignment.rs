//! How a sensor's axes sit on the board: the rotation from the sensor's frame into the body frame
//! (FLU: x forward, y left, z up, as `cyb_core::frames::Body`).
//!
//! Only the rotations a board or a GPS-and-compass module is actually mounted with are offered;
//! each is exact (a permutation with signs), so applying it costs no rounding.

/// The sensor → body rotation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Alignment {
    /// The sensor's axes are the body's.
    #[default]
    Identity,
    /// Rotated 90° about z (counter-clockwise seen from above): sensor x points left.
    Yaw90,
    /// Rotated 180° about z: sensor x points backward.
    Yaw180,
    /// Rotated 270° about z: sensor x points right.
    Yaw270,
    /// Upside down, turned over the x axis: sensor y and z are reversed.
    Roll180,
    /// Upside down, turned over the y axis: sensor x and z are reversed.
    Pitch180,
}

impl Alignment {
    /// `v_body = R · v_sensor`.
    pub fn apply(self, [x, y, z]: [f32; 3]) -> [f32; 3] {
        match self {
            Alignment::Identity => [x, y, z],
            Alignment::Yaw90 => [-y, x, z],
            Alignment::Yaw180 => [-x, -y, z],
            Alignment::Yaw270 => [y, -x, z],
            Alignment::Roll180 => [x, -y, -z],
            Alignment::Pitch180 => [-x, y, -z],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ALL: [Alignment; 6] = [
        Alignment::Identity,
        Alignment::Yaw90,
        Alignment::Yaw180,
        Alignment::Yaw270,
        Alignment::Roll180,
        Alignment::Pitch180,
    ];

    fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    }

    #[test]
    fn every_alignment_is_a_proper_rotation() {
        // R·x × R·y = R·z for a rotation (a reflection would flip the sign).
        for a in ALL {
            let (x, y, z) = (a.apply([1.0, 0.0, 0.0]), a.apply([0.0, 1.0, 0.0]), a.apply([0.0, 0.0, 1.0]));
            assert_eq!(cross(x, y), z, "{a:?}");
        }
    }

    #[test]
    fn yaw90_turns_the_sensor_x_axis_to_the_left() {
        assert_eq!(Alignment::Yaw90.apply([1.0, 0.0, 0.0]), [0.0, 1.0, 0.0]);
        assert_eq!(Alignment::Pitch180.apply([0.0, 0.0, 9.81]), [0.0, 0.0, -9.81]);
    }
}
