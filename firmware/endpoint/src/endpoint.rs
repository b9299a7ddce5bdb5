//! [`Endpoint`]: the vehicle's MAVLink side, sans-IO. The host pushes each received message into
//! [`Endpoint::handle`] and calls [`Endpoint::poll`] every tick; both hand the messages to send to
//! a sink, which the host encodes (one sequence for all links) and writes to every link.
//!
//! Services: heartbeat (1 Hz), AUTOPILOT_VERSION on request, SYS_STATUS, STATUSTEXT for every
//! refusal, the parameter protocol ([`crate::services::params`]), commands with COMMAND_ACK
//! ([`Endpoint::command`]), telemetry streams ([`crate::services::streams`]) and the trajectory
//! upload ([`crate::services::upload`]). Once a signing key is provisioned, every frame passes
//! [`crate::services::signing`] first.

mod transaction;
#[cfg(test)]
mod transaction_tests;

use crate::modes;
use crate::services::command_cache::CommandCache;
use crate::services::external_pose::{self, PoseRefusal};
use crate::services::param_transaction::ParamTransaction;
use crate::services::params::{ParamList, value_of};
use crate::services::signing::{Signing, SigningPolicy};
use crate::services::status_text::{StatusTexts, text};
use crate::services::streams::{IntervalRefused, Streams};
use crate::services::upload::{NO_SEGMENT, Peer, UploadConfig, UploadEvent, UploadReceiver};
use crate::telemetry::{self, LoadedInfo};
use crate::vehicle::{Applied, Vehicle};
use cyb_core::supervisor::{FailsafeAction, FlightMode};
use cyb_core::time::TimeUs;
use cyb_core::trajectory::feasibility::first_discontinuity;
use cyb_core::variants::{InnerKind, OuterKind};
use cyb_params::{ParamId, SetRefused};
use cyb_protocol::conventions::{FORCE_DISARM_MAGIC, param_name};
use cyb_protocol::dialect::*;
use cyb_protocol::framing::Frame;
use cyb_protocol::signing::Rejected;
use cyb_protocol::{MavHeader, MavMessage, Message, MessageData};

/// Longest heartbeat interval a SET_MESSAGE_INTERVAL may ask for [µs].
pub const HEARTBEAT_MAX_INTERVAL_US: f32 = 5e6;

/// How long after its last failed outer step a fallback counts as one episode [µs]: within it, the
/// reason stays in CYB_CONTROLLER_STATUS and no new STATUSTEXT is said.
pub const FALLBACK_HOLD_US: u64 = 1_000_000;

/// A message id from a command parameter: finite, whole and within MAVLink 2's 24 bits.
fn message_id(p: f32) -> Option<u32> {
    (p.is_finite() && (0.0..16_777_216.0).contains(&p) && libm::truncf(p) == p).then_some(p as u32)
}

/// Samples of an uploaded trajectory's feasibility check per poll (1 kHz): a 128-segment upload of
/// a minute is checked in about 30 ms, without holding up any tick.
pub const CHECK_SAMPLES_PER_POLL: usize = 200;

/// The endpoint's identity and pacing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EndpointConfig {
    /// Our system id.
    pub system_id: u8,
    /// Our component id.
    pub component_id: u8,
    /// Interval between PARAM_VALUEs of a full download [µs].
    pub param_list_interval_us: u64,
    /// Upload timing.
    pub upload: UploadConfig,
    /// Which unsigned frames a vehicle with a signing key still takes.
    pub signing_policy: SigningPolicy,
}

impl Default for EndpointConfig {
    fn default() -> Self {
        Self {
            system_id: 1,
            component_id: 1,
            param_list_interval_us: 250,
            upload: UploadConfig::default(),
            signing_policy: SigningPolicy::default(),
        }
    }
}

/// The streams and their default intervals [µs] (0 = off until requested).
pub const DEFAULT_STREAMS: [(u32, u64); 15] = [
    (HEARTBEAT_DATA::ID, 1_000_000),
    (SYS_STATUS_DATA::ID, 1_000_000),
    (BATTERY_STATUS_DATA::ID, 500_000),
    (EXTENDED_SYS_STATE_DATA::ID, 1_000_000),
    (CURRENT_MODE_DATA::ID, 1_000_000),
    (ATTITUDE_QUATERNION_DATA::ID, 20_000),
    (LOCAL_POSITION_NED_DATA::ID, 33_333),
    (ODOMETRY_DATA::ID, 33_333),
    (POSITION_TARGET_LOCAL_NED_DATA::ID, 33_333),
    (HIGHRES_IMU_DATA::ID, 20_000),
    (ESC_STATUS_DATA::ID, 100_000),
    (ACTUATOR_OUTPUT_STATUS_DATA::ID, 100_000),
    (CYB_CONTROLLER_STATUS_DATA::ID, 50_000),
    (CYB_ESTIMATOR_STATUS_DATA::ID, 200_000),
    (CYB_TRAJECTORY_PROGRESS_DATA::ID, 200_000),
];

/// Counters of what the endpoint did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EndpointCounters {
    /// Messages handled.
    pub handled: u32,
    /// Messages for another system or component.
    pub not_for_us: u32,
    /// Commands answered from the repeat cache.
    pub repeated_commands: u32,
    /// Parameter sets refused.
    pub param_refusals: u32,
    /// Uploads accepted.
    pub uploads_accepted: u32,
    /// Frames refused by signing (unsigned changes, bad signatures, replays; details in
    /// [`Signing::counters`]).
    pub refused_unauthenticated: u32,
    /// External position fixes (ODOMETRY, ATT_POS_MOCAP) handed to the estimator.
    pub external_fixes: u32,
    /// External position fixes refused (`services::external_pose`).
    pub external_fixes_refused: u32,
}

