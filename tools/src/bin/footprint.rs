//! `cyb-footprint`: the flash and RAM the MAVLink endpoint costs on the Cortex-M7.
//!
//! Builds the two images of `cyb-footprint-fw` for `thumbv7em-none-eabihf` with the workspace's
//! release profile and `-C target-cpu=cortex-m7` (in `target/footprint`, so the flags do not
//! rebuild other thumbv7em builds), reads their ELF section headers and prints a markdown table:
//!
//! - flash = `.vector_table` + `.text` + `.rodata` + `.data`: the load image (`.data`'s initial
//!   values are stored in flash and copied at reset);
//! - RAM = `.data` + `.bss` + `.uninit`: the statics. The stack (the rest of RAM) is not counted.
//!
//! and the endpoint's cost as the endpoint image minus the stack image. A second table gives the
//! target's `size_of` of the endpoint's big types, read from the endpoint image's
//! `CYB_FOOTPRINT_SIZES` records (layout in `cyb_footprint_fw::type_sizes`).
//!
//! `--board` instead measures the flight firmware of the MATEK H743 (`cyb-board-matek-h743`, every
//! controller variant compiled in), built the same way, and checks it against the budget:
//! flash ≤ [`FLASH_BUDGET_BYTES`] (1 MiB) and RAM ≤ [`RAM_BUDGET_BYTES`] (512 KiB, the AXI SRAM the
//! image runs in; what the statics leave is the stack's).
//!
//! Exit 1 when an image cannot be read as expected (an allocated section the table does not know,
//! missing or malformed size records) or the board image is over budget; exit 2 when the images
//! could not be built.

use clap::Parser;
use cyb_tools::workspace_root;
use object::{Object, ObjectSection, ObjectSymbol, SectionFlags, elf};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};

/// The firmware's target triple.
const TARGET: &str = "thumbv7em-none-eabihf";

/// The code-generation flags of the images (`CARGO_ENCODED_RUSTFLAGS`, so any `RUSTFLAGS` in the
/// environment cannot change the measurement).
const RUSTFLAGS: &str = "-Ctarget-cpu=cortex-m7";

/// The firmware package.
const PACKAGE: &str = "cyb-footprint-fw";

/// The baseline image: the flight stack alone.
const STACK_BIN: &str = "cyb-footprint-stack";

/// The stack plus the MAVLink endpoint.
const ENDPOINT_BIN: &str = "cyb-footprint-endpoint";

/// The flight firmware of the MATEK H743.
const BOARD_PACKAGE: &str = "cyb-board-matek-h743";

/// The board image's flash budget [bytes] (issue 11).
const FLASH_BUDGET_BYTES: u64 = 1024 * 1024;

/// The board image's RAM budget [bytes] (issue 11): the 512 KiB AXI SRAM its `memory.x` gives it.
const RAM_BUDGET_BYTES: u64 = 512 * 1024;

/// The endpoint image's symbol holding the type sizes.
const SIZES_SYMBOL: &str = "CYB_FOOTPRINT_SIZES";

/// Bytes of a type name in a size record (`cyb_footprint_fw::type_sizes::NAME_BYTES`).
const RECORD_NAME_BYTES: usize = 24;

/// Bytes of one size record: the name, then a little-endian `u32`.
const RECORD_BYTES: usize = RECORD_NAME_BYTES + 4;

/// The allocated sections an image may have, in table order.
const COLUMNS: [&str; 6] = [".vector_table", ".text", ".rodata", ".data", ".bss", ".uninit"];

#[derive(Parser)]
#[command(name = "cyb-footprint", about = "Flash and RAM of the MAVLink endpoint on the Cortex-M7")]
struct Args {
    /// Measure this baseline ELF instead of building `cyb-footprint-stack` (needs --endpoint-elf).
    #[arg(long, requires = "endpoint_elf")]
    stack_elf: Option<PathBuf>,
    /// Measure this endpoint ELF instead of building `cyb-footprint-endpoint` (needs --stack-elf).
    #[arg(long, requires = "stack_elf")]
    endpoint_elf: Option<PathBuf>,
    /// Measure the MATEK H743 flight firmware instead, and check it against the budget.
    #[arg(long, conflicts_with_all = ["stack_elf", "endpoint_elf"])]
    board: bool,
    /// With --board: measure this ELF instead of building `cyb-board-matek-h743`.
    #[arg(long, requires = "board")]
    board_elf: Option<PathBuf>,
}

