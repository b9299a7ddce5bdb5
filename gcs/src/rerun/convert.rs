//! MAVLink telemetry → Rerun archetypes, on the entities of [`layout`](super::layout): the one
//! mapping behind both `cyb log rerun` and `cyb tui --rerun`.
//!
//! | message | entity | archetype |
//! |---|---|---|
//! | LOCAL_POSITION_NED + the latest ATTITUDE_QUATERNION | `world/vehicle` | Transform3D (ENU ← FLU) |
//! | the same | `world/path/executed` | LineStrips3D coloured by speed ([`PathStrip`]) |
//! | LOCAL_POSITION_NED | `plots/speed_mps` | Scalars, `|v|` |
//! | POSITION_TARGET_LOCAL_NED | `world/reference`, `world/path/reference` | Points3D, LineStrips3D |
//! | CYB_CONTROLLER_STATUS | `plots/tracking_error_m`, `plots/solve_time_us`, `plots/iterations` | Scalars |
//! | ACTUATOR_OUTPUT_STATUS | `plots/motor_command/i` for each active output | Scalars |
//! | STATUSTEXT | `log` | TextLog |
//! | an accepted upload's plan | `world/path/plan` | LineStrips3D |
//!
//! Positions and attitudes go through the flight log's own decoder ([`Decoder`]), so the
//! recording's frames are the MCAP channels' frames: NED `[n, e, d]` → ENU `[e, n, −d]`, the
//! attitude body FLU → world ENU. A pose waits for the first attitude; non-finite values are
//! left out. The path strips are logged again at most every [`STRIP_PERIOD_NS`] of log time (and
//! by [`Converter::finish`]), each time whole, so scrubbing shows the path flown up to then.

use super::layout as at;
use super::path_strip::PathStrip;
use ::rerun::{
    Arrows3D, Boxes3D, Color, LineStrips3D, Points3D, Quaternion, RecordingStream, RecordingStreamResult,
    Scalars, TextLog, Transform3D, ViewCoordinates,
};
use cyb_flightlog::decode::{Decoded, Decoder, status_text};
use cyb_flightlog::topics;
use cyb_protocol::MavMessage;
use cyb_protocol::dialect::MavSeverity;

/// The path strips are logged again after this much log time [ns].
pub const STRIP_PERIOD_NS: u64 = 500_000_000;
/// Line width of the paths [m].
const PATH_RADIUS_M: f32 = 0.01;
/// The plan's colour.
const PLAN_COLOUR: [u8; 3] = [120, 120, 255];
/// The reference's colour.
const REFERENCE_COLOUR: [u8; 3] = [255, 170, 0];

/// The converter's memory between messages (module docs).
#[derive(Debug, Default)]
pub struct Converter {
    decoder: Decoder,
    first_ns: Option<u64>,
    speed_mps: f32,
    executed: PathStrip,
    reference: PathStrip,
    strips_changed: bool,
    strips_logged_ns: Option<u64>,
    poses: u64,
}

fn colour([r, g, b]: [u8; 3]) -> Color {
    Color::from_rgb(r, g, b)
}

impl Converter {
    /// Logs what does not change: the world's axes (ENU, Z up) and the vehicle's box and arrows.
    /// The SDK's own `log_time` (the time of the logging call) is turned off: ours, of the same
    /// name, is the message's arrival.
    pub fn start(&mut self, rec: &RecordingStream) -> RecordingStreamResult<()> {
        rec.set_log_time_enabled(false);
        rec.log_static(at::WORLD, &ViewCoordinates::RIGHT_HAND_Z_UP())?;
        rec.log_static(
            at::VEHICLE_BODY,
            &Boxes3D::from_half_sizes([at::BODY_HALF_SIZE_M]).with_colors([colour([200, 200, 200])]),
        )?;
        let l = at::AXIS_LENGTH_M;
        rec.log_static(
            at::VEHICLE_AXES,
            &Arrows3D::from_vectors([[l, 0.0, 0.0], [0.0, l, 0.0], [0.0, 0.0, l]]).with_colors([
                colour([255, 0, 0]),
                colour([0, 255, 0]),
                colour([0, 0, 255]),
            ]),
        )
    }

    /// Poses logged so far (rows of `world/vehicle`).
    pub fn poses(&self) -> u64 {
        self.poses
    }

    /// Sets both timelines to `log_time_ns` for what is logged next.
    fn at(&mut self, rec: &RecordingStream, log_time_ns: u64) {
        let first = *self.first_ns.get_or_insert(log_time_ns);
        rec.set_timestamp_nanos_since_epoch(at::LOG_TIME, i64::try_from(log_time_ns).unwrap_or(i64::MAX));
        rec.set_duration_secs(at::FLIGHT_TIME, log_time_ns.saturating_sub(first) as f64 * 1e-9);
    }

