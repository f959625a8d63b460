//! What `cagefree bench` measures of one mesh: a row of its table, an object of its JSON.

use serde::Serialize;

/// One row of the table (the paper's columns first).
#[derive(Debug, Serialize)]
pub struct BenchRow {
    pub model: String,
    pub model_points: usize,
    pub q: usize,
    pub interior_q: usize,
    pub convexes: usize,
    pub connectivity_ms: f64,
    pub gbc_ms: f64,
    pub total_ms: f64,
    /// GBC of the first build, which writes memory the process has not used yet, as opening a
    /// mesh does (`gbc_ms` is the median of all builds).
    pub gbc_first_ms: f64,
    /// Eq. 2 for all vertices (f32 output, as uploaded to the GPU).
    pub deform_ms: f64,
    /// Eq. 2 plus vertex normals: the CPU work of one frame drawn with the full sums.
    pub deform_normals_ms: f64,
    /// Starting a drag of one point, from the frame drawn before it (once per drag; the first
    /// drag of a mesh also allocates its buffers, which the median leaves out).
    pub drag_start_ms: f64,
    /// Eq. 2 in a frame of a drag of one point, which adds only that point's column.
    pub drag_deform_ms: f64,
    /// The normals in a frame of that drag, which are linear in the moving point.
    pub drag_normals_ms: f64,
    /// Writing a frame's positions and normals for the GPU, as the editor does (`None` without
    /// a GPU adapter).
    pub upload_ms: Option<f64>,
    /// The whole CPU work of a frame of a drag: eq. 2, normals and upload.
    pub drag_frame_ms: Option<f64>,
    /// Starting a transform of a selection of 10 points (4 hull, 6 interior), from the frame
    /// drawn before it (nothing to ready: more points than a drag takes are drawn by the full
    /// sum, which is faster for them).
    pub transform_start_ms: f64,
    /// Eq. 2 in a frame of that transform (a rotation about the selection's median point).
    pub transform_deform_ms: f64,
    /// The normals in a frame of that transform.
    pub transform_normals_ms: f64,
    /// The whole CPU work of a frame of that transform: eq. 2, normals and upload.
    pub transform_frame_ms: Option<f64>,
    /// `cagefree render` of the deformed mesh once it is posed, at that command's default size:
    /// upload, draw, overlay and readback on the GPU adapter (`None` without one).
    pub render_ms: Option<f64>,
    /// Inserting one interior point: partition update and the coordinates it changes.
    pub insert_ms: f64,
    /// Inserting the first interior point (partition 1 was the hull: every vertex gets a cell).
    pub insert_first_ms: f64,
    /// GBC in the smooth mode at the default locality (median of all builds).
    pub gbc_smooth_ms: f64,
    /// Inserting one interior point in the smooth mode (every vertex recomputed).
    pub insert_smooth_ms: f64,
    /// Eq. 2 in a frame of a drag of one point in the smooth mode.
    pub drag_deform_smooth_ms: f64,
    /// Exporting an animation of 10 keys, as `cagefree animate` does once the scene is open:
    /// eq. 2 and normals per key, and the GLB written (atomically) to a temporary file.
    pub animate_10_keys_ms: f64,
    pub coordinates_mib: f64,
    /// The registers the hull weights were computed on, picked at run time for this CPU.
    pub hull_kernel: &'static str,
}
