//! Polynomial segments on the wire, and the upload's CRC-32.
//!
//! A [`PolySegment`] of the core (world ENU, yaw from east) travels as one `CYB_TRAJECTORY_SEGMENT`
//! in local NED with yaw from north (see [`crate::ned`]). The change of frame is linear in the
//! coefficients: north and east swap, down is minus up, and with `ψ_ned = π/2 − ψ_enu` the yaw
//! polynomial's constant becomes `π/2 − c₀` and every other coefficient changes sign.
//!
//! The CRC-32 (ISO-HDLC, the one of zlib and Ethernet) runs over each segment in order: the
//! little-endian bytes of `duration`, then of `coeff_x`, `coeff_y`, `coeff_z`, `coeff_yaw`, exactly
//! as sent, so both ends compute it from the same `f32`s.

use crate::dialect::CYB_TRAJECTORY_SEGMENT_DATA;
use core::f32::consts::FRAC_PI_2;
use cyb_core::trajectory::{MAX_COEFFS, PolySegment};

/// The CRC of the upload protocol.
pub const CRC32: crc::Crc<u32> = crc::Crc::<u32>::new(&crc::CRC_32_ISO_HDLC);

/// The wire form of a segment: duration and NED coefficients, without the addressing fields.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WireSegment {
    /// Duration [s].
    pub duration_s: f32,
    /// North, east, down [m] and yaw-from-north [rad] coefficients, ascending powers of τ.
    pub coeffs_ned: [[f32; MAX_COEFFS]; 4],
}

impl WireSegment {
    /// The wire form of a core segment.
    pub fn from_segment(s: &PolySegment) -> Self {
        let mut yaw = s.coeffs[3].map(|c| -c);
        yaw[0] = FRAC_PI_2 - s.coeffs[3][0];
        Self {
            duration_s: s.duration_s,
            coeffs_ned: [s.coeffs[1], s.coeffs[0], s.coeffs[2].map(|c| -c), yaw],
        }
    }

    /// Back to the core's frames (the caller validates duration and finiteness).
    pub fn to_segment(&self) -> PolySegment {
        let [n, e, d, y] = self.coeffs_ned;
        let mut yaw = y.map(|c| -c);
        yaw[0] = FRAC_PI_2 - y[0];
        PolySegment { duration_s: self.duration_s, coeffs: [e, n, d.map(|c| -c), yaw] }
    }

    /// From a received message.
    pub fn from_message(m: &CYB_TRAJECTORY_SEGMENT_DATA) -> Self {
        Self { duration_s: m.duration, coeffs_ned: [m.coeff_x, m.coeff_y, m.coeff_z, m.coeff_yaw] }
    }

    /// The message that carries this segment.
    pub fn to_message(
        &self,
        target_system: u8,
        target_component: u8,
        trajectory_id: u32,
        seq: u16,
    ) -> CYB_TRAJECTORY_SEGMENT_DATA {
        let [x, y, z, yaw] = self.coeffs_ned;
        CYB_TRAJECTORY_SEGMENT_DATA {
            target_system,
            target_component,
            trajectory_id,
            seq,
            duration: self.duration_s,
            coeff_x: x,
            coeff_y: y,
            coeff_z: z,
            coeff_yaw: yaw,
        }
    }

    /// Feeds this segment's bytes into a running CRC (module docs).
    pub fn update_crc(&self, digest: &mut crc::Digest<'_, u32>) {
        digest.update(&self.duration_s.to_le_bytes());
        for axis in &self.coeffs_ned {
            for c in axis {
                digest.update(&c.to_le_bytes());
            }
        }
    }
}

/// The CRC-32 of a whole upload.
pub fn crc32_of(segments: impl IntoIterator<Item = WireSegment>) -> u32 {
    let mut d = CRC32.digest();
    for s in segments {
        s.update_crc(&mut d);
    }
    d.finalize()
}

#[cfg(test)]
mod tests {
    use super::*;
    use cyb_core::frames::Vec3;

    fn segment() -> PolySegment {
        let mut s = PolySegment::hold(Vec3::new(1.0, 2.0, 3.0), 0.4, 2.5);
        for axis in 0..4 {
            for k in 1..MAX_COEFFS {
                s.coeffs[axis][k] = (axis * 10 + k) as f32 * 0.01;
            }
        }
        s
    }

    #[test]
    fn segments_round_trip_exactly() {
        let s = segment();
        let w = WireSegment::from_segment(&s);
        let back = w.to_segment();
        assert_eq!(back.duration_s, s.duration_s);
        for axis in 0..3 {
            assert_eq!(back.coeffs[axis], s.coeffs[axis], "axis {axis}");
        }
        for k in 1..MAX_COEFFS {
            assert_eq!(back.coeffs[3][k], s.coeffs[3][k]);
        }
        assert!((back.coeffs[3][0] - s.coeffs[3][0]).abs() < 1e-6);
        let m = w.to_message(1, 1, 7, 3);
        assert_eq!(WireSegment::from_message(&m), w);
    }

    #[test]
    fn the_wire_segment_evaluates_to_the_same_physical_path() {
        let s = segment();
        let w = WireSegment::from_segment(&s).to_segment();
        let ned = WireSegment::from_segment(&s);
        for &tau in &[0.0, 0.7, 2.5] {
            let enu = s.evaluate_local(tau);
            let eval = |c: &[f32; MAX_COEFFS]| c.iter().rev().fold(0.0f32, |acc, &ck| acc * tau + ck);
            let n = eval(&ned.coeffs_ned[0]);
            let e = eval(&ned.coeffs_ned[1]);
            let d = eval(&ned.coeffs_ned[2]);
            let yaw = eval(&ned.coeffs_ned[3]);
            assert!((n - enu.position_m.y()).abs() < 1e-4);
            assert!((e - enu.position_m.x()).abs() < 1e-4);
            assert!((d + enu.position_m.z()).abs() < 1e-4);
            assert!((cyb_core::math::wrap_angle_rad(yaw - crate::ned::yaw_ned(enu.yaw_rad))).abs() < 1e-4);
            assert_eq!(w.evaluate_local(tau).position_m, enu.position_m);
        }
    }

    #[test]
    fn crc_matches_zlib_on_a_known_vector_and_sees_one_flipped_bit() {
        // zlib.crc32(b"123456789") == 0xCBF43926, the check value of CRC-32/ISO-HDLC.
        assert_eq!(CRC32.checksum(b"123456789"), 0xCBF4_3926);
        let w = WireSegment::from_segment(&segment());
        let a = crc32_of([w, w]);
        let mut w2 = w;
        w2.coeffs_ned[2][5] = f32::from_bits(w2.coeffs_ned[2][5].to_bits() ^ 1);
        assert_ne!(a, crc32_of([w, w2]));
        assert_ne!(a, crc32_of([w]));
    }
}
