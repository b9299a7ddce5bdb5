//! Flight modes and the transitions between them.
//!
//! ```text
//! from                             event                                              to
//! Disarmed                         arm (estimate ready and fresh, resting on ground)  Idle
//! Idle                             takeoff                                            Takeoff
//! Idle                             start (trajectory begins at the vehicle, at rest)  Trajectory
//! Idle                             land, or idle_disarm_s with nothing to do          Disarmed
//! Takeoff                          its plan ends                                      Hold
//! Takeoff, Hold                    start (after a transfer to the start)              Trajectory
//! Trajectory                       it ends in the air                                 Hold
//! Takeoff, Trajectory, Land        hold                                               Hold
//! Takeoff, Hold, Trajectory        land                                               Land
//! Trajectory, Land                 plan ended on the ground, landed for landed_hold_s Disarmed
//! any                              kill; disarm (in the air only when forced)         Disarmed
//! ```
//!
//! "Landed" means the active plan has ended on the ground (its final reference is within
//! `landed_altitude_m` of the world floor, z = 0), the estimated speed is below `landed_speed_mps`,
//! and the vehicle is within `landed_altitude_m` of the final reference. The plans each mode flies
//! are in [`super::plans`]; the [`crate::scheduler::FlightStack`] builds them.

use crate::time::TimeUs;

/// The vehicle's flight mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Hash)]
pub enum FlightMode {
    /// Motors stopped.
    #[default]
    Disarmed,
    /// Armed on the ground, rotors at idle, waiting for a takeoff or a trajectory.
    Idle,
    /// Climbing to the takeoff height.
    Takeoff,
    /// Holding a position in the air.
    Hold,
    /// Flying the loaded trajectory (after a transfer to its start, when needed).
    Trajectory,
    /// Descending to land; disarms once landed.
    Land,
}

impl FlightMode {
    /// Every mode.
    pub const ALL: [FlightMode; 6] = [
        FlightMode::Disarmed,
        FlightMode::Idle,
        FlightMode::Takeoff,
        FlightMode::Hold,
        FlightMode::Trajectory,
        FlightMode::Land,
    ];

    /// True when the motors may spin.
    pub const fn is_armed(self) -> bool {
        !matches!(self, FlightMode::Disarmed)
    }

    /// True when the controllers fly a plan (every armed mode but `Idle`).
    pub const fn is_flying(self) -> bool {
        matches!(self, FlightMode::Takeoff | FlightMode::Hold | FlightMode::Trajectory | FlightMode::Land)
    }

    /// The name shown to users.
    pub const fn name(self) -> &'static str {
        match self {
            FlightMode::Disarmed => "disarmed",
            FlightMode::Idle => "idle",
            FlightMode::Takeoff => "takeoff",
            FlightMode::Hold => "hold",
            FlightMode::Trajectory => "trajectory",
            FlightMode::Land => "land",
        }
    }
}

/// Why arming was refused (the pre-arm checks).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArmRefusal {
    /// The estimator is not initialised or not healthy.
    EstimatorNotReady,
    /// The estimate is older than the stack's estimate timeout.
    EstimateStale,
    /// The vehicle is not resting on the ground.
    NotOnGround,
    /// The vehicle is tilted more than `arm_max_tilt_rad`.
    NotLevel,
    /// No IMU sample within the estimate timeout.
    ImuStale,
    /// A failsafe condition holds (a stale position source, a low battery, outside the fence…).
    Failsafe(super::FailsafeKind),
    /// The loaded trajectory leaves the geofence.
    TrajectoryOutsideFence,
}

impl core::fmt::Display for ArmRefusal {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            ArmRefusal::EstimatorNotReady => "estimator not ready",
            ArmRefusal::EstimateStale => "estimate is stale",
            ArmRefusal::NotOnGround => "vehicle is not resting on the ground",
            ArmRefusal::NotLevel => "vehicle is not level",
            ArmRefusal::ImuStale => "no IMU samples",
            ArmRefusal::Failsafe(kind) => kind.name(),
            ArmRefusal::TrajectoryOutsideFence => "the loaded trajectory leaves the geofence",
        })
    }
}

/// Thresholds of the supervisor and the limits of the plans it asks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SupervisorConfig {
    /// Largest speed that still counts as landed [m/s].
    pub landed_speed_mps: f32,
    /// Largest height above the final reference that still counts as landed [m].
    pub landed_altitude_m: f32,
    /// How long the landed condition must hold before the motors stop [s].
    pub landed_hold_s: f32,
    /// Once the plan has ended on the ground and the vehicle is within this height of its final
    /// point, the rotors spool down to idle while the landed condition is confirmed [m].
    pub spool_down_height_m: f32,
    /// Height a takeoff climbs to, above the point it starts from [m].
    pub takeoff_height_m: f32,
    /// Peak climb speed of a takeoff [m/s].
    pub takeoff_speed_mps: f32,
    /// Peak descent speed of a landing [m/s].
    pub land_speed_mps: f32,
    /// Peak speed of the transfer from a hold to a trajectory's start [m/s].
    pub transfer_speed_mps: f32,
    /// A trajectory started on the ground must begin within this distance of the vehicle [m].
    pub start_tolerance_m: f32,
    /// Armed on the ground with nothing to do for this long, the vehicle disarms [s].
    pub idle_disarm_s: f32,
    /// Largest tilt at which the vehicle may arm [rad].
    pub arm_max_tilt_rad: f32,
}

