//! The vehicle's sensor suite: every channel, sampled after each physics step and drained on poll.

use super::baro::{Baro, BaroConfig};
use super::battery_monitor::{BatteryMonitor, BatteryMonitorConfig};
use super::channel::SensorChannel;
use super::erpm::{Erpm, ErpmConfig};
use super::events::{SensorEvent, SensorEvents};
use super::gnss::{Gnss, GnssConfig};
use super::imu::{Imu, ImuConfig};
use super::mag::{Mag, MagConfig};
use super::mocap::{MoCap, MoCapConfig};
use super::timing::SensorTiming;
use crate::config::ConfigError;
use crate::truth::Truth;
use cyb_core::time::TimeUs;

/// Settings of every sensor.
///
/// The default is the indoor vehicle: IMU, barometer, magnetometer, eRPM telemetry and MoCap on,
/// GNSS off; [`SensorsConfig::outdoor`] swaps MoCap for GNSS.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorsConfig {
    /// Inertial measurement unit.
    pub imu: ImuConfig,
    /// Barometer.
    pub baro: BaroConfig,
    /// Magnetometer.
    pub mag: MagConfig,
    /// ESC eRPM telemetry.
    pub erpm: ErpmConfig,
    /// Motion capture.
    pub mocap: MoCapConfig,
    /// RTK GNSS.
    pub gnss: GnssConfig,
    /// Battery monitor (voltage, current, charge drawn).
    pub battery: BatteryMonitorConfig,
}

impl Default for SensorsConfig {
    fn default() -> Self {
        let gnss = GnssConfig::default();
        Self {
            imu: ImuConfig::default(),
            baro: BaroConfig::default(),
            mag: MagConfig::default(),
            erpm: ErpmConfig::default(),
            mocap: MoCapConfig::default(),
            gnss: GnssConfig { timing: gnss.timing.disabled(), ..gnss },
            battery: BatteryMonitorConfig::default(),
        }
    }
}

impl SensorsConfig {
    /// The outdoor vehicle: GNSS on, MoCap off, the rest as the default.
    pub fn outdoor() -> Self {
        let d = Self::default();
        Self {
            mocap: MoCapConfig { timing: d.mocap.timing.disabled(), ..d.mocap },
            gnss: GnssConfig { timing: SensorTiming { enabled: true, ..d.gnss.timing }, ..d.gnss },
            ..d
        }
    }

    /// Checks every enabled sensor's timing.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.imu.timing.validate("imu")?;
        self.baro.timing.validate("baro")?;
        self.mag.timing.validate("mag")?;
        self.erpm.timing.validate("erpm")?;
        self.mocap.timing.validate("mocap")?;
        self.gnss.timing.validate("gnss")?;
        self.battery.timing.validate("battery")
    }
}

/// Every sensor channel of the vehicle.
#[derive(Clone, Debug)]
pub struct SensorSuite {
    imu: SensorChannel<Imu>,
    baro: SensorChannel<Baro>,
    mag: SensorChannel<Mag>,
    erpm: SensorChannel<Erpm>,
    mocap: SensorChannel<MoCap>,
    gnss: SensorChannel<Gnss>,
    battery: SensorChannel<BatteryMonitor>,
}

impl SensorSuite {
    /// The suite of `config` on a physics step of `physics_period_us`; the barometer reads zero at
    /// `reference_altitude_m`.
    pub fn new(config: &SensorsConfig, physics_period_us: u64, reference_altitude_m: f64, seed: u64) -> Self {
        let period = |t: &SensorTiming| t.period_us(physics_period_us);
        let secs = |us: u64| us as f64 * 1e-6;
        let (imu_p, baro_p) = (period(&config.imu.timing), period(&config.baro.timing));
        Self {
            imu: SensorChannel::new(Imu::new(&config.imu, secs(imu_p), seed), &config.imu.timing, imu_p),
            baro: SensorChannel::new(
                Baro::new(&config.baro, secs(baro_p), reference_altitude_m, seed),
                &config.baro.timing,
                baro_p,
            ),
            mag: SensorChannel::new(
                Mag::new(&config.mag, seed),
                &config.mag.timing,
                period(&config.mag.timing),
            ),
            erpm: SensorChannel::new(
                Erpm::new(&config.erpm, seed),
                &config.erpm.timing,
                period(&config.erpm.timing),
            ),
            mocap: SensorChannel::new(
                MoCap::new(&config.mocap, seed),
                &config.mocap.timing,
                period(&config.mocap.timing),
            ),
            gnss: SensorChannel::new(
                Gnss::new(&config.gnss, seed),
                &config.gnss.timing,
                period(&config.gnss.timing),
            ),
            battery: SensorChannel::new(
                BatteryMonitor,
                &config.battery.timing,
                period(&config.battery.timing),
            ),
        }
    }

    /// Samples every sensor that is due at `truth.time`.
    pub fn update(&mut self, truth: &Truth) {
        self.imu.update(truth);
        self.baro.update(truth);
        self.mag.update(truth);
        self.erpm.update(truth);
        self.mocap.update(truth);
        self.gnss.update(truth);
        self.battery.update(truth);
    }

    /// Appends every sample delivered by `now` to `out`, grouped by sensor.
    pub fn drain(&mut self, now: TimeUs, out: &mut SensorEvents) {
        while let Some(s) = self.imu.pop_ready(now) {
            out.push(SensorEvent::Imu(s));
        }
        while let Some(s) = self.erpm.pop_ready(now) {
            out.push(SensorEvent::RotorFeedback(s));
        }
        while let Some(s) = self.baro.pop_ready(now) {
            out.push(SensorEvent::Baro(s));
        }
        while let Some(s) = self.mag.pop_ready(now) {
            out.push(SensorEvent::Mag(s));
        }
        while let Some(s) = self.mocap.pop_ready(now) {
            out.push(SensorEvent::Odometry(s));
        }
        while let Some(s) = self.gnss.pop_ready(now) {
            out.push(SensorEvent::Gnss(s));
        }
        while let Some(s) = self.battery.pop_ready(now) {
            out.push(SensorEvent::Battery(s));
        }
    }

    /// The IMU channel (for its biases and noise levels).
    pub fn imu(&self) -> &SensorChannel<Imu> {
        &self.imu
    }

    /// The barometer channel.
    pub fn baro(&self) -> &SensorChannel<Baro> {
        &self.baro
    }

    /// Samples lost to full delay lines, all sensors.
    pub fn dropped(&self) -> u64 {
        self.imu.dropped()
            + self.baro.dropped()
            + self.mag.dropped()
            + self.erpm.dropped()
            + self.mocap.dropped()
            + self.gnss.dropped()
            + self.battery.dropped()
    }
}
