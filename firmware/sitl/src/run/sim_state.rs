//! SIM_STATE: the simulator's truth on the wire, as PX4's and ArduPilot's SITLs stream it, so a
//! ground station or a test can compare the vehicle's estimate (ODOMETRY, LOCAL_POSITION_NED) with
//! what really happened. It is the SITL host's message, not the firmware's: the vehicle never sees
//! the truth (unless the `truth` estimator is selected).

use cyb_core::frames::{Attitude, Vec3};
use cyb_core::geodesy::LocalEnu;
use cyb_protocol::MavMessage;
use cyb_protocol::dialect::SIM_STATE_DATA;
use cyb_protocol::ned::{Frd, quaternion_ned_frd};
use cyb_sim::Simulator;

/// SIM_STATE of the simulator now: attitude FRD→NED, WGS-84 position (1e-7° integers and metres
/// above the ellipsoid), NED velocity, body specific force and rates (FRD).
pub fn sim_state(sim: &Simulator) -> MavMessage {
    let t = sim.truth_f64();
    let frame = LocalEnu::new(sim.config().sensors.gnss.origin);
    let p = t.position_m;
    let llh = frame.to_llh([p.x, p.y, p.z]);
    let att = Attitude(t.attitude.cast::<f32>());
    let q = quaternion_ned_frd(&att);
    let (roll, pitch, yaw) = {
        let uq = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
        uq.euler_angles()
    };
    let v = t.velocity_mps;
    let f = Frd::from_body(&Vec3::from_raw(t.specific_force_body_mps2.cast::<f32>())).0;
    let w = Frd::from_body(&Vec3::from_raw(t.body_rate_radps.cast::<f32>())).0;
    MavMessage::SIM_STATE(SIM_STATE_DATA {
        q1: q[0],
        q2: q[1],
        q3: q[2],
        q4: q[3],
        roll,
        pitch,
        yaw,
        xacc: f[0],
        yacc: f[1],
        zacc: f[2],
        xgyro: w[0],
        ygyro: w[1],
        zgyro: w[2],
        lat: llh.lat_deg() as f32,
        lon: llh.lon_deg() as f32,
        alt: llh.alt_m as f32,
        std_dev_horz: 0.0,
        std_dev_vert: 0.0,
        vn: v.y as f32,
        ve: v.x as f32,
        vd: -v.z as f32,
        lat_int: (llh.lat_deg() * 1e7).round() as i32,
        lon_int: (llh.lon_deg() * 1e7).round() as i32,
    })
}
