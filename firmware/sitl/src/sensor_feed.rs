//! The simulator's sensors into the flight stack, one physics step at a time: IMU, barometer,
//! magnetometer, rotor feedback, battery monitor, MoCap odometry, and GNSS fixes through the core's GNSS adapter
//! (anchored at the simulator's origin, so the two worlds coincide). With the `truth` estimator the
//! simulator's true state and IMU biases go in as well.

use cyb_core::frames::Vec3;
use cyb_core::scheduler::FlightStack;
use cyb_core::sensors::GnssAdapter;
use cyb_core::types::{ImuBias, Odometry, VehicleState};
use cyb_pil_protocol::Sample;
use cyb_sim::{SensorEvent, SensorEvents, Simulator};

/// The feed (module docs).
pub struct SensorFeed {
    events: SensorEvents,
    gnss: GnssAdapter,
    /// GNSS fixes the adapter refused.
    pub gnss_rejected: u32,
}

impl SensorFeed {
    /// A feed for `sim`.
    pub fn new(sim: &Simulator) -> Self {
        Self {
            events: SensorEvents::new(),
            gnss: GnssAdapter::new(Some(sim.config().sensors.gnss.origin)),
            gnss_rejected: 0,
        }
    }

    /// Appends the samples due at the simulator's current time to `out`, in the order the
    /// simulator produced them, GNSS fixes converted to odometry (the flight loop's input, which
    /// the SITL and the PIL stacks take alike).
    pub fn samples(&mut self, sim: &mut Simulator, out: &mut Vec<Sample>) {
        let now = sim.time();
        self.events.clear();
        sim.poll_sensors(&mut self.events);
        for ev in self.events.iter() {
            out.push(match ev {
                SensorEvent::Imu(s) => Sample::imu(s, now),
                SensorEvent::Baro(s) => Sample::baro(s, now),
                SensorEvent::Mag(s) => Sample::mag(s, now),
                SensorEvent::RotorFeedback(s) => Sample::rotors(s, now),
                SensorEvent::Battery(s) => Sample::battery(s, now),
                SensorEvent::Odometry(s) => Sample::odometry(s, now),
                SensorEvent::Gnss(fix) => match self.gnss.convert(fix) {
                    Ok(odom) => Sample::odometry(&odom, now),
                    Err(_) => {
                        self.gnss_rejected = self.gnss_rejected.saturating_add(1);
                        continue;
                    }
                },
            });
        }
    }

    /// Delivers the samples due at the simulator's current time. Position fixes go through
    /// `on_fix` (which may drop or alter them, for fault injection).
    pub fn feed(
        &mut self,
        sim: &mut Simulator,
        stack: &mut FlightStack,
        mut on_fix: impl FnMut(&mut FlightStack, &Odometry),
    ) {
        self.events.clear();
        sim.poll_sensors(&mut self.events);
        for ev in self.events.iter() {
            match ev {
                SensorEvent::Imu(s) => stack.on_imu(s),
                SensorEvent::Baro(s) => stack.on_baro(s),
                SensorEvent::Mag(s) => stack.on_mag(s),
                SensorEvent::RotorFeedback(s) => stack.on_rotor_feedback(s),
                SensorEvent::Battery(s) => stack.on_battery(s),
                SensorEvent::Odometry(s) => on_fix(stack, s),
                SensorEvent::Gnss(fix) => match self.gnss.convert(fix) {
                    Ok(odom) => on_fix(stack, &odom),
                    Err(_) => self.gnss_rejected = self.gnss_rejected.saturating_add(1),
                },
            }
        }
    }
}

/// The `truth` estimator's input: the simulator's state (`truth`, possibly perturbed) and IMU
/// biases, as one sample delivered now.
pub fn truth_sample(sim: &Simulator, truth: &VehicleState) -> Sample {
    let imu = sim.sensors().imu().model();
    let bias = ImuBias {
        gyro_radps: Vec3::from_raw(imu.gyro_bias_radps().map(|c| c as f32)),
        accel_mps2: Vec3::from_raw(imu.accel_bias_mps2().map(|c| c as f32)),
    };
    Sample::truth(truth, &bias, sim.time())
}

/// Hands the `truth` estimator the simulator's state (`truth`, possibly perturbed) and IMU biases.
pub fn feed_truth(sim: &Simulator, stack: &mut FlightStack, truth: &VehicleState) {
    stack.on_ground_truth(truth);
    let imu = sim.sensors().imu().model();
    // The simulator's biases are always finite, so this is always applied.
    let _ = stack.on_ground_truth_imu_bias(&ImuBias {
        gyro_radps: Vec3::from_raw(imu.gyro_bias_radps().map(|c| c as f32)),
        accel_mps2: Vec3::from_raw(imu.accel_bias_mps2().map(|c| c as f32)),
    });
}