    /// Logs `message`, received at `log_time_ns` [ns since the Unix epoch] (module docs' table).
    pub fn message(
        &mut self,
        rec: &RecordingStream,
        log_time_ns: u64,
        message: &MavMessage,
    ) -> RecordingStreamResult<()> {
        self.at(rec, log_time_ns);
        match message {
            MavMessage::LOCAL_POSITION_NED(p) => {
                let v = p.vx.hypot(p.vy).hypot(p.vz);
                if v.is_finite() {
                    self.speed_mps = v;
                    rec.log(at::SPEED, &Scalars::single(f64::from(v)))?;
                }
            }
            MavMessage::CYB_CONTROLLER_STATUS(c) => {
                if c.tracking_error.is_finite() {
                    rec.log(at::TRACKING_ERROR, &Scalars::single(f64::from(c.tracking_error)))?;
                }
                if c.solve_time_us > 0 {
                    rec.log(at::SOLVE_TIME, &Scalars::single(f64::from(c.solve_time_us)))?;
                }
                rec.log(at::ITERATIONS, &Scalars::single(f64::from(c.iterations)))?;
            }
            MavMessage::ACTUATOR_OUTPUT_STATUS(a) => {
                for (i, &command) in a.actuator.iter().enumerate() {
                    if a.active & (1 << i) != 0 && command.is_finite() {
                        rec.log(at::motor_command(i), &Scalars::single(f64::from(command)))?;
                    }
                }
            }
            MavMessage::STATUSTEXT(m) => {
                rec.log(at::LOG, &TextLog::new(status_text(m)).with_level(level(m.severity)))?;
            }
            _ => {}
        }
        for d in self.decoder.decode(log_time_ns, message) {
            let Decoded::Pose { topic, pose } = d else { continue };
            let Some(p) = pose.pose.and_then(|p| p.position.zip(p.orientation)) else { continue };
            let (v, q) = p;
            let position = [v.x, v.y, v.z].map(|x| x as f32);
            if topic == topics::POSE {
                let rotation = Quaternion::from_xyzw([q.x, q.y, q.z, q.w].map(|x| x as f32));
                rec.log(at::VEHICLE, &Transform3D::from_translation_rotation(position, rotation))?;
                self.poses += 1;
                self.strips_changed |= self.executed.push(position, self.speed_mps);
            } else if topic == topics::REFERENCE {
                rec.log(
                    at::REFERENCE,
                    &Points3D::new([position]).with_colors([colour(REFERENCE_COLOUR)]).with_radii([0.03]),
                )?;
                self.strips_changed |= self.reference.push(position, 0.0);
            }
        }
        let due = self.strips_logged_ns.is_none_or(|t| log_time_ns.saturating_sub(t) >= STRIP_PERIOD_NS);
        if self.strips_changed && due {
            self.log_strips(rec, log_time_ns)?;
        }
        Ok(())
    }

    /// Logs the planned path of an accepted upload, `points_enu_m` in `world` (ENU) [m].
    pub fn plan(
        &mut self,
        rec: &RecordingStream,
        log_time_ns: u64,
        points_enu_m: &[[f64; 3]],
    ) -> RecordingStreamResult<()> {
        self.at(rec, log_time_ns);
        let points: Vec<[f32; 3]> = points_enu_m
            .iter()
            .map(|p| p.map(|x| x as f32))
            .filter(|p| p.iter().all(|x| x.is_finite()))
            .collect();
        rec.log(
            at::PLAN_PATH,
            &LineStrips3D::new([points]).with_colors([colour(PLAN_COLOUR)]).with_radii([PATH_RADIUS_M]),
        )
    }

    /// Logs the path strips as they are at `log_time_ns`.
    fn log_strips(&mut self, rec: &RecordingStream, log_time_ns: u64) -> RecordingStreamResult<()> {
        let (segments, colours) = self.executed.coloured_segments();
        if !segments.is_empty() {
            rec.log(
                at::EXECUTED_PATH,
                &LineStrips3D::new(segments)
                    .with_colors(colours.into_iter().map(colour))
                    .with_radii([PATH_RADIUS_M]),
            )?;
        }
        if self.reference.len() > 1 {
            rec.log(
                at::REFERENCE_PATH,
                &LineStrips3D::new([self.reference.points()])
                    .with_colors([colour(REFERENCE_COLOUR)])
                    .with_radii([PATH_RADIUS_M / 2.0]),
            )?;
        }
        self.strips_changed = false;
        self.strips_logged_ns = Some(log_time_ns);
        Ok(())
    }

    /// Logs the path strips whole at `log_time_ns`, the end (what changed since they were last
    /// logged).
    pub fn finish(&mut self, rec: &RecordingStream, log_time_ns: u64) -> RecordingStreamResult<()> {
        if self.strips_changed {
            self.at(rec, log_time_ns);
            self.log_strips(rec, log_time_ns)?;
        }
        Ok(())
    }
}

/// A MAVLink severity as a Rerun log level.
fn level(severity: MavSeverity) -> &'static str {
    use ::rerun::components::TextLogLevel as L;
    use MavSeverity as S;
    match severity {
        S::MAV_SEVERITY_EMERGENCY | S::MAV_SEVERITY_ALERT | S::MAV_SEVERITY_CRITICAL => L::CRITICAL,
        S::MAV_SEVERITY_ERROR => L::ERROR,
        S::MAV_SEVERITY_WARNING => L::WARN,
        S::MAV_SEVERITY_NOTICE | S::MAV_SEVERITY_INFO => L::INFO,
        S::MAV_SEVERITY_DEBUG => L::DEBUG,
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_pinned_version_is_the_sdk_linked_in() {
        let v = ::rerun::build_info().version;
        assert_eq!(v.to_string(), super::at::RERUN_VERSION);
    }
}
