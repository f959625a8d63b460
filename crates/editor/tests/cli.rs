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
    write_scene_with(dir, handles, "")
}

/// [`write_scene`] with more top-level keys, `keys` (`"coordinates": "smooth",` for example).
fn write_scene_with(dir: &Path, handles: &str, keys: &str) -> PathBuf {
    let scene = dir.join("scene.json");
    let json = format!(
        r#"{{"version": 1, "mesh": {:?}, "handles": "{handles}", {keys} "control_points": [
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

const SMOOTH: &str = r#""coordinates": "smooth", "locality": 3,"#;

/// `cagefree coords` of `scene` into `dir`, as a dense row-major matrix of 10 columns.
fn coords_of(dir: &Path, scene: &Path) -> Vec<f64> {
    let out = dir.join("alpha.npy");
    let text = |path: &Path| path.to_str().expect("temporary paths are UTF-8").to_owned();
    run_ok(&["coords", "--scene", &text(scene), "--out", &text(&out)]);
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
        run_ok(&[
            "deform",
            "--scene",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        cagefree_core::io::read_mesh(&out).unwrap().positions
    };
    let rendered = |scene: &Path, name: &str| {
        let out = dir.path().join(name);
        run_ok(&[
            "render",
            "--scene",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--size",
            "160x120",
        ]);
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
        "gbc_smooth_ms",
        "insert_smooth_ms",
        "drag_deform_smooth_ms",
        "animate_10_keys_ms",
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

/// A key of the teapot scene: its time, and the two points it moves with their targets.
type Key = (f64, [(usize, [f64; 3]); 2]);

/// The teapot scene's 10 points posed in three keys (at 0, 0.5 and 2 s): the rest pose, then
/// interior point 8 raised and hull point 1 pulled out, then interior point 9 lowered and hull
/// point 6 lifted.
const KEYS: [Key; 3] = [
    (0.0, [(8, [0.0, 1.5, 0.0]), (9, [6.0, 2.0, 0.5])]),
    (0.5, [(8, [0.0, 5.0, 0.0]), (1, [22.0, -9.0, -14.0])]),
    (2.0, [(9, [6.0, -3.0, 2.0]), (6, [-18.0, 13.0, 12.0])]),
];

/// The rest positions of [`write_scene`]'s points.
const REST: [[f64; 3]; 10] = [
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

/// The targets of key `key`, one per point.
fn key_targets(key: usize) -> Vec<[f64; 3]> {
    let mut targets = REST.to_vec();
    for (point, target) in KEYS[key].1 {
        targets[point] = target;
    }
    targets
}

/// A scene of the teapot: posed by `deformed` (one target per point), and with the three
/// [`KEYS`] as its animation when `animated`.
fn write_posed_scene(path: &Path, handles: &str, deformed: &[[f64; 3]], animated: bool) -> PathBuf {
    let points: Vec<serde_json::Value> = REST
        .iter()
        .zip(deformed)
        .map(|(rest, deformed)| serde_json::json!({"rest": rest, "deformed": deformed}))
        .collect();
    let mut scene = serde_json::json!({
        "version": 1,
        "mesh": teapot_path(),
        "handles": handles,
        "control_points": points,
    });
    if animated {
        let keys: Vec<serde_json::Value> = (0..KEYS.len())
            .map(|k| serde_json::json!({"time": KEYS[k].0, "deformed": key_targets(k)}))
            .collect();
        scene["animation"] = serde_json::json!({ "keys": keys });
    }
    let text = serde_json::to_string_pretty(&scene).expect("JSON values serialize");
    std::fs::write(path, text).expect("the temporary folder is writable");
    path.to_owned()
}

fn run_ok(args: &[&str]) {
    let output = cagefree(args);
    assert!(output.status.success(), "{args:?}: {output:?}");
}

#[test]
fn animate_writes_each_keys_shape_as_deform_gives_it_at_the_key_times() {
    let dir = tempfile::tempdir().unwrap();
    let teapot = cagefree_core::io::read_mesh(&teapot_path()).unwrap();
    let diagonal = teapot.bounds().map(|(lo, hi)| lo.distance(hi)).unwrap();
    for handles in ["paper", "interpolating"] {
        let scene = write_posed_scene(
            &dir.path().join(format!("animated-{handles}.json")),
            handles,
            &REST,
            true,
        );
        let glb = dir.path().join(format!("anim-{handles}.glb"));
        run_ok(&[
            "animate",
            "--scene",
            scene.to_str().unwrap(),
            "--out",
            glb.to_str().unwrap(),
        ]);

        // Our reader gives the rest mesh; the morph targets are read from the same document.
        let rest = cagefree_core::io::read_mesh(&glb).unwrap();
        assert_eq!(rest.triangles, teapot.triangles);
        let (document, buffers) = {
            let gltf = gltf::Gltf::open(&glb).unwrap();
            let blob = gltf.blob.clone().unwrap();
            (gltf.document, blob)
        };
        let mesh = document.meshes().next().unwrap();
        let primitive = mesh.primitives().next().unwrap();
        let reader = primitive.reader(|_| Some(&buffers[..]));
        let targets: Vec<Vec<[f32; 3]>> = reader
            .read_morph_targets()
            .map(|(positions, _, _)| positions.unwrap().collect())
            .collect();
        assert_eq!(targets.len(), KEYS.len());
        let animation = document.animations().next().unwrap();
        let channel = animation.channels().next().unwrap();
        assert_eq!(
            channel.target().property(),
            gltf::animation::Property::MorphTargetWeights
        );
        let times: Vec<f32> = channel
            .reader(|_| Some(&buffers[..]))
            .read_inputs()
            .unwrap()
            .collect();
        let key_times: Vec<f32> = KEYS.iter().map(|(time, _)| *time as f32).collect();
        assert_eq!(times, key_times, "the sampler's times are the key times");

        for (k, target) in targets.iter().enumerate() {
            let posed = write_posed_scene(
                &dir.path().join(format!("key{k}-{handles}.json")),
                handles,
                &key_targets(k),
                false,
            );
            let deformed_path = dir.path().join(format!("key{k}-{handles}.ply"));
            run_ok(&[
                "deform",
                "--scene",
                posed.to_str().unwrap(),
                "--out",
                deformed_path.to_str().unwrap(),
            ]);
            let deformed = cagefree_core::io::read_mesh(&deformed_path).unwrap();
            let worst = rest
                .positions
                .iter()
                .zip(target)
                .zip(&deformed.positions)
                .map(|((r, d), expected)| {
                    (r.as_vec3() + glam::Vec3::from_array(*d))
                        .as_dvec3()
                        .distance(*expected)
                })
                .fold(0.0, f64::max);
            assert!(
                worst <= 1e-5 * diagonal,
                "{handles}, key {k}: rest + target is {worst} from deform"
            );
        }
    }
}

#[test]
fn render_at_a_time_is_the_pose_at_that_time() {
    let dir = tempfile::tempdir().unwrap();
    let animated = write_posed_scene(&dir.path().join("animated.json"), "paper", &REST, true);
    let render = |scene: &Path, time: Option<&str>, out: &str| -> Vec<u8> {
        let out = dir.path().join(out);
        let mut args = vec![
            "render",
            "--scene",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--size",
            "160x120",
        ];
        if let Some(time) = time {
            args.extend(["--time", time]);
        }
        run_ok(&args);
        std::fs::read(out).unwrap()
    };
    let posed = |targets: &[[f64; 3]], name: &str| {
        write_posed_scene(&dir.path().join(name), "paper", targets, false)
    };
    for (k, time) in ["0", "0.5", "2"].into_iter().enumerate() {
        let at_key = render(&animated, Some(time), &format!("t{k}.png"));
        let key_pose = render(
            &posed(&key_targets(k), &format!("k{k}.json")),
            None,
            &format!("k{k}.png"),
        );
        assert!(
            at_key == key_pose,
            "render --time {time} differs from key {k}'s pose"
        );
    }
    // Between keys 1 and 2 (at 1.25 s, half way) the targets are the average of both keys'.
    let (one, two) = (key_targets(1), key_targets(2));
    let halfway: Vec<[f64; 3]> = one
        .iter()
        .zip(&two)
        .map(|(a, b)| std::array::from_fn(|i| a[i] + 0.5 * (b[i] - a[i])))
        .collect();
    let between = render(&animated, Some("1.25"), "between.png");
    assert!(between == render(&posed(&halfway, "halfway.json"), None, "halfway.png"));
    assert!(between != render(&animated, Some("0.5"), "again.png"));
    // Outside the keys the first and last poses hold.
    assert!(
        render(&animated, Some("-1"), "before.png") == render(&animated, Some("0"), "zero.png")
    );
    assert!(render(&animated, Some("9"), "after.png") == render(&animated, Some("2"), "end.png"));
}

#[test]
fn animate_and_render_time_refuse_a_scene_without_keys_in_one_line() {
    let dir = tempfile::tempdir().unwrap();
    let still = write_posed_scene(&dir.path().join("still.json"), "paper", &REST, false);
    let out = dir.path().join("anim.glb");
    let output = cagefree(&[
        "animate",
        "--scene",
        still.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let line = stderr_line(&output);
    assert!(
        line.contains("still.json") && line.contains("no \"animation\""),
        "{line}"
    );
    assert!(!out.exists());
    let png = dir.path().join("shot.png");
    let output = cagefree(&[
        "render",
        "--scene",
        still.to_str().unwrap(),
        "--out",
        png.to_str().unwrap(),
        "--time",
        "1",
    ]);
    assert!(stderr_line(&output).contains("no \"animation\""));
    let animated = write_posed_scene(&dir.path().join("animated.json"), "paper", &REST, true);
    let output = cagefree(&[
        "animate",
        "--scene",
        animated.to_str().unwrap(),
        "--out",
        "anim.ply",
    ]);
    assert!(stderr_line(&output).contains(".glb"));
    let output = cagefree(&[
        "render",
        "--scene",
        animated.to_str().unwrap(),
        "--out",
        png.to_str().unwrap(),
        "--time",
        "nan",
    ]);
    assert!(!output.status.success());
}

/// Runs `cagefree <command> --scene <scene> --out <out>`.
fn write_command(command: &str, scene: &Path, out: &Path) -> Output {
    cagefree(&[
        command,
        "--scene",
        scene.to_str().expect("a UTF-8 path"),
        "--out",
        out.to_str().expect("a UTF-8 path"),
    ])
}

/// The teapot copied into `dir`, with a scene beside it that names the copy.
fn scene_with_local_mesh(dir: &Path) -> (PathBuf, PathBuf) {
    let mesh = dir.join("teapot.obj");
    std::fs::copy(teapot_path(), &mesh).expect("the temporary folder is writable");
    let scene = write_scene(dir, "paper");
    let text = std::fs::read_to_string(&scene)
        .expect("the scene was just written")
        .replace(
            &format!("{:?}", teapot_path().display().to_string()),
            "\"teapot.obj\"",
        );
    std::fs::write(&scene, text).expect("the temporary folder is writable");
    (scene, mesh)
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

/// The same file under another name (hard link, symbolic link, `..` in the path) is refused as
/// an output before any work, and the input is left as it was.
#[cfg(unix)]
#[test]
fn writing_commands_refuse_their_inputs_under_any_name() {
    let dir = tempfile::tempdir().unwrap();
    let (scene, mesh) = scene_with_local_mesh(dir.path());
    let scene_before = std::fs::read(&scene).unwrap();
    let mesh_before = std::fs::read(&mesh).unwrap();
    let hard_link_to_scene = dir.path().join("scene-alias.npy");
    std::fs::hard_link(&scene, &hard_link_to_scene).unwrap();
    let glb_link_to_scene = dir.path().join("scene-alias.glb");
    std::fs::hard_link(&scene, &glb_link_to_scene).unwrap();
    let symlink_to_mesh = dir.path().join("link.obj");
    std::os::unix::fs::symlink(&mesh, &symlink_to_mesh).unwrap();
    std::fs::create_dir(dir.path().join("sub")).unwrap();
    let dotted_mesh = dir.path().join("sub/../teapot.obj");
    let cases: [(&str, &Path, &str); 5] = [
        ("coords", &hard_link_to_scene, "the scene"),
        ("animate", &glb_link_to_scene, "the scene"),
        ("deform", &mesh, "the scene's mesh"),
        ("deform", &symlink_to_mesh, "the scene's mesh"),
        ("deform", &dotted_mesh, "the scene's mesh"),
    ];
    for (command, out, role) in cases {
        let output = write_command(command, &scene, out);
        assert!(!output.status.success(), "{command} {out:?}: {output:?}");
        let line = stderr_line(&output);
        assert!(
            line.contains(role) && line.contains("choose another --out"),
            "{line}"
        );
    }
    assert_eq!(std::fs::read(&scene).unwrap(), scene_before);
    assert_eq!(std::fs::read(&mesh).unwrap(), mesh_before);
    assert!(
        std::fs::symlink_metadata(&symlink_to_mesh)
            .unwrap()
            .is_symlink()
    );
}

/// A glTF's buffer and image files are inputs too.
#[test]
fn writing_commands_refuse_the_files_of_a_gltf_mesh() {
    let dir = tempfile::tempdir().unwrap();
    // One triangle inside the scene's hull, its buffer in a file named like a mesh.
    let corners: [[f32; 3]; 3] = [[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [0.0, 4.0, 0.0]];
    let mut buffer: Vec<u8> = corners
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    buffer.extend([0u32, 1, 2].iter().flat_map(|i| i.to_le_bytes()));
    std::fs::write(dir.path().join("buffer.ply"), &buffer).unwrap();
    std::fs::write(dir.path().join("wood.png"), b"not read").unwrap();
    let gltf = serde_json::json!({
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
            {"bufferView": 1, "componentType": 5125, "count": 3, "type": "SCALAR"}
        ],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 36},
            {"buffer": 0, "byteOffset": 36, "byteLength": 12}
        ],
        "buffers": [{"byteLength": 48, "uri": "buffer.ply"}],
        "images": [{"uri": "wood.png"}]
    });
    std::fs::write(dir.path().join("triangle.gltf"), gltf.to_string()).unwrap();
    let scene = write_scene(dir.path(), "paper");
    let text = std::fs::read_to_string(&scene).unwrap().replace(
        &format!("{:?}", teapot_path().display().to_string()),
        "\"triangle.gltf\"",
    );
    std::fs::write(&scene, text).unwrap();

    for (command, name) in [("deform", "buffer.ply"), ("render", "wood.png")] {
        let out = dir.path().join(name);
        let before = std::fs::read(&out).unwrap();
        let output = write_command(command, &scene, &out);
        assert!(!output.status.success(), "{output:?}");
        let line = stderr_line(&output);
        assert!(line.contains("a file of the scene's mesh"), "{line}");
        assert_eq!(std::fs::read(&out).unwrap(), before);
    }
    let output = write_command("deform", &scene, &dir.path().join("deformed.ply"));
    assert!(output.status.success(), "{output:?}");
}

#[test]
fn deform_writes_every_format_it_lists_and_lists_every_format_it_writes() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "paper");
    let output = write_command("deform", &scene, &dir.path().join("out.xyz"));
    let line = stderr_line(&output);
    let listed = line
        .split("use one of ")
        .nth(1)
        .unwrap_or_else(|| panic!("{line}"));
    let extensions: Vec<&str> = listed
        .split([',', ' '])
        .filter(|word| word.starts_with('.'))
        .collect();
    assert_eq!(
        extensions,
        [".obj", ".ply", ".gltf", ".glb", ".stl", ".off"]
    );
    for extension in extensions {
        let out = dir.path().join(format!("deformed{extension}"));
        let output = write_command("deform", &scene, &out);
        assert!(output.status.success(), "{extension}: {output:?}");
        assert_eq!(
            cagefree_core::io::read_mesh(&out).unwrap().triangles.len(),
            992
        );
    }
}

#[test]
fn deform_refuses_a_pose_beyond_f32_where_the_format_stores_f32() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "paper");
    let text = std::fs::read_to_string(&scene)
        .unwrap()
        .replace("\"deformed\": [0, 5, 0]", "\"deformed\": [0, 1e100, 0]");
    std::fs::write(&scene, text).unwrap();
    for extension in ["glb", "gltf", "stl"] {
        let out = dir.path().join(format!("huge.{extension}"));
        std::fs::write(&out, "old").unwrap();
        let output = write_command("deform", &scene, &out);
        assert!(!output.status.success(), "{output:?}");
        let line = stderr_line(&output);
        assert!(
            line.contains("vertex") && line.contains("outside the range of the 32-bit floats"),
            "{line}"
        );
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "old");
    }
    let output = write_command("deform", &scene, &dir.path().join("huge.ply"));
    assert!(output.status.success(), "{output:?}");
}

#[test]
fn render_writes_jpeg_for_jpg_and_refuses_other_extensions() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "paper");
    let out = dir.path().join("shot.jpg");
    let output = cagefree(&[
        "render",
        "--scene",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--size",
        "64x48",
    ]);
    assert!(output.status.success(), "{output:?}");
    let bytes = std::fs::read(&out).unwrap();
    assert_eq!(
        &bytes[..3],
        [0xFF, 0xD8, 0xFF],
        "JPEG's start-of-image marker"
    );
    let decoded = image::load_from_memory(&bytes).unwrap();
    assert_eq!((decoded.width(), decoded.height()), (64, 48));

    let output = write_command("render", &scene, &dir.path().join("shot.bmp"));
    let line = stderr_line(&output);
    assert!(line.contains(".png or .jpg or .jpeg"), "{line}");
}

