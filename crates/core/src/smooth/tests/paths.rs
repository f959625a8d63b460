//! The smooth weights computed by different paths agree: each SIMD kernel with the scalar path
//! within the bound derived for it, any number of threads bit for bit, and the stored `f32`
//! weights with the `f64` ones to rounding.

use super::*;

/// The bound between a kernel's certified weights at `x` and the scalar path's: both
/// certificates (the kernel's is [`CERTIFIED_L1`]), the rounding of both final evaluations (at
/// the scalar path's `λ`; the kernel's is within the certificates of it) and the rounding of the
/// kernel's updates. `None` where the scalar path's weights are not certified (next to the
/// hull boundary), which the kernel's never are either.
fn kernel_bound(lme: &LocalMaxEntropy, points: &[DVec3], x: DVec3) -> Option<f64> {
    let (_, solution) = lme_weights(lme, x);
    let scalar_bound = solution.error_bound?;
    let offsets: Vec<DVec3> = points.iter().map(|&q| q - x).collect();
    let problem = Problem {
        offsets: &offsets,
        beta: lme.beta(),
        dims: 3,
        width: lme.diagonal(),
        tolerance: 0.0,
    };
    let rounding = evaluation_rounding(&problem, solution.lambda);
    Some(CERTIFIED_L1 + scalar_bound + 2.0 * rounding + UPDATE_ROUNDING)
}

fn l1_distance(row: &[f64], rows: &[BlockRow<f64>], lane: usize) -> f64 {
    row.iter().zip(rows).map(|(a, r)| (a - r[lane]).abs()).sum()
}

#[test]
fn every_kernel_matches_the_scalar_path_within_the_derived_bound() {
    let mut rng = fastrand::Rng::with_seed(8);
    let points = layout(&mut rng, 6);
    let coordinates = smooth(&points, 2.0);
    let lme = coordinates.lme();
    let diagonal = diagonal(&points);
    let m = points.len();
    let hull = ConvexHull::new(&points).unwrap();
    // Inside (along a random walk, so that blocks start from their neighbours' solutions, and
    // scattered), outside, and at distances from 1e-13 to 1e-2 diagonals of the hull.
    let mut walker = DVec3::ZERO;
    let mut xs: Vec<DVec3> = (0..640)
        .map(|_| {
            walker = (walker + (random(&mut rng) - 0.5) * 0.05).clamp(-DVec3::ONE, DVec3::ONE);
            walker
        })
        .collect();
    xs.extend((0..300).map(|_| (random(&mut rng) - 0.5) * 2.4));
    for t in &hull.triangles {
        let [a, b, c] = t.map(|v| points[v as usize]);
        let n = (b - a).cross(c - a).normalize();
        for k in 2..=13 {
            xs.push((a + b + c) / 3.0 - n * (diagonal * 10f64.powi(-k)));
        }
    }
    let mut tested = Vec::new();
    for (name, kernel) in every_kernel() {
        let (mut kept, mut scratch) = (0, LmeBatchScratch::default());
        for block in xs.chunks(BLOCK) {
            let mut rows = vec![BlockRow::splat(f64::NAN); m];
            let (xs_block, used) = (block_points(block), used_lanes(block.len()));
            // The same start for the block path below.
            let mut same_start = scratch.clone();
            let left = lme.kernel_lanes(Some(kernel), &xs_block, used, &mut scratch, &mut rows);
            for l in lanes(used & !left) {
                kept += 1;
                let x = block[l];
                let bound = kernel_bound(lme, &points, x).expect("the scalar path certifies it");
                let l1 = l1_distance(&lme_weights(lme, x).0, &rows, l);
                assert!(l1 <= bound, "{name} at {x}: {l1} > {bound}");
            }
            // With the scalar path for the lanes the kernel leaves, those are its own.
            let count = block.len();
            lme.weights_block_using(Some(kernel), &xs_block, count, &mut same_start, &mut rows);
            for l in lanes(left) {
                assert_eq!(l1_distance(&lme_weights(lme, block[l]).0, &rows, l), 0.0);
            }
        }
        // The kernel keeps the points well inside (the test compares something).
        assert!(kept > xs.len() / 2, "{name} kept {kept} of {}", xs.len());
        tested.push(name);
    }
    // α on each kernel and on none: half the hull kernel's bound (1e-12 per weight, tested in
    // `mvc_batch`) and half the one above (0 where the kernel leaves the lane, as it does all
    // that the scalar path does not certify).
    let paths = every_kernel().map(|(_, kernel)| Some(kernel)).chain([None]);
    let h = coordinates.hull_mvc().columns().len() as f64;
    for kernel in paths {
        let mut scratch = SmoothScratch::default();
        for block in xs.chunks(BLOCK) {
            let mut rows = vec![BlockRow::splat(f64::NAN); m];
            let xs_block = block_points(block);
            coordinates.weights_block_using(
                kernel,
                &xs_block,
                block.len(),
                &mut scratch,
                &mut rows,
            );
            for (l, &x) in block.iter().enumerate() {
                let l1 = l1_distance(&alpha(&coordinates, x), &rows, l);
                let inside =
                    lme.faces.near_face(x, lme.band()).is_none() && lme.nearest_point(x) == x;
                let lme_bound = inside.then(|| kernel_bound(lme, &points, x)).flatten();
                let bound = 0.5 * h * 1e-12 + 0.5 * lme_bound.unwrap_or(0.0);
                assert!(l1 <= bound, "{x}: {l1} > {bound}");
            }
        }
    }
    // Which register types ran, so a run on a CPU without AVX-512 shows it was not tested.
    eprintln!("kernels compared with the scalar path: {tested:?}");
}

