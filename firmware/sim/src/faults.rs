//! Fault injection, as PX4's failure injection does it: faults of the simulated world that the
//! firmware sees only through its sensors, its motors, the wind and the link.
//!
//! A [`Fault`] is a kind, an instance, a magnitude and a time window `[start, end)` (no end: until
//! cleared). The [`FaultSet`] holds the faults injected so far (at most [`MAX_FAULTS`]) and applies
//! the ones active at each instant:
//!
//! | kind | instance | magnitude | effect |
//! |---|---|---|---|
//! | [`FaultKind::SensorDropout`] | a [`SensorId`] | — | the sensor's samples are not delivered |
//! | [`FaultKind::SensorStuck`] | a [`SensorId`] | — | the last sample delivered before the fault is repeated, with fresh times |
//! | [`FaultKind::SensorBias`] | a [`SensorId`] | offset, unit per sensor ([`SensorId::bias_unit`]) | added to every sample |
//! | [`FaultKind::Motor`] | motor 1…n (rotor index + 1) | efficiency 0…1 (0 = dead) | thrust scaled by it |
//! | [`FaultKind::GnssJump`] | axis 0 east, 1 north, 2 up | offset [m] | the position source steps by it |
//! | [`FaultKind::LinkLoss`] | — | — | the SITL drops every MAVLink byte in and out ([`FaultSet::link_lost`]) |
//! | [`FaultKind::WindGust`] | axis 0 east, 1 north, 2 up | speed [m/s], signed | the air moves along the axis |
//!
//! A motor at efficiency `e` lags towards `√e` times its commanded steady speed, so in steady state
//! its thrust (and drag torque) is `e` times the commanded one, and its ESC telemetry shows the
//! slower speed (a dead motor reads 0). A gust rises as `(1 − cos(π·t/T_r))/2` over
//! [`GUST_RISE_S`] and holds until it ends (it stops at once). A bias on the position source (and a
//! GNSS jump) moves MoCap poses and GNSS fixes alike; GNSS fixes are moved in the simulator's local
//! ENU frame and converted back to WGS-84.
//!
//! Sensor faults act on the samples *delivered* in their window (a sample taken just before the
//! start but delivered after it is hit too), as a fault in the wiring or the driver would.
//!
//! Every change (a fault injected, started, ended, cleared) is queued as a [`FaultNotice`] for the
//! SITL to report (it sends each as a STATUSTEXT). Nothing here allocates after construction, and
//! nothing panics.

use crate::sensors::{SensorEvent, SensorEvents};
use core::fmt;
use cyb_core::frames::Vec3;
use cyb_core::geodesy::{Llh, LocalEnu};
use cyb_core::time::TimeUs;
use cyb_core::types::{BaroSample, BatterySample, ImuSample, MAX_ROTORS, MagSample, Odometry, RotorFeedback};
use nalgebra::Vector3;

/// Most faults held at once (active or scheduled).
pub const MAX_FAULTS: usize = 16;
/// Most notices queued before the oldest are dropped.
pub const MAX_NOTICES: usize = 32;
/// Rise time of a wind gust [s].
pub const GUST_RISE_S: f64 = 0.5;
/// Largest GNSS jump or position bias [m].
pub const MAX_JUMP_M: f64 = 1000.0;
/// Largest gust speed [m/s].
pub const MAX_GUST_MPS: f64 = 30.0;

/// The kinds of fault; the values are the dialect's `CYB_FAULT_KIND`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaultKind {
    /// A sensor's samples stop.
    SensorDropout = 0,
    /// A sensor repeats its last sample.
    SensorStuck = 1,
    /// A constant offset on a sensor.
    SensorBias = 2,
    /// A motor loses thrust.
    Motor = 3,
    /// The position source steps.
    GnssJump = 4,
    /// The MAVLink link is cut.
    LinkLoss = 5,
    /// A wind gust.
    WindGust = 6,
}

