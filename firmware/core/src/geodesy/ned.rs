//! The axis swap between a local NED triad (north, east, down: what GNSS receivers report) and the
//! local ENU triad (east, north, up: the flight core's convention) at the same point.
//!
//! ```text
//! [e, n, u] = [n_NED.e, n_NED.n, −n_NED.d]      (a proper rotation, and its own inverse)
//! ```
//!
//! This only relabels axes at one point. To express a vector measured at one point in the ENU frame of
//! another, use [`LocalEnu::ned_at_to_enu`](super::LocalEnu::ned_at_to_enu).

/// `[north, east, down]` → `[east, north, up]`.
pub fn ned_to_enu(ned: [f64; 3]) -> [f64; 3] {
    [ned[1], ned[0], -ned[2]]
}

/// `[east, north, up]` → `[north, east, down]`.
pub fn enu_to_ned(enu: [f64; 3]) -> [f64; 3] {
    [enu[1], enu[0], -enu[2]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn north_is_enu_y_and_down_is_minus_z_and_the_swap_inverts() {
        assert_eq!(ned_to_enu([1.0, 0.0, 0.0]), [0.0, 1.0, 0.0]);
        assert_eq!(ned_to_enu([0.0, 1.0, 0.0]), [1.0, 0.0, 0.0]);
        assert_eq!(ned_to_enu([0.0, 0.0, 1.0]), [0.0, 0.0, -1.0]);
        let v = [1.5, -2.0, 3.25];
        assert_eq!(enu_to_ned(ned_to_enu(v)), v);
    }
}
