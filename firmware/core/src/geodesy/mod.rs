//! Geodesy: WGS-84 geodetic coordinates, Earth-centred Earth-fixed coordinates and the local ENU frame
//! that the flight core calls the world.
//!
//! ```text
//! Llh (lat, lon, ellipsoidal height) ──Ecef::from_llh──> Ecef (x, y, z) ──LocalEnu──> ENU at the origin
//!                                    <──Ecef::to_llh───                 <──────────
//! ```
//!
//! All of it is `f64`: one ulp of an `f32` latitude is about 0.5 m on the ground, and an ECEF
//! coordinate (~6.4·10⁶ m) in `f32` is only good to about half a metre too. Only the final local ENU
//! position, within the adapter's 100 km limit, is narrowed to `f32` (by the
//! [`GnssAdapter`](crate::sensors::GnssAdapter)).

mod ecef;
mod llh;
mod local_enu;
mod ned;
pub mod wgs84;

pub use ecef::Ecef;
pub use llh::Llh;
pub use local_enu::LocalEnu;
pub use ned::{enu_to_ned, ned_to_enu};