impl FaultKind {
    /// Every kind, in value order.
    pub const ALL: [FaultKind; 7] = [
        FaultKind::SensorDropout,
        FaultKind::SensorStuck,
        FaultKind::SensorBias,
        FaultKind::Motor,
        FaultKind::GnssJump,
        FaultKind::LinkLoss,
        FaultKind::WindGust,
    ];

    /// The kind of wire value `v`.
    pub fn from_u8(v: u8) -> Option<Self> {
        Self::ALL.get(usize::from(v)).copied()
    }

    /// The name in fault specs and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            FaultKind::SensorDropout => "dropout",
            FaultKind::SensorStuck => "stuck",
            FaultKind::SensorBias => "bias",
            FaultKind::Motor => "motor",
            FaultKind::GnssJump => "gnss-jump",
            FaultKind::LinkLoss => "link-loss",
            FaultKind::WindGust => "gust",
        }
    }

    /// True for the three sensor faults, whose instance is a [`SensorId`].
    pub fn is_sensor_fault(self) -> bool {
        matches!(self, FaultKind::SensorDropout | FaultKind::SensorStuck | FaultKind::SensorBias)
    }
}

/// The sensors a fault can hit; the values are the dialect's `CYB_FAULT_SENSOR`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SensorId {
    /// The IMU (a bias goes on the gyro's body x axis, rad/s).
    Imu = 0,
    /// The position source: MoCap or GNSS (a bias goes east, m).
    Position = 1,
    /// The barometer (a bias goes on the altitude, m).
    Baro = 2,
    /// The magnetometer (a bias goes on body x, gauss).
    Mag = 3,
    /// The ESCs' rotor-speed telemetry (a bias goes on every rotor, rad/s).
    Esc = 4,
    /// The battery monitor (a bias goes on the voltage, V).
    Battery = 5,
}

impl SensorId {
    /// Every sensor, in value order.
    pub const ALL: [SensorId; 6] =
        [SensorId::Imu, SensorId::Position, SensorId::Baro, SensorId::Mag, SensorId::Esc, SensorId::Battery];

    /// The sensor of wire value `v`.
    pub fn from_u8(v: u8) -> Option<Self> {
        Self::ALL.get(usize::from(v)).copied()
    }

    /// The name in fault specs.
    pub fn name(self) -> &'static str {
        match self {
            SensorId::Imu => "imu",
            SensorId::Position => "position",
            SensorId::Baro => "baro",
            SensorId::Mag => "mag",
            SensorId::Esc => "esc",
            SensorId::Battery => "battery",
        }
    }

    /// What a bias on this sensor offsets, and its unit.
    pub fn bias_unit(self) -> &'static str {
        match self {
            SensorId::Imu => "rad/s on gyro x",
            SensorId::Position => "m east",
            SensorId::Baro => "m of altitude",
            SensorId::Mag => "gauss on body x",
            SensorId::Esc => "rad/s on every rotor",
            SensorId::Battery => "V",
        }
    }

    /// Largest bias accepted, in magnitude, in [`bias_unit`](Self::bias_unit).
    pub fn max_bias(self) -> f64 {
        match self {
            SensorId::Imu => 10.0,
            SensorId::Position | SensorId::Baro => MAX_JUMP_M,
            SensorId::Mag => 10.0,
            SensorId::Esc => 5000.0,
            SensorId::Battery => 60.0,
        }
    }

    /// The sensor a delivered event comes from.
    pub fn of(event: &SensorEvent) -> Self {
        match event {
            SensorEvent::Imu(_) => SensorId::Imu,
            SensorEvent::Baro(_) => SensorId::Baro,
            SensorEvent::Mag(_) => SensorId::Mag,
            SensorEvent::RotorFeedback(_) => SensorId::Esc,
            SensorEvent::Odometry(_) | SensorEvent::Gnss(_) => SensorId::Position,
            SensorEvent::Battery(_) => SensorId::Battery,
        }
    }
}

/// The name of world axis `i` (0 east, 1 north, 2 up).
pub fn axis_name(i: u8) -> &'static str {
    ["east", "north", "up"].get(usize::from(i)).copied().unwrap_or("?")
}

