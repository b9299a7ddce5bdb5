//! `cyb params list|get|set|save|load|diff`.
//!
//! Values are checked on the laptop against the parameter metadata of `cyb-params` (the same
//! table and the same checks the firmware applies) before anything is sent, so a typo or an
//! out-of-range value never reaches the vehicle. Files are TOML (`cyb_params::file`). A load is
//! all or nothing unless `--partial`: every value and their combination are checked first, then
//! the changed values are written in one parameter transaction ([`transaction`]), which the
//! vehicle applies whole or not at all. A vehicle without transactions gets one confirmed
//! PARAM_SET per value, and a cut link then leaves it with part of the file ([`load_cut`] names
//! which part).

mod transaction;

use super::error::{CliError, CliResult};
use super::output::{Output, Tone};
use super::{Global, ParamsCommand, session};
use crate::client::VehicleClient;
use crate::client::params::{Download, ParamValue, wire_type};
use cyb_core::vehicle::VehicleParams;
use cyb_params::file::{self, ParamFile, ParamFileErrors};
use cyb_params::{ParamId, ParamTable};
use serde_json::json;
use std::path::Path;
use std::time::Instant;

/// `cyb params …`.
pub async fn run(g: &Global, out: &Output, c: &ParamsCommand) -> CliResult {
    match c {
        ParamsCommand::List { pattern } => list(g, out, pattern.as_deref()).await,
        ParamsCommand::Get { names } => get(g, out, names).await,
        ParamsCommand::Set { name, value } => set(g, out, name, value).await,
        ParamsCommand::Save { file } => save(g, out, file).await,
        ParamsCommand::Load { file, partial, dry_run } => load(g, out, file, *partial, *dry_run).await,
        ParamsCommand::Diff { file } => diff(g, out, file).await,
    }
}

/// Downloads the table with a progress bar.
async fn download(client: &VehicleClient, out: &Output) -> CliResult<(Download, f64)> {
    let bar = out.bar(0, "parameters");
    let t0 = Instant::now();
    let d = client
        .param_download(|p| {
            bar.set_length(p.count as u64);
            bar.set_position(p.received as u64);
        })
        .await?;
    bar.finish_and_clear();
    Ok((d, t0.elapsed().as_secs_f64() * 1e3))
}

fn unit_of(name: &str) -> &'static str {
    ParamId::from_name(name).map_or("", |id| id.meta().unit)
}

async fn list(g: &Global, out: &Output, pattern: Option<&str>) -> CliResult {
    let client = session::connect(g, out).await?;
    let (d, ms) = download(&client, out).await?;
    let pattern = pattern.map(str::to_ascii_uppercase);
    let shown: Vec<&ParamValue> = d
        .values
        .iter()
        .filter(|p| pattern.as_ref().is_none_or(|pat| p.name.contains(pat.as_str())))
        .collect();
    if out.json {
        out.json_value(&json!({
            "count": d.values.len(),
            "params": shown,
            "stats": { "elapsed_ms": ms, "from_list": d.from_list, "reads_sent": d.reads_sent },
        }));
        return Ok(());
    }
    for p in &shown {
        out.line(format!("{:<16} {:>14} {}", p.name, shown_value(p), out.tone(Tone::Dim, unit_of(&p.name))));
    }
    out.note(format!("{} of {} parameters in {ms:.0} ms", shown.len(), d.values.len()));
    Ok(())
}

/// A value as the metadata would write it (integers without a fraction).
fn shown_value(p: &ParamValue) -> String {
    ParamId::from_name(&p.name).map_or_else(|| p.value.to_string(), |id| file::value_to_string(id, p.value))
}

/// The ids of `names`, or an input error for each unknown one (with the closest name).
fn known(names: &[String]) -> CliResult<Vec<ParamId>> {
    let mut ids = Vec::new();
    let mut bad = Vec::new();
    for n in names {
        match ParamId::from_name(n) {
            Some(id) => ids.push(id),
            None => bad.push(one_line_problem(&format!("{n} = 0"))),
        }
    }
    if bad.is_empty() { Ok(ids) } else { Err(CliError::input(bad.join("\n"))) }
}

/// The parse problem of a one-line file, without the file and line prefix.
fn one_line_problem(line: &str) -> String {
    match file::parse(line, "") {
        Ok(_) => String::new(),
        Err(e) => e.errors().iter().map(|e| e.problem.to_string()).collect::<Vec<_>>().join("; "),
    }
}

async fn get(g: &Global, out: &Output, names: &[String]) -> CliResult {
    let ids = known(names)?;
    let client = session::connect(g, out).await?;
    let mut got = Vec::new();
    for id in ids {
        got.push(client.param_read(id.name()).await?);
    }
    if out.json {
        out.json_value(&json!({ "params": got }));
    } else {
        for p in &got {
            out.line(format!(
                "{:<16} {:>14} {}",
                p.name,
                shown_value(p),
                out.tone(Tone::Dim, unit_of(&p.name))
            ));
        }
    }
    Ok(())
}

