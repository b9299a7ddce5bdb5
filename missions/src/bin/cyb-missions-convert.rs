//! `cyb-missions-convert`: upstream YAML schedules → Cybflight TOML missions.
//!
//! ```text
//! cyb-missions-convert [--upstream] --out-dir DIR FILE.yaml...
//! ```
//!
//! Writes `DIR/<stem>.toml` for each input. `--upstream` marks the inputs as copies of the upstream
//! cybflight missions and writes their attribution into `[source]`.

use cyb_missions::format::{parse_yaml_str, to_toml_string};
use cyb_missions::reference_set::{conversion_header, upstream_attribution};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

const USAGE: &str = "usage: cyb-missions-convert [--upstream] --out-dir DIR FILE.yaml...";

fn main() -> ExitCode {
    match run(std::env::args().skip(1).collect()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("cyb-missions-convert: {message}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: Vec<String>) -> Result<(), String> {
    let mut upstream = false;
    let mut out_dir: Option<PathBuf> = None;
    let mut inputs = Vec::new();
    let mut args = args.into_iter();
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--upstream" => upstream = true,
            "--out-dir" => {
                out_dir = Some(args.next().ok_or(format!("--out-dir needs a value\n{USAGE}"))?.into())
            }
            "-h" | "--help" => return Err(USAGE.to_string()),
            _ => inputs.push(PathBuf::from(arg)),
        }
    }
    let out_dir = out_dir.ok_or(format!("--out-dir is required\n{USAGE}"))?;
    if inputs.is_empty() {
        return Err(format!("no input file\n{USAGE}"));
    }
    for input in &inputs {
        let output = convert(input, &out_dir, upstream)?;
        println!("{} -> {}", input.display(), output.display());
    }
    Ok(())
}

fn convert(input: &Path, out_dir: &Path, upstream: bool) -> Result<PathBuf, String> {
    let file = input.display().to_string();
    let text = std::fs::read_to_string(input).map_err(|e| format!("{file}: cannot read: {e}"))?;
    let mut mission = parse_yaml_str(&text, &file).map_err(|e| e.to_string())?;
    let file_name = input.file_name().and_then(|n| n.to_str()).unwrap_or(&file);
    if upstream {
        mission.source = Some(upstream_attribution(file_name));
    }
    let output = out_dir.join(format!("{}.toml", mission.name));
    std::fs::write(&output, to_toml_string(&mission, &conversion_header(file_name, upstream)))
        .map_err(|e| format!("{}: cannot write: {e}", output.display()))?;
    Ok(output)
}