/// One fault and its window.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fault {
    /// What fails.
    pub kind: FaultKind,
    /// Which one (module docs: the sensor, motor or axis); 0 for link loss.
    pub instance: u8,
    /// How much (module docs); 0 where unused.
    pub magnitude: f64,
    /// When it starts.
    pub start: TimeUs,
    /// When it ends; `None` until cleared.
    pub end: Option<TimeUs>,
}

/// A fault refused: why, in words that name the field, its value and what is allowed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FaultError(pub String);

impl fmt::Display for FaultError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for FaultError {}

impl Fault {
    /// Checks instance and magnitude for a vehicle of `rotor_count` rotors.
    pub fn validate(&self, rotor_count: usize) -> Result<(), FaultError> {
        let m = self.magnitude;
        let kind = self.kind.name();
        let err = |s: String| Err(FaultError(s));
        if !m.is_finite() {
            return err(format!("{kind}: magnitude {m} is not finite"));
        }
        if let Some(end) = self.end
            && end <= self.start
        {
            return err(format!("{kind}: the duration must be positive"));
        }
        match self.kind {
            k if k.is_sensor_fault() => {
                let Some(sensor) = SensorId::from_u8(self.instance) else {
                    return err(format!(
                        "{kind}: sensor {} does not exist; sensors are {}",
                        self.instance,
                        sensor_list()
                    ));
                };
                if k == FaultKind::SensorBias && m.abs() > sensor.max_bias() {
                    return err(format!(
                        "bias on {}: {m} {} is beyond ±{}",
                        sensor.name(),
                        sensor.bias_unit(),
                        sensor.max_bias()
                    ));
                }
                Ok(())
            }
            FaultKind::Motor => {
                let n = usize::from(self.instance);
                if n == 0 || n > rotor_count {
                    return err(format!(
                        "motor: motor {n} does not exist; motors are 1 to {rotor_count} (motor 1 = rotor index 0)"
                    ));
                }
                if !(0.0..=1.0).contains(&m) {
                    return err(format!("motor {n}: efficiency {m} must be 0 (dead) to 1 (healthy)"));
                }
                Ok(())
            }
            FaultKind::GnssJump | FaultKind::WindGust => {
                if self.instance > 2 {
                    return err(format!(
                        "{kind}: axis {} does not exist; axes are 0 (east), 1 (north), 2 (up)",
                        self.instance
                    ));
                }
                let (max, unit) =
                    if self.kind == FaultKind::GnssJump { (MAX_JUMP_M, "m") } else { (MAX_GUST_MPS, "m/s") };
                if m.abs() > max {
                    return err(format!("{kind}: {m} {unit} is beyond ±{max} {unit}"));
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }

    /// True while active at `now`.
    pub fn active_at(&self, now: TimeUs) -> bool {
        now >= self.start && self.end.is_none_or(|e| now < e)
    }

    /// The sensor of a sensor fault.
    pub fn sensor(&self) -> Option<SensorId> {
        if self.kind.is_sensor_fault() { SensorId::from_u8(self.instance) } else { None }
    }

    /// The offset of a position bias or GNSS jump, world ENU [m] (zero for other faults).
    fn position_offset_m(&self) -> Vector3<f64> {
        let mut v = Vector3::zeros();
        match self.kind {
            FaultKind::SensorBias if self.sensor() == Some(SensorId::Position) => v.x = self.magnitude,
            FaultKind::GnssJump => v[usize::from(self.instance.min(2))] = self.magnitude,
            _ => {}
        }
        v
    }
}

fn sensor_list() -> String {
    SensorId::ALL.iter().map(|s| format!("{} ({})", s.as_u8(), s.name())).collect::<Vec<_>>().join(", ")
}

impl SensorId {
    /// The wire value.
    pub fn as_u8(self) -> u8 {
        self as u8
    }
}

impl fmt::Display for Fault {
    /// E.g. `motor 2 at 0 % efficiency from 5.00 s for 3.00 s`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sensor = self.sensor().map_or("?", SensorId::name);
        let m = self.magnitude;
        match self.kind {
            FaultKind::SensorDropout => write!(f, "{sensor} dropout")?,
            FaultKind::SensorStuck => write!(f, "{sensor} stuck")?,
            FaultKind::SensorBias => {
                let unit = self.sensor().map_or("", SensorId::bias_unit);
                write!(f, "{sensor} bias {m:+} {unit}")?
            }
            FaultKind::Motor => write!(f, "motor {} at {:.0} % efficiency", self.instance, 100.0 * m)?,
            FaultKind::GnssJump => write!(f, "position jump {m:+} m {}", axis_name(self.instance))?,
            FaultKind::LinkLoss => write!(f, "link loss")?,
            FaultKind::WindGust => write!(f, "gust {m:+} m/s {}", axis_name(self.instance))?,
        }
        write!(f, " from {:.2} s", self.start.as_secs_f64())?;
        match self.end {
            Some(e) => write!(f, " for {:.2} s", e.secs_since(self.start)),
            None => write!(f, " until cleared"),
        }
    }
}

/// What happened to a fault.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NoticeKind {
    /// Accepted (it may start later).
    Injected,
    /// Its window began.
    Started,
    /// Its window ended.
    Ended,
    /// Removed by a clear.
    Cleared,
}

/// One change to report.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaultNotice {
    /// When.
    pub time: TimeUs,
    /// What happened.
    pub what: NoticeKind,
    /// To which fault.
    pub fault: Fault,
}

