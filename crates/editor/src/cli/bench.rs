//! `cagefree bench`: Table 1 of the paper reproduced, plus the per-frame costs of the editor.
//!
//! Every mesh gets the same seeded layout (8 points around its bounding box, 6 interior); each
//! figure is the median of several runs. The mesh is first renumbered as the editor does
//! ([`VertexOrder`]), so the per-frame figures are the editor's.

use crate::default_model::{TEAPOT_NAME, teapot};
use crate::render::{AdapterChoice, HeadlessRenderer, OrbitCamera, PosedScene, RenderOptions};
use cagefree_core::animation::{Animation, PoseKey};
use cagefree_core::io::{read_mesh, write_shape_animation};
use cagefree_core::layout::benchmark_points;
use cagefree_core::mvc_batch::single_precision_kernel;
use cagefree_core::normals::VertexNormals;
use cagefree_core::packed_normal::PACKED_Z;
use cagefree_core::point_drag::PointDrag;
use cagefree_core::vertex_order::VertexOrder;
use cagefree_core::{Deformer, HandleMode, Mesh};
use glam::{DVec3, Vec3};
use serde::Serialize;
use std::path::PathBuf;
use std::time::Instant;

/// Seed of the benchmark layout, fixed so runs compare.
const LAYOUT_SEED: u64 = 2013;
/// The image size of the render figure: `cagefree render`'s default.
const RENDER_SIZE_PX: [u32; 2] = [1280, 960];

/// Keys of the animation whose export is timed (issue 18 asks for 10 keys of bunny-sub2 in 2 s).
const ANIMATION_KEYS: usize = 10;

#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Meshes to measure (any readable format); the embedded teapot when none is given.
    pub meshes: Vec<PathBuf>,
    /// Print a JSON array instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Runs per figure; the median is reported. Fifteen, because the first builds of a process
    /// also fault in memory (measured: the 1st, 2nd and 4th, until dropped coordinates left
    /// their buffers for reuse; the 1st since), which moved a median of 7.
    #[arg(long, default_value_t = 15, value_parser = clap::value_parser!(u32).range(1..))]
    pub runs: u32,
}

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
    /// Eq. 2 plus vertex normals: the CPU work of one dragging frame before upload.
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
    /// `cagefree render` of the deformed mesh once it is posed, at that command's default size:
    /// upload, draw, overlay and readback on the GPU adapter (`None` without one).
    pub render_ms: Option<f64>,
    /// Inserting one interior point: partition update and the coordinates it changes.
    pub insert_ms: f64,
    /// Inserting the first interior point (partition 1 was the hull: every vertex gets a cell).
    pub insert_first_ms: f64,
    /// Exporting an animation of 10 keys, as `cagefree animate` does once the scene is open:
    /// eq. 2 and normals per key, and the GLB written (atomically) to a temporary file.
    pub animate_10_keys_ms: f64,
    pub coordinates_mib: f64,
    /// The registers the hull weights were computed on, picked at run time for this CPU.
    pub hull_kernel: &'static str,
}