#[test]
fn the_results_do_not_depend_on_the_threads_or_the_run() {
    let mut rng = fastrand::Rng::with_seed(12);
    let points = layout(&mut rng, 6);
    let coordinates = smooth(&points, 2.0);
    let xs: Vec<DVec3> = (0..5000).map(|_| (random(&mut rng) - 0.5) * 2.0).collect();
    let first = coordinates.weights_of(&xs);
    let one_thread = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let again = one_thread.install(|| coordinates.weights_of(&xs));
    assert!(
        first
            .iter()
            .zip(&again)
            .all(|(a, b)| a.to_bits() == b.to_bits())
    );
    let (stored, stored_again) = (
        SmoothWeightRows::compute(&xs, &coordinates, &Arc::default()),
        one_thread.install(|| SmoothWeightRows::compute(&xs, &coordinates, &Arc::default())),
    );
    for point in 0..points.len() {
        assert_eq!(stored.column(point), stored_again.column(point));
    }
}

#[test]
fn the_stored_f32_weights_are_the_f64_ones_rounded() {
    let mut rng = fastrand::Rng::with_seed(10);
    let points = layout(&mut rng, 6);
    let coordinates = smooth(&points, 2.0);
    // Not a multiple of the block, some outside.
    let vertices: Vec<DVec3> = (0..3 * BLOCK + 2100 + 7)
        .map(|_| (random(&mut rng) - 0.5) * 2.3)
        .collect();
    let stored = SmoothWeightRows::compute(&vertices, &coordinates, &Arc::default());
    let dense = coordinates.weights_of(&vertices);
    let m = points.len();
    assert!(stored.outside_count() > 0);
    for (v, exact) in dense.chunks(m).enumerate() {
        for (a, b) in exact.iter().zip(stored.row(v)) {
            assert!((a - f64::from(b)).abs() < 2e-7, "vertex {v}: {exact:?}");
        }
    }
    for point in 0..m {
        let column = stored.column(point);
        assert_eq!(column.len(), vertices.len());
        for (v, &w) in column.iter().enumerate() {
            assert_eq!(w, stored.row(v)[point]);
        }
    }
}