impl fmt::Display for FaultNotice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = match self.what {
            NoticeKind::Injected => "injected",
            NoticeKind::Started => "started",
            NoticeKind::Ended => "ended",
            NoticeKind::Cleared => "cleared",
        };
        write!(f, "fault {what}: {}", self.fault)
    }
}

/// A held fault and whether its start was announced.
#[derive(Clone, Copy, Debug)]
struct Held {
    fault: Fault,
    started: bool,
}

/// The last sample of each sensor delivered to the firmware, which a stuck sensor repeats.
#[derive(Clone, Copy, Debug, Default)]
struct LastSamples {
    imu: Option<ImuSample>,
    baro: Option<BaroSample>,
    mag: Option<MagSample>,
    esc: Option<RotorFeedback>,
    position: Option<SensorEvent>,
    battery: Option<BatterySample>,
}

/// Samples a fault removed or changed, per sensor ([`SensorId`] order).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FaultCounters {
    /// Samples dropped.
    pub dropped: [u64; 6],
    /// Samples replaced by a stuck value or offset.
    pub altered: [u64; 6],
}

/// The faults of one run (module docs).
#[derive(Clone, Debug)]
pub struct FaultSet {
    held: Vec<Held>,
    notices: Vec<FaultNotice>,
    last: LastSamples,
    rotor_count: usize,
    frame: LocalEnu,
    counters: FaultCounters,
}

impl FaultSet {
    /// No faults, for a vehicle of `rotor_count` rotors whose GNSS fixes are in the local frame at
    /// `gnss_origin`.
    pub fn new(rotor_count: usize, gnss_origin: Llh) -> Self {
        Self {
            held: Vec::with_capacity(MAX_FAULTS),
            notices: Vec::with_capacity(MAX_NOTICES),
            last: LastSamples::default(),
            rotor_count,
            frame: LocalEnu::new(gnss_origin),
            counters: FaultCounters::default(),
        }
    }

    fn notify(&mut self, time: TimeUs, what: NoticeKind, fault: Fault) {
        if self.notices.len() >= MAX_NOTICES {
            self.notices.remove(0);
        }
        self.notices.push(FaultNotice { time, what, fault });
    }

    /// Adds `fault` at `now` (checked first; a full set refuses it).
    pub fn inject(&mut self, now: TimeUs, fault: Fault) -> Result<(), FaultError> {
        fault.validate(self.rotor_count)?;
        if self.held.len() >= MAX_FAULTS {
            return Err(FaultError(format!("{MAX_FAULTS} faults are held already; clear them first")));
        }
        self.held.push(Held { fault, started: false });
        self.notify(now, NoticeKind::Injected, fault);
        Ok(())
    }

