//! `cagefree bench`: the columns of the paper's Table 1 and the editor's timings.

use super::cagefree;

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