async fn set(g: &Global, out: &Output, name: &str, value: &str) -> CliResult {
    let (id, value) = crate::param_text::parse_setting(name, value).map_err(CliError::input)?;
    let client = session::connect(g, out).await?;
    let meta = id.meta();
    let reply = client.param_set(meta.name, value, wire_type(meta.ty.is_integer())).await?;
    for t in &reply.texts {
        out.note(format!("vehicle: {}", t.text));
    }
    if !reply.accepted {
        let why = match (reply.texts.last(), client.signing_hint()) {
            (Some(t), _) => t.text.clone(),
            (None, Some(hint)) => hint.to_string(),
            (None, None) => "no reason given".to_string(),
        };
        return Err(CliError::refused(format!(
            "{} = {} refused by the vehicle ({why}); it keeps {}",
            meta.name,
            file::value_to_string(id, value),
            file::value_to_string(id, reply.echo.value)
        )));
    }
    if out.json {
        out.json_value(
            &json!({ "ok": true, "name": meta.name, "value": reply.echo.value, "attempts": reply.attempts }),
        );
    } else {
        out.note(format!("{} = {} {}", meta.name, file::value_to_string(id, reply.echo.value), meta.unit));
    }
    Ok(())
}

/// A load that stopped part way (the link failed): what the vehicle now holds, value by value,
/// so nothing is left unknown. `rest` starts with the value whose set failed.
fn load_cut(
    path: &Path,
    written: &[&str],
    rest: &[file::ParamEntry],
    err: &crate::client::ClientError,
) -> CliError {
    let rest: Vec<&str> = rest.iter().map(|e| e.id.name()).collect();
    let list = |names: &[&str]| if names.is_empty() { "none".to_string() } else { names.join(", ") };
    CliError::link(format!(
        "{}: the load stopped part way: {err}. The vehicle holds the file's values of {} ({} of {}) \
         and may hold the file's value of {} (its echo was lost) but its old values of the rest: {}. \
         Load the file again to finish, or `cyb params diff` it to see",
        path.display(),
        list(written),
        written.len(),
        written.len() + rest.len(),
        rest.first().copied().unwrap_or("none"),
        list(rest.get(1..).unwrap_or_default()),
    ))
}

fn read_file(path: &Path) -> CliResult<String> {
    std::fs::read_to_string(path).map_err(|e| CliError::input(format!("{}: {e}", path.display())))
}

/// Parses a parameter file; every problem is listed (exit 2), unless `partial` keeps the valid part.
fn parse_file(path: &Path, out: &Output, partial: bool) -> CliResult<ParamFile> {
    let text = read_file(path)?;
    match file::parse(&text, &path.display().to_string()) {
        Ok(f) => Ok(f),
        Err(e) if partial && !e.accepted().is_empty() => {
            out.warn(format!("skipping what is invalid (--partial):\n{e}"));
            Ok(e.accepted().clone())
        }
        Err(e) => Err(invalid(path, &e)),
    }
}

fn invalid(path: &Path, e: &ParamFileErrors) -> CliError {
    CliError::input(format!("{}: nothing written, {} problem(s):\n{e}", path.display(), e.errors().len()))
}

/// The vehicle's values by id (names this build does not know are skipped, with a warning).
fn by_id(values: &[ParamValue], out: &Output) -> Vec<(ParamId, f32)> {
    let mut unknown = Vec::new();
    let v = values
        .iter()
        .filter_map(|p| match ParamId::from_name(&p.name) {
            Some(id) => Some((id, p.value)),
            None => {
                unknown.push(p.name.as_str());
                None
            }
        })
        .collect();
    if !unknown.is_empty() {
        out.warn(format!("the vehicle has parameters this cyb does not know: {}", unknown.join(", ")));
    }
    v
}

async fn save(g: &Global, out: &Output, path: &Path) -> CliResult {
    let client = session::connect(g, out).await?;
    let (d, _) = download(&client, out).await?;
    let values = by_id(&d.values, out);
    let system = client.target()?.system;
    let header = format!(
        "Cybflight parameters of system {system}, saved by cyb {} ({} values).\nLoad with: cyb params load FILE",
        env!("CARGO_PKG_VERSION"),
        values.len()
    );
    let text = file::render(values.iter().copied(), &header);
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".part");
    let tmp = std::path::PathBuf::from(tmp);
    std::fs::write(&tmp, text)
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|e| CliError::input(format!("{}: {e}", path.display())))?;
    if out.json {
        out.json_value(&json!({ "ok": true, "file": path.display().to_string(), "count": values.len() }));
    } else {
        out.note(format!("saved {} parameters to {}", values.len(), path.display()));
    }
    Ok(())
}

