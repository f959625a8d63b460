//! `cagefree coords`: the coordinate matrix as .npy, and only as .npy.

use super::{scene_with_local_mesh, stderr_line, write_command, write_scene};

#[test]
fn coords_writes_a_numpy_matrix_whose_rows_are_partitions_of_unity() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "paper");
    let out = dir.path().join("alpha.npy");
    let output = write_command("coords", &scene, &out);
    assert!(output.status.success(), "{output:?}");
    let bytes = std::fs::read(&out).unwrap();
    let npy = npyz::NpyFile::new(&bytes[..]).unwrap();
    assert_eq!(npy.shape(), &[529, 10]);
    let alpha: Vec<f64> = npy.into_vec().unwrap();
    for row in alpha.chunks(10) {
        assert!((row.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    }
}

#[test]
fn coords_writes_only_npy() {
    let dir = tempfile::tempdir().unwrap();
    let (scene, mesh) = scene_with_local_mesh(dir.path());
    let scene_before = std::fs::read(&scene).unwrap();
    let mesh_before = std::fs::read(&mesh).unwrap();
    for out in [&scene, &mesh, &dir.path().join("alpha.txt")] {
        let output = write_command("coords", &scene, out);
        assert!(!output.status.success(), "{output:?}");
        let line = stderr_line(&output);
        assert!(line.contains("only as .npy"), "{line}");
    }
    assert_eq!(std::fs::read(&scene).unwrap(), scene_before);
    assert_eq!(std::fs::read(&mesh).unwrap(), mesh_before);
    let output = write_command("coords", &scene, &dir.path().join("ALPHA.NPY"));
    assert!(output.status.success(), "{output:?}");
}
