//! `cyb`: the ground station's command line (`cyb --help`; `docs/cli.md`).

use clap::Parser;

fn main() -> std::process::ExitCode {
    let cli = cyb_gcs::cli::Cli::parse();
    cyb_gcs::cli::main(cli)
}
