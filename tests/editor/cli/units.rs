//! The same scene in units from 1e-200 to 1e200 gives the same partitions and coordinates.

use super::{SCENE_POINTS, cagefree, read_npy, write_command, write_scaled_scene};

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
        let output = write_command("coords", &scene, &out);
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