#[test]
fn scenes_with_a_byte_order_mark_read_and_an_empty_mesh_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "paper");
    let text = std::fs::read_to_string(&scene).unwrap();
    std::fs::write(&scene, format!("\u{feff}{text}")).unwrap();
    let output = cagefree(&["info", "--scene", scene.to_str().unwrap()]);
    assert!(output.status.success(), "{output:?}");

    std::fs::write(&scene, r#"{"version": 1, "mesh": ""}"#).unwrap();
    let output = cagefree(&["info", "--scene", scene.to_str().unwrap()]);
    let line = stderr_line(&output);
    assert!(line.contains("\"mesh\" is empty"), "{line}");
}

/// A scene on a generated grid mesh big enough that writing its coordinates takes a while.
#[cfg(unix)]
fn large_scene(dir: &Path, side: u32) -> PathBuf {
    let vertex =
        |i: u32, j: u32| glam::DVec3::new(f64::from(i), f64::from(j), 0.3 * f64::from((i + j) % 7));
    let mesh = cagefree_core::Mesh {
        positions: (0..side)
            .flat_map(|j| (0..side).map(move |i| vertex(i, j)))
            .collect(),
        triangles: (0..side - 1)
            .flat_map(|j| {
                (0..side - 1).flat_map(move |i| {
                    let corner = j * side + i;
                    [
                        [corner, corner + 1, corner + side],
                        [corner + 1, corner + side + 1, corner + side],
                    ]
                })
            })
            .collect(),
    };
    let mesh_path = dir.join("grid.ply");
    cagefree_core::io::write_mesh(&mesh_path, &mesh, None).expect("the grid is a valid mesh");
    let (low, high) = (-1.0, f64::from(side));
    let mut points: Vec<String> = (0..8)
        .map(|k| {
            let pick = |bit: u32| if k >> bit & 1 == 1 { high } else { low };
            format!(
                "{{\"rest\": [{}, {}, {}]}}",
                pick(0),
                pick(1),
                3.0 * pick(2) / high
            )
        })
        .collect();
    let mut rng = fastrand::Rng::with_seed(16);
    points.extend((0..24).map(|_| {
        let mut inside = |scale: f64| rng.f64() * scale * 0.8 + scale * 0.1;
        format!(
            "{{\"rest\": [{}, {}, {}]}}",
            inside(high),
            inside(high),
            inside(3.0)
        )
    }));
    let scene = dir.join("large.json");
    let json = format!(
        r#"{{"version": 1, "mesh": "grid.ply", "control_points": [{}]}}"#,
        points.join(", ")
    );
    std::fs::write(&scene, json).expect("the temporary folder is writable");
    scene
}

