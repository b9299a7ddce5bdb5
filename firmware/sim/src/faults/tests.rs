//! Each fault kind against a twin simulator without it: same seed, so every difference is the fault's.

use super::*;
use crate::sensors::SensorsConfig;
use crate::{SimConfig, Simulator};
use approx::assert_relative_eq;
use cyb_core::types::RotorCommands;

/// Armed at a throttle that stays on the floor (3 N of thrust for 5.9 N of weight).
fn idle_cmd() -> RotorCommands {
    let mut cmd = RotorCommands { time: TimeUs(0), armed: true, ..Default::default() };
    cmd.throttle[..4].fill(0.3);
    cmd
}

fn sim(config: SimConfig) -> Simulator {
    Simulator::new(config).unwrap()
}

fn secs(s: f64) -> TimeUs {
    TimeUs::from_secs_f64(s)
}

fn fault(kind: FaultKind, instance: u8, magnitude: f64, start_s: f64, duration_s: Option<f64>) -> Fault {
    Fault { kind, instance, magnitude, start: secs(start_s), end: duration_s.map(|d| secs(start_s + d)) }
}

/// Steps `a` and `b` together for `duration_s`, handing each step's events to `check(t, a, b)`.
fn twin_run(
    a: &mut Simulator,
    b: &mut Simulator,
    duration_s: f64,
    mut check: impl FnMut(TimeUs, &SensorEvents, &SensorEvents),
) {
    let (mut ea, mut eb) = (SensorEvents::new(), SensorEvents::new());
    let cmd = idle_cmd();
    while a.time() < secs(duration_s) {
        a.step(&cmd);
        b.step(&cmd);
        a.poll_sensors(&mut ea);
        b.poll_sensors(&mut eb);
        check(a.time(), &ea, &eb);
    }
}

fn count(events: &SensorEvents, sensor: SensorId) -> usize {
    events.iter().filter(|e| SensorId::of(e) == sensor).count()
}

#[test]
fn a_dropout_removes_the_sensor_s_samples_only_in_its_window() {
    let (mut a, mut b) = (sim(SimConfig::default()), sim(SimConfig::default()));
    a.faults_mut()
        .inject(TimeUs(0), fault(FaultKind::SensorDropout, SensorId::Imu as u8, 0.0, 0.2, Some(0.3)))
        .unwrap();
    let (mut inside, mut outside) = (0, 0);
    twin_run(&mut a, &mut b, 1.0, |t, ea, eb| {
        let (na, nb) = (count(ea, SensorId::Imu), count(eb, SensorId::Imu));
        if t >= secs(0.2) && t < secs(0.5) {
            assert_eq!(na, 0, "IMU sample at {t:?} inside the dropout");
            inside += nb;
        } else {
            assert_eq!(na, nb);
            outside += na;
        }
        assert_eq!(count(ea, SensorId::Baro), count(eb, SensorId::Baro), "baro untouched");
    });
    assert!(inside > 250 && outside > 600, "{inside} {outside}");
    assert_eq!(a.faults().counters().dropped[SensorId::Imu as usize], inside as u64);
}

#[test]
fn a_stuck_sensor_repeats_its_last_value_with_fresh_times() {
    let (mut a, mut b) = (sim(SimConfig::default()), sim(SimConfig::default()));
    a.faults_mut()
        .inject(TimeUs(0), fault(FaultKind::SensorStuck, SensorId::Imu as u8, 0.0, 0.3, Some(0.2)))
        .unwrap();
    let mut held = None;
    let mut stuck_samples = 0;
    twin_run(&mut a, &mut b, 0.8, |t, ea, eb| {
        for (x, y) in ea.iter().zip(eb.iter()) {
            let (SensorEvent::Imu(x), SensorEvent::Imu(y)) = (x, y) else { continue };
            assert_eq!(x.time, y.time, "times stay fresh");
            if t >= secs(0.3) && t < secs(0.5) {
                let h = *held.get_or_insert(x.gyro_radps);
                assert_eq!(x.gyro_radps, h, "stuck at {t:?}");
                stuck_samples += 1;
            } else {
                assert_eq!(x, y);
            }
        }
    });
    assert!(stuck_samples > 150);
    // The noise makes the true samples differ, so holding one is visible.
    assert_ne!(a.faults().counters().altered[SensorId::Imu as usize], 0);
}