async fn load(g: &Global, out: &Output, path: &Path, partial: bool, dry_run: bool) -> CliResult {
    let f = parse_file(path, out, partial)?;
    let client = session::connect(g, out).await?;
    let (d, _) = download(&client, out).await?;
    let current = by_id(&d.values, out);
    let mut base = ParamTable::new(&VehicleParams::reference());
    for &(id, v) in &current {
        // The vehicle's own values: its table accepted them, so only an order issue can refuse one.
        let _ = base.set(id, v);
    }
    for &(id, v) in &current {
        let _ = base.set(id, v);
    }
    let order = match file::check_combination(&f, &base) {
        Ok(applied) => applied.write_order,
        Err(e) if partial => {
            out.warn(format!("skipping values refused in combination (--partial):\n{e}"));
            // What the table accepted, less what the vehicle already holds.
            e.accepted()
                .entries()
                .iter()
                .copied()
                .filter(|x| base.get(x.id).to_bits() != x.value.to_bits())
                .collect()
        }
        Err(e) => return Err(invalid(path, &e)),
    };
    let unchanged = f.len().saturating_sub(order.len());
    let mut written = Vec::new();
    let mut refused = Vec::new();
    let mut in_transaction = false;
    if !dry_run && !order.is_empty() {
        in_transaction =
            matches!(transaction::load(&client, out, path, &order).await?, transaction::TxLoad::Committed);
        if in_transaction {
            written = order.iter().map(|e| e.id.name()).collect();
        }
    }
    if !dry_run && !in_transaction {
        let bar = out.bar(order.len() as u64, "writing");
        for (k, e) in order.iter().enumerate() {
            let meta = e.id.meta();
            let r = match client.param_set(meta.name, e.value, wire_type(meta.ty.is_integer())).await {
                Ok(r) => r,
                Err(err) => return Err(load_cut(path, &written, &order[k..], &err)),
            };
            if r.accepted {
                written.push(meta.name);
            } else {
                let why = r.texts.last().map_or("no reason given".to_string(), |t| t.text.clone());
                refused.push(json!({ "name": meta.name, "reason": why }));
            }
            bar.inc(1);
        }
        bar.finish_and_clear();
    }
    let would: Vec<&str> = order.iter().map(|e| e.id.name()).collect();
    if out.json {
        out.json_value(&json!({
            "ok": refused.is_empty(),
            "file": path.display().to_string(),
            "dry_run": dry_run,
            "transaction": in_transaction,
            "written": written,
            "would_write": would,
            "unchanged": unchanged,
            "refused": refused,
        }));
    } else if dry_run {
        for e in &order {
            let was = base.get(e.id);
            out.line(format!(
                "{}: {} → {}",
                e.id.name(),
                file::value_to_string(e.id, was),
                file::value_to_string(e.id, e.value)
            ));
        }
        out.note(format!("{} would change, {unchanged} unchanged (dry run: nothing written)", order.len()));
    } else {
        let how = if in_transaction { "committed as one" } else { "written and confirmed one by one" };
        out.note(format!(
            "{}: {} {how}, {unchanged} unchanged, {} refused",
            path.display(),
            written.len(),
            refused.len()
        ));
    }
    if !refused.is_empty() {
        let list: Vec<String> = refused.iter().map(|r| format!("{} ({})", r["name"], r["reason"])).collect();
        return Err(CliError::refused(format!("the vehicle refused: {}", list.join(", "))));
    }
    Ok(())
}

async fn diff(g: &Global, out: &Output, path: &Path) -> CliResult {
    let f = parse_file(path, out, false)?;
    let client = session::connect(g, out).await?;
    let (d, _) = download(&client, out).await?;
    let current = by_id(&d.values, out);
    let vehicle = |id: ParamId| current.iter().find(|(i, _)| *i == id).map(|(_, v)| *v);
    let changes = file::diff(&f, vehicle);
    if out.json {
        let list: Vec<_> = changes
            .iter()
            .map(|c| json!({ "name": c.id.name(), "file": c.file_value, "vehicle": c.vehicle_value }))
            .collect();
        out.json_value(
            &json!({ "file": path.display().to_string(), "compared": f.len(), "differences": list }),
        );
        return Ok(());
    }
    if changes.is_empty() {
        out.line(format!("no differences: the vehicle holds all {} values of {}", f.len(), path.display()));
    }
    for c in &changes {
        let v = c.vehicle_value.map_or("(missing)".to_string(), |v| file::value_to_string(c.id, v));
        out.line(format!(
            "{:<16} file {:>12}   vehicle {:>12} {}",
            c.id.name(),
            file::value_to_string(c.id, c.file_value),
            v,
            out.tone(Tone::Dim, c.id.meta().unit)
        ));
    }
    Ok(())
}
