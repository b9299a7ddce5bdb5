//! # cyb-fuzz-harness: the bodies of the fuzz targets
//!
//! Each `pub fn` here takes the fuzzer's input and panics only when an invariant of the code under
//! test is broken (or when that code panics itself). libFuzzer calls them from `fuzz/fuzz_targets/`
//! (nightly, `cargo +nightly fuzz run TARGET`); `tests/corpus.rs` replays the committed corpus in
//! `fuzz/corpus/` through the same functions on stable, so every corpus entry is a regression test
//! of the normal test run. `docs/fuzzing.md` lists the targets and what each one asserts.
//!
//! - [`frame_endpoint::run_bytes`]: arbitrary bytes, in arbitrary chunks, into the vehicle's
//!   [`Receiver`](cyb_protocol::framing::Receiver) and every decoded message into the real
//!   [`Endpoint`](cyb_endpoint::Endpoint) and [`Vehicle`](cyb_endpoint::Vehicle), ticked at advancing
//!   times; afterwards the link must still answer a parameter read.
//! - [`frame_endpoint::run_messages`]: the same rig fed a structured sequence of valid messages of
//!   our dialect (commands, parameter sets, uploads, any message id with any payload), encoded, with
//!   byte noise, so the fuzzer reaches armed and flying states.
//! - [`mission_file::run`]: the mission readers (TOML, upstream YAML) and the polynomial file reader.
//! - [`param_file::run`]: the parameter file reader.
//! - [`trajectory_upload::run`]: the upload state machine, through the endpoint, against an
//!   arbitrary sequence of BEGINs, segments, cancels and time jumps: the loaded trajectory is only
//!   ever the old one or a complete new one, exactly as sent.

pub mod frame_endpoint;
pub mod mission_file;
pub mod param_file;
pub mod rig;
pub mod seeds;
pub mod trajectory_upload;
