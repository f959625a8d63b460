#![no_main]

use cagefree_core::io::MeshFormat;

// JSON .gltf and binary .glb take the same path: the reader tells them apart by the magic.
libfuzzer_sys::fuzz_target!(|bytes: &[u8]| {
    cagefree_fuzz::read_and_check(bytes, MeshFormat::Gltf);
});