/// The vehicle's MAVLink endpoint (module docs).
pub struct Endpoint {
    config: EndpointConfig,
    streams: Streams,
    param_list: ParamList,
    upload: UploadReceiver,
    texts: StatusTexts,
    commands: CommandCache,
    transaction: ParamTransaction,
    loaded: LoadedInfo,
    last_mode: FlightMode,
    last_fallbacks: u32,
    last_outer_faults: [u32; 5],
    last_fallback_at: Option<TimeUs>,
    /// Why the last external fix was refused, while they keep being refused (said once).
    pose_refusal: Option<PoseRefusal>,
    fallback: CybFallbackReason,
    last_selection: Option<(OuterKind, InnerKind)>,
    pending: heapless::Deque<u32, 8>,
    counters: EndpointCounters,
    signing: Signing,
}

type Out<'a> = &'a mut dyn FnMut(&MavMessage);

impl Endpoint {
    /// An endpoint with `config`.
    pub fn new(config: EndpointConfig) -> Self {
        Self {
            config,
            streams: Streams::new(&DEFAULT_STREAMS),
            param_list: ParamList::new(config.param_list_interval_us),
            upload: UploadReceiver::new(config.upload),
            texts: StatusTexts::default(),
            commands: CommandCache::default(),
            transaction: ParamTransaction::default(),
            loaded: LoadedInfo::default(),
            last_mode: FlightMode::Disarmed,
            last_fallbacks: 0,
            last_outer_faults: [0; 5],
            last_fallback_at: None,
            pose_refusal: None,
            fallback: CybFallbackReason::CYB_FALLBACK_REASON_NONE,
            last_selection: None,
            pending: heapless::Deque::new(),
            counters: EndpointCounters::default(),
            signing: Signing::new(config.signing_policy),
        }
    }

    /// What the endpoint did so far.
    pub fn counters(&self) -> EndpointCounters {
        self.counters
    }

    /// The signing state: the key, the clock, what was refused.
    pub fn signing(&self) -> &Signing {
        &self.signing
    }

    /// The signing state, to provision a stored key at boot, advance the clock, or take a key
    /// change to store.
    pub fn signing_mut(&mut self) -> &mut Signing {
        &mut self.signing
    }

    /// Queues a STATUSTEXT.
    pub fn say(&mut self, severity: MavSeverity, args: core::fmt::Arguments<'_>) {
        self.texts.push(severity, text(args));
    }

    /// Sets a stream's interval from the host, as a SET_MESSAGE_INTERVAL would (−1 stops it, 0
    /// restores its default, else 1000 µs to 100 s), without a reply. The PIL firmware sends its
    /// heartbeat faster this way, because its sim time runs slower than a ground station's clock.
    pub fn set_stream_interval(
        &mut self,
        now: TimeUs,
        message_id: u32,
        interval_us: f32,
    ) -> Result<(), IntervalRefused> {
        self.streams.set_interval(now, message_id, interval_us)
    }

    fn for_us(&self, system: u8, component: u8) -> bool {
        (system == 0 || system == self.config.system_id)
            && (component == 0 || component == self.config.component_id)
    }

    /// Handles one received message without its frame: taken as unsigned, so once a key is set
    /// only reads pass (the policy). Hosts with the bytes use [`Endpoint::handle_frame`].
    pub fn handle(
        &mut self,
        now: TimeUs,
        header: &MavHeader,
        msg: &MavMessage,
        v: &mut Vehicle,
        out: Out<'_>,
    ) {
        self.handle_from(now, header, msg, None, false, v, out);
    }

    /// Handles one received frame: its signature is checked once a key is set. `trusted_link`:
    /// it came on a link that may provision a key (module docs of [`crate::services::signing`]).
    pub fn handle_frame(
        &mut self,
        now: TimeUs,
        frame: &Frame,
        trusted_link: bool,
        v: &mut Vehicle,
        out: Out<'_>,
    ) {
        self.handle_from(now, &frame.header, &frame.message, Some(frame.raw_bytes()), trusted_link, v, out);
    }

