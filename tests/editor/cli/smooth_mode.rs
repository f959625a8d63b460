//! The smooth coordinate mode through every command, and its `locality` key.

use std::path::Path;

use super::{cagefree, run_ok, stderr_line, write_args, write_scene, write_scene_with};

const SMOOTH: &str = r#""coordinates": "smooth", "locality": 3,"#;

/// `cagefree coords` of `scene` into `dir`, as a dense row-major matrix of 10 columns.
fn coords_of(dir: &Path, scene: &Path) -> Vec<f64> {
    let out = dir.join("alpha.npy");
    run_ok(&write_args("coords", scene, &out));
    let bytes = std::fs::read(&out).expect("coords wrote its output");
    let npy = npyz::NpyFile::new(&bytes[..]).expect("coords writes .npy");
    assert_eq!(npy.shape(), &[529, 10]);
    npy.into_vec().expect("coords writes float64")
}

#[test]
fn info_coords_deform_and_render_honour_the_smooth_mode() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene_with(dir.path(), "paper", SMOOTH);
    let output = cagefree(&["info", "--scene", scene.to_str().unwrap(), "--json"]);
    assert!(output.status.success(), "{output:?}");
    let info: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(info["coordinates"], "smooth");
    assert_eq!(info["locality"], 3.0);
    let output = cagefree(&["info", "--scene", scene.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(text.contains("coordinates: smooth, locality 3"), "{text}");

    // Every vertex is inside the hull: the smooth weights are all positive, the paper's are
    // zero outside each vertex's cell.
    let smooth = coords_of(dir.path(), &scene);
    for row in smooth.chunks(10) {
        assert!((row.iter().sum::<f64>() - 1.0).abs() < 1e-9, "{row:?}");
        assert!(row.iter().all(|&w| w > 0.0), "{row:?}");
    }
    let deformed = |scene: &Path, name: &str| {
        let out = dir.path().join(name);
        run_ok(&write_args("deform", scene, &out));
        cagefree_core::io::read_mesh(&out).unwrap().positions
    };
    let rendered = |scene: &Path, name: &str| {
        let out = dir.path().join(name);
        let mut args = write_args("render", scene, &out);
        args.extend(["--size", "160x120"]);
        run_ok(&args);
        std::fs::read(out).unwrap()
    };
    let (smooth_mesh, smooth_image) = (
        deformed(&scene, "smooth.obj"),
        rendered(&scene, "smooth.png"),
    );
    let paper_scene = write_scene(dir.path(), "paper");
    let paper = coords_of(dir.path(), &paper_scene);
    assert!(paper.contains(&0.0));
    let paper_mesh = deformed(&paper_scene, "paper.obj");
    let moved = paper_mesh
        .iter()
        .zip(&smooth_mesh)
        .filter(|(a, b)| a.distance(**b) > 1e-3)
        .count();
    assert!(moved > 100, "the modes differ at only {moved} vertices");
    assert_ne!(rendered(&paper_scene, "paper.png"), smooth_image);
}

#[test]
fn a_bad_locality_is_one_line_that_says_how_to_fix_it() {
    let dir = tempfile::tempdir().unwrap();
    for (keys, fix) in [
        (
            r#""coordinates": "smooth", "locality": 0,"#,
            "greater than 0 and at most 8",
        ),
        (
            r#""coordinates": "smooth", "locality": -2,"#,
            "greater than 0 and at most 8",
        ),
        (
            r#""locality": 2,"#,
            "set \"coordinates\": \"smooth\" or remove \"locality\"",
        ),
    ] {
        let scene = write_scene_with(dir.path(), "paper", keys);
        let output = cagefree(&["info", "--scene", scene.to_str().unwrap()]);
        assert!(!output.status.success());
        let line = stderr_line(&output);
        assert!(
            line.contains("scene.json") && line.contains("\"locality\"") && line.contains(fix),
            "{line}"
        );
    }
}
