//! `cyb fault inject|clear|list`: fault injection in a simulated vehicle (CYB_FAULT_INJECT,
//! answered by CYB_FAULT_STATUS; docs/faults.md). A vehicle on a board answers UNSUPPORTED; no
//! answer at all is reported as such (no SITL there, or the request was lost). An injection is
//! sent once (a repeat could inject twice); clear and list are repeated up to three times.

use super::error::{CliError, CliResult};
use super::output::{Output, Tone};
use super::{FaultCommand, Global, session};
use crate::client::{Filter, VehicleClient};
use cyb_protocol::dialect::{
    CYB_FAULT_INJECT_DATA, CYB_FAULT_STATUS_DATA, CybFaultAction, CybFaultKind, CybFaultResult,
};
use cyb_protocol::{MavMessage, MessageData};
use serde_json::json;
use std::time::Duration;

/// How long to wait for each answer.
const REPLY_TIMEOUT: Duration = Duration::from_millis(1500);

/// The kinds by their command-line names.
const KINDS: [(&str, CybFaultKind); 7] = [
    ("dropout", CybFaultKind::CYB_FAULT_KIND_SENSOR_DROPOUT),
    ("stuck", CybFaultKind::CYB_FAULT_KIND_SENSOR_STUCK),
    ("bias", CybFaultKind::CYB_FAULT_KIND_SENSOR_BIAS),
    ("motor", CybFaultKind::CYB_FAULT_KIND_MOTOR),
    ("gnss-jump", CybFaultKind::CYB_FAULT_KIND_GNSS_JUMP),
    ("link-loss", CybFaultKind::CYB_FAULT_KIND_LINK_LOSS),
    ("gust", CybFaultKind::CYB_FAULT_KIND_WIND_GUST),
];
/// The sensors of the sensor faults, in CYB_FAULT_SENSOR order.
const SENSORS: [&str; 6] = ["imu", "position", "baro", "mag", "esc", "battery"];
/// The axes of a jump or gust.
const AXES: [&str; 3] = ["east", "north", "up"];

fn kind_name(k: CybFaultKind) -> &'static str {
    KINDS.iter().find(|(_, w)| *w == k).map_or("?", |(n, _)| n)
}

fn is_sensor(k: CybFaultKind) -> bool {
    matches!(
        k,
        CybFaultKind::CYB_FAULT_KIND_SENSOR_DROPOUT
            | CybFaultKind::CYB_FAULT_KIND_SENSOR_STUCK
            | CybFaultKind::CYB_FAULT_KIND_SENSOR_BIAS
    )
}

/// The instance `text` names for `kind`: a sensor or axis name, or a number.
fn instance(kind: CybFaultKind, text: Option<&str>) -> CliResult<u8> {
    let names: &[&str] = if is_sensor(kind) {
        &SENSORS
    } else if matches!(kind, CybFaultKind::CYB_FAULT_KIND_GNSS_JUMP | CybFaultKind::CYB_FAULT_KIND_WIND_GUST)
    {
        &AXES
    } else {
        &[]
    };
    let Some(t) = text else {
        return match kind {
            CybFaultKind::CYB_FAULT_KIND_LINK_LOSS => Ok(0),
            CybFaultKind::CYB_FAULT_KIND_MOTOR => {
                Err(CliError::input("fault motor: give --instance N (motor 1 = rotor index 0)"))
            }
            _ => Err(CliError::input(format!(
                "fault {}: give --instance, one of {}",
                kind_name(kind),
                names.join(", ")
            ))),
        };
    };
    let t = match t {
        "mocap" | "gnss" => "position",
        t => t,
    };
    names.iter().position(|n| *n == t).map(|i| i as u8).or_else(|| t.parse::<u8>().ok()).ok_or_else(|| {
        CliError::input(format!(
            "fault {}: instance '{t}' is not {}",
            kind_name(kind),
            if names.is_empty() {
                "a number".to_string()
            } else {
                format!("a number or one of {}", names.join(", "))
            }
        ))
    })
}

/// Describes one fault of a CYB_FAULT_STATUS.
fn describe(s: &CYB_FAULT_STATUS_DATA) -> String {
    let k = s.kind;
    let what = if is_sensor(k) {
        let sensor = SENSORS.get(usize::from(s.instance)).copied().unwrap_or("?");
        if k == CybFaultKind::CYB_FAULT_KIND_SENSOR_BIAS {
            format!("{sensor} bias {:+}", s.magnitude)
        } else {
            format!("{sensor} {}", kind_name(k))
        }
    } else {
        match k {
            CybFaultKind::CYB_FAULT_KIND_MOTOR => {
                format!("motor {} at {:.0} %", s.instance, 100.0 * s.magnitude)
            }
            CybFaultKind::CYB_FAULT_KIND_LINK_LOSS => "link loss".into(),
            _ => format!(
                "{} {:+} {}",
                kind_name(k),
                s.magnitude,
                AXES.get(usize::from(s.instance)).copied().unwrap_or("?")
            ),
        }
    };
    let until = if s.remaining < 0.0 { "until cleared".into() } else { format!("{:.1} s left", s.remaining) };
    format!("{what}, from {:.2} s, {until}", s.start)
}

fn status_json(s: &CYB_FAULT_STATUS_DATA) -> serde_json::Value {
    json!({
        "kind": kind_name(s.kind),
        "instance": s.instance,
        "magnitude": s.magnitude,
        "start_s": s.start,
        "remaining_s": if s.remaining < 0.0 { serde_json::Value::Null } else { json!(s.remaining) },
        "text": describe(s),
    })
}

