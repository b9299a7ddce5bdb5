//! `cyb-params-doc`: writes `docs/params.md` from the parameter table, or with `--json` prints the
//! metadata export for the ground station.

use cyb_params::export::{DOC_PATH, markdown_doc, metadata_json};
use std::io::{ErrorKind, Write};
use std::path::Path;
use std::process::ExitCode;

const USAGE: &str = "usage: cyb-params-doc [--json]\n  (no flag)  write docs/params.md\n  --json     print the parameter metadata as JSON";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.as_slice() {
        [] => write_doc(),
        [flag] if flag == "--json" => print_json(),
        [flag] if flag == "--help" || flag == "-h" => {
            println!("{USAGE}");
            ExitCode::SUCCESS
        }
        _ => {
            eprintln!("{USAGE}");
            ExitCode::from(2)
        }
    }
}

fn write_doc() -> ExitCode {
    // The workspace root is the parent of this crate's directory.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(DOC_PATH);
    match std::fs::write(&path, markdown_doc()) {
        Ok(()) => {
            println!("wrote {DOC_PATH} ({} parameters)", cyb_params::COUNT);
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: cannot write {DOC_PATH}: {e}");
            ExitCode::FAILURE
        }
    }
}

fn print_json() -> ExitCode {
    match writeln!(std::io::stdout().lock(), "{}", metadata_json()) {
        // A reader that stops early (`| head`) is not an error.
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.kind() == ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: cannot print the metadata: {e}");
            ExitCode::FAILURE
        }
    }
}
