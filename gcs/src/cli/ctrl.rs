//! `cyb ctrl list` and `cyb ctrl set`: the controllers the firmware was built with
//! (CYB_CONTROLLER_VARIANTS, asked for with REQUEST_MESSAGE) and the switch
//! (MAV_CMD_CYB_SELECT_CONTROLLER, which the vehicle applies at once, in flight too).

use super::error::{CliError, CliResult};
use super::output::{Output, Tone};
use super::{CtrlCommand, Global, session};
use crate::client::{Filter, VehicleClient};
use cyb_params::choices::{ESTIMATOR_LABELS, INNER_LABELS, OUTER_LABELS};
use cyb_protocol::dialect::{CYB_CONTROLLER_VARIANTS_DATA, MavCmd};
use cyb_protocol::{MavMessage, MessageData};
use serde_json::json;
use std::time::Duration;

/// How long to wait for CYB_CONTROLLER_VARIANTS after asking.
const VARIANTS_TIMEOUT: Duration = Duration::from_millis(1500);

/// The variants, by name.
struct Variants {
    compiled: [Vec<&'static str>; 3],
    selected: [&'static str; 3],
}

fn names(mask: u8, labels: &[&'static str]) -> Vec<&'static str> {
    labels.iter().enumerate().filter(|(i, _)| mask & (1 << i) != 0).map(|(_, l)| *l).collect()
}

fn label(labels: &[&'static str], i: u8) -> &'static str {
    labels.get(usize::from(i)).copied().unwrap_or("unknown")
}

impl Variants {
    fn of(m: &CYB_CONTROLLER_VARIANTS_DATA) -> Self {
        Self {
            compiled: [
                names(m.outer_compiled, &OUTER_LABELS),
                names(m.inner_compiled, &INNER_LABELS),
                names(m.estimator_compiled, &ESTIMATOR_LABELS),
            ],
            selected: [
                label(&OUTER_LABELS, m.outer as u8),
                label(&INNER_LABELS, m.inner as u8),
                label(&ESTIMATOR_LABELS, m.estimator as u8),
            ],
        }
    }
    fn json(&self) -> serde_json::Value {
        json!({
            "outer": { "compiled": self.compiled[0], "selected": self.selected[0] },
            "inner": { "compiled": self.compiled[1], "selected": self.selected[1] },
            "estimator": { "compiled": self.compiled[2], "selected": self.selected[2] },
        })
    }
}

async fn variants(c: &VehicleClient) -> CliResult<Variants> {
    let mut sub = c.subscribe(Filter::Ids(vec![CYB_CONTROLLER_VARIANTS_DATA::ID]), 16).await?;
    let reply = c
        .command(
            MavCmd::MAV_CMD_REQUEST_MESSAGE,
            [CYB_CONTROLLER_VARIANTS_DATA::ID as f32, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        )
        .await?;
    if !reply.accepted() {
        return Err(CliError::refused(format!("controller variants: {}", reply.describe())));
    }
    let deadline = tokio::time::Instant::now() + VARIANTS_TIMEOUT;
    while let Ok(Some(i)) = tokio::time::timeout_at(deadline, sub.recv()).await {
        if let MavMessage::CYB_CONTROLLER_VARIANTS(m) = i.message {
            return Ok(Variants::of(&m));
        }
    }
    Err(CliError::link("the vehicle acknowledged but did not send CYB_CONTROLLER_VARIANTS"))
}

/// Index of `name` among `labels`, or an input error listing what the firmware has.
fn pick(kind: &str, name: &str, labels: &[&str], compiled: &[&str]) -> CliResult<u8> {
    let i = labels.iter().position(|l| l.eq_ignore_ascii_case(name));
    match i {
        Some(i) if compiled.contains(&labels[i]) => Ok(i as u8),
        Some(_) => Err(CliError::input(format!(
            "{kind} controller '{name}' is not compiled into this firmware; it has: {}",
            compiled.join(", ")
        ))),
        None => Err(CliError::input(format!(
            "unknown {kind} controller '{name}'; this firmware has: {}",
            compiled.join(", ")
        ))),
    }
}

/// `cyb ctrl …`.
pub async fn run(g: &Global, out: &Output, c: &CtrlCommand) -> CliResult {
    if let CtrlCommand::Set { outer: None, inner: None } = c {
        return Err(CliError::input("ctrl set: give --outer NAME, --inner NAME or both"));
    }
    let client = session::connect(g, out).await?;
    let v = variants(&client).await?;
    match c {
        CtrlCommand::List => {
            if out.json {
                out.json_value(&v.json());
            } else {
                for (k, kind) in ["outer", "inner", "estimator"].iter().enumerate() {
                    let list: Vec<String> = v.compiled[k]
                        .iter()
                        .map(|n| {
                            if *n == v.selected[k] {
                                out.tone(Tone::Good, &format!("[{n}]"))
                            } else {
                                n.to_string()
                            }
                        })
                        .collect();
                    out.line(format!("{kind:>9}: {}", list.join("  ")));
                }
            }
            Ok(())
        }
        CtrlCommand::Set { outer, inner } => {
            let o = outer.as_deref().map(|n| pick("outer", n, &OUTER_LABELS, &v.compiled[0])).transpose()?;
            let i = inner.as_deref().map(|n| pick("inner", n, &INNER_LABELS, &v.compiled[1])).transpose()?;
            let p1 = o.map_or(-1.0, f32::from);
            let p2 = i.map_or(-1.0, f32::from);
            let reply = client
                .command(MavCmd::MAV_CMD_CYB_SELECT_CONTROLLER, [p1, p2, 0.0, 0.0, 0.0, 0.0, 0.0])
                .await?;
            if !reply.accepted() {
                return Err(CliError::refused(format!("controller switch refused: {}", reply.describe())));
            }
            let now = variants(&client).await?;
            let wanted = [o.map(|x| label(&OUTER_LABELS, x)), i.map(|x| label(&INNER_LABELS, x))];
            for (k, w) in wanted.iter().enumerate() {
                if let Some(w) = w
                    && now.selected[k] != *w
                {
                    return Err(CliError::refused(format!(
                        "the vehicle accepted the switch but flies {} instead of {w}",
                        now.selected[k]
                    )));
                }
            }
            if out.json {
                out.json_value(&json!({ "ok": true, "selected": now.json() }));
            } else {
                out.note(format!(
                    "flying outer {}, inner {}",
                    out.tone(Tone::Good, now.selected[0]),
                    out.tone(Tone::Good, now.selected[1])
                ));
            }
            Ok(())
        }
    }
}
