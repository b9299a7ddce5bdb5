//! The endpoint with a signing key: frames as a ground station would send them, signed or not,
//! through the real receiver, so the signature bytes are the ones on the wire.

use crate::services::signing::{REFUSAL_REPLIES_PER_INTERVAL, SigningPolicy};
use crate::{Endpoint, EndpointConfig, Vehicle};
use cyb_core::time::{DurationUs, TimeUs};
use cyb_core::types::VehicleState;
use cyb_core::variants::EstimatorKind;
use cyb_core::vehicle::VehicleParams;
use cyb_params::{ParamId, ParamTable};
use cyb_protocol::MavMessage;
use cyb_protocol::dialect::*;
use cyb_protocol::framing::{Encoder, Frame, Receiver};
use cyb_protocol::signing::{SecretKey, Signer};
use std::string::String;
use std::vec::Vec;

const KEY: SecretKey = SecretKey::new([0x5a; 32]);
/// The signing clock of the tests [10 µs since 2015]: some day in 2025.
const T0: u64 = 32_000_000_000_000;

struct Rig {
    e: Endpoint,
    v: Vehicle,
    now: TimeUs,
    gcs: Encoder,
    signer: Signer,
    sent: Vec<MavMessage>,
}

impl Rig {
    fn new(policy: SigningPolicy) -> Self {
        let vehicle = VehicleParams::reference();
        let mut table = ParamTable::new(&vehicle);
        let truth = EstimatorKind::ALL.iter().position(|k| *k == EstimatorKind::Truth).unwrap();
        table.set(ParamId::CtlEstimator, truth as f32).unwrap();
        let config = EndpointConfig { signing_policy: policy, ..EndpointConfig::default() };
        let mut r = Self {
            e: Endpoint::new(config),
            v: Vehicle::new(vehicle, table).unwrap(),
            now: TimeUs(0),
            gcs: Encoder::new(255, 190),
            signer: Signer::new(Some(KEY), 0),
            sent: Vec::new(),
        };
        r.e.signing_mut().observe_clock(T0);
        r.run(10);
        r
    }
    /// A vehicle keyed with [`KEY`] at boot.
    fn keyed(policy: SigningPolicy) -> Self {
        let mut r = Self::new(policy);
        r.e.signing_mut().provision(Some(KEY), T0);
        r
    }
    fn run(&mut self, ms: u64) {
        for _ in 0..ms {
            self.now = self.now + DurationUs(1000);
            let s = VehicleState { time: self.now, ..VehicleState::default() };
            self.v.stack_mut().on_ground_truth(&s);
            self.v.tick(self.now);
            let sent = &mut self.sent;
            self.e.poll(self.now, &mut self.v, &mut |o| sent.push(o.clone()));
        }
    }
    /// The wire bytes of `m`, signed by the rig's signer (with [`KEY`] unless changed).
    fn signed(&mut self, m: &MavMessage) -> Vec<u8> {
        let t = T0 + self.now.0 / 10;
        self.signer.encode(&mut self.gcs, m, t).raw_bytes().to_vec()
    }
    fn unsigned(&mut self, m: &MavMessage) -> Vec<u8> {
        self.gcs.encode(m).raw_bytes().to_vec()
    }
    /// Delivers wire bytes as the SITL does (untrusted unless `trusted`).
    fn deliver(&mut self, bytes: &[u8], trusted: bool) {
        let mut rx = Receiver::new();
        let mut frames: Vec<Frame> = Vec::new();
        rx.feed_frames(bytes, |f| frames.push(f));
        assert_eq!(frames.len(), 1, "one frame decodes");
        let sent = &mut self.sent;
        self.e.handle_frame(self.now, &frames[0], trusted, &mut self.v, &mut |o| sent.push(o.clone()));
    }
    fn take(&mut self) -> Vec<MavMessage> {
        core::mem::take(&mut self.sent)
    }
    fn texts(&mut self) -> Vec<String> {
        self.run(20);
        // Chunks of one text (same non-zero id) joined again.
        let mut texts: Vec<(u16, String)> = Vec::new();
        for m in self.take() {
            if let MavMessage::STATUSTEXT(t) = m {
                let part = t.text.to_str().unwrap_or("");
                match texts.last_mut() {
                    Some((id, text)) if t.id != 0 && *id == t.id => text.push_str(part),
                    _ => texts.push((t.id, String::from(part))),
                }
            }
        }
        texts.into_iter().map(|(_, t)| t).collect()
    }
    fn armed(&self) -> bool {
        self.v.stack().mode().is_armed()
    }
}

fn arm(on: bool) -> MavMessage {
    MavMessage::COMMAND_LONG(COMMAND_LONG_DATA {
        command: MavCmd::MAV_CMD_COMPONENT_ARM_DISARM,
        param1: if on { 1.0 } else { 0.0 },
        target_system: 1,
        target_component: 1,
        ..Default::default()
    })
}

