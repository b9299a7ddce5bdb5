//! Replays the committed corpus (`fuzz/corpus/<target>/`) through the fuzz targets' bodies on
//! stable, so each entry (the seeds and the inputs that once found a bug) is a regression test of
//! the normal test run. A target's body panics when one of its invariants breaks.

use std::path::PathBuf;

fn corpus(target: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../fuzz/corpus").join(target);
    let mut entries: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("a readable corpus entry").path())
        .collect();
    entries.sort();
    assert!(!entries.is_empty(), "{}: no corpus", dir.display());
    entries
        .into_iter()
        .map(|p| {
            let bytes = std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            (p, bytes)
        })
        .collect()
}

fn replay(target: &str, body: fn(&[u8])) {
    for (path, bytes) in corpus(target) {
        if let Err(panic) = std::panic::catch_unwind(|| body(&bytes)) {
            let why = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            panic!("{}: {why}", path.display());
        }
    }
}

#[test]
fn frame_endpoint_corpus() {
    replay("frame_endpoint", cyb_fuzz_harness::frame_endpoint::run_bytes);
}

#[test]
fn frame_messages_corpus() {
    replay("frame_messages", cyb_fuzz_harness::frame_endpoint::run_messages);
}

#[test]
fn mission_file_corpus() {
    replay("mission_file", cyb_fuzz_harness::mission_file::run);
}

#[test]
fn param_file_corpus() {
    replay("param_file", cyb_fuzz_harness::param_file::run);
}

#[test]
fn trajectory_upload_corpus() {
    replay("trajectory_upload", cyb_fuzz_harness::trajectory_upload::run);
}

/// The upload corpus reaches accepted uploads, so the invariant about what gets loaded is exercised.
#[test]
fn the_upload_corpus_gets_uploads_accepted() {
    let accepted: usize = corpus("trajectory_upload")
        .iter()
        .map(|(_, b)| cyb_fuzz_harness::trajectory_upload::run_counting(b))
        .sum();
    assert!(accepted > 0, "no committed trajectory_upload input gets an upload accepted");
}

/// The seeds built in code (`cyb_fuzz_harness::seeds`) are in the corpus as they are built now.
#[test]
fn the_built_seeds_are_committed() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../fuzz/corpus/frame_endpoint");
    for (name, bytes) in cyb_fuzz_harness::seeds::frame_endpoint() {
        let path = dir.join(name);
        if std::env::var_os("CYB_FUZZ_WRITE_SEEDS").is_some() {
            std::fs::write(&path, &bytes).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        }
        let committed = std::fs::read(&path)
            .unwrap_or_else(|e| panic!("{}: {e} (CYB_FUZZ_WRITE_SEEDS=1 writes it)", path.display()));
        assert_eq!(
            committed,
            bytes,
            "{}: differs from the seed built (CYB_FUZZ_WRITE_SEEDS=1 rewrites it)",
            path.display()
        );
    }
}