/// Sends `request` (`tries` times at most) and collects the CYB_FAULT_STATUS answers: one, or for
/// a list all `fault_count` of them.
async fn ask(
    c: &VehicleClient,
    request: CYB_FAULT_INJECT_DATA,
    tries: u32,
) -> CliResult<Vec<CYB_FAULT_STATUS_DATA>> {
    let mut sub = c.subscribe(Filter::Ids(vec![CYB_FAULT_STATUS_DATA::ID]), 64).await?;
    let list = request.action == CybFaultAction::CYB_FAULT_ACTION_LIST;
    for _ in 0..tries {
        c.send(MavMessage::CYB_FAULT_INJECT(request.clone())).await?;
        let mut got: Vec<CYB_FAULT_STATUS_DATA> = Vec::new();
        let deadline = tokio::time::Instant::now() + REPLY_TIMEOUT;
        while let Ok(Some(i)) = tokio::time::timeout_at(deadline, sub.recv()).await {
            let MavMessage::CYB_FAULT_STATUS(s) = i.message else { continue };
            let whole = !list
                || s.result != CybFaultResult::CYB_FAULT_RESULT_LISTED
                || s.fault_count == 0
                || usize::from(s.fault_count) == got.len() + 1;
            got.push(s);
            if whole {
                return Ok(got);
            }
        }
    }
    Err(CliError::link(format!(
        "no CYB_FAULT_STATUS after {tries} request(s) of {:.1} s: this vehicle does not inject faults (only cyb-sitl does; \
         firmware on a board answers UNSUPPORTED), or the link lost the request",
        REPLY_TIMEOUT.as_secs_f64()
    )))
}

fn refuse_unsupported(s: &CYB_FAULT_STATUS_DATA) -> CliResult {
    if s.result == CybFaultResult::CYB_FAULT_RESULT_UNSUPPORTED {
        return Err(CliError::refused("the vehicle cannot inject faults: it is not a simulator (cyb-sitl)"));
    }
    Ok(())
}

/// `cyb fault …`.
pub async fn run(g: &Global, out: &Output, c: &FaultCommand) -> CliResult {
    // Check the input before touching the link.
    let request = |action| CYB_FAULT_INJECT_DATA { action, ..Default::default() };
    let (req, tries) = match c {
        FaultCommand::Inject { kind, instance: inst, magnitude, duration } => {
            let Some((_, k)) =
                KINDS.iter().find(|(n, _)| *n == kind.as_str() || (kind == "jump" && *n == "gnss-jump"))
            else {
                let names: Vec<&str> = KINDS.iter().map(|(n, _)| *n).collect();
                return Err(CliError::input(format!(
                    "unknown fault kind '{kind}'; kinds are {}",
                    names.join(", ")
                )));
            };
            if let Some(d) = duration
                && !(d.is_finite() && *d > 0.0)
            {
                return Err(CliError::input(format!(
                    "--duration {d}: seconds above 0 (omit it for until cleared)"
                )));
            }
            if !magnitude.is_finite() {
                return Err(CliError::input(format!("--magnitude {magnitude}: must be a finite number")));
            }
            let r = CYB_FAULT_INJECT_DATA {
                action: CybFaultAction::CYB_FAULT_ACTION_INJECT,
                kind: *k,
                instance: instance(*k, inst.as_deref())?,
                magnitude: *magnitude,
                duration: duration.unwrap_or(0.0),
                ..Default::default()
            };
            (r, 1)
        }
        FaultCommand::Clear => (request(CybFaultAction::CYB_FAULT_ACTION_CLEAR_ALL), 3),
        FaultCommand::List => (request(CybFaultAction::CYB_FAULT_ACTION_LIST), 3),
    };
    let client = session::connect(g, out).await?;
    let target = client.target()?;
    let req =
        CYB_FAULT_INJECT_DATA { target_system: target.system, target_component: target.component, ..req };
    let replies = ask(&client, req, tries).await?;
    let first = replies.first().ok_or_else(|| CliError::link("empty answer"))?;
    refuse_unsupported(first)?;
    match first.result {
        CybFaultResult::CYB_FAULT_RESULT_ACCEPTED => {
            if out.json {
                out.json_value(
                    &json!({ "ok": true, "fault": status_json(first), "held": first.fault_count }),
                );
            } else {
                out.note(format!(
                    "injected: {} ({} held)",
                    out.tone(Tone::Good, &describe(first)),
                    first.fault_count
                ));
            }
            Ok(())
        }
        CybFaultResult::CYB_FAULT_RESULT_INVALID => Err(CliError::refused(
            "the vehicle refused the fault (out of range, or 16 held already); its STATUSTEXT says why (cyb watch)",
        )),
        CybFaultResult::CYB_FAULT_RESULT_CLEARED => {
            if out.json {
                out.json_value(&json!({ "ok": true, "cleared": first.fault_count }));
            } else {
                out.note(format!("cleared {} fault(s)", first.fault_count));
            }
            Ok(())
        }
        _ => {
            let faults: Vec<&CYB_FAULT_STATUS_DATA> = replies.iter().filter(|s| s.fault_count > 0).collect();
            if out.json {
                out.json_value(
                    &json!({ "faults": faults.iter().map(|s| status_json(s)).collect::<Vec<_>>() }),
                );
            } else if faults.is_empty() {
                out.line("no faults");
            } else {
                for s in faults {
                    out.line(describe(s));
                }
            }
            Ok(())
        }
    }
}
