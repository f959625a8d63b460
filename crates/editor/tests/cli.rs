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

/// The rest positions of `write_scene`'s control points.
const SCENE_POINTS: [[f64; 3]; 10] = [
    [-18.0, -9.0, -12.0],
    [18.0, -9.0, -12.0],
    [-18.0, 9.0, -12.0],
    [18.0, 9.0, -12.0],
    [-18.0, -9.0, 12.0],
    [18.0, -9.0, 12.0],
    [-18.0, 9.0, 12.0],
    [18.0, 9.0, 12.0],
    [0.0, 1.5, 0.0],
    [6.0, 2.0, 0.5],
];

/// A scene on the teapot with control points `rest`, the mesh and the points scaled by `scale`.
fn write_scaled_scene(dir: &Path, scale: f64, rest: &[[f64; 3]]) -> PathBuf {
    let obj = std::fs::read_to_string(teapot_path()).expect("the teapot is in assets/");
    let scaled: String = obj
        .lines()
        .map(|line| match line.strip_prefix("v ") {
            Some(xyz) => {
                let v: Vec<String> = xyz
                    .split_whitespace()
                    .map(|x| {
                        format!(
                            "{:e}",
                            x.parse::<f64>()
                                .expect("the teapot's coordinates are numbers")
                                * scale
                        )
                    })
                    .collect();
                format!("v {}\n", v.join(" "))
            }
            None => format!("{line}\n"),
        })
        .collect();
    let mesh = dir.join(format!("teapot-{scale:e}.obj"));
    std::fs::write(&mesh, scaled).expect("the temporary folder is writable");
    let points: Vec<String> = rest
        .iter()
        .map(|p| {
            let [x, y, z] = p.map(|c: f64| c * scale);
            format!(r#"{{"rest": [{x:e}, {y:e}, {z:e}]}}"#)
        })
        .collect();
    let scene = dir.join(format!("scene-{scale:e}.json"));
    let json = format!(
        r#"{{"version": 1, "mesh": {:?}, "control_points": [{}]}}"#,
        mesh.display().to_string(),
        points.join(", ")
    );
    std::fs::write(&scene, json).expect("the temporary folder is writable");
    scene
}

fn read_npy(path: &Path) -> Vec<f64> {
    let bytes = std::fs::read(path).expect("coords wrote its output");
    npyz::NpyFile::new(&bytes[..])
        .and_then(|npy| npy.into_vec())
        .expect("coords writes a valid .npy")
}

#[test]
fn info_and_coords_do_not_depend_on_the_units() {
    let dir = tempfile::tempdir().unwrap();
    let mut reference: Option<(serde_json::Value, Vec<f64>)> = None;
    for scale in [1.0, 1e-200, 1e-110, 1e-3, 1e100, 1e110, 1e200] {
        let scene = write_scaled_scene(dir.path(), scale, &SCENE_POINTS);
        let output = cagefree(&["info", "--scene", scene.to_str().unwrap(), "--json"]);
        assert!(output.status.success(), "{scale:e}: {output:?}");
        let info: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
        let out = dir.path().join(format!("alpha-{scale:e}.npy"));
        let output = cagefree(&[
            "coords",
            "--scene",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(output.status.success(), "{scale:e}: {output:?}");
        let alpha = read_npy(&out);
        assert!(
            alpha.iter().all(|w| w.is_finite()),
            "{scale:e}: NaN written"
        );
        match &reference {
            None => reference = Some((info, alpha)),
            Some((expected, expected_alpha)) => {
                for key in [
                    "hull_points",
                    "interior_points",
                    "convexes_per_partition",
                    "vertices_outside_hull",
                ] {
                    assert_eq!(info[key], expected[key], "{scale:e}: {key}");
                }
                let quality = info["worst_cell_quality"].as_f64().unwrap();
                let expected_quality = expected["worst_cell_quality"].as_f64().unwrap();
                assert!((quality - expected_quality).abs() < 1e-12, "{scale:e}");
                let difference = alpha
                    .iter()
                    .zip(expected_alpha)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                assert!(
                    difference < 1e-12,
                    "{scale:e}: coordinates differ by {difference}"
                );
            }
        }
    }
    let (info, _) = reference.unwrap();
    assert_eq!(info["convexes_per_partition"], serde_json::json!([1, 15]));
}

#[test]
fn a_point_near_a_cell_face_splits_both_cells() {
    let dir = tempfile::tempdir().unwrap();
    let mesh = dir.path().join("tet.obj");
    std::fs::write(&mesh, "v 0.1 0.2 0.3\nv 0.5 0.1 0.2\nv 0.2 0.6 0.1\nv 0.3 0.2 0.7\nf 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n").unwrap();
    let scene = dir.path().join("box.json");
    let corners: Vec<String> = (0..8)
        .map(|i| {
            let c = |bit: i32| if i & bit == 0 { -1 } else { 1 };
            format!(r#"{{"rest": [{}, {}, {}]}}"#, c(1), c(2), c(4))
        })
        .collect();
    std::fs::write(
        &scene,
        format!(
            r#"{{"version": 1, "mesh": "tet.obj", "control_points": [{}, {{"rest": [0, 0, 0]}}, {{"rest": [0.5, 0.500000000001, 0]}}]}}"#,
            corners.join(", ")
        ),
    )
    .unwrap();
    let output = cagefree(&["info", "--scene", scene.to_str().unwrap()]);
    assert!(output.status.success(), "{output:?}");
    let text = String::from_utf8(output.stdout).unwrap();
    assert!(
        text.contains("convexes: partition 0: 1, partition 1: 16 (total 17)"),
        "{text}"
    );
    assert!(text.contains("worst cell quality: "), "{text}");
    assert!(!text.contains("sliver"), "{text}");
    let output = cagefree(&["info", "--scene", scene.to_str().unwrap(), "--json"]);
    let info: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let quality = info["worst_cell_quality"].as_f64().unwrap();
    assert!(quality > 0.01 && quality <= 1.0, "{info}");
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
    // The upload needs a GPU adapter (lavapipe here); a drag frame includes its eq. 2.
    let drag_ms = row["drag_frame_ms"].as_f64();
    assert_eq!(
        row["upload_ms"].as_f64().is_some(),
        drag_ms.is_some(),
        "{row}"
    );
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

    // At 1e200 the distances are the scene's, not infinite.
    let mut points = SCENE_POINTS;
    points[9] = [0.0, 1.5 + 1e-12, 0.0];
    let huge = write_scaled_scene(dir.path(), 1e200, &points);
    let output = cagefree(&["info", "--scene", huge.to_str().unwrap()]);
    let line = stderr_line(&output);
    assert!(
        line.contains("#8 and #9") && line.contains("9.999e187 apart") && !line.contains("inf"),
        "{line}"
    );
}