    #[allow(clippy::too_many_arguments)]
    fn handle_from(
        &mut self,
        now: TimeUs,
        header: &MavHeader,
        msg: &MavMessage,
        raw: Option<&[u8]>,
        trusted_link: bool,
        v: &mut Vehicle,
        out: Out<'_>,
    ) {
        if let (Some(s), c) = (msg.target_system_id(), msg.target_component_id())
            && !self.for_us(s, c.unwrap_or(0))
        {
            self.counters.not_for_us = self.counters.not_for_us.saturating_add(1);
            return;
        }
        let peer = Peer { system: header.system_id as u8, component: header.component_id };
        let admitted = match self.signing.admit(raw, header.system_id, header.component_id, msg) {
            Ok(a) => a,
            Err(why) => return self.refuse(now, peer, msg, why, v, out),
        };
        self.counters.handled = self.counters.handled.saturating_add(1);
        self.transaction.heard(now, peer);
        match msg {
            // A ground station's heartbeat keeps the link failsafe quiet (other vehicles' and
            // components' heartbeats do not); once keyed, only a signed one does, so a forged
            // heartbeat cannot keep a vehicle flying whose ground station is gone.
            MavMessage::HEARTBEAT(h)
                if h.mavtype == MavType::MAV_TYPE_GCS
                    && !matches!(admitted, crate::services::signing::Admitted::UnsignedRead) =>
            {
                v.stack_mut().on_gcs_heartbeat(now)
            }
            MavMessage::SETUP_SIGNING(m) => {
                let armed = v.stack().mode() != FlightMode::Disarmed;
                match self.signing.setup(m, admitted, trusted_link, armed) {
                    Ok(change) if change.key.is_some() => self.say(
                        MavSeverity::MAV_SEVERITY_NOTICE,
                        format_args!("signing: key set, frames signed"),
                    ),
                    Ok(_) => {
                        self.say(MavSeverity::MAV_SEVERITY_NOTICE, format_args!("signing: off (key cleared)"))
                    }
                    Err(why) => self
                        .say(MavSeverity::MAV_SEVERITY_ERROR, format_args!("SETUP_SIGNING refused: {why}")),
                }
            }
            MavMessage::PARAM_REQUEST_LIST(_) => self.param_list.start(now),
            MavMessage::PARAM_REQUEST_READ(m) => {
                let id = if m.param_index >= 0 {
                    ParamId::from_index(m.param_index as usize)
                } else {
                    ParamId::from_name(param_name(&m.param_id))
                };
                match id {
                    Some(id) => out(&MavMessage::PARAM_VALUE(value_of(v.params(), id))),
                    None => self.say(
                        MavSeverity::MAV_SEVERITY_WARNING,
                        format_args!(
                            "param read: no '{}' / index {}",
                            param_name(&m.param_id),
                            m.param_index
                        ),
                    ),
                }
            }
            MavMessage::PARAM_SET(m) if self.transaction.owned_by(peer) => {
                self.param_stage(peer, param_name(&m.param_id), m.param_value, v, out)
            }
            MavMessage::PARAM_SET(m) => self.param_set(param_name(&m.param_id), m.param_value, v, out),
            MavMessage::COMMAND_LONG(m) => {
                let p = [m.param1, m.param2, m.param3, m.param4, m.param5, m.param6, m.param7];
                self.command_with_ack(now, peer, m.command, &p, m.confirmation, v, out);
            }
            // COMMAND_INT has no confirmation field: every one is executed (the commands are
            // idempotent where it matters: arming, takeoff, hold, land and start accept a repeat).
            MavMessage::COMMAND_INT(m) => {
                let p = [m.param1, m.param2, m.param3, m.param4, m.x as f32, m.y as f32, m.z];
                self.command_with_ack(now, peer, m.command, &p, 0, v, out);
            }
            // Stock ground stations ask for the mission, fence and rally lists on connect. This
            // vehicle flies uploaded polynomials, not missions: every list is empty, said at once so
            // they do not time out and retry.
            MavMessage::MISSION_REQUEST_LIST(m) => out(&MavMessage::MISSION_COUNT(MISSION_COUNT_DATA {
                count: 0,
                target_system: peer.system,
                target_component: peer.component,
                mission_type: m.mission_type,
                opaque_id: 0,
            })),
            MavMessage::ODOMETRY(m) => self.external_fix(external_pose::from_odometry(m, now), v),
            MavMessage::ATT_POS_MOCAP(m) => self.external_fix(external_pose::from_att_pos_mocap(m, now), v),
            // TIMESYNC: a request (tc1 = 0) is answered with our clock [ns] and its own timestamp,
            // so the sender can estimate the offset and the round trip.
            MavMessage::TIMESYNC(m) if m.tc1 == 0 => out(&MavMessage::TIMESYNC(TIMESYNC_DATA {
                tc1: (now.0 as i64).saturating_mul(1000),
                ts1: m.ts1,
                target_system: peer.system,
                target_component: peer.component,
            })),
            MavMessage::CYB_TRAJECTORY_BEGIN(m) => {
                let busy = v.stack().mode() == FlightMode::Trajectory;
                let mut events = heapless::Vec::<UploadEvent, 2>::new();
                self.upload.on_begin(now, peer, m, busy, &mut |e| {
                    let _ = events.push(e);
                });
                for e in events {
                    self.upload_event(e, v, now, out);
                }
            }
            MavMessage::CYB_TRAJECTORY_SEGMENT(m) => {
                let mut events = heapless::Vec::<UploadEvent, 2>::new();
                self.upload.on_segment(now, peer, m, &mut |e| {
                    let _ = events.push(e);
                });
                for e in events {
                    self.upload_event(e, v, now, out);
                }
            }
            // Fault injection is the simulator's (the SITL host answers it before the firmware
            // sees it); the firmware itself has nothing to inject into.
            MavMessage::CYB_FAULT_INJECT(_) => out(&MavMessage::CYB_FAULT_STATUS(CYB_FAULT_STATUS_DATA {
                target_system: peer.system,
                target_component: peer.component,
                result: CybFaultResult::CYB_FAULT_RESULT_UNSUPPORTED,
                ..Default::default()
            })),
            _ => {}
        }
    }

    /// An external position fix: to the estimator, or refused, counted, and said once while the
    /// same reason repeats (a MoCap stream of the wrong frame would otherwise say it 100 times a
    /// second).
    fn external_fix(&mut self, fix: Result<cyb_core::types::Odometry, PoseRefusal>, v: &mut Vehicle) {
        match fix {
            Ok(fix) => {
                self.counters.external_fixes = self.counters.external_fixes.saturating_add(1);
                self.pose_refusal = None;
                v.stack_mut().on_odometry(&fix);
            }
            Err(why) => {
                self.counters.external_fixes_refused = self.counters.external_fixes_refused.saturating_add(1);
                if self.pose_refusal != Some(why) {
                    self.pose_refusal = Some(why);
                    self.say(MavSeverity::MAV_SEVERITY_WARNING, format_args!("external pose refused: {why}"));
                }
            }
        }
    }

