//! [`Session`]: the firmware's answer to each [`Request`] (the order is in `cyb_pil_protocol`).
//!
//! It holds the parameter values staged, the vehicle once configured (the flight stack inside the
//! endpoint's `Vehicle`, with the parameter table it was built from, so the MAVLink endpoint of the
//! [`GroundLink`] can read and set it), and the trajectory being assembled. A refused request
//! changes none of them.
//!
//! A `Step` runs the ground link's receive, the table's application (a parameter a ground station
//! set lands before the tick, as `Vehicle::tick` does it), `serve::step` on the stack, and the ground
//! link's poll, all at the step's time. Without a ground station the table never changes, so the
//! step is the bare stack's.

use crate::ground_link::GroundLink;
use cyb_core::estimation::Eskf;
use cyb_core::scheduler::{FlightStack, StackConfig};
use cyb_core::time::TimeUs;
use cyb_core::trajectory::{PiecewisePolynomial, PolySegment};
use cyb_core::variants::{EstimatorKind, EstimatorVariant};
use cyb_core::vehicle::VehicleParams;
use cyb_endpoint::Vehicle;
use cyb_params::{ParamId, ParamTable, StagedValues};
use cyb_pil_protocol::{MAX_FRAME_BYTES, Refusal, Reply, Request, VERSION, serve};

/// The firmware's state between requests (module docs).
pub struct Session {
    staged: StagedValues,
    vehicle: Option<Vehicle>,
    trajectory: PiecewisePolynomial,
}

impl Session {
    /// Nothing staged, no vehicle, an empty trajectory.
    pub fn new() -> Self {
        Self { staged: StagedValues::default(), vehicle: None, trajectory: PiecewisePolynomial::new() }
    }

    /// Acts on `request`; the reply says what came of it. A `Step` also serves `ground`.
    pub fn handle(&mut self, request: &Request, ground: &mut GroundLink) -> Reply {
        match self.try_handle(request, ground) {
            Ok(reply) => reply,
            Err(refusal) => Reply::Refused(refusal),
        }
    }

    fn try_handle(&mut self, request: &Request, ground: &mut GroundLink) -> Result<Reply, Refusal> {
        match request {
            Request::Hello => Ok(Reply::Hello { version: VERSION, max_frame_bytes: MAX_FRAME_BYTES as u16 }),
            Request::StageParams(values) => {
                let mut staged = self.staged.clone();
                for v in values {
                    let id =
                        ParamId::from_index(usize::from(v.index)).ok_or(Refusal::UnknownParam(v.index))?;
                    staged.stage(id, v.value).map_err(|_| Refusal::BadValue(v.index))?;
                }
                self.staged = staged;
                Ok(Reply::Ack)
            }
            Request::Configure { emulate_solve_delay } => {
                self.vehicle = Some(self.build(*emulate_solve_delay)?);
                self.staged = StagedValues::default();
                Ok(Reply::Ack)
            }
            Request::ClearTrajectory => {
                self.trajectory.clear();
                Ok(Reply::Ack)
            }
            Request::PushSegment(s) => {
                let index = self.trajectory.len() as u16;
                let segment = PolySegment { duration_s: s.duration_s, coeffs: s.coeffs };
                self.trajectory.try_push(segment).map_err(|_| Refusal::Segment(index))?;
                Ok(Reply::Ack)
            }
            Request::LoadTrajectory => {
                let vehicle = self.vehicle.as_mut().ok_or(Refusal::NotConfigured)?;
                vehicle.stack_mut().load_trajectory(&self.trajectory).map_err(|_| Refusal::Trajectory)?;
                Ok(Reply::Ack)
            }
            Request::Step(step) => {
                let vehicle = self.vehicle.as_mut().ok_or(Refusal::NotConfigured)?;
                let now = TimeUs(step.time_us);
                ground.receive(now, vehicle);
                // A refusal stays in the vehicle until the endpoint's poll says it.
                let _ = vehicle.apply_params();
                let reply = serve::step(vehicle.stack_mut(), step);
                ground.poll(now, vehicle);
                Ok(Reply::Stepped(reply))
            }
            Request::Summary => {
                let vehicle = self.vehicle.as_ref().ok_or(Refusal::NotConfigured)?;
                Ok(Reply::Summary(serve::summary(vehicle.stack())))
            }
        }
    }

    /// The vehicle the reference vehicle's table with the staged values gives, as the host's SITL
    /// builds it: the table's selection and stack configuration over the fly mode's base, and an
    /// ESKF of the table's configuration when the ESKF is selected. Later parameter sets are laid
    /// over the same base.
    fn build(&self, emulate_solve_delay: bool) -> Result<Vehicle, Refusal> {
        let vehicle = VehicleParams::reference();
        let mut table = ParamTable::new(&vehicle);
        table
            .commit(&self.staged)
            .map_err(|c| Refusal::Conflict(c.blamed().map_or(u16::MAX, |id| id.index() as u16)))?;
        let snap = table.snapshot();
        let base = StackConfig { emulate_solve_delay, ..StackConfig::default() };
        let config = snap.stack_config_over(base).map_err(|_| Refusal::Stack)?;
        let selection = snap.selection();
        let mut stack = FlightStack::new(vehicle, config, selection).map_err(|_| Refusal::Stack)?;
        if selection.estimator == EstimatorKind::Eskf {
            // A fresh stack is disarmed, so this is not refused.
            let _ = stack.set_estimator(EstimatorVariant::Eskf(Eskf::new(snap.eskf_config())));
        }
        Ok(Vehicle::from_stack(stack, table, base))
    }
}
