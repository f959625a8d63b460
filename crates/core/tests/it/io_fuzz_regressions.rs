//! The fuzz targets' seed files still read, and every input the fuzzers found crashing a reader
//! (kept here byte for byte) now gives an error instead.

use std::path::Path;

use cagefree_core::io::{MeshFormat, read_mesh_bytes};

#[test]
fn fuzz_seeds_read() {
    let seeds = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/seeds");
    let targets = [
        ("read_obj", MeshFormat::Obj),
        ("read_ply", MeshFormat::Ply),
        ("read_gltf", MeshFormat::Gltf),
        ("read_stl", MeshFormat::Stl),
        ("read_off", MeshFormat::Off),
    ];
    for (target, format) in targets {
        let mut seen = 0;
        for entry in std::fs::read_dir(seeds.join(target)).unwrap() {
            let path = entry.unwrap().path();
            let bytes = std::fs::read(&path).unwrap();
            let name = path.display().to_string();
            let mesh =
                read_mesh_bytes(&bytes, format, &name).unwrap_or_else(|error| panic!("{error}"));
            assert!(mesh.triangles.len() >= 2, "{name}");
            seen += 1;
        }
        assert!(seen > 0, "{target} has no seeds");
    }
}

/// gltf-json's validation looked up the POSITION accessor of a document whose `accessors` key
/// is misspelled (so there are none) and panicked on the index.
#[test]
fn gltf_position_accessor_that_does_not_exist() {
    let crash = br#"{"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"translation": [1, 0, 0], "children": [1]}, {"scale": [2, 2, 2], "mesh": 0}], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}, {"attributes": {"POSITION": 0}, "mode": 5}]}], "acc%ssors": [{"bufferView": 0, "componentType": 5126, "count": 5, "type": "VEC3"}, {"buuffer": 0, "byteOffset": 60, "byteLength": 12}], "buffers": [{"byteLength": 74, "uri": "data:AAAAAAAAAACAPwAAgD8AAAAAAAAAAAAAgD8AAAAAAAAAPwAAAD8AAIA/AAABAAIAAAACAAMAAAA="}]}"#;
    let error = read_mesh_bytes(crash, MeshFormat::Gltf, "crash").unwrap_err();
    assert!(error.to_string().contains("accessor 0"), "{error}");
}