    /// A frame signing refused: counted; said at most once a second (with how many were not said);
    /// a command gets a DENIED ACK and a parameter set the current value, within the reply budget.
    fn refuse(
        &mut self,
        now: TimeUs,
        peer: Peer,
        msg: &MavMessage,
        why: Rejected,
        v: &Vehicle,
        out: Out<'_>,
    ) {
        self.counters.refused_unauthenticated = self.counters.refused_unauthenticated.saturating_add(1);
        if let Some(unsaid) = self.signing.may_say_refusal(now) {
            let name = msg.message_name();
            let (s, c) = (peer.system, peer.component);
            let reason = why.reason();
            if unsaid > 0 {
                self.say(
                    MavSeverity::MAV_SEVERITY_WARNING,
                    format_args!("{name} from {s}/{c} refused: {reason}, signing on (+{unsaid} more)"),
                );
            } else {
                self.say(
                    MavSeverity::MAV_SEVERITY_WARNING,
                    format_args!("{name} from {s}/{c} refused: {reason}, signing on"),
                );
            }
        }
        if !self.signing.may_reply_to_refusal(now) {
            return;
        }
        let command = match msg {
            MavMessage::COMMAND_LONG(m) => Some(m.command),
            MavMessage::COMMAND_INT(m) => Some(m.command),
            MavMessage::PARAM_SET(m) => {
                if let Some(id) = ParamId::from_name(param_name(&m.param_id)) {
                    out(&MavMessage::PARAM_VALUE(value_of(v.params(), id)));
                }
                None
            }
            _ => None,
        };
        if let Some(command) = command {
            out(&MavMessage::COMMAND_ACK(COMMAND_ACK_DATA {
                command,
                result: MavResult::MAV_RESULT_DENIED,
                progress: 0,
                result_param2: 0,
                target_system: peer.system,
                target_component: peer.component,
            }));
        }
    }

    fn param_set(&mut self, name: &str, value: f32, v: &mut Vehicle, out: Out<'_>) {
        match v.params_mut().set_by_name(name, value) {
            Ok(outcome) => {
                if let Some(id) = ParamId::from_name(name) {
                    out(&MavMessage::PARAM_VALUE(value_of(v.params(), id)));
                    if matches!(outcome, cyb_params::SetOutcome::ChangedAtReboot { .. }) {
                        self.say(
                            MavSeverity::MAV_SEVERITY_NOTICE,
                            format_args!("{name}: takes effect after a reboot"),
                        );
                    }
                }
            }
            Err(refused) => {
                self.counters.param_refusals = self.counters.param_refusals.saturating_add(1);
                // The current value is echoed so the sender sees the set did not take.
                if let Some(id) = ParamId::from_name(name) {
                    out(&MavMessage::PARAM_VALUE(value_of(v.params(), id)));
                }
                let severity = match refused {
                    SetRefused::UnknownName(_) | SetRefused::UnknownIndex(_) => {
                        MavSeverity::MAV_SEVERITY_WARNING
                    }
                    _ => MavSeverity::MAV_SEVERITY_ERROR,
                };
                self.say(severity, format_args!("{refused}"));
            }
        }
    }

    fn upload_event(&mut self, e: UploadEvent, v: &mut Vehicle, now: TimeUs, out: Out<'_>) {
        match e {
            UploadEvent::Request { .. } | UploadEvent::Ack { .. } => self.upload_reply(e, out),
            UploadEvent::Complete { id, .. } => {
                if let Some(seg) = first_discontinuity(self.upload.staged()) {
                    self.say(
                        MavSeverity::MAV_SEVERITY_ERROR,
                        format_args!(
                            "traj {id}: seg {seg} does not join seg {} (position, velocity, acceleration or yaw jump)",
                            seg - 1
                        ),
                    );
                    self.finish_upload(
                        CybTrajectoryResult::CYB_TRAJECTORY_RESULT_INVALID,
                        seg as u16,
                        v,
                        now,
                        out,
                    );
                } else {
                    // The feasibility check runs a slice per poll (`CHECK_SAMPLES_PER_POLL`), inside
                    // the receiver's state, against the limits of now.
                    self.upload.start_check(v.feasibility_limits());
                }
            }
        }
    }

    /// Advances the feasibility check of a complete upload; loads it when it passes.
    fn check_upload(&mut self, now: TimeUs, v: &mut Vehicle, out: Out<'_>) {
        let Some((id, crc32, verdict)) = self.upload.check_step(v.stack().vehicle(), CHECK_SAMPLES_PER_POLL)
        else {
            return;
        };
        let (result, failed) = match verdict {
            Err(inf) => {
                self.say(MavSeverity::MAV_SEVERITY_ERROR, format_args!("traj {id} infeasible: {inf}"));
                (CybTrajectoryResult::CYB_TRAJECTORY_RESULT_INFEASIBLE, inf.segment as u16)
            }
            Ok(()) => match v.stack_mut().load_trajectory(self.upload.staged()) {
                Ok(()) => {
                    self.loaded = LoadedInfo { id, crc32 };
                    self.counters.uploads_accepted = self.counters.uploads_accepted.saturating_add(1);
                    (CybTrajectoryResult::CYB_TRAJECTORY_RESULT_ACCEPTED, NO_SEGMENT)
                }
                // It started flying the old one while this one was checked.
                Err(_) => (CybTrajectoryResult::CYB_TRAJECTORY_RESULT_BUSY, NO_SEGMENT),
            },
        };
        self.finish_upload(result, failed, v, now, out);
    }

