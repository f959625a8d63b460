//! The bench's rows as a text table, one column per figure.

use super::row::BenchRow;

/// A figure that may be missing, as the table prints it.
fn optional_ms(ms: Option<f64>) -> String {
    ms.map_or_else(|| "-".to_owned(), |ms| format!("{ms:.2}"))
}

pub(super) fn table(rows: &[BenchRow]) -> String {
    let mut text = format!(
        "{:<24} {:>12} {:>4} {:>10} {:>8} {:>17} {:>9} {:>10} {:>15} {:>11} {:>20} {:>15} {:>16} {:>17} {:>11} {:>16} {:>20} {:>21} {:>22} {:>21} {:>11} {:>11} {:>17} {:>15} {:>18} {:>23} {:>20} {:>10} {:>13}\n",
        "Model",
        "Model points",
        "|Q|",
        "Interior Q",
        "Convexes",
        "Connectivity (ms)",
        "GBC (ms)",
        "Total (ms)",
        "GBC first (ms)",
        "Deform (ms)",
        "Deform+normals (ms)",
        "Drag start (ms)",
        "Drag deform (ms)",
        "Drag normals (ms)",
        "Upload (ms)",
        "Drag frame (ms)",
        "Transform start (ms)",
        "Transform deform (ms)",
        "Transform normals (ms)",
        "Transform frame (ms)",
        "Render (ms)",
        "Insert (ms)",
        "Insert first (ms)",
        "GBC smooth (ms)",
        "Insert smooth (ms)",
        "Drag deform smooth (ms)",
        "Animate 10 keys (ms)",
        "Coords MiB",
        "Hull kernel"
    );
    for r in rows {
        text.push_str(&format!(
            "{:<24} {:>12} {:>4} {:>10} {:>8} {:>17.3} {:>9.2} {:>10.2} {:>15.2} {:>11.2} {:>20.2} {:>15.2} {:>16.2} {:>17.2} {:>11} {:>16} {:>20.2} {:>21.2} {:>22.2} {:>21} {:>11} {:>11.2} {:>17.2} {:>15.2} {:>18.2} {:>23.2} {:>20.1} {:>10.1} {:>13}\n",
            r.model,
            r.model_points,
            r.q,
            r.interior_q,
            r.convexes,
            r.connectivity_ms,
            r.gbc_ms,
            r.total_ms,
            r.gbc_first_ms,
            r.deform_ms,
            r.deform_normals_ms,
            r.drag_start_ms,
            r.drag_deform_ms,
            r.drag_normals_ms,
            optional_ms(r.upload_ms),
            optional_ms(r.drag_frame_ms),
            r.transform_start_ms,
            r.transform_deform_ms,
            r.transform_normals_ms,
            optional_ms(r.transform_frame_ms),
            optional_ms(r.render_ms),
            r.insert_ms,
            r.insert_first_ms,
            r.gbc_smooth_ms,
            r.insert_smooth_ms,
            r.drag_deform_smooth_ms,
            r.animate_10_keys_ms,
            r.coordinates_mib,
            r.hull_kernel
        ));
    }
    text
}
