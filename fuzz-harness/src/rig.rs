//! The vehicle a target drives: the real [`Vehicle`] and [`Endpoint`] as the SITL builds them, on
//! the truth estimator (so it can arm without a sensor feed), resting on the floor.

use cyb_core::time::{DurationUs, TimeUs};
use cyb_core::types::VehicleState;
use cyb_core::variants::EstimatorKind;
use cyb_core::vehicle::VehicleParams;
use cyb_endpoint::{Endpoint, EndpointConfig, Vehicle};
use cyb_params::{ParamId, ParamTable};
use cyb_protocol::dialect::{COMMAND_LONG_DATA, MavCmd};
use cyb_protocol::{MavHeader, MavMessage};

/// A COMMAND_LONG to the rig's vehicle (system 1, component 1).
pub fn command_long(command: MavCmd, p: [f32; 7], confirmation: u8) -> MavMessage {
    MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
        param1: p[0],
        param2: p[1],
        param3: p[2],
        param4: p[3],
        param5: p[4],
        param6: p[5],
        param7: p[6],
        command,
        target_system: 1,
        target_component: 1,
        confirmation,
    })
}

/// The ground station's address in every target.
pub const GCS: MavHeader = MavHeader { system_id: 255, component_id: 190, sequence: 0 };

/// One tick of the rig [µs] (the SITL's physics period, 1 kHz).
pub const TICK_US: u64 = 1000;

/// A vehicle and its endpoint at a time, with everything they sent.
pub struct Rig {
    /// The endpoint.
    pub endpoint: Endpoint,
    /// The vehicle.
    pub vehicle: Vehicle,
    /// Now.
    pub now: TimeUs,
    /// Every message sent since the last [`Rig::take_sent`].
    pub sent: Vec<MavMessage>,
}

impl Default for Rig {
    fn default() -> Self {
        Self::new()
    }
}

impl Rig {
    /// A disarmed vehicle on the reference airframe and the truth estimator at t = 0.
    pub fn new() -> Self {
        let params = VehicleParams::reference();
        let mut table = ParamTable::new(&params);
        let truth = EstimatorKind::ALL.iter().position(|k| *k == EstimatorKind::Truth).unwrap_or(0);
        table.set(ParamId::CtlEstimator, truth as f32).expect("the truth estimator is a valid choice");
        let vehicle = Vehicle::new(params, table).expect("the reference vehicle builds");
        let mut rig = Self {
            endpoint: Endpoint::new(EndpointConfig::default()),
            vehicle,
            now: TimeUs(0),
            sent: Vec::new(),
        };
        rig.feed_truth();
        rig
    }

    /// The vehicle's state as the truth estimator sees it: at rest on the floor.
    fn feed_truth(&mut self) {
        let s = VehicleState { time: self.now, ..VehicleState::default() };
        self.vehicle.stack_mut().on_ground_truth(&s);
    }

    /// Hands `msg` from `header` to the endpoint.
    pub fn handle(&mut self, header: &MavHeader, msg: &MavMessage) {
        let sent = &mut self.sent;
        self.endpoint.handle(self.now, header, msg, &mut self.vehicle, &mut |m| sent.push(m.clone()));
    }

    /// Runs `ticks` ticks: truth, [`Vehicle::tick`], [`Endpoint::poll`], as the SITL's loop does.
    pub fn run_ticks(&mut self, ticks: u32) {
        for _ in 0..ticks {
            self.now = self.now + DurationUs(TICK_US as i64);
            self.feed_truth();
            self.vehicle.tick(self.now);
            let sent = &mut self.sent;
            self.endpoint.poll(self.now, &mut self.vehicle, &mut |m| sent.push(m.clone()));
        }
    }

    /// Jumps the clock by `us` without ticking (a stalled host), then ticks once.
    pub fn jump(&mut self, us: u64) {
        self.now = TimeUs(self.now.0.saturating_add(us));
        self.run_ticks(1);
    }

    /// Everything sent since the last call.
    pub fn take_sent(&mut self) -> Vec<MavMessage> {
        core::mem::take(&mut self.sent)
    }
}