    /// Sends the verdict on a complete upload, and starts it when asked to.
    fn finish_upload(
        &mut self,
        result: CybTrajectoryResult,
        failed: u16,
        v: &mut Vehicle,
        now: TimeUs,
        out: Out<'_>,
    ) {
        let start =
            self.upload.staged_flags() & CybTrajectoryFlags::CYB_TRAJECTORY_FLAGS_START_ON_ACCEPT.bits() != 0;
        if let Some(ack) = self.upload.finish(now, result, failed) {
            self.upload_reply(ack, out);
        }
        if start && result == CybTrajectoryResult::CYB_TRAJECTORY_RESULT_ACCEPTED {
            self.run_command(now, MavCmd::MAV_CMD_MISSION_START, &[0.0; 7], v, out);
        }
    }

    fn say_upload_refusal(&mut self, id: u32, result: CybTrajectoryResult, failed: u16) {
        let why = match result {
            CybTrajectoryResult::CYB_TRAJECTORY_RESULT_CRC_MISMATCH => "CRC mismatch, old trajectory kept",
            CybTrajectoryResult::CYB_TRAJECTORY_RESULT_TOO_MANY_SEGMENTS => "too many segments (max 128)",
            CybTrajectoryResult::CYB_TRAJECTORY_RESULT_BUSY => "busy: flying a trajectory",
            CybTrajectoryResult::CYB_TRAJECTORY_RESULT_INVALID => "invalid segment",
            CybTrajectoryResult::CYB_TRAJECTORY_RESULT_CANCELLED => "cancelled",
            _ => return,
        };
        if failed == NO_SEGMENT {
            self.say(MavSeverity::MAV_SEVERITY_WARNING, format_args!("traj {id}: {why}"));
        } else {
            self.say(MavSeverity::MAV_SEVERITY_WARNING, format_args!("traj {id}: {why} (seg {failed})"));
        }
    }

    /// Runs a command and acknowledges it. A retry (`confirmation` > 0) of the sender's last
    /// command, which was accepted, gets that ACK again without running twice
    /// ([`CommandCache`]).
    #[allow(clippy::too_many_arguments)]
    fn command_with_ack(
        &mut self,
        now: TimeUs,
        peer: Peer,
        cmd: MavCmd,
        p: &[f32; 7],
        confirmation: u8,
        v: &mut Vehicle,
        out: Out<'_>,
    ) {
        let sender = (peer.system, peer.component);
        let result = if confirmation > 0 && self.commands.is_retry(now, sender, cmd, p) {
            self.counters.repeated_commands = self.counters.repeated_commands.saturating_add(1);
            MavResult::MAV_RESULT_ACCEPTED
        } else {
            let r = if cmd == MavCmd::MAV_CMD_PARAM_TRANSACTION {
                self.param_transaction(now, peer, p, v)
            } else {
                self.run_command(now, cmd, p, v, out)
            };
            self.commands.remember(now, sender, cmd, p, r);
            r
        };
        out(&MavMessage::COMMAND_ACK(COMMAND_ACK_DATA {
            command: cmd,
            result,
            progress: 0,
            result_param2: 0,
            target_system: peer.system,
            target_component: peer.component,
        }));
    }

