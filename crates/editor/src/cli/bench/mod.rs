//! `cagefree bench`: Table 1 of the paper reproduced, plus the per-frame costs of the editor.
//!
//! Every mesh gets the same seeded layout (8 points around its bounding box, 6 interior); each
//! figure is the median of several runs. The paper's coordinate mode is measured in full; the
//! smooth mode's figures (`*_smooth_ms`) are those it changes: its build, an insertion, which
//! recomputes every vertex, and a drag frame, which should cost what the paper's does. Everything runs through the posing engine the editor
//! uses ([`PosedMesh`], which numbers the vertices as the editor does), so the per-frame
//! figures are the editor's.
//!
//! The parts: this module measures a mesh and runs the command; `frames` times the editor's
//! frames (full sums, a drag, a transform), `row` is what a mesh's measurement holds, `table`
//! prints the rows, `timing` takes and reduces the samples.

mod frames;
mod row;
mod table;
mod timing;

use frames::{frame_figures, one_point_drag};
pub use row::BenchRow;
use timing::{median, time_ms};

use crate::default_model::{TEAPOT_NAME, teapot};
use crate::posed_scene::PosedScene;
use crate::render::{AdapterChoice, HeadlessRenderer, OrbitCamera, RenderOptions};
use cagefree_core::coordinates::hull_kernel;
use cagefree_core::io::{read_mesh, write_shape_animation};
use cagefree_core::posing::{BuildOptions, Edit, PosedMesh, Timings};
use cagefree_core::scene::{Animation, PoseKey, benchmark_points};
use cagefree_core::{CoordinateMode, HandleMode, Mesh, Scene};
use glam::DVec3;
use std::path::PathBuf;
use std::sync::Arc;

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

/// `gpu` takes the uploads; without it the upload columns stay empty.
pub fn measure(
    model: String,
    mesh: &Arc<Mesh>,
    runs: u32,
    mut gpu: Option<&mut HeadlessRenderer>,
) -> anyhow::Result<BenchRow> {
    let (lo, hi) = mesh
        .bounds()
        .ok_or_else(|| anyhow::anyhow!("{model}: the mesh has no vertices"))?;
    let points = benchmark_points(lo, hi, LAYOUT_SEED);
    let scene = Scene::new(Arc::clone(mesh), &points);
    let (builds, mut engine) = timed_builds(&scene, runs)?;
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
    let frame = frame_figures(&mut engine, &targets, runs, gpu.as_deref_mut())?;
    let render_ms = gpu
        .map(|gpu| median_render_ms(gpu, &mut engine, &targets, runs))
        .transpose()?;
    let inserted = (lo + hi) * 0.5 + (hi - lo) * DVec3::new(0.03, -0.02, 0.01);
    let insert_ms = median_insert_ms(&engine, inserted, runs)?;
    // The layout lists its hull points first.
    let hull_count = points.len() - engine.interior_count();
    let hull_only = PosedMesh::for_scene(
        &Scene::new(Arc::clone(mesh), &points[..hull_count]),
        &BuildOptions::default(),
    )?;
    let insert_first_ms = median_insert_ms(&hull_only, points[hull_count], runs)?;
    let animate_10_keys_ms = median_animate_ms(&engine, &points, runs)?;
    let smooth = Scene {
        coordinates: CoordinateMode::SMOOTH,
        ..scene
    };
    drop(hull_only);
    let (smooth_builds, mut smooth_engine) = timed_builds(&smooth, runs)?;
    let gbc_smooth_ms = median(smooth_builds.iter().map(|t| t.gbc_ms).collect());
    let insert_smooth_ms = median_insert_ms(&smooth_engine, inserted, runs)?;
    let smooth_drag = one_point_drag(&mut smooth_engine, &targets, runs)?;
    Ok(BenchRow {
        model,
        model_points: mesh.vertex_count(),
        q: points.len(),
        interior_q: engine.interior_count(),
        convexes: engine.convex_count(),
        connectivity_ms,
        gbc_ms,
        total_ms,
        gbc_first_ms,
        deform_ms: frame.deform_ms,
        deform_normals_ms: frame.deform_normals_ms,
        drag_start_ms: frame.drag.start_ms,
        drag_deform_ms: frame.drag.deform_ms,
        drag_normals_ms: frame.drag.normals_ms,
        upload_ms: frame.upload_ms,
        drag_frame_ms: frame.drag.frame_ms,
        transform_start_ms: frame.transform.start_ms,
        transform_deform_ms: frame.transform.deform_ms,
        transform_normals_ms: frame.transform.normals_ms,
        transform_frame_ms: frame.transform.frame_ms,
        render_ms,
        insert_ms,
        insert_first_ms,
        gbc_smooth_ms,
        insert_smooth_ms,
        drag_deform_smooth_ms: smooth_drag.deform_ms,
        animate_10_keys_ms,
        coordinates_mib: engine.coordinates_memory_bytes() as f64 / (1024.0 * 1024.0),
        hull_kernel: hull_kernel(),
    })
}