    /// Removes every fault; returns how many there were.
    pub fn clear_all(&mut self, now: TimeUs) -> usize {
        let n = self.held.len();
        for i in 0..n {
            if let Some(h) = self.held.get(i).copied() {
                self.notify(now, NoticeKind::Cleared, h.fault);
            }
        }
        self.held.clear();
        n
    }

    /// Announces faults whose window began and drops those whose window ended, by `now`.
    pub fn advance(&mut self, now: TimeUs) {
        let mut i = 0;
        while i < self.held.len() {
            let h = self.held[i];
            if !h.started && now >= h.fault.start {
                self.held[i].started = true;
                self.notify(h.fault.start, NoticeKind::Started, h.fault);
            }
            if let Some(end) = h.fault.end
                && now >= end
            {
                self.held.remove(i);
                self.notify(end, NoticeKind::Ended, h.fault);
            } else {
                i += 1;
            }
        }
    }

    /// The notices since the last call, oldest first.
    pub fn drain_notices(&mut self) -> std::vec::Drain<'_, FaultNotice> {
        self.notices.drain(..)
    }

    /// Every fault held (active or scheduled).
    pub fn held(&self) -> impl Iterator<Item = &Fault> {
        self.held.iter().map(|h| &h.fault)
    }

    /// The faults active at `now`.
    pub fn active(&self, now: TimeUs) -> impl Iterator<Item = &Fault> {
        self.held().filter(move |f| f.active_at(now))
    }

    /// Samples removed or changed so far.
    pub fn counters(&self) -> &FaultCounters {
        &self.counters
    }

    /// True while a link-loss fault is active.
    pub fn link_lost(&self, now: TimeUs) -> bool {
        self.active(now).any(|f| f.kind == FaultKind::LinkLoss)
    }

    /// The factor on rotor `index`'s commanded steady speed, `√e` of the worst motor fault on it
    /// (1 when healthy).
    pub fn rotor_speed_factor(&self, now: TimeUs, index: usize) -> f64 {
        self.active(now)
            .filter(|f| f.kind == FaultKind::Motor && usize::from(f.instance) == index + 1)
            .map(|f| f.magnitude.clamp(0.0, 1.0).sqrt())
            .fold(1.0, f64::min)
    }

    /// Scales `targets` by [`rotor_speed_factor`](Self::rotor_speed_factor).
    pub fn apply_to_rotor_targets(&self, now: TimeUs, targets: &mut [f64; MAX_ROTORS]) {
        if !self.held.iter().any(|h| h.fault.kind == FaultKind::Motor) {
            return;
        }
        for (i, t) in targets.iter_mut().enumerate() {
            *t *= self.rotor_speed_factor(now, i);
        }
    }

    /// The wind of every active gust, world ENU [m/s] (module docs give the rise).
    pub fn gust_mps(&self, now: TimeUs) -> Vector3<f64> {
        let mut v = Vector3::zeros();
        for f in self.active(now).filter(|f| f.kind == FaultKind::WindGust) {
            let t = now.secs_since(f.start) as f64;
            let rise = if t >= GUST_RISE_S {
                1.0
            } else {
                0.5 * (1.0 - (core::f64::consts::PI * t / GUST_RISE_S).cos())
            };
            v[usize::from(f.instance.min(2))] += f.magnitude * rise;
        }
        v
    }

    /// Applies the active sensor faults to the samples delivered at `now`, in place: drops,
    /// repeats and offsets. Remembers the last sample of each sensor that went through.
    pub fn apply_to_sensors(&mut self, now: TimeUs, events: &mut SensorEvents) {
        let mut dropout = [false; 6];
        let mut stuck = [false; 6];
        let mut bias = [0.0f64; 6];
        let mut offset_m = Vector3::zeros();
        for f in self.active(now) {
            if let Some(s) = f.sensor() {
                let i = s as usize;
                match f.kind {
                    FaultKind::SensorDropout => dropout[i] = true,
                    FaultKind::SensorStuck => stuck[i] = true,
                    _ => bias[i] += f.magnitude,
                }
            }
            offset_m += f.position_offset_m();
        }
        // The position bias is applied through `offset_m`, with the jump.
        bias[SensorId::Position as usize] = 0.0;
        let frame = self.frame;
        let rotors = self.rotor_count;
        let last = &mut self.last;
        let counters = &mut self.counters;
        events.retain_mut(|ev| {
            let i = SensorId::of(ev) as usize;
            if dropout[i] {
                counters.dropped[i] += 1;
                return false;
            }
            if stuck[i] {
                let Some(held) = stuck_value(last, ev) else {
                    counters.dropped[i] += 1;
                    return false;
                };
                *ev = held;
                counters.altered[i] += 1;
                return true;
            }
            if bias[i] != 0.0 || (i == SensorId::Position as usize && offset_m != Vector3::zeros()) {
                offset(ev, bias[i], &offset_m, &frame, rotors);
                counters.altered[i] += 1;
            }
            remember(last, ev);
            true
        });
    }
}

