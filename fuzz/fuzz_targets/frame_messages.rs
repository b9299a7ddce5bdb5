#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| cyb_fuzz_harness::frame_endpoint::run_messages(data));