    /// Executes one command and returns its result; refusals are explained by STATUSTEXT.
    /// (GET_MESSAGE_INTERVAL and REQUEST_AUTOPILOT_CAPABILITIES are superseded by REQUEST_MESSAGE
    /// but still sent by stock ground stations, so both are served.)
    #[allow(deprecated)]
    pub fn run_command(
        &mut self,
        now: TimeUs,
        cmd: MavCmd,
        p: &[f32; 7],
        v: &mut Vehicle,
        out: Out<'_>,
    ) -> MavResult {
        use MavResult as R;
        let denied = |e: &mut Self, what: &str, why: &dyn core::fmt::Display| {
            e.say(MavSeverity::MAV_SEVERITY_WARNING, format_args!("{what} denied: {why}"));
            R::MAV_RESULT_DENIED
        };
        match cmd {
            MavCmd::MAV_CMD_COMPONENT_ARM_DISARM => {
                if p[0] > 0.5 {
                    match v.stack_mut().arm(now) {
                        Ok(()) => R::MAV_RESULT_ACCEPTED,
                        Err(r) => denied(self, "arm", &r),
                    }
                } else {
                    let force = (p[1] - FORCE_DISARM_MAGIC).abs() < 0.5;
                    match v.stack_mut().disarm(now, force) {
                        Ok(()) => R::MAV_RESULT_ACCEPTED,
                        Err(r) => denied(self, "disarm", &r),
                    }
                }
            }
            MavCmd::MAV_CMD_NAV_TAKEOFF => {
                let h = (p[6].is_finite() && p[6] > 0.0).then_some(p[6]);
                match v.stack_mut().takeoff(now, h) {
                    Ok(()) => R::MAV_RESULT_ACCEPTED,
                    Err(r) => denied(self, "takeoff", &r),
                }
            }
            MavCmd::MAV_CMD_NAV_LAND => match v.stack_mut().land(now) {
                Ok(()) => R::MAV_RESULT_ACCEPTED,
                Err(r) => denied(self, "land", &r),
            },
            MavCmd::MAV_CMD_MISSION_START => match v.stack_mut().start_trajectory(now) {
                Ok(()) => R::MAV_RESULT_ACCEPTED,
                Err(r) => denied(self, "start", &r),
            },
            MavCmd::MAV_CMD_DO_PAUSE_CONTINUE => {
                let r =
                    if p[0] < 0.5 { v.stack_mut().hold(now) } else { v.stack_mut().start_trajectory(now) };
                match r {
                    Ok(()) => R::MAV_RESULT_ACCEPTED,
                    Err(r) => denied(self, if p[0] < 0.5 { "hold" } else { "continue" }, &r),
                }
            }
            MavCmd::MAV_CMD_DO_FLIGHTTERMINATION => {
                if p[0] > 0.5 {
                    v.stack_mut().kill(now);
                    self.say(
                        MavSeverity::MAV_SEVERITY_CRITICAL,
                        format_args!("flight terminated: motors stopped"),
                    );
                }
                R::MAV_RESULT_ACCEPTED
            }
            MavCmd::MAV_CMD_DO_SET_STANDARD_MODE => {
                let Some(std) = num_traits::FromPrimitive::from_u32(p[0] as u32) else {
                    return denied(self, "mode", &"unknown standard mode");
                };
                match modes::from_standard(std) {
                    Some(m) => self.set_mode(now, m, v),
                    None => {
                        self.say(
                            MavSeverity::MAV_SEVERITY_WARNING,
                            format_args!("mode {}: not supported", p[0]),
                        );
                        R::MAV_RESULT_UNSUPPORTED
                    }
                }
            }
            MavCmd::MAV_CMD_DO_SET_MODE => match modes::from_custom(p[1] as u32) {
                Some(m) => self.set_mode(now, m, v),
                None => denied(self, "mode", &"unknown custom mode"),
            },
            MavCmd::MAV_CMD_SET_MESSAGE_INTERVAL
            | MavCmd::MAV_CMD_GET_MESSAGE_INTERVAL
            | MavCmd::MAV_CMD_REQUEST_MESSAGE
                if message_id(p[0]).is_none() =>
            {
                denied(self, "message id", &p[0])
            }
            // Ground stations drop a link without heartbeats: at most 5 s apart, never off.
            MavCmd::MAV_CMD_SET_MESSAGE_INTERVAL
                if p[0] as u32 == HEARTBEAT_DATA::ID && (p[1] < -0.5 || p[1] > HEARTBEAT_MAX_INTERVAL_US) =>
            {
                denied(self, "heartbeat interval", &"allowed 1000 us … 5 s")
            }
            MavCmd::MAV_CMD_SET_MESSAGE_INTERVAL => match self.streams.set_interval(now, p[0] as u32, p[1]) {
                Ok(()) => R::MAV_RESULT_ACCEPTED,
                Err(IntervalRefused::Unsupported) => {
                    self.say(
                        MavSeverity::MAV_SEVERITY_WARNING,
                        format_args!("msg {} is not streamed", p[0] as u32),
                    );
                    R::MAV_RESULT_UNSUPPORTED
                }
                Err(IntervalRefused::TooFast) => denied(self, "interval", &"below 1000 us"),
                Err(IntervalRefused::TooSlow) => denied(self, "interval", &"above 100 s (use -1 to stop)"),
            },
            MavCmd::MAV_CMD_GET_MESSAGE_INTERVAL => match self.streams.interval_us(p[0] as u32) {
                Some(us) => {
                    let interval_us = if us == 0 { -1 } else { us.min(i32::MAX as u64) as i32 };
                    out(&MavMessage::MESSAGE_INTERVAL(MESSAGE_INTERVAL_DATA {
                        interval_us,
                        message_id: p[0] as u16,
                    }));
                    R::MAV_RESULT_ACCEPTED
                }
                None => {
                    out(&MavMessage::MESSAGE_INTERVAL(MESSAGE_INTERVAL_DATA {
                        interval_us: 0,
                        message_id: p[0] as u16,
                    }));
                    R::MAV_RESULT_ACCEPTED
                }
            },
            MavCmd::MAV_CMD_REQUEST_MESSAGE => match self.message(p[0] as u32, now, v) {
                Some(m) => {
                    self.emit_message(m, p[0] as u32, out);
                    R::MAV_RESULT_ACCEPTED
                }
                // A stream that exists but has nothing to say yet (no state estimate).
                None if self.streams.interval_us(p[0] as u32).is_some() => {
                    self.say(
                        MavSeverity::MAV_SEVERITY_INFO,
                        format_args!("msg {}: nothing to send yet (no estimate)", p[0] as u32),
                    );
                    R::MAV_RESULT_TEMPORARILY_REJECTED
                }
                None => {
                    self.say(
                        MavSeverity::MAV_SEVERITY_WARNING,
                        format_args!("msg {} cannot be requested", p[0] as u32),
                    );
                    R::MAV_RESULT_UNSUPPORTED
                }
            },
            MavCmd::MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES => {
                out(&telemetry::autopilot_version());
                R::MAV_RESULT_ACCEPTED
            }
            MavCmd::MAV_CMD_CYB_SELECT_CONTROLLER => self.select_controller(p, v),
            other => {
                self.say(
                    MavSeverity::MAV_SEVERITY_INFO,
                    format_args!("command {} unsupported", other as u32),
                );
                R::MAV_RESULT_UNSUPPORTED
            }
        }
    }

    fn set_mode(&mut self, now: TimeUs, mode: FlightMode, v: &mut Vehicle) -> MavResult {
        let s = v.stack_mut();
        let r = match mode {
            FlightMode::Takeoff => s.takeoff(now, None),
            FlightMode::Hold => s.hold(now),
            FlightMode::Trajectory => s.start_trajectory(now),
            FlightMode::Land => s.land(now),
            FlightMode::Disarmed | FlightMode::Idle => {
                self.say(
                    MavSeverity::MAV_SEVERITY_WARNING,
                    format_args!("mode {}: use arm/disarm", mode.name()),
                );
                return MavResult::MAV_RESULT_DENIED;
            }
        };
        match r {
            Ok(()) => MavResult::MAV_RESULT_ACCEPTED,
            Err(why) => {
                self.say(MavSeverity::MAV_SEVERITY_WARNING, format_args!("{} denied: {why}", mode.name()));
                MavResult::MAV_RESULT_DENIED
            }
        }
    }

