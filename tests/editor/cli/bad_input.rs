//! Bad scene files: one line naming the file, the problem and the fix.

use std::path::Path;

use super::{SCENE_POINTS, cagefree, stderr_line, write_command, write_scaled_scene, write_scene};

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
    let output = write_command("coords", &scene, Path::new("x.npy"));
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
