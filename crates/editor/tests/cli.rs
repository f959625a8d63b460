//! End-to-end tests of the `cagefree` subcommands, run as a user runs them.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn cagefree(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cagefree"))
        .args(args)
        .output()
        .expect("the cagefree binary runs")
}

fn teapot_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/teapot.obj")
}

/// A scene on the teapot (about 32 x 16 x 20 units): 8 points around it, two interior points, one of them dragged.
fn write_scene(dir: &Path, handles: &str) -> PathBuf {
    let scene = dir.join("scene.json");
    let json = format!(
        r#"{{"version": 1, "mesh": {:?}, "handles": "{handles}", "control_points": [
            {{"rest": [-18, -9, -12]}}, {{"rest": [18, -9, -12]}}, {{"rest": [-18, 9, -12]}}, {{"rest": [18, 9, -12]}},
            {{"rest": [-18, -9, 12]}}, {{"rest": [18, -9, 12]}}, {{"rest": [-18, 9, 12]}}, {{"rest": [18, 9, 12]}},
            {{"rest": [0, 1.5, 0], "deformed": [0, 5, 0]}}, {{"rest": [6, 2, 0.5]}}
        ]}}"#,
        teapot_path().display().to_string()
    );
    std::fs::write(&scene, json).expect("the temporary folder is writable");
    scene
}

fn stderr_line(output: &Output) -> String {
    let text = String::from_utf8_lossy(&output.stderr).trim().to_owned();
    assert_eq!(text.lines().count(), 1, "expected one line, got {text:?}");
    text
}

#[test]
fn coords_writes_a_numpy_matrix_whose_rows_are_partitions_of_unity() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "paper");
    let out = dir.path().join("alpha.npy");
    let output = cagefree(&[
        "coords",
        "--scene",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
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
fn deform_writes_every_format_with_the_files_vertex_count() {
    let dir = tempfile::tempdir().unwrap();
    for handles in ["paper", "interpolating"] {
        let scene = write_scene(dir.path(), handles);
        for ext in ["obj", "ply", "glb", "stl"] {
            let out = dir.path().join(format!("deformed-{handles}.{ext}"));
            let output = cagefree(&[
                "deform",
                "--scene",
                scene.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
            ]);
            assert!(output.status.success(), "{output:?}");
            let mesh = cagefree_core::io::read_mesh(&out).unwrap();
            assert_eq!(mesh.triangles.len(), 992);
            if ext != "stl" {
                assert_eq!(mesh.positions.len(), 529);
            }
        }
    }
    let rest = cagefree_core::io::read_mesh(&teapot_path()).unwrap();
    let paper = cagefree_core::io::read_mesh(&dir.path().join("deformed-paper.obj")).unwrap();
    let moved = rest
        .positions
        .iter()
        .zip(&paper.positions)
        .filter(|(a, b)| a.distance(**b) > 1e-3)
        .count();
    assert!(
        moved > 100,
        "dragging an interior point moved only {moved} vertices"
    );
}

#[test]
fn info_reports_the_partitions() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "paper");
    let output = cagefree(&["info", "--scene", scene.to_str().unwrap(), "--json"]);
    assert!(output.status.success(), "{output:?}");
    let info: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(info["hull_points"].as_array().unwrap().len(), 8);
    assert_eq!(info["interior_points"], serde_json::json!([8, 9]));
    assert_eq!(info["convexes_per_partition"], serde_json::json!([1, 15]));
    assert_eq!(info["vertices_outside_hull"], 0);
}

