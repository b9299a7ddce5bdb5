//! The failsafes' thresholds and chosen actions (the `FS_*`, `GF_*` and `BAT_*` parameters).

use super::FailsafeAction;

/// The geofence: a box in the world frame (ENU, the estimator's origin) and a ceiling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeofenceBox {
    /// What a breach does ([`FailsafeAction::None`] turns the fence off).
    pub action: FailsafeAction,
    /// Westmost and eastmost allowed `x` [m].
    pub east_m: (f32, f32),
    /// Southmost and northmost allowed `y` [m].
    pub north_m: (f32, f32),
    /// Highest allowed `z` over the floor [m].
    pub ceiling_m: f32,
}

impl GeofenceBox {
    /// How far `p` = (x, y, z) lies outside the box [m]: 0 inside, else the largest excess over a
    /// face (the floor is not a face: below it is the ground's business).
    pub fn excess_m(&self, p: [f32; 3]) -> f32 {
        // A non-finite position is not inside any box.
        if !p.iter().all(|v| v.is_finite()) {
            return f32::INFINITY;
        }
        let out = |v: f32, (lo, hi): (f32, f32)| (lo - v).max(v - hi).max(0.0);
        out(p[0], self.east_m).max(out(p[1], self.north_m)).max((p[2] - self.ceiling_m).max(0.0))
    }
}

impl Default for GeofenceBox {
    /// 400 m × 400 m around the origin, 100 m high: wider than every reference mission flown
    /// from near the origin (the outdoor ones span about 230 m), so the default only catches a
    /// fly-away.
    fn default() -> Self {
        Self {
            action: FailsafeAction::Land,
            east_m: (-200.0, 200.0),
            north_m: (-200.0, 200.0),
            ceiling_m: 100.0,
        }
    }
}

/// Thresholds and actions of every failsafe (see the table in [`super`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FailsafeConfig {
    /// Ground-station silence that counts as a lost link [s].
    pub link_timeout_s: f32,
    /// What a lost link does (none, hold or land).
    pub link_action: FailsafeAction,
    /// Age of the last fused position fix that counts as a lost position source [s].
    pub position_timeout_s: f32,
    /// How long every fix may be refused by the gate before the estimator counts as diverged [s].
    pub reject_timeout_s: f32,
    /// Position σ past which the estimate counts as diverged and a landing flies on attitude
    /// alone [m].
    pub diverged_std_m: f32,
    /// Failed outer steps in a row that give the vehicle to the geometric controller.
    pub outer_fault_limit: u32,
    /// The geofence.
    pub fence: GeofenceBox,
    /// Rotor-feedback silence that counts as lost ESC telemetry [s].
    pub esc_timeout_s: f32,
    /// Cell voltage under which the battery is low [V] (0 turns the check off).
    pub battery_low_cell_v: f32,
    /// Remaining charge under which the battery is low, a fraction (0 turns the check off).
    pub battery_low_fraction: f32,
    /// How long a battery reading must stay low before it counts [s] (a sag under a burst of
    /// thrust is not a low battery).
    pub battery_low_time_s: f32,
    /// Tilt past which the vehicle counts as flipped outside a trajectory [rad].
    pub flip_tilt_rad: f32,
    /// How long the tilt must last [s].
    pub flip_time_s: f32,
    /// Specific force that counts as an impact [m/s²].
    pub crash_accel_mps2: f32,
    /// Slowest estimated speed at which an impact counts as a crash [m/s] (a touchdown's contact
    /// is slower).
    pub crash_min_speed_mps: f32,
    /// How long the IMU may repeat one sample bit for bit before it counts as stuck [s].
    pub imu_stuck_s: f32,
    /// Descent speed on attitude alone [m/s].
    pub descent_speed_mps: f32,
}

impl Default for FailsafeConfig {
    fn default() -> Self {
        Self {
            link_timeout_s: 5.0,
            link_action: FailsafeAction::Land,
            position_timeout_s: 0.5,
            reject_timeout_s: 1.0,
            diverged_std_m: 2.0,
            outer_fault_limit: 25,
            fence: GeofenceBox::default(),
            esc_timeout_s: 0.2,
            battery_low_cell_v: 3.4,
            battery_low_fraction: 0.15,
            battery_low_time_s: 2.0,
            flip_tilt_rad: 70f32.to_radians(),
            flip_time_s: 0.3,
            crash_accel_mps2: 150.0,
            crash_min_speed_mps: 2.0,
            imu_stuck_s: 0.05,
            descent_speed_mps: 0.7,
        }
    }
}
