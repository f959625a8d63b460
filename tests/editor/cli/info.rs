//! `cagefree info`: the partitions and the cells' quality.

use super::{cagefree, write_scene};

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