#[test]
fn bench_prints_the_table_1_columns() {
    let output = cagefree(&["bench", "--json", "--runs", "1"]);
    assert!(output.status.success(), "{output:?}");
    let rows: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let row = &rows[0];
    for key in [
        "model",
        "model_points",
        "q",
        "interior_q",
        "convexes",
        "connectivity_ms",
        "gbc_ms",
        "total_ms",
        "gbc_first_ms",
        "deform_ms",
        "drag_deform_ms",
        "insert_ms",
        "insert_first_ms",
    ] {
        assert!(!row[key].is_null(), "missing {key} in {row}");
    }
    let kernels = ["AVX-512 f32", "AVX2+FMA f32", "scalar f64"];
    assert!(
        kernels.iter().any(|&k| row["hull_kernel"] == k),
        "hull_kernel in {row}"
    );
    assert_eq!(
        (
            row["model_points"].as_u64(),
            row["q"].as_u64(),
            row["convexes"].as_u64()
        ),
        (Some(529), Some(14), Some(28))
    );
    // The upload and the render need a GPU adapter (lavapipe here); a drag frame includes its
    // eq. 2.
    let drag_ms = row["drag_frame_ms"].as_f64();
    let has_adapter = row["upload_ms"].as_f64().is_some();
    assert_eq!(has_adapter, drag_ms.is_some(), "{row}");
    assert_eq!(has_adapter, row["render_ms"].as_f64().is_some(), "{row}");
    if let Some(drag_ms) = drag_ms {
        assert!(drag_ms >= row["drag_deform_ms"].as_f64().unwrap(), "{row}");
    }
}

#[test]
fn bad_input_gives_one_line_naming_the_file_and_the_problem() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("broken.json");
    std::fs::write(&scene, r#"{"version": 1, "mesh": "missing.obj"}"#).unwrap();
    let output = cagefree(&["info", "--scene", scene.to_str().unwrap()]);
    assert!(!output.status.success());
    assert!(stderr_line(&output).contains("missing.obj"));

    std::fs::write(
        &scene,
        r#"{"version": 1, "mesh": "a.obj", "control_points": [{"rest": [0, 0]}]}"#,
    )
    .unwrap();
    let output = cagefree(&[
        "coords",
        "--scene",
        scene.to_str().unwrap(),
        "--out",
        "x.npy",
    ]);
    let line = stderr_line(&output);
    assert!(
        line.contains("broken.json") && line.contains("line 1"),
        "{line}"
    );

    let duplicate = write_scene(dir.path(), "paper");
    let text = std::fs::read_to_string(&duplicate)
        .unwrap()
        .replace("[6, 2, 0.5]", "[0, 1.5, 0]");
    std::fs::write(&duplicate, text).unwrap();
    let output = cagefree(&["info", "--scene", duplicate.to_str().unwrap()]);
    let line = stderr_line(&output);
    assert!(
        line.contains("control_points") && line.contains("#8 and #9"),
        "{line}"
    );
}

/// `cagefree` with the environment of a headless machine (CI, ssh, a container): no
/// `XDG_RUNTIME_DIR`, and temporary files in `tmp`, to see what the run leaves there.
fn cagefree_headless(args: &[&str], tmp: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cagefree"))
        .args(args)
        .env_remove("XDG_RUNTIME_DIR")
        .env("TMPDIR", tmp)
        .output()
        .expect("the cagefree binary runs")
}

#[test]
fn without_xdg_runtime_dir_a_render_prints_nothing_on_stderr_and_leaves_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "paper");
    let out = dir.path().join("shot.png");
    let tmp = dir.path().join("tmp");
    std::fs::create_dir(&tmp).unwrap();
    let output = cagefree_headless(
        &[
            "render",
            "--scene",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--size",
            "160x120",
        ],
        &tmp,
    );
    assert!(output.status.success(), "{output:?}");
    assert_eq!(String::from_utf8_lossy(&output.stderr), "");
    assert!(image::open(&out).is_ok());
    let left: Vec<_> = std::fs::read_dir(&tmp).unwrap().collect();
    assert!(left.is_empty(), "the run left {left:?}");
}

#[test]
fn without_xdg_runtime_dir_bench_of_a_missing_mesh_prints_only_its_error() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("missing.ply");
    let output = cagefree_headless(
        &["bench", "--runs", "1", missing.to_str().unwrap()],
        dir.path(),
    );
    assert!(!output.status.success());
    let line = stderr_line(&output);
    assert!(
        line.starts_with("cagefree: ") && line.contains("missing.ply"),
        "{line}"
    );
}