impl Default for SupervisorConfig {
    fn default() -> Self {
        Self {
            landed_speed_mps: 0.25,
            landed_altitude_m: 0.08,
            landed_hold_s: 0.3,
            spool_down_height_m: 0.02,
            takeoff_height_m: 1.0,
            takeoff_speed_mps: 0.7,
            land_speed_mps: 0.5,
            transfer_speed_mps: 1.0,
            start_tolerance_m: 0.3,
            idle_disarm_s: 10.0,
            arm_max_tilt_rad: 15f32.to_radians(),
        }
    }
}

/// The mode, and the timers of the automatic transitions (module docs).
#[derive(Clone, Copy, Debug, Default)]
pub struct Supervisor {
    config: SupervisorConfig,
    mode: FlightMode,
    mode_since: TimeUs,
    landed_since: Option<TimeUs>,
    completed_flights: u32,
}

impl Supervisor {
    /// A disarmed supervisor.
    pub fn new(config: SupervisorConfig) -> Self {
        Self { config, ..Self::default() }
    }
    /// The current mode.
    pub fn mode(&self) -> FlightMode {
        self.mode
    }
    /// When the current mode was entered.
    pub fn mode_since(&self) -> TimeUs {
        self.mode_since
    }
    /// The thresholds.
    pub fn config(&self) -> &SupervisorConfig {
        &self.config
    }
    /// Replaces the thresholds (between ticks).
    pub fn set_config(&mut self, config: SupervisorConfig) {
        self.config = config;
    }
    /// Flights that ended by landing and auto-disarming.
    pub fn completed_flights(&self) -> u32 {
        self.completed_flights
    }
    /// Enters `mode` at `now`. The flight stack checks each command's preconditions first.
    pub fn enter(&mut self, mode: FlightMode, now: TimeUs) {
        if mode != self.mode {
            self.mode = mode;
            self.mode_since = now;
        }
        self.landed_since = None;
    }
    /// Stops the motors.
    pub fn disarm(&mut self, now: TimeUs) {
        self.enter(FlightMode::Disarmed, now);
    }
    /// Disarms after `idle_disarm_s` in `Idle`; returns `true` when it just did.
    pub fn observe_idle(&mut self, now: TimeUs) -> bool {
        if self.mode == FlightMode::Idle && now.secs_since(self.mode_since) >= self.config.idle_disarm_s {
            self.disarm(now);
            return true;
        }
        false
    }
    /// Checks the landed condition; returns `true` when it just auto-disarmed.
    ///
    /// `height_above_final_m` is the estimated height over the active plan's final point, and
    /// `final_on_ground` whether that final point is on the ground.
    pub fn observe(
        &mut self,
        now: TimeUs,
        plan_done: bool,
        final_on_ground: bool,
        height_above_final_m: f32,
        speed_mps: f32,
    ) -> bool {
        if !self.mode.is_flying() {
            return false;
        }
        let landed = plan_done
            && final_on_ground
            && height_above_final_m.abs() < self.config.landed_altitude_m
            && speed_mps < self.config.landed_speed_mps;
        if !landed {
            self.landed_since = None;
            return false;
        }
        let since = *self.landed_since.get_or_insert(now);
        if now.secs_since(since) >= self.config.landed_hold_s {
            self.disarm(now);
            self.completed_flights = self.completed_flights.saturating_add(1);
            return true;
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn auto_disarm_waits_for_the_hold_time() {
        let mut s = Supervisor::new(SupervisorConfig::default());
        s.enter(FlightMode::Trajectory, TimeUs(0));
        assert!(!s.observe(TimeUs(0), true, true, 0.01, 0.0));
        assert!(!s.observe(TimeUs(200_000), true, true, 0.01, 0.0));
        // The condition breaks, so the hold restarts.
        assert!(!s.observe(TimeUs(250_000), true, true, 0.5, 0.0));
        assert!(!s.observe(TimeUs(300_000), true, true, 0.01, 0.0));
        assert!(s.observe(TimeUs(600_000), true, true, 0.01, 0.0));
        assert_eq!(s.mode(), FlightMode::Disarmed);
        assert_eq!(s.completed_flights(), 1);
    }

    #[test]
    fn idle_disarms_after_its_timeout_only_in_idle() {
        let mut s = Supervisor::new(SupervisorConfig::default());
        s.enter(FlightMode::Idle, TimeUs(1_000_000));
        assert!(!s.observe_idle(TimeUs(10_999_999)));
        assert!(s.observe_idle(TimeUs(11_000_000)));
        assert_eq!(s.mode(), FlightMode::Disarmed);
        s.enter(FlightMode::Hold, TimeUs(0));
        assert!(!s.observe_idle(TimeUs(100_000_000)));
    }

    #[test]
    fn a_plan_in_the_air_never_counts_as_landed() {
        let mut s = Supervisor::new(SupervisorConfig::default());
        s.enter(FlightMode::Hold, TimeUs(0));
        for k in 0..100 {
            assert!(!s.observe(TimeUs(k * 100_000), true, false, 0.0, 0.0));
        }
        assert_eq!(s.mode(), FlightMode::Hold);
    }
}
