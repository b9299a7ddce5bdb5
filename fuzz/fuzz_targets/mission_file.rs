#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| cyb_fuzz_harness::mission_file::run(data));
