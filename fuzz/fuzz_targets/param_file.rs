#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| cyb_fuzz_harness::param_file::run(data));