#[test]
fn a_bias_adds_its_offset_to_each_sensor() {
    let cases = [
        (SensorId::Baro, -2.5),
        (SensorId::Imu, 0.1),
        (SensorId::Mag, 0.2),
        (SensorId::Battery, -1.0),
        (SensorId::Esc, 50.0),
        (SensorId::Position, 3.0),
    ];
    for (sensor, bias) in cases {
        let (mut a, mut b) = (sim(SimConfig::default()), sim(SimConfig::default()));
        a.faults_mut()
            .inject(TimeUs(0), fault(FaultKind::SensorBias, sensor as u8, bias, 0.1, None))
            .unwrap();
        let mut seen = 0;
        twin_run(&mut a, &mut b, 0.5, |t, ea, eb| {
            for (x, y) in ea.iter().zip(eb.iter()).filter(|(x, _)| SensorId::of(x) == sensor) {
                let d = match (x, y) {
                    (SensorEvent::Baro(x), SensorEvent::Baro(y)) => f64::from(x.altitude_m - y.altitude_m),
                    (SensorEvent::Imu(x), SensorEvent::Imu(y)) => {
                        f64::from((x.gyro_radps - y.gyro_radps).x())
                    }
                    (SensorEvent::Mag(x), SensorEvent::Mag(y)) => {
                        f64::from((x.field_gauss - y.field_gauss).x())
                    }
                    (SensorEvent::Battery(x), SensorEvent::Battery(y)) => {
                        f64::from(x.voltage_v - y.voltage_v)
                    }
                    (SensorEvent::RotorFeedback(x), SensorEvent::RotorFeedback(y)) => {
                        assert_eq!(x.speed_radps[4], 0.0, "unused slots stay zero");
                        f64::from(x.speed_radps[3] - y.speed_radps[3])
                    }
                    (SensorEvent::Odometry(x), SensorEvent::Odometry(y)) => {
                        f64::from((x.position_m - y.position_m).x())
                    }
                    _ => panic!("events out of step"),
                };
                // Faults act on delivery, so a sample taken before the start but delivered after it
                // is hit too.
                let want = if t >= secs(0.1) { bias } else { 0.0 };
                assert_relative_eq!(d, want, epsilon = 1e-4 * bias.abs().max(1.0));
                seen += usize::from(want != 0.0);
            }
        });
        assert!(seen >= 10, "{sensor:?}: {seen} samples");
    }
}

#[test]
fn a_gnss_jump_steps_the_fix_in_the_local_frame() {
    let outdoor = SimConfig { sensors: SensorsConfig::outdoor(), ..SimConfig::default() };
    let (mut a, mut b) = (sim(outdoor), sim(outdoor));
    a.faults_mut().inject(TimeUs(0), fault(FaultKind::GnssJump, 1, 5.0, 0.3, Some(0.5))).unwrap();
    let frame = LocalEnu::new(outdoor.sensors.gnss.origin);
    let mut jumped = 0;
    twin_run(&mut a, &mut b, 1.2, |t, ea, eb| {
        for (x, y) in ea.iter().zip(eb.iter()) {
            let (SensorEvent::Gnss(x), SensorEvent::Gnss(y)) = (x, y) else { continue };
            let (px, py) = (frame.to_enu(&x.position), frame.to_enu(&y.position));
            let north = if t >= secs(0.3) && t < secs(0.8) { 5.0 } else { 0.0 };
            jumped += usize::from(north != 0.0);
            assert_relative_eq!(px[1] - py[1], north, epsilon = 1e-6);
            assert_relative_eq!(px[0] - py[0], 0.0, epsilon = 1e-6);
            assert_relative_eq!(px[2] - py[2], 0.0, epsilon = 1e-6);
        }
    });
    assert!(jumped >= 4, "{jumped} fixes in the window");
}

#[test]
fn a_dead_motor_stops_its_rotor_and_a_weak_one_scales_its_thrust() {
    let (mut a, mut b) = (sim(SimConfig::default()), sim(SimConfig::default()));
    a.faults_mut().inject(TimeUs(0), fault(FaultKind::Motor, 1, 0.0, 0.0, None)).unwrap();
    a.faults_mut().inject(TimeUs(0), fault(FaultKind::Motor, 3, 0.49, 0.0, None)).unwrap();
    twin_run(&mut a, &mut b, 0.5, |_, _, _| {});
    let (wa, wb) = (a.rotor_speeds_radps(), b.rotor_speeds_radps());
    assert!(wa[0] < 1.0, "dead rotor at {} rad/s", wa[0]);
    assert_relative_eq!(wa[2], 0.7 * wb[2], max_relative = 1e-3);
    assert_eq!(wa[1], wb[1]);
    assert_relative_eq!(
        a.rotors().thrust_n(2, wa[2]),
        0.49 * b.rotors().thrust_n(2, wb[2]),
        max_relative = 2e-3
    );
}