fn read_param() -> MavMessage {
    MavMessage::PARAM_REQUEST_READ(PARAM_REQUEST_READ_DATA {
        param_index: -1,
        target_system: 1,
        target_component: 1,
        param_id: "MIS_TAKEOFF_ALT".into(),
    })
}

fn setup(key: [u8; 32], t: u64) -> MavMessage {
    MavMessage::SETUP_SIGNING(SETUP_SIGNING_DATA {
        initial_timestamp: t,
        target_system: 1,
        target_component: 1,
        secret_key: key,
    })
}

fn acks(sent: &[MavMessage]) -> Vec<MavResult> {
    sent.iter()
        .filter_map(|m| match m {
            MavMessage::COMMAND_ACK(a) => Some(a.result),
            _ => None,
        })
        .collect()
}

#[test]
fn a_signed_arm_is_accepted_and_an_unsigned_one_refused_once_keyed() {
    let mut r = Rig::keyed(SigningPolicy::ReadsUnsigned);
    let plain = r.unsigned(&arm(true));
    r.deliver(&plain, false);
    assert!(!r.armed(), "unsigned arm refused");
    assert_eq!(acks(&r.take()), [MavResult::MAV_RESULT_DENIED]);
    assert_eq!(r.e.signing().counters().refused_unsigned, 1);
    assert_eq!(r.e.counters().refused_unauthenticated, 1);
    let texts = r.texts();
    assert!(texts.iter().any(|t| t.contains("COMMAND_LONG from 255/190 refused: unsigned")), "{texts:?}");
    let signed = r.signed(&arm(true));
    r.deliver(&signed, false);
    assert!(r.armed(), "signed arm accepted");
    assert_eq!(acks(&r.take()), [MavResult::MAV_RESULT_ACCEPTED]);
    assert_eq!(r.e.signing().counters().accepted_signed, 1);
}

#[test]
fn a_flipped_bit_a_wrong_key_and_a_replay_are_refused() {
    let mut r = Rig::keyed(SigningPolicy::ReadsUnsigned);
    let mut flipped = r.signed(&arm(true));
    let n = flipped.len();
    flipped[n - 1] ^= 0x01; // the signature's last byte: the CRC still holds
    r.deliver(&flipped, false);
    r.signer.set_key(Some(SecretKey::new([0x11; 32])));
    let wrong = r.signed(&arm(true));
    r.deliver(&wrong, false);
    assert!(!r.armed());
    assert_eq!(r.e.signing().counters().refused_bad_signature, 2);
    r.signer.set_key(Some(KEY));
    let good = r.signed(&arm(true));
    r.deliver(&good, false);
    assert!(r.armed());
    r.run(5);
    let disarm = r.signed(&arm(false));
    r.deliver(&disarm, false);
    assert!(!r.armed());
    r.take();
    // The arm frame again, byte for byte: its timestamp is not newer than the stream's last.
    r.deliver(&good, false);
    assert!(!r.armed(), "a replayed arm is refused");
    assert_eq!(acks(&r.take()), [MavResult::MAV_RESULT_DENIED]);
    assert_eq!(r.e.signing().counters().refused_timestamp, 1);
}

#[test]
fn parameter_sets_and_uploads_need_a_signature() {
    let mut r = Rig::keyed(SigningPolicy::ReadsUnsigned);
    let set = MavMessage::PARAM_SET(PARAM_SET_DATA {
        param_value: 3.0,
        target_system: 1,
        target_component: 1,
        param_id: "MIS_TAKEOFF_ALT".into(),
        param_type: MavParamType::MAV_PARAM_TYPE_REAL32,
    });
    let before = r.v.params().get(ParamId::MisTakeoffAlt);
    let plain = r.unsigned(&set);
    r.deliver(&plain, false);
    assert_eq!(r.v.params().get(ParamId::MisTakeoffAlt), before, "unsigned set refused");
    let echoed: Vec<f32> = r
        .take()
        .iter()
        .filter_map(|m| if let MavMessage::PARAM_VALUE(p) = m { Some(p.param_value) } else { None })
        .collect();
    assert_eq!(echoed, [before], "the current value is echoed");
    let begin = MavMessage::CYB_TRAJECTORY_BEGIN(CYB_TRAJECTORY_BEGIN_DATA {
        target_system: 1,
        target_component: 1,
        ..Default::default()
    });
    let plain = r.unsigned(&begin);
    r.deliver(&plain, false);
    assert!(
        !r.take().iter().any(|m| matches!(
            m,
            MavMessage::CYB_TRAJECTORY_REQUEST_SEGMENT(_) | MavMessage::CYB_TRAJECTORY_ACK(_)
        )),
        "an unsigned upload gets no reply from the upload service"
    );
    let signed = r.signed(&set);
    r.deliver(&signed, false);
    assert_eq!(r.v.params().get(ParamId::MisTakeoffAlt), 3.0);
}

