//! What every fuzz target checks: reading arbitrary bytes never panics (libFuzzer reports
//! panics, overflows and oversized allocations as crashes), and a mesh that reads is valid.

use cagefree_core::io::{MeshFormat, read_mesh_bytes};

pub fn read_and_check(bytes: &[u8], format: MeshFormat) {
    let Ok(mesh) = read_mesh_bytes(bytes, format, "fuzz input") else {
        return;
    };
    assert!(!mesh.triangles.is_empty());
    assert!(mesh.positions.iter().all(|p| p.is_finite()));
    let vertex_count = mesh.vertex_count();
    assert!(
        mesh.triangles
            .iter()
            .flatten()
            .all(|&corner| (corner as usize) < vertex_count)
    );
}