fn median(mut samples: Vec<f64>) -> f64 {
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

fn time_ms(f: impl FnOnce()) -> f64 {
    let start = Instant::now();
    f();
    start.elapsed().as_secs_f64() * 1e3
}

/// `gpu` takes the uploads; without it the upload columns stay empty.
pub fn measure(
    model: String,
    mesh: &Mesh,
    runs: u32,
    mut gpu: Option<&mut HeadlessRenderer>,
) -> anyhow::Result<BenchRow> {
    let mesh = &VertexOrder::breadth_first(&mesh.triangles, mesh.vertex_count()).mesh(mesh);
    let (lo, hi) = mesh
        .bounds()
        .ok_or_else(|| anyhow::anyhow!("{model}: the mesh has no vertices"))?;
    let points = benchmark_points(lo, hi, LAYOUT_SEED);
    // One build at a time, each dropped before the next, as the editor drops a deformer once it
    // has replaced it. Holding them all made every run write memory new to the process, which
    // this VM's host backs on first touch (5-30 ms a build, measured here). The first build
    // pays that, as opening a mesh does, and is reported on its own.
    let mut builds = Vec::new();
    let mut deformer = None;
    for _ in 0..runs {
        drop(deformer.take());
        let built = Deformer::new(&mesh.positions, &points)?;
        builds.push(built.timings());
        deformer = Some(built);
    }
    let deformer = deformer.ok_or_else(|| anyhow::anyhow!("no run"))?;
    let gbc_first_ms = builds[0].gbc_ms;
    let connectivity_ms = median(builds.iter().map(|t| t.connectivity_ms).collect());
    let gbc_ms = median(builds.iter().map(|t| t.gbc_ms).collect());
    let total_ms = median(
        builds
            .iter()
            .map(|t| t.connectivity_ms + t.gbc_ms)
            .collect(),
    );

    let targets: Vec<DVec3> = points
        .iter()
        .enumerate()
        .map(|(i, &p)| p + DVec3::new(0.0, 0.05 * (i % 3) as f64, 0.0) * (hi - lo))
        .collect();
    let frame = frame_figures(&deformer, mesh, &targets, runs, gpu.as_deref_mut())?;
    let render_ms = gpu
        .map(|gpu| median_render_ms(gpu, mesh, &deformer, &targets, runs))
        .transpose()?;
    let inserted = (lo + hi) * 0.5 + (hi - lo) * DVec3::new(0.03, -0.02, 0.01);
    let insert_ms = median_insert_ms(&deformer, inserted, runs)?;
    // The layout lists its hull points first.
    let hull_count = points.len() - deformer.interior_count();
    let hull_only = Deformer::new(&mesh.positions, &points[..hull_count])?;
    let insert_first_ms = median_insert_ms(&hull_only, points[hull_count], runs)?;
    let animate_10_keys_ms = median_animate_ms(&deformer, mesh, &points, runs)?;
    Ok(BenchRow {
        model,
        model_points: mesh.positions.len(),
        q: points.len(),
        interior_q: deformer.interior_count(),
        convexes: deformer.convex_count(),
        connectivity_ms,
        gbc_ms,
        total_ms,
        gbc_first_ms,
        deform_ms: frame.deform_ms,
        deform_normals_ms: frame.deform_normals_ms,
        drag_start_ms: frame.drag_start_ms,
        drag_deform_ms: frame.drag_deform_ms,
        drag_normals_ms: frame.drag_normals_ms,
        upload_ms: frame.upload_ms,
        drag_frame_ms: frame.drag_frame_ms,
        render_ms,
        insert_ms,
        insert_first_ms,
        animate_10_keys_ms,
        coordinates_mib: deformer.coordinates().memory_bytes() as f64 / (1024.0 * 1024.0),
        hull_kernel: single_precision_kernel(),
    })
}

/// Per-frame medians, in milliseconds (see [`BenchRow`]).
struct FrameFigures {
    deform_ms: f64,
    deform_normals_ms: f64,
    drag_start_ms: f64,
    drag_deform_ms: f64,
    drag_normals_ms: f64,
    upload_ms: Option<f64>,
    drag_frame_ms: Option<f64>,
}

/// The editor's frames on `mesh`: full eq. 2 to `targets` (with and without normals), then a
/// drag of point 0 (a hull corner), frame by frame as the editor draws it.
fn frame_figures(
    deformer: &Deformer,
    mesh: &Mesh,
    targets: &[DVec3],
    runs: u32,
    mut gpu: Option<&mut HeadlessRenderer>,
) -> anyhow::Result<FrameFigures> {
    let mut positions = vec![Vec3::ZERO; mesh.positions.len()];
    let mut normals = vec![PACKED_Z; mesh.positions.len()];
    let mut vertex_normals = VertexNormals::new(&mesh.triangles, mesh.positions.len());
    let frames = (runs * 3) as usize;
    let (mut deform, mut deform_normals) = (Vec::new(), Vec::new());
    for _ in 0..frames {
        deform.push(time_ms(|| {
            let _ = deformer.deform_into(targets, HandleMode::Paper, &mut positions);
        }));
        deform_normals.push(time_ms(|| {
            let _ = deformer.deform_into(targets, HandleMode::Paper, &mut positions);
            vertex_normals.compute(&positions, &mut normals);
        }));
    }
    if let Some(gpu) = gpu.as_deref_mut() {
        gpu.set_mesh(&positions, &normals, &mesh.triangles)?;
        gpu.finish()?;
    }
    // Paper handles: the effective points are the targets, and `positions` is their frame.
    // Successive drags reuse the buffers of the first, as in the editor.
    let mut drag = PointDrag::default();
    let mut drag_start = Vec::new();
    for _ in 0..runs {
        let mut started = Ok(());
        drag_start.push(time_ms(|| {
            let coordinates = deformer.coordinates();
            started = drag.start(coordinates, &vertex_normals, targets, &positions, 0);
        }));
        started?;
    }
    let (mut drag_deform, mut drag_normal) = (Vec::new(), Vec::new());
    let (mut upload, mut drag_frame) = (Vec::new(), Vec::new());
    let mut moved = targets.to_vec();
    let step = 1e-3 * moved[0].distance(moved[1]);
    for _ in 0..frames {
        moved[0].x += step;
        let mut dragged = false;
        let deform_ms = time_ms(|| dragged = drag.deform_into(&moved, &mut positions));
        anyhow::ensure!(
            dragged,
            "the drag refused a frame in which only its point moved"
        );
        let normals_ms = time_ms(|| {
            drag.normals_into(&moved, &mut vertex_normals, &mut normals);
        });
        drag_deform.push(deform_ms);
        drag_normal.push(normals_ms);
        if let Some(gpu) = gpu.as_deref_mut() {
            let mut uploaded = Ok(());
            let upload_ms = time_ms(|| uploaded = gpu.update_vertices(&positions, &normals));
            uploaded?;
            gpu.finish()?;
            upload.push(upload_ms);
            drag_frame.push(deform_ms + normals_ms + upload_ms);
        }
    }
    let optional_median = |samples: Vec<f64>| (!samples.is_empty()).then(|| median(samples));
    Ok(FrameFigures {
        deform_ms: median(deform),
        deform_normals_ms: median(deform_normals),
        drag_start_ms: median(drag_start),
        drag_deform_ms: median(drag_deform),
        drag_normals_ms: median(drag_normal),
        upload_ms: optional_median(upload),
        drag_frame_ms: optional_median(drag_frame),
    })
}

/// Median time of `cagefree render`'s GPU work on `mesh` posed at `targets`.
fn median_render_ms(
    gpu: &mut HeadlessRenderer,
    mesh: &Mesh,
    deformer: &Deformer,
    targets: &[DVec3],
    runs: u32,
) -> anyhow::Result<f64> {
    let posed = PosedScene::deformed(mesh, deformer, targets, HandleMode::Paper)?;
    let geometry = posed.geometry();
    let sphere = geometry
        .bounding_sphere()
        .ok_or_else(|| anyhow::anyhow!("the posed mesh has nothing to frame"))?;
    let aspect_ratio = RENDER_SIZE_PX[0] as f32 / RENDER_SIZE_PX[1] as f32;
    let options = RenderOptions::new(RENDER_SIZE_PX, OrbitCamera::framing(sphere, aspect_ratio));
    let mut samples = Vec::new();
    for _ in 0..runs {
        let mut rendered = Ok(());
        samples.push(time_ms(|| {
            rendered = gpu.render(&geometry, &options).map(drop);
        }));
        rendered?;
    }
    Ok(median(samples))
}

/// Median time of inserting `p` into copies of `deformer`.
fn median_insert_ms(deformer: &Deformer, p: DVec3, runs: u32) -> anyhow::Result<f64> {
    let mut samples = Vec::new();
    for _ in 0..runs {
        let mut edited = deformer.clone();
        let mut result = Ok(());
        samples.push(time_ms(|| result = edited.insert_point(p).map(drop)));
        result?;
    }
    Ok(median(samples))
}

/// Median time of exporting an animation of [`ANIMATION_KEYS`] poses of `points` (each key
/// lifts a different third of the points) to a temporary GLB file.
fn median_animate_ms(
    deformer: &Deformer,
    mesh: &Mesh,
    points: &[DVec3],
    runs: u32,
) -> anyhow::Result<f64> {
    let (lo, hi) = mesh
        .bounds()
        .ok_or_else(|| anyhow::anyhow!("the mesh has no vertices"))?;
    let keys = (0..ANIMATION_KEYS)
        .map(|k| PoseKey {
            time_s: 0.5 * k as f64,
            targets: points
                .iter()
                .enumerate()
                .map(|(i, &p)| p + DVec3::new(0.0, 0.05 * ((i + k) % 3) as f64, 0.0) * (hi - lo))
                .collect(),
        })
        .collect();
    let animation = Animation::new(keys, points.len())?;
    let path = std::env::temp_dir().join(format!("cagefree-bench-{}.glb", std::process::id()));
    let mut samples = Vec::new();
    let mut result = Ok(());
    for _ in 0..runs {
        samples.push(time_ms(|| {
            result = animation
                .shapes(deformer, HandleMode::Paper)
                .map_err(anyhow::Error::from)
                .and_then(|keys| Ok(write_shape_animation(&path, mesh, &keys)?));
        }));
        if result.is_err() {
            break;
        }
    }
    // The file is only a by-product of the timing.
    let _ = std::fs::remove_file(&path);
    result?;
    Ok(median(samples))
}

/// A figure that may be missing, as the table prints it.
fn optional_ms(ms: Option<f64>) -> String {
    ms.map_or_else(|| "-".to_owned(), |ms| format!("{ms:.2}"))
}

fn table(rows: &[BenchRow]) -> String {
    let mut text = format!(
        "{:<24} {:>12} {:>4} {:>10} {:>8} {:>17} {:>9} {:>10} {:>15} {:>11} {:>20} {:>15} {:>16} {:>17} {:>11} {:>16} {:>11} {:>11} {:>17} {:>20} {:>10} {:>13}\n",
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
        "Render (ms)",
        "Insert (ms)",
        "Insert first (ms)",
        "Animate 10 keys (ms)",
        "Coords MiB",
        "Hull kernel"
    );
    for r in rows {
        text.push_str(&format!(
            "{:<24} {:>12} {:>4} {:>10} {:>8} {:>17.3} {:>9.2} {:>10.2} {:>15.2} {:>11.2} {:>20.2} {:>15.2} {:>16.2} {:>17.2} {:>11} {:>16} {:>11} {:>11.2} {:>17.2} {:>20.1} {:>10.1} {:>13}\n",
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
            optional_ms(r.render_ms),
            r.insert_ms,
            r.insert_first_ms,
            r.animate_10_keys_ms,
            r.coordinates_mib,
            r.hull_kernel
        ));
    }
    text
}

pub fn run(args: &BenchArgs) -> anyhow::Result<String> {
    // The upload goes to the adapter the editor would pick; without one the other figures stand.
    let mut gpu = HeadlessRenderer::new(AdapterChoice::Fastest)
        .inspect_err(|error| eprintln!("cagefree bench: no upload figures: {error}"))
        .ok();
    let mut rows = Vec::new();
    if args.meshes.is_empty() {
        rows.push(measure(
            TEAPOT_NAME.to_owned(),
            &teapot(),
            args.runs,
            gpu.as_mut(),
        )?);
    }
    for path in &args.meshes {
        let mesh = read_mesh(path)?;
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        rows.push(measure(name, &mesh, args.runs, gpu.as_mut())?);
    }
    Ok(if args.json {
        serde_json::to_string_pretty(&rows)?
    } else {
        table(&rows)
    })
}
