#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    wobble_fuzz::gltf(data);
});