/// What the table needs of one section header.
#[derive(Clone, Debug, PartialEq)]
struct Section {
    name: String,
    size: u64,
    /// `SHF_ALLOC`: the section occupies memory at run time.
    alloc: bool,
    /// `SHF_WRITE`: it lives in RAM.
    write: bool,
    /// It has bytes in the file (not `SHT_NOBITS`): they are part of the load image.
    in_file: bool,
}

/// One image's sizes [bytes].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Footprint {
    /// The sizes of [`COLUMNS`], in that order.
    columns: [u64; COLUMNS.len()],
    /// Flash: the load image.
    flash: u64,
    /// RAM: the statics.
    ram: u64,
}

impl Footprint {
    /// Sums the allocated sections: those with file bytes are flash, the writable ones RAM. Fails
    /// on a non-empty allocated section that is not in [`COLUMNS`], so the columns always add up.
    fn of(sections: &[Section]) -> Result<Self, String> {
        let mut f = Footprint::default();
        for s in sections.iter().filter(|s| s.alloc && s.size > 0) {
            let column = COLUMNS.iter().position(|c| *c == s.name).ok_or_else(|| {
                format!("allocated section {} ({} bytes) is not in the table", s.name, s.size)
            })?;
            f.columns[column] += s.size;
            if s.in_file {
                f.flash += s.size;
            }
            if s.write {
                f.ram += s.size;
            }
        }
        Ok(f)
    }

    /// `self − base`, per column (signed: an image may lose a section's bytes).
    fn minus(&self, base: &Footprint) -> [i64; COLUMNS.len() + 2] {
        let mut d = [0i64; COLUMNS.len() + 2];
        for (i, (a, b)) in self.columns.iter().zip(&base.columns).enumerate() {
            d[i] = *a as i64 - *b as i64;
        }
        d[COLUMNS.len()] = self.flash as i64 - base.flash as i64;
        d[COLUMNS.len() + 1] = self.ram as i64 - base.ram as i64;
        d
    }
}

/// The section headers of `file`.
fn sections(file: &object::File<'_>) -> Vec<Section> {
    file.sections()
        .map(|s| {
            let (sh_type, sh_flags) = match s.flags() {
                SectionFlags::Elf { sh_type, sh_flags } => (sh_type, sh_flags),
                _ => (elf::SHT_NULL, elf::SectionFlags(0)),
            };
            Section {
                name: s.name().unwrap_or("?").to_string(),
                size: s.size(),
                alloc: sh_flags.contains(elf::SHF_ALLOC),
                write: sh_flags.contains(elf::SHF_WRITE),
                in_file: sh_type != elf::SHT_NOBITS,
            }
        })
        .collect()
}

/// Decodes size records (module docs): `(type name, size_of in bytes)`.
fn decode_size_records(bytes: &[u8]) -> Result<Vec<(String, u32)>, String> {
    if bytes.is_empty() || !bytes.len().is_multiple_of(RECORD_BYTES) {
        return Err(format!(
            "{SIZES_SYMBOL} holds {} bytes, not whole {RECORD_BYTES}-byte records",
            bytes.len()
        ));
    }
    bytes
        .chunks_exact(RECORD_BYTES)
        .map(|r| {
            let (name, size) = r.split_at(RECORD_NAME_BYTES);
            let end = name.iter().position(|b| *b == 0).unwrap_or(RECORD_NAME_BYTES);
            let name = std::str::from_utf8(&name[..end])
                .map_err(|_| format!("{SIZES_SYMBOL} has a record whose name is not UTF-8"))?;
            // `split_at` left exactly 4 bytes.
            let size = u32::from_le_bytes(size.try_into().expect("4 bytes"));
            Ok((name.to_string(), size))
        })
        .collect()
}