/// Ctrl+C (SIGINT) or SIGTERM while `coords` writes: the old output stays, and no hidden
/// temporary is left beside it. The signal is sent once the temporary is seen in the output
/// folder, i.e. during the write; a run that finished first is retried on a larger scene.
#[cfg(unix)]
#[test]
fn a_stop_signal_during_the_write_leaves_the_old_file_and_no_temporary() {
    use std::os::unix::process::ExitStatusExt as _;
    let dir = tempfile::tempdir().unwrap();
    let out_folder = dir.path().join("out");
    std::fs::create_dir(&out_folder).unwrap();
    let out = out_folder.join("alpha.npy");
    for (signal, name) in [(2, "INT"), (15, "TERM")] {
        let mut caught = false;
        for side in [400, 700, 1000] {
            let scene = large_scene(dir.path(), side);
            std::fs::write(&out, "old coordinates").unwrap();
            let mut child = Command::new(env!("CARGO_BIN_EXE_cagefree"))
                .args([
                    "coords",
                    "--scene",
                    scene.to_str().unwrap(),
                    "--out",
                    out.to_str().unwrap(),
                ])
                .spawn()
                .unwrap();
            let temporary_seen = loop {
                let names: Vec<String> = std::fs::read_dir(&out_folder)
                    .unwrap()
                    .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
                    .collect();
                if names.iter().any(|name| name.starts_with(".alpha.npy.")) {
                    break true;
                }
                if child.try_wait().unwrap().is_some() {
                    break false;
                }
                std::thread::sleep(std::time::Duration::from_millis(1));
            };
            if !temporary_seen {
                continue;
            }
            let kill = Command::new("kill")
                .args([format!("-{name}"), child.id().to_string()])
                .status()
                .unwrap();
            assert!(kill.success());
            let status = child.wait().unwrap();
            if status.success() {
                // The write finished between the look and the signal.
                continue;
            }
            assert_eq!(status.signal(), Some(signal), "{status:?}");
            let names: Vec<String> = std::fs::read_dir(&out_folder)
                .unwrap()
                .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
                .collect();
            assert_eq!(names, ["alpha.npy"], "SIG{name} left files behind");
            assert_eq!(std::fs::read_to_string(&out).unwrap(), "old coordinates");
            caught = true;
            break;
        }
        assert!(
            caught,
            "no run of coords was still writing when SIG{name} was sent"
        );
    }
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