    /// MAV_CMD_CYB_SELECT_CONTROLLER, through the CTL_OUTER / CTL_INNER parameters, so the table
    /// and the stack agree; applied at the next tick.
    fn select_controller(&mut self, p: &[f32; 7], v: &mut Vehicle) -> MavResult {
        let pick =
            |x: f32, all: &[&'static str], compiled: &dyn Fn(usize) -> bool| -> Result<Option<usize>, ()> {
                if !x.is_finite() {
                    return Err(());
                }
                if x < -0.5 {
                    return Ok(None);
                }
                let i = x as usize;
                if (x - i as f32).abs() > 1e-3 || i >= all.len() || !compiled(i) {
                    return Err(());
                }
                Ok(Some(i))
            };
        let outer = pick(p[0], &cyb_params::choices::OUTER_LABELS, &|i| OuterKind::ALL[i].is_compiled());
        let inner = pick(p[1], &cyb_params::choices::INNER_LABELS, &|i| InnerKind::ALL[i].is_compiled());
        let (Ok(outer), Ok(inner)) = (outer, inner) else {
            self.say(
                MavSeverity::MAV_SEVERITY_WARNING,
                format_args!("select {}/{}: not a variant compiled in", p[0], p[1]),
            );
            return MavResult::MAV_RESULT_DENIED;
        };
        let table = v.params_mut();
        for (id, value) in [(ParamId::CtlOuter, outer), (ParamId::CtlInner, inner)] {
            if let Some(i) = value
                && let Err(e) = table.set(id, i as f32)
            {
                self.say(MavSeverity::MAV_SEVERITY_WARNING, format_args!("{e}"));
                return MavResult::MAV_RESULT_DENIED;
            }
        }
        match v.apply_params() {
            Applied::Refused(what) => {
                // Said here, with the command's context, not again by the next poll.
                let _ = v.take_refusal();
                self.say(MavSeverity::MAV_SEVERITY_ERROR, format_args!("select refused: {what}"));
                MavResult::MAV_RESULT_FAILED
            }
            _ => {
                let sel = v.stack().selection();
                self.say(
                    MavSeverity::MAV_SEVERITY_INFO,
                    format_args!("controllers: {} / {}", sel.outer.name(), sel.inner.name()),
                );
                MavResult::MAV_RESULT_ACCEPTED
            }
        }
    }

    /// The message `id` as it would be sent now, for streams and MAV_CMD_REQUEST_MESSAGE.
    fn message(&self, id: u32, now: TimeUs, v: &Vehicle) -> Option<MavMessage> {
        Some(match id {
            HEARTBEAT_DATA::ID => telemetry::heartbeat(v),
            SYS_STATUS_DATA::ID => telemetry::sys_status(v, now),
            BATTERY_STATUS_DATA::ID => telemetry::battery_status(v, now)?,
            EXTENDED_SYS_STATE_DATA::ID => telemetry::extended_sys_state(v),
            CURRENT_MODE_DATA::ID => {
                let mode = v.stack().mode();
                MavMessage::CURRENT_MODE(CURRENT_MODE_DATA {
                    custom_mode: modes::custom_mode(mode),
                    intended_custom_mode: modes::custom_mode(mode),
                    standard_mode: modes::standard_mode(mode),
                })
            }
            ATTITUDE_QUATERNION_DATA::ID => telemetry::attitude_quaternion(v, now)?,
            LOCAL_POSITION_NED_DATA::ID => telemetry::local_position_ned(v, now)?,
            ODOMETRY_DATA::ID => telemetry::odometry(v)?,
            POSITION_TARGET_LOCAL_NED_DATA::ID => telemetry::position_target(v, now)?,
            HIGHRES_IMU_DATA::ID => telemetry::highres_imu(v),
            ESC_STATUS_DATA::ID => telemetry::esc_status(v, now),
            ACTUATOR_OUTPUT_STATUS_DATA::ID => telemetry::actuator_output_status(v, now),
            CYB_CONTROLLER_STATUS_DATA::ID => telemetry::controller_status(v, now, self.fallback),
            CYB_ESTIMATOR_STATUS_DATA::ID => telemetry::estimator_status(v, now),
            CYB_TRAJECTORY_PROGRESS_DATA::ID => telemetry::trajectory_progress(v, now, self.loaded),
            CYB_CONTROLLER_VARIANTS_DATA::ID => telemetry::controller_variants(v),
            AUTOPILOT_VERSION_DATA::ID => telemetry::autopilot_version(),
            // AVAILABLE_MODES is a sequence; see `emit_message`.
            AVAILABLE_MODES_DATA::ID => self.available_mode(0),
            _ => return None,
        })
    }

    fn available_mode(&self, index: usize) -> MavMessage {
        let selectable: [FlightMode; 4] =
            [FlightMode::Takeoff, FlightMode::Hold, FlightMode::Trajectory, FlightMode::Land];
        let m = selectable[index];
        MavMessage::AVAILABLE_MODES(AVAILABLE_MODES_DATA {
            custom_mode: modes::custom_mode(m),
            properties: modes::properties(m),
            number_modes: selectable.len() as u8,
            mode_index: (index + 1) as u8,
            standard_mode: modes::standard_mode(m),
            mode_name: m.name().into(),
        })
    }

    fn emit_message(&mut self, m: MavMessage, id: u32, out: Out<'_>) {
        if id == AVAILABLE_MODES_DATA::ID {
            for i in 0..4 {
                out(&self.available_mode(i));
            }
        } else {
            out(&m);
        }
    }

