//! Sensor noise statistics against their configured densities.

mod scenario;

use cyb_sim::sensors::ImuConfig;
use cyb_sim::{SensorEvent, SensorEvents, SimConfig, Simulator};

/// IMU samples of a vehicle resting on the floor for `n` samples: (gyro, accel) per axis as f64.
fn resting_imu(imu: ImuConfig, n: usize) -> Vec<([f64; 3], [f64; 3])> {
    resting_imu_seeded(imu, n, SimConfig::default().seed)
}

fn resting_imu_seeded(imu: ImuConfig, n: usize, seed: u64) -> Vec<([f64; 3], [f64; 3])> {
    let mut cfg = SimConfig { seed, ..SimConfig::default() };
    cfg.sensors.imu = imu;
    let mut sim = Simulator::new(cfg).unwrap();
    let mut events = SensorEvents::new();
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        sim.step(&scenario::disarmed());
        sim.poll_sensors(&mut events);
        for e in &events {
            if let SensorEvent::Imu(s) = e {
                let g = s.gyro_radps.into_raw().cast::<f64>();
                let a = s.accel_mps2.into_raw().cast::<f64>();
                out.push(([g.x, g.y, g.z], [a.x, a.y, a.z]));
            }
        }
    }
    out
}

/// `std(x[k+1] − x[k]) / √2`: the white-noise σ, insensitive to the slow bias walk.
fn white_std(x: &[f64]) -> f64 {
    let d: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let mean = d.iter().sum::<f64>() / d.len() as f64;
    let var = d.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (d.len() - 1) as f64;
    (var / 2.0).sqrt()
}

#[test]
fn imu_white_noise_matches_density_times_root_rate() {
    // Without the turn-on bias, so the resting mean is gravity alone.
    let cfg = ImuConfig { accel_initial_bias_std_mps2: 0.0, ..ImuConfig::default() };
    let samples = resting_imu(cfg, 20_000);
    let rate = cfg.timing.rate_hz;
    let gyro_expected = cfg.gyro_noise_density_radps_rthz * rate.sqrt();
    let accel_expected = cfg.accel_noise_density_mps2_rthz * rate.sqrt();
    for axis in 0..3 {
        let g: Vec<f64> = samples.iter().map(|s| s.0[axis]).collect();
        let a: Vec<f64> = samples.iter().map(|s| s.1[axis]).collect();
        let (gs, as_) = (white_std(&g), white_std(&a));
        assert!((gs / gyro_expected - 1.0).abs() < 0.05, "gyro axis {axis}: {gs} vs {gyro_expected}");
        assert!((as_ / accel_expected - 1.0).abs() < 0.05, "accel axis {axis}: {as_} vs {accel_expected}");
    }
    // At rest the accelerometer's mean is +g on body z.
    let mean_az = samples.iter().map(|s| s.1[2]).sum::<f64>() / samples.len() as f64;
    assert!((mean_az - 9.81).abs() < 0.05, "mean accel z {mean_az}");
}

/// The accelerometer's turn-on bias is drawn per seed with the configured σ (0.05 m/s² by default):
/// the resting mean minus gravity, over 40 seeds and three axes.
#[test]
fn accel_turn_on_bias_is_drawn_per_seed_with_its_sigma() {
    let cfg = ImuConfig::default();
    let mut offsets = Vec::new();
    for seed in 0..40u64 {
        let samples = resting_imu_seeded(cfg, 1000, seed);
        for axis in 0..3 {
            let mean = samples.iter().map(|s| s.1[axis]).sum::<f64>() / samples.len() as f64;
            offsets.push(mean - if axis == 2 { 9.81 } else { 0.0 });
        }
    }
    let mean = offsets.iter().sum::<f64>() / offsets.len() as f64;
    let std =
        (offsets.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (offsets.len() - 1) as f64).sqrt();
    let expected = cfg.accel_initial_bias_std_mps2;
    assert!(expected > 0.0);
    assert!((std / expected - 1.0).abs() < 0.25, "turn-on bias σ {std} vs {expected}");
    assert!(mean.abs() < 0.03, "mean offset {mean}");
}

#[test]
fn imu_bias_walk_matches_density_times_root_dt() {
    // With the white noise off, the sample-to-sample change is the bias-walk increment.
    let cfg = ImuConfig {
        gyro_noise_density_radps_rthz: 0.0,
        accel_noise_density_mps2_rthz: 0.0,
        ..Default::default()
    };
    let samples = resting_imu(cfg, 20_000);
    let dt = 1.0 / cfg.timing.rate_hz;
    let gyro_expected = cfg.gyro_bias_walk_radps2_rthz * dt.sqrt();
    let accel_expected = cfg.accel_bias_walk_mps3_rthz * dt.sqrt();
    let g: Vec<f64> = samples.iter().map(|s| s.0[0]).collect();
    let a: Vec<f64> = samples.iter().map(|s| s.1[0]).collect();
    // white_std divides by √2; a pure walk's increments have σ_walk, so scale back.
    let (gs, as_) = (white_std(&g) * 2f64.sqrt(), white_std(&a) * 2f64.sqrt());
    assert!((gs / gyro_expected - 1.0).abs() < 0.05, "gyro walk {gs} vs {gyro_expected}");
    assert!((as_ / accel_expected - 1.0).abs() < 0.05, "accel walk {as_} vs {accel_expected}");
}
