//! Where an uploaded trajectory is flown: at its own coordinates, or moved to start at the vehicle.
//!
//! A trajectory's positions are world ENU [m], the frame of the vehicle's position estimate (its
//! origin is wherever the estimator's origin is: the motion-capture arena's, or the GNSS home).
//!
//! - [`Placement::Absolute`] flies the coordinates as written. Use it when the trajectory was made
//!   for this world frame, e.g. an arena mission flown in that arena.
//! - [`Placement::Relative`] translates the whole trajectory by `d = vehicle − start`, where `start`
//!   is the trajectory's position at `t = 0`, so it starts where the vehicle is now and keeps its
//!   shape. Only positions move: each segment's constant coefficient `c_0` of x, y and z gets `d`
//!   added (a translation adds a constant to every polynomial and leaves every derivative as it
//!   was, so joints, speeds and the feasibility verdict are unchanged). Yaw is not rotated: the
//!   trajectory keeps its headings in the world frame.
//!
//! Where the trajectory starts matters when it is started, not when it is uploaded: on the ground
//! the vehicle starts it only within `MIS_START_TOL` (0.3 m by default) of where it stands, and at
//! rest; in the air it first flies to the trajectory's start.

use cyb_core::trajectory::PolySegment;

/// Where the trajectory is flown (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Placement {
    /// Translate the trajectory so that its start lands on `vehicle_enu_m`.
    Relative {
        /// The vehicle's current position, world ENU [m].
        vehicle_enu_m: [f32; 3],
    },
    /// Fly the coordinates as written.
    Absolute,
}

impl Placement {
    /// The translation that [`apply`](Self::apply) adds to every position, world ENU [m]: zero for
    /// [`Placement::Absolute`] and for no segments.
    pub fn offset_m(&self, segments: &[PolySegment]) -> [f64; 3] {
        match (self, segments.first()) {
            (Placement::Relative { vehicle_enu_m }, Some(first)) => {
                core::array::from_fn(|axis| f64::from(vehicle_enu_m[axis]) - f64::from(first.coeffs[axis][0]))
            }
            _ => [0.0; 3],
        }
    }

    /// Moves `segments` in place (module docs). The sums are formed in `f64` and rounded once, so
    /// the first segment starts exactly at `vehicle_enu_m`.
    pub fn apply(&self, segments: &mut [PolySegment]) {
        let offset = self.offset_m(segments);
        if offset == [0.0; 3] {
            return;
        }
        for s in segments.iter_mut() {
            for (c, d) in s.coeffs.iter_mut().zip(offset) {
                c[0] = (f64::from(c[0]) + d) as f32;
            }
        }
    }

    /// A moved copy of `segments`.
    pub fn placed(&self, segments: &[PolySegment]) -> Vec<PolySegment> {
        let mut out = segments.to_vec();
        self.apply(&mut out);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cyb_core::frames::Vec3;

    fn move_segment() -> PolySegment {
        let mut s = PolySegment::hold(Vec3::new(1.0, 2.0, 3.0), 0.7, 2.0);
        s.coeffs[0][1] = 0.5;
        s.coeffs[2][3] = -0.1;
        s
    }

    #[test]
    fn absolute_changes_nothing() {
        let segs = [move_segment(), move_segment()];
        assert_eq!(Placement::Absolute.placed(&segs), segs);
        assert_eq!(Placement::Absolute.offset_m(&segs), [0.0; 3]);
    }

    #[test]
    fn relative_moves_only_the_position_constants() {
        let segs = [move_segment(), move_segment()];
        let placement = Placement::Relative { vehicle_enu_m: [-4.0, 0.5, 1.0] };
        assert_eq!(placement.offset_m(&segs), [-5.0, -1.5, -2.0]);
        let moved = placement.placed(&segs);
        for (a, b) in segs.iter().zip(&moved) {
            assert_eq!(a.duration_s, b.duration_s);
            assert_eq!(a.coeffs[3], b.coeffs[3], "yaw is unchanged");
            for axis in 0..3 {
                assert_eq!(a.coeffs[axis][1..], b.coeffs[axis][1..], "derivatives are unchanged");
            }
        }
        assert_eq!([moved[0].coeffs[0][0], moved[0].coeffs[1][0], moved[0].coeffs[2][0]], [-4.0, 0.5, 1.0]);
    }

    #[test]
    fn no_segments_is_no_op() {
        let mut none: [PolySegment; 0] = [];
        Placement::Relative { vehicle_enu_m: [1.0, 1.0, 1.0] }.apply(&mut none);
        assert_eq!(Placement::Relative { vehicle_enu_m: [1.0, 1.0, 1.0] }.offset_m(&none), [0.0; 3]);
    }
}