    /// Work due at `now`: the parameter download, upload retries, streams, STATUSTEXTs, and the
    /// notices of automatic decisions (mode changes, controller fallbacks).
    pub fn poll(&mut self, now: TimeUs, v: &mut Vehicle, out: Out<'_>) {
        self.check_upload(now, v, out);
        self.expire_transaction(now);
        if let Some(what) = v.take_refusal() {
            self.say(MavSeverity::MAV_SEVERITY_ERROR, format_args!("parameters not applied: {what} refused"));
        }
        // Every failsafe is said, so it is in every log of the link.
        while let Some(e) = v.stack_mut().take_failsafe_event() {
            let severity = if e.action >= FailsafeAction::Descend {
                MavSeverity::MAV_SEVERITY_EMERGENCY
            } else {
                MavSeverity::MAV_SEVERITY_CRITICAL
            };
            self.say(severity, format_args!("{e}"));
            let _ = self.pending.push_back(HEARTBEAT_DATA::ID);
        }
        let v: &Vehicle = v;
        self.observe(now, v);
        while let Some(id) = self.param_list.poll(now) {
            out(&MavMessage::PARAM_VALUE(value_of(v.params(), id)));
        }
        let mut events = heapless::Vec::<UploadEvent, 2>::new();
        self.upload.poll(now, &mut |e| {
            let _ = events.push(e);
        });
        // Retries and give-ups only: neither needs the vehicle.
        for e in events {
            self.upload_reply(e, out);
        }
        let mut due = heapless::Vec::<u32, { crate::services::streams::MAX_STREAMS + 8 }>::new();
        self.streams.due(now, |id| {
            let _ = due.push(id);
        });
        while let Some(id) = self.pending.pop_front() {
            let _ = due.push(id);
        }
        for id in due {
            if let Some(m) = self.message(id, now, v) {
                out(&m);
            }
        }
        if let Some(c) = self.texts.next_chunk() {
            out(&MavMessage::STATUSTEXT(STATUSTEXT_DATA {
                severity: c.severity,
                text: c.text.into(),
                id: c.id,
                chunk_seq: c.chunk_seq,
            }));
        }
    }

    /// Sends a segment request or an ACK (a refusal also gets its STATUSTEXT).
    fn upload_reply(&mut self, e: UploadEvent, out: Out<'_>) {
        match e {
            UploadEvent::Request { to, id, seq } => {
                out(&MavMessage::CYB_TRAJECTORY_REQUEST_SEGMENT(CYB_TRAJECTORY_REQUEST_SEGMENT_DATA {
                    target_system: to.system,
                    target_component: to.component,
                    trajectory_id: id,
                    seq,
                }))
            }
            UploadEvent::Ack { to, id, result, failed_segment, crc32 } => {
                if result != CybTrajectoryResult::CYB_TRAJECTORY_RESULT_ACCEPTED {
                    self.say_upload_refusal(id, result, failed_segment);
                }
                out(&MavMessage::CYB_TRAJECTORY_ACK(CYB_TRAJECTORY_ACK_DATA {
                    target_system: to.system,
                    target_component: to.component,
                    trajectory_id: id,
                    result,
                    failed_segment,
                    crc32,
                }))
            }
            UploadEvent::Complete { .. } => {}
        }
    }

    /// Notices what changed by itself since the last poll.
    fn observe(&mut self, now: TimeUs, v: &Vehicle) {
        let mode = v.stack().mode();
        if mode != self.last_mode {
            self.say(MavSeverity::MAV_SEVERITY_INFO, format_args!("mode: {}", mode.name()));
            let _ = self.pending.push_back(HEARTBEAT_DATA::ID);
            let _ = self.pending.push_back(CURRENT_MODE_DATA::ID);
            self.last_mode = mode;
        }
        // Which fault kinds struck since the last poll (the counters are per ControlFault).
        let c = v.stack().counters();
        let grew = |i: usize| c.outer_faults[i] > self.last_outer_faults[i];
        // One episode lasts until FALLBACK_HOLD_US after its last failed outer step, so a fault
        // every other step is one episode, said once, not one per step.
        let reason = if c.outer_fallbacks == self.last_fallbacks {
            let over = self.last_fallback_at.is_none_or(|t| now.0.saturating_sub(t.0) > FALLBACK_HOLD_US);
            if over { CybFallbackReason::CYB_FALLBACK_REASON_NONE } else { self.fallback }
        } else if grew(1) || grew(0) {
            CybFallbackReason::CYB_FALLBACK_REASON_NON_FINITE
        } else if grew(2) {
            CybFallbackReason::CYB_FALLBACK_REASON_DIVERGED
        } else if grew(3) {
            CybFallbackReason::CYB_FALLBACK_REASON_OVERRUN
        } else {
            CybFallbackReason::CYB_FALLBACK_REASON_OTHER
        };
        if reason != CybFallbackReason::CYB_FALLBACK_REASON_NONE
            && self.fallback == CybFallbackReason::CYB_FALLBACK_REASON_NONE
        {
            // The geometric controller is the fallback; when it is the one failing, the stack
            // levels the vehicle at hover thrust instead.
            let outer = v.stack().selection().outer;
            let instead = if outer == OuterKind::Geometric { "levelling" } else { "geometric" };
            self.say(
                MavSeverity::MAV_SEVERITY_CRITICAL,
                format_args!("{} failed: flying the {instead} fallback", outer.name()),
            );
        }
        if c.outer_fallbacks != self.last_fallbacks {
            self.last_fallback_at = Some(now);
        }
        self.fallback = reason;
        self.last_fallbacks = c.outer_fallbacks;
        self.last_outer_faults = c.outer_faults;
        let sel = v.stack().selection();
        let now_sel = Some((sel.outer, sel.inner));
        if self.last_selection.is_some() && self.last_selection != now_sel {
            let _ = self.pending.push_back(CYB_CONTROLLER_VARIANTS_DATA::ID);
        }
        self.last_selection = now_sel;
    }
}