/// The held value of `ev`'s sensor, restamped with `ev`'s time.
fn stuck_value(last: &LastSamples, ev: &SensorEvent) -> Option<SensorEvent> {
    let t = ev.time();
    Some(match ev {
        SensorEvent::Imu(_) => SensorEvent::Imu(ImuSample { time: t, ..last.imu? }),
        SensorEvent::Baro(_) => SensorEvent::Baro(BaroSample { time: t, ..last.baro? }),
        SensorEvent::Mag(_) => SensorEvent::Mag(MagSample { time: t, ..last.mag? }),
        SensorEvent::RotorFeedback(_) => SensorEvent::RotorFeedback(RotorFeedback { time: t, ..last.esc? }),
        SensorEvent::Battery(_) => SensorEvent::Battery(BatterySample { time: t, ..last.battery? }),
        SensorEvent::Odometry(_) | SensorEvent::Gnss(_) => match last.position? {
            SensorEvent::Odometry(o) => SensorEvent::Odometry(Odometry { time: t, ..o }),
            SensorEvent::Gnss(g) => SensorEvent::Gnss(cyb_core::types::GnssFix { time: t, ..g }),
            other => other,
        },
    })
}

fn remember(last: &mut LastSamples, ev: &SensorEvent) {
    match ev {
        SensorEvent::Imu(s) => last.imu = Some(*s),
        SensorEvent::Baro(s) => last.baro = Some(*s),
        SensorEvent::Mag(s) => last.mag = Some(*s),
        SensorEvent::RotorFeedback(s) => last.esc = Some(*s),
        SensorEvent::Battery(s) => last.battery = Some(*s),
        SensorEvent::Odometry(_) | SensorEvent::Gnss(_) => last.position = Some(*ev),
    }
}

/// Adds a sensor's bias (module docs give its axis and unit) or the position offset.
fn offset(ev: &mut SensorEvent, bias: f64, offset_m: &Vector3<f64>, frame: &LocalEnu, rotors: usize) {
    let b = bias as f32;
    match ev {
        SensorEvent::Imu(s) => s.gyro_radps += Vec3::new(b, 0.0, 0.0),
        SensorEvent::Baro(s) => s.altitude_m += b,
        SensorEvent::Mag(s) => s.field_gauss += Vec3::new(b, 0.0, 0.0),
        SensorEvent::RotorFeedback(s) => {
            for w in s.speed_radps.iter_mut().take(rotors) {
                *w += b;
            }
        }
        SensorEvent::Battery(s) => s.voltage_v += b,
        SensorEvent::Odometry(o) => o.position_m += Vec3::from_raw(offset_m.cast::<f32>()),
        SensorEvent::Gnss(g) => {
            let p = frame.to_enu(&g.position);
            g.position = frame.to_llh([p[0] + offset_m.x, p[1] + offset_m.y, p[2] + offset_m.z]);
        }
    }
}

#[cfg(test)]
mod tests;
