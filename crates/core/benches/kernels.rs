//! The coordinate kernels, cell location and eq. 2, on a seeded cloud of vertices shaped like a
//! mesh in file order: what the comments that say "measured" refer to, rerun by
//! `cargo bench -p cagefree-core --bench kernels --features internals`. Figures for whole meshes (build, drag, frame)
//! come from `cagefree bench`.

use cagefree_core::internals::{
    BLOCK, BatchScratch, BlockPoints, BlockRow, ConvexHull, Deformer, HullMvc,
    PaperMeshCoordinates, benchmark_points, single_precision_kernel,
};
use divan::Bencher;
use glam::{DVec3, Vec3};

fn main() {
    eprintln!("hull weights in f32 run on: {}", single_precision_kernel());
    divan::main();
}

/// Vertices of the cloud: enough for the buffers to leave the caches, as a big mesh's do.
const VERTICES: usize = 200_000;

/// Vertices in the unit box, in runs of neighbours along a random walk, as the vertices of a
/// mesh in file order are (which the cell location relies on).
fn cloud() -> Vec<DVec3> {
    let mut rng = fastrand::Rng::with_seed(17);
    let mut at = DVec3::splat(0.5);
    (0..VERTICES)
        .map(|_| {
            let step = DVec3::new(rng.f64(), rng.f64(), rng.f64()) - 0.5;
            at = (at + step * 0.01).clamp(DVec3::splat(0.05), DVec3::splat(0.95));
            at
        })
        .collect()
}

/// The benchmark layout of `cagefree bench` (8 hull points, 6 interior) around the cloud.
fn points() -> Vec<DVec3> {
    benchmark_points(DVec3::ZERO, DVec3::ONE, 1)
}

fn deformer() -> Deformer {
    Deformer::new(&cloud(), &points()).expect("the benchmark layout encloses the cloud")
}

/// The cloud as blocks of x, y and z rows.
fn blocks() -> Vec<BlockPoints> {
    cloud()
        .chunks(BLOCK)
        .map(|xs| {
            let mut rows = [
                BlockRow::splat(xs[0].x),
                BlockRow::splat(xs[0].y),
                BlockRow::splat(xs[0].z),
            ];
            for (l, p) in xs.iter().enumerate() {
                (rows[0][l], rows[1][l], rows[2][l]) = (p.x, p.y, p.z);
            }
            rows
        })
        .collect()
}

fn hull_mvc() -> HullMvc {
    let points = points();
    let hull = ConvexHull::new(&points).expect("the benchmark layout spans a volume");
    HullMvc::new(&hull, &points)
}

/// Mean value coordinates w.r.t. the hull, one block at a time, in `f32` (what a build stores).
#[divan::bench(sample_count = 20)]
fn hull_weights_f32(bencher: Bencher) {
    let (mvc, blocks) = (hull_mvc(), blocks());
    let mut rows = vec![BlockRow::splat(0.0f32); mvc.columns().len()];
    let mut scratch = BatchScratch::default();
    bencher.bench_local(|| {
        for block in &blocks {
            mvc.weights_block_f32(block, BLOCK, &mut scratch, &mut rows);
        }
    });
}

/// The same in `f64` (files, analysis, the `f64` deformation).
#[divan::bench(sample_count = 20)]
fn hull_weights_f64(bencher: Bencher) {
    let (mvc, blocks) = (hull_mvc(), blocks());
    let mut rows = vec![BlockRow::splat(0.0f64); mvc.columns().len()];
    let mut scratch = BatchScratch::default();
    bencher.bench_local(|| {
        for block in &blocks {
            mvc.weights_block(block, BLOCK, &mut scratch, &mut rows);
        }
    });
}

/// Finding every vertex's partition-1 cell anew (tries in recent cells, then walks), and
/// storing the cell weights.
#[divan::bench(sample_count = 20)]
fn cell_location(bencher: Bencher) {
    let deformer = deformer();
    bencher
        .with_inputs(|| {
            deformer
                .coordinates()
                .paper()
                .expect("the bench deformer is in the paper mode")
                .clone()
        })
        .bench_local_values(|mut coordinates: PaperMeshCoordinates| {
            coordinates.relocate_all(deformer.partition());
            coordinates
        });
}

/// The whole build of the coordinates: hull weights, cell location and the stored layout.
#[divan::bench(sample_count = 10)]
fn build(bencher: Bencher) {
    let (cloud, points) = (cloud(), points());
    bencher.bench_local(|| Deformer::new(&cloud, &points));
}

/// The control points moved as `cagefree bench` moves them.
fn targets(deformer: &Deformer) -> Vec<DVec3> {
    deformer
        .points()
        .iter()
        .enumerate()
        .map(|(i, &p)| p + DVec3::new(0.0, 0.05 * (i % 3) as f64, 0.0))
        .collect()
}

/// Eq. 2 in `f32`, what every frame of a drag without the fast path computes.
#[divan::bench]
fn eq2_f32(bencher: Bencher) {
    let deformer = deformer();
    let targets = targets(&deformer);
    let mut out = vec![Vec3::ZERO; VERTICES];
    bencher.bench_local(|| deformer.coordinates().deform_into(&targets, &mut out));
}

/// Eq. 2 in `f64` from the `f64` weights, recomputed (bakes, exports).
#[divan::bench(sample_count = 10)]
fn eq2_f64(bencher: Bencher) {
    let deformer = deformer();
    let targets = targets(&deformer);
    let mut out = vec![DVec3::ZERO; VERTICES];
    bencher.bench_local(|| deformer.coordinates().deform_into(&targets, &mut out));
}
