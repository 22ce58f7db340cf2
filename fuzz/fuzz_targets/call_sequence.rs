#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    actuator_fmus_fuzz::call_sequence(data);
});