#[test]
fn reads_follow_the_policy() {
    for (policy, answered) in [(SigningPolicy::ReadsUnsigned, true), (SigningPolicy::AllSigned, false)] {
        let mut r = Rig::keyed(policy);
        let plain = r.unsigned(&read_param());
        r.deliver(&plain, false);
        let got = r.take().iter().any(|m| matches!(m, MavMessage::PARAM_VALUE(_)));
        assert_eq!(got, answered, "{policy:?}");
        let signed = r.signed(&read_param());
        r.deliver(&signed, false);
        assert!(r.take().iter().any(|m| matches!(m, MavMessage::PARAM_VALUE(_))), "signed reads always");
    }
}

#[test]
fn without_a_key_everything_is_taken() {
    let mut r = Rig::new(SigningPolicy::AllSigned);
    let plain = r.unsigned(&arm(true));
    r.deliver(&plain, false);
    assert!(r.armed());
    assert_eq!(r.e.signing().counters().refused(), 0);
}

#[test]
fn a_flood_of_forged_commands_gets_one_text_a_second_and_bounded_replies() {
    let mut r = Rig::keyed(SigningPolicy::ReadsUnsigned);
    for _ in 0..200 {
        let plain = r.unsigned(&arm(true));
        r.deliver(&plain, false);
    }
    let sent = r.take();
    assert_eq!(acks(&sent).len(), REFUSAL_REPLIES_PER_INTERVAL as usize);
    let texts = r.texts();
    assert_eq!(texts.len(), 1, "{texts:?}");
    r.run(1000);
    let plain = r.unsigned(&arm(true));
    r.deliver(&plain, false);
    let texts = r.texts();
    assert_eq!(texts.len(), 1, "{texts:?}");
    assert!(texts[0].contains("(+199 more)"), "{texts:?}");
    assert_eq!(r.e.signing().counters().refused_unsigned, 201);
    assert!(!r.armed());
}

#[test]
fn setup_signing_needs_a_trusted_link_or_the_current_key_and_well_formed_fields() {
    let mut r = Rig::new(SigningPolicy::ReadsUnsigned);
    let new_key = [0x42; 32];
    let m = r.unsigned(&setup(new_key, T0));
    r.deliver(&m, false);
    assert!(r.e.signing().key().is_none(), "untrusted link");
    assert!(r.texts().iter().any(|t| t.contains("SETUP_SIGNING refused: not on a trusted link")));
    for (key, t, why) in [
        ([0; 32], T0, "all-zero key clears signing only with initial_timestamp 0"),
        (new_key, 0, "initial_timestamp 0"),
        (new_key, 1 << 48, "beyond 48 bits"),
    ] {
        let m = r.unsigned(&setup(key, t));
        r.deliver(&m, true);
        assert!(r.e.signing().key().is_none());
        let texts = r.texts();
        assert!(texts.iter().any(|x| x.contains(why)), "{why}: {texts:?}");
    }
    assert_eq!(r.e.signing_mut().take_key_change(), None);
    let m = r.unsigned(&setup(new_key, T0));
    r.deliver(&m, true);
    assert_eq!(r.e.signing().key(), Some(&SecretKey::new(new_key)));
    let change = r.e.signing_mut().take_key_change().expect("a change to store");
    assert_eq!(change.key, Some(SecretKey::new(new_key)));
    // Rotation on an untrusted link, signed with the current key.
    r.signer.set_key(Some(SecretKey::new(new_key)));
    let m = r.signed(&setup(*KEY.bytes(), T0 + 1000));
    r.deliver(&m, false);
    assert_eq!(r.e.signing().key(), Some(&KEY));
    // Not while armed, even signed.
    r.signer.set_key(Some(KEY));
    let a = r.signed(&arm(true));
    r.deliver(&a, false);
    assert!(r.armed());
    let m = r.signed(&setup([0; 32], 0));
    r.deliver(&m, false);
    assert_eq!(r.e.signing().key(), Some(&KEY), "refused while armed");
    let d = r.signed(&arm(false));
    r.deliver(&d, false);
    // Clearing: an all-zero key and timestamp 0, signed.
    let m = r.signed(&setup([0; 32], 0));
    r.deliver(&m, false);
    assert_eq!(r.e.signing().key(), None);
    assert_eq!(r.e.signing_mut().take_key_change().map(|c| c.key), Some(None));
}

#[test]
fn handle_without_the_frame_counts_as_unsigned() {
    let mut r = Rig::keyed(SigningPolicy::ReadsUnsigned);
    let header = cyb_protocol::MavHeader { system_id: 255, component_id: 190, sequence: 0 };
    let sent = &mut r.sent;
    r.e.handle(r.now, &header, &arm(true), &mut r.v, &mut |o| sent.push(o.clone()));
    assert!(!r.armed());
}