#[test]
fn a_gust_rises_over_its_rise_time_along_its_axis() {
    let mut a = sim(SimConfig::default());
    a.faults_mut().inject(TimeUs(0), fault(FaultKind::WindGust, 0, 8.0, 0.1, Some(1.0))).unwrap();
    let cmd = idle_cmd();
    let at = |s: f64, a: &mut Simulator| {
        while a.time() < secs(s) {
            a.step(&cmd);
        }
        a.truth_f64().wind_mps
    };
    assert_eq!(at(0.05, &mut a), Vector3::zeros());
    assert_relative_eq!(at(0.1 + GUST_RISE_S / 2.0, &mut a).x, 4.0, epsilon = 0.05);
    let full = at(0.9, &mut a);
    assert_relative_eq!(full, Vector3::new(8.0, 0.0, 0.0), epsilon = 1e-12);
    assert_eq!(at(1.2, &mut a), Vector3::zeros());
}

#[test]
fn link_loss_holds_for_its_window_and_notices_come_in_order() {
    let mut a = sim(SimConfig::default());
    a.faults_mut().inject(TimeUs(0), fault(FaultKind::LinkLoss, 0, 0.0, 0.2, Some(0.3))).unwrap();
    let cmd = idle_cmd();
    let mut lost = Vec::new();
    while a.time() < secs(0.8) {
        a.step(&cmd);
        lost.push((a.time(), a.faults().link_lost(a.time())));
    }
    for (t, l) in lost {
        assert_eq!(l, t >= secs(0.2) && t < secs(0.5), "at {t:?}");
    }
    let notices: Vec<_> = a.faults_mut().drain_notices().map(|n| (n.what, n.time)).collect();
    assert_eq!(
        notices,
        [(NoticeKind::Injected, TimeUs(0)), (NoticeKind::Started, secs(0.2)), (NoticeKind::Ended, secs(0.5))]
    );
    assert_eq!(a.faults().held().count(), 0, "an ended fault is dropped");
}

#[test]
fn clear_all_removes_every_fault_and_says_so() {
    let mut a = sim(SimConfig::default());
    let f = a.faults_mut();
    f.inject(TimeUs(0), fault(FaultKind::LinkLoss, 0, 0.0, 0.0, None)).unwrap();
    f.inject(TimeUs(0), fault(FaultKind::Motor, 2, 0.5, 0.0, None)).unwrap();
    assert!(f.link_lost(TimeUs(10)));
    assert_eq!(f.clear_all(TimeUs(10)), 2);
    assert!(!f.link_lost(TimeUs(20)));
    assert_eq!(f.rotor_speed_factor(TimeUs(20), 1), 1.0);
    let cleared = f.drain_notices().filter(|n| n.what == NoticeKind::Cleared).count();
    assert_eq!(cleared, 2);
}

#[test]
fn a_full_set_and_a_bad_fault_are_refused_whole() {
    let mut a = sim(SimConfig::default());
    let f = a.faults_mut();
    let e = f.inject(TimeUs(0), fault(FaultKind::Motor, 5, 0.0, 0.0, None)).unwrap_err();
    assert!(e.0.contains("motors are 1 to 4"), "{e}");
    for _ in 0..MAX_FAULTS {
        f.inject(TimeUs(0), fault(FaultKind::LinkLoss, 0, 0.0, 0.0, None)).unwrap();
    }
    let e = f.inject(TimeUs(0), fault(FaultKind::LinkLoss, 0, 0.0, 0.0, None)).unwrap_err();
    assert!(e.0.contains("clear them first"), "{e}");
    assert_eq!(f.held().count(), MAX_FAULTS);
}

#[test]
fn the_text_of_a_fault_says_what_when_and_for_how_long() {
    let f = fault(FaultKind::Motor, 2, 0.0, 5.0, Some(3.0));
    assert_eq!(f.to_string(), "motor 2 at 0 % efficiency from 5.00 s for 3.00 s");
    let f = fault(FaultKind::SensorBias, SensorId::Baro as u8, -2.0, 1.0, None);
    assert_eq!(f.to_string(), "baro bias -2 m of altitude from 1.00 s until cleared");
}