/// `runs` builds of the engine for `scene`, and the last one.
///
/// One build at a time, each dropped before the next, as the editor drops an engine once it has
/// replaced it. Holding them all made every run write memory new to the process, which this
/// VM's host backs on first touch (the gap between `gbc_first_ms` and `gbc_ms`). The first build pays that,
/// as opening a mesh does, and is reported on its own.
fn timed_builds(scene: &Scene, runs: u32) -> anyhow::Result<(Vec<Timings>, PosedMesh)> {
    // The builds share one pool of coordinate buffers, as the editor's rebuilds of one engine
    // do.
    let options = BuildOptions::default();
    let mut builds = Vec::new();
    let mut engine = None;
    for _ in 0..runs {
        drop(engine.take());
        let built = PosedMesh::for_scene(scene, &options)?;
        builds.push(built.timings());
        engine = Some(built);
    }
    let engine = engine.ok_or_else(|| anyhow::anyhow!("no run"))?;
    Ok((builds, engine))
}

/// Median time of `cagefree render`'s GPU work on `mesh` posed at `targets`.
fn median_render_ms(
    gpu: &mut HeadlessRenderer,
    engine: &mut PosedMesh,
    targets: &[DVec3],
    runs: u32,
) -> anyhow::Result<f64> {
    let posed = PosedScene::deformed(engine, targets, HandleMode::Paper)?;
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

/// Median time of inserting `p` into copies of `engine`.
fn median_insert_ms(engine: &PosedMesh, p: DVec3, runs: u32) -> anyhow::Result<f64> {
    let mut samples = Vec::new();
    for _ in 0..runs {
        let mut edited = engine.clone();
        let mut result = Ok(());
        samples.push(time_ms(|| result = edited.apply(Edit::Insert(p)).map(drop)));
        result?;
    }
    Ok(median(samples))
}

/// Median time of exporting an animation of [`ANIMATION_KEYS`] poses of `points` (each key
/// lifts a different third of the points) to a temporary GLB file.
fn median_animate_ms(engine: &PosedMesh, points: &[DVec3], runs: u32) -> anyhow::Result<f64> {
    let mesh = engine.mesh();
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
            result = engine
                .animation_shapes(&animation, HandleMode::Paper)
                .map_err(anyhow::Error::from)
                .and_then(|shapes| Ok(write_shape_animation(&path, mesh, &shapes)?));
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

pub fn run(args: &BenchArgs) -> anyhow::Result<String> {
    // The upload goes to the adapter the editor would pick; without one the other figures stand.
    let mut gpu = HeadlessRenderer::new(AdapterChoice::Fastest)
        .inspect_err(|error| eprintln!("cagefree bench: no upload figures: {error}"))
        .ok();
    let mut rows = Vec::new();
    if args.meshes.is_empty() {
        rows.push(measure(
            TEAPOT_NAME.to_owned(),
            &Arc::new(teapot()),
            args.runs,
            gpu.as_mut(),
        )?);
    }
    for path in &args.meshes {
        let mesh = Arc::new(read_mesh(path)?);
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        rows.push(measure(name, &mesh, args.runs, gpu.as_mut())?);
    }
    Ok(if args.json {
        serde_json::to_string_pretty(&rows)?
    } else {
        table::table(&rows)
    })
}