/// The endpoint image's size records.
fn type_sizes(file: &object::File<'_>) -> Result<Vec<(String, u32)>, String> {
    if !file.is_little_endian() {
        return Err("the endpoint image is not little-endian".into());
    }
    let symbol = file
        .symbol_by_name(SIZES_SYMBOL)
        .ok_or_else(|| format!("the endpoint image has no {SIZES_SYMBOL} symbol"))?;
    let index = symbol.section_index().ok_or_else(|| format!("{SIZES_SYMBOL} is in no section"))?;
    let section = file.section_by_index(index).map_err(|e| format!("{SIZES_SYMBOL}'s section: {e}"))?;
    let bytes = section
        .data_range(symbol.address(), symbol.size())
        .map_err(|e| format!("reading {SIZES_SYMBOL}: {e}"))?
        .ok_or_else(|| format!("{SIZES_SYMBOL} lies outside its section"))?;
    decode_size_records(bytes)
}

/// Reads `elf` and hands the parsed file to `f`.
fn with_elf<T>(elf: &Path, f: impl FnOnce(&object::File<'_>) -> Result<T, String>) -> Result<T, String> {
    let data = std::fs::read(elf).map_err(|e| format!("reading {}: {e}", elf.display()))?;
    let file = object::File::parse(&*data).map_err(|e| format!("parsing {}: {e}", elf.display()))?;
    if file.architecture() != object::Architecture::Arm {
        return Err(format!("{} is not an ARM image", elf.display()));
    }
    f(&file).map_err(|e| format!("{}: {e}", elf.display()))
}

/// Why an image is over the budget, or `Ok` when it fits.
fn check_budget(f: &Footprint, flash_budget: u64, ram_budget: u64) -> Result<(), String> {
    let mut over = Vec::new();
    if f.flash > flash_budget {
        over.push(format!("flash {} bytes > budget {flash_budget}", f.flash));
    }
    if f.ram > ram_budget {
        over.push(format!("RAM {} bytes > budget {ram_budget}", f.ram));
    }
    if over.is_empty() { Ok(()) } else { Err(format!("{BOARD_PACKAGE} is over budget: {}", over.join(", "))) }
}

/// Builds the board image and returns its ELF.
fn build_board() -> Result<PathBuf, String> {
    let stdout = cargo_build(BOARD_PACKAGE)?;
    executable(&stdout, BOARD_PACKAGE, BOARD_PACKAGE)
}

/// `cargo build` of `package`'s binaries for the firmware target (module docs); its JSON messages.
fn cargo_build(package: &str) -> Result<String, String> {
    let root = workspace_root();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let output = Command::new(cargo)
        .current_dir(&root)
        .env("CARGO_ENCODED_RUSTFLAGS", RUSTFLAGS)
        .args(["build", "--quiet", "--release", "-p", package, "--bins", "--target", TARGET])
        .arg("--target-dir")
        .arg(root.join("target/footprint"))
        .args(["--message-format=json-render-diagnostics"])
        .stderr(Stdio::inherit())
        .output()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if !output.status.success() {
        return Err(format!(
            "building {package} for {TARGET} failed (is the target installed? `rustup target add {TARGET}`)"
        ));
    }
    Ok(String::from_utf8_lossy(&output.stdout).into_owned())
}

/// The executable `name` of `package` among cargo's JSON messages.
fn executable(stdout: &str, package: &str, name: &str) -> Result<PathBuf, String> {
    stdout
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .filter(|m| m["reason"] == "compiler-artifact" && m["target"]["name"] == name)
        .find_map(|m| m["executable"].as_str().map(PathBuf::from))
        .ok_or_else(|| format!("cargo built {package} but named no {name} executable"))
}

/// Builds both images and returns their ELFs, baseline first.
fn build_images() -> Result<(PathBuf, PathBuf), String> {
    let stdout = cargo_build(PACKAGE)?;
    Ok((executable(&stdout, PACKAGE, STACK_BIN)?, executable(&stdout, PACKAGE, ENDPOINT_BIN)?))
}

fn row<T: std::fmt::Display>(name: &str, cells: &[T]) -> String {
    let cells: Vec<String> = cells.iter().map(ToString::to_string).collect();
    format!("| {name} | {} |", cells.join(" | "))
}

fn kib(bytes: i64) -> f64 {
    bytes as f64 / 1024.0
}

fn print_report(stack: &Footprint, endpoint: &Footprint, sizes: &[(String, u32)]) {
    let with_totals = |f: &Footprint| f.columns.iter().copied().chain([f.flash, f.ram]).collect::<Vec<u64>>();
    let cost = endpoint.minus(stack);
    println!("Cortex-M7 ({TARGET}, {RUSTFLAGS}, release profile), bytes:");
    println!();
    println!("| image | {} | flash | RAM |", COLUMNS.join(" | "));
    println!("|---|{}", "---:|".repeat(COLUMNS.len() + 2));
    println!("{}", row(STACK_BIN, &with_totals(stack)));
    println!("{}", row(ENDPOINT_BIN, &with_totals(endpoint)));
    println!("{}", row("endpoint − stack", &cost));
    println!();
    println!("flash = .vector_table + .text + .rodata + .data (load image); RAM = .data + .bss + .uninit");
    println!("(statics; the stack is not counted).");
    let (flash, ram) = (cost[COLUMNS.len()], cost[COLUMNS.len() + 1]);
    println!(
        "The endpoint costs {flash} bytes ({:.1} KiB) of flash and {ram} bytes ({:.1} KiB) of RAM.",
        kib(flash),
        kib(ram)
    );
    println!();
    println!("| type | size_of on {TARGET} [bytes] |");
    println!("|---|---:|");
    for (name, size) in sizes {
        println!("| {name} | {size} |");
    }
}

fn print_board_report(board: &Footprint) {
    let with_totals: Vec<u64> = board.columns.iter().copied().chain([board.flash, board.ram]).collect();
    println!("Cortex-M7 ({TARGET}, {RUSTFLAGS}, release profile), bytes:");
    println!();
    println!("| image | {} | flash | RAM |", COLUMNS.join(" | "));
    println!("|---|{}", "---:|".repeat(COLUMNS.len() + 2));
    println!("{}", row(BOARD_PACKAGE, &with_totals));
    let blanks = vec![""; COLUMNS.len()];
    println!("| budget | {} | {FLASH_BUDGET_BYTES} | {RAM_BUDGET_BYTES} |", blanks.join(" | "));
    println!();
    println!("flash = .vector_table + .text + .rodata + .data (load image); RAM = .data + .bss + .uninit");
    println!("(statics; the stack has the rest of the 512 KiB AXI SRAM).");
    let pct = |used: u64, budget: u64| 100.0 * used as f64 / budget as f64;
    println!(
        "Flash {:.1} KiB of {} KiB ({:.0} %), RAM {:.1} KiB of {} KiB ({:.0} %); {:.1} KiB of RAM left for the stack.",
        kib(board.flash as i64),
        FLASH_BUDGET_BYTES / 1024,
        pct(board.flash, FLASH_BUDGET_BYTES),
        kib(board.ram as i64),
        RAM_BUDGET_BYTES / 1024,
        pct(board.ram, RAM_BUDGET_BYTES),
        kib(RAM_BUDGET_BYTES.saturating_sub(board.ram) as i64)
    );
}

fn run_board(args: &Args) -> Result<Result<(), String>, String> {
    let elf = match &args.board_elf {
        Some(e) => e.clone(),
        None => build_board()?,
    };
    Ok(with_elf(&elf, |f| Footprint::of(&sections(f))).and_then(|board| {
        print_board_report(&board);
        check_budget(&board, FLASH_BUDGET_BYTES, RAM_BUDGET_BYTES)
    }))
}

fn run(args: &Args) -> Result<Result<(), String>, String> {
    if args.board {
        return run_board(args);
    }
    let (stack_elf, endpoint_elf) = match (&args.stack_elf, &args.endpoint_elf) {
        (Some(s), Some(e)) => (s.clone(), e.clone()),
        _ => build_images()?,
    };
    let measured = with_elf(&stack_elf, |f| Footprint::of(&sections(f))).and_then(|stack| {
        with_elf(&endpoint_elf, |f| Ok((stack, Footprint::of(&sections(f))?, type_sizes(f)?)))
    });
    Ok(measured.map(|(stack, endpoint, sizes)| print_report(&stack, &endpoint, &sizes)))
}

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(Ok(())) => ExitCode::SUCCESS,
        Ok(Err(failure)) => {
            eprintln!("cyb-footprint: {failure}");
            ExitCode::from(1)
        }
        Err(cannot_run) => {
            eprintln!("cyb-footprint: {cannot_run}");
            ExitCode::from(2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn section(name: &str, size: u64, write: bool, in_file: bool) -> Section {
        Section { name: name.into(), size, alloc: true, write, in_file }
    }

    /// cortex-m-rt's layout: code and constants in flash, `.data` in both, `.bss` in RAM only.
    fn image(text: u64, data: u64, bss: u64) -> Vec<Section> {
        vec![
            section(".vector_table", 1024, false, true),
            section(".text", text, false, true),
            section(".rodata", 100, false, true),
            section(".data", data, true, true),
            section(".gnu.sgstubs", 0, false, true),
            section(".bss", bss, true, false),
            Section { name: ".debug_info".into(), size: 9999, alloc: false, write: false, in_file: true },
        ]
    }

    #[test]
    fn flash_is_the_load_image_and_ram_the_statics() {
        let f = Footprint::of(&image(5000, 8, 300)).expect("known sections");
        assert_eq!(f.columns, [1024, 5000, 100, 8, 300, 0]);
        assert_eq!(f.flash, 1024 + 5000 + 100 + 8);
        assert_eq!(f.ram, 8 + 300);
    }

    #[test]
    fn the_cost_is_the_difference_per_column() {
        let stack = Footprint::of(&image(5000, 8, 300)).expect("known sections");
        let endpoint = Footprint::of(&image(7000, 4, 900)).expect("known sections");
        assert_eq!(endpoint.minus(&stack), [0, 2000, 0, -4, 600, 0, 1996, 596]);
    }

    #[test]
    fn an_unknown_allocated_section_is_an_error() {
        let mut sections = image(5000, 8, 300);
        sections.push(section(".ramfunc", 64, true, true));
        assert!(Footprint::of(&sections).unwrap_err().contains(".ramfunc"));
    }

    #[test]
    fn the_budget_check_fails_on_either_figure_over() {
        let f = Footprint::of(&image(5000, 8, 300)).expect("known sections");
        // flash 6132, RAM 308.
        assert_eq!(check_budget(&f, 6132, 308), Ok(()));
        let flash = check_budget(&f, 6131, 308).unwrap_err();
        assert!(flash.contains("flash 6132 bytes > budget 6131") && !flash.contains("RAM"), "{flash}");
        let ram = check_budget(&f, 6132, 307).unwrap_err();
        assert!(ram.contains("RAM 308 bytes > budget 307") && !ram.contains("flash"), "{ram}");
        assert!(check_budget(&f, 0, 0).unwrap_err().contains(", "));
    }

    #[test]
    fn size_records_decode_and_bad_lengths_are_refused() {
        let mut bytes = Vec::new();
        for (name, size) in [("Endpoint", 19512u32), ("UploadReceiver", 7)] {
            let mut padded = [0u8; RECORD_NAME_BYTES];
            padded[..name.len()].copy_from_slice(name.as_bytes());
            bytes.extend_from_slice(&padded);
            bytes.extend_from_slice(&size.to_le_bytes());
        }
        let records = decode_size_records(&bytes).expect("whole records");
        assert_eq!(records, vec![("Endpoint".to_string(), 19512), ("UploadReceiver".to_string(), 7)]);
        assert!(decode_size_records(&bytes[..RECORD_BYTES + 3]).is_err());
        assert!(decode_size_records(&[]).is_err());
    }
}
