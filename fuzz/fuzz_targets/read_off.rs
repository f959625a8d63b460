#![no_main]

use cagefree_core::io::MeshFormat;

libfuzzer_sys::fuzz_target!(|bytes: &[u8]| {
    cagefree_fuzz::read_and_check(bytes, MeshFormat::Off);
});
