//! Times the smooth mode's coordinates against the paper mode's on a mesh, with the layout of
//! `cagefree bench` (8 points around the box, 6 inside, seed 2013, vertices renumbered as the
//! editor does), until `cagefree bench` measures both modes itself:
//!
//! `cargo run --release -p cagefree-core --example smooth_gbc -- MESH [RUNS] [LOCALITY]`
//!
//! Prints for both modes the median wall-clock GBC and the least CPU time of a build (all
//! threads; under load from other processes it moves far less than the wall clock), the median
//! of the per-run ratio of their CPU times (the builds run in turns), the registers each ran
//! on, and how far the smooth weights reach (the share of vertices each point weighs more than
//! 1e-9 in, and the share of blocks of 32 vertices whose row of a point is below 1e-9
//! throughout).

#![allow(clippy::print_stdout)]

use cagefree_core::control_point_layouts::benchmark_points;
use cagefree_core::hull::ConvexHull;
use cagefree_core::io::read_mesh;
use cagefree_core::mesh_coordinates::MeshCoordinateBuffers;
use cagefree_core::mvc_batch::single_precision_kernel;
use cagefree_core::smooth::{
    DEFAULT_LOCALITY, LmeScratch, SmoothCoordinates, SmoothWeights, smooth_kernel,
};
use cagefree_core::vertex_order::VertexOrder;
use cagefree_core::{CoordinateMode, Deformer};
use std::error::Error;
use std::path::PathBuf;
use std::time::Instant;

/// The seed `cagefree bench` lays its points out with.
const LAYOUT_SEED: u64 = 2013;

/// A weight below this is negligible for eq. 2 (the threshold).
const NEGLIGIBLE: f32 = 1e-9;

/// CPU time of the whole process so far (all threads, user and system), in ms: under load from
/// other processes it moves far less than the wall clock.
#[cfg(target_os = "linux")]
fn cpu_ms() -> f64 {
    // SAFETY: `getrusage` only writes the struct it is given.
    let usage = unsafe {
        let mut usage = std::mem::zeroed::<libc::rusage>();
        libc::getrusage(libc::RUSAGE_SELF, &mut usage);
        usage
    };
    let ms = |t: libc::timeval| t.tv_sec as f64 * 1e3 + t.tv_usec as f64 * 1e-3;
    ms(usage.ru_utime) + ms(usage.ru_stime)
}

#[cfg(not(target_os = "linux"))]
fn cpu_ms() -> f64 {
    f64::NAN
}

fn median(mut samples: Vec<f64>) -> f64 {
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let path = PathBuf::from(
        args.next()
            .ok_or("usage: smooth_gbc MESH [RUNS] [LOCALITY]")?,
    );
    let runs: usize = args.next().map_or(Ok(9), |a| a.parse())?;
    let locality: f64 = args.next().map_or(Ok(DEFAULT_LOCALITY), |a| a.parse())?;
    let mesh = read_mesh(&path)?;
    let mesh = VertexOrder::breadth_first(&mesh.triangles, mesh.vertex_count()).mesh(&mesh);
    let (lo, hi) = mesh.bounds().ok_or("the mesh has no vertices")?;
    let points = benchmark_points(lo, hi, LAYOUT_SEED);
    let vertices = &mesh.positions;

    // Paper and smooth builds in turns, so that both see the same load from other processes.
    let hull = ConvexHull::new(&points)?;
    let (mut paper, mut paper_cpu) = (Vec::new(), Vec::new());
    let (mut smooth, mut smooth_cpu) = (Vec::new(), Vec::new());
    // Each mode's builds reuse the memory of the one before, as the editor's rebuilds do.
    let buffers = MeshCoordinateBuffers::default();
    let mut deformer = None;
    let mut weights = SmoothWeights::default();
    for _ in 0..runs {
        drop(deformer.take());
        let cpu = cpu_ms();
        let built =
            Deformer::with_mode_and_buffers(vertices, &points, CoordinateMode::Paper, &buffers)?;
        paper_cpu.push(cpu_ms() - cpu);
        paper.push(built.timings().gbc_ms);
        deformer = Some(built);
        drop(std::mem::take(&mut weights));
        let (start, cpu) = (Instant::now(), cpu_ms());
        let coordinates = SmoothCoordinates::new(&points, &hull, locality)?;
        weights = SmoothWeights::compute(vertices, &coordinates, buffers.smooth());
        smooth.push(start.elapsed().as_secs_f64() * 1e3);
        smooth_cpu.push(cpu_ms() - cpu);
    }
    let ratios: Vec<f64> = smooth_cpu
        .iter()
        .zip(&paper_cpu)
        .map(|(s, p)| s / p)
        .collect();
    let (paper, smooth, ratio) = (median(paper), median(smooth), median(ratios));
    let least = |v: Vec<f64>| v.into_iter().fold(f64::INFINITY, f64::min);
    let (paper_cpu, smooth_cpu) = (least(paper_cpu), least(smooth_cpu));
    println!(
        "{}: {} vertices, {} points, γ = {locality}, {} threads",
        path.display(),
        vertices.len(),
        points.len(),
        rayon::current_num_threads()
    );
    println!(
        "paper GBC  {paper:8.2} ms, build CPU {paper_cpu:8.2} ms  (hull kernel {})",
        single_precision_kernel()
    );
    println!(
        "smooth GBC {smooth:8.2} ms, build CPU {smooth_cpu:8.2} ms  ({:.2}x paper's wall, {ratio:.2}x its CPU; smooth kernel {}), {:.1} MiB, {} outside",
        smooth / paper,
        smooth_kernel(),
        weights.memory_bytes() as f64 / (1 << 20) as f64,
        weights.outside_count()
    );

    let coordinates = SmoothCoordinates::new(&points, &hull, locality)?;
    let mut iterations = [0usize; 8];
    let mut scratch = LmeScratch::default();
    let mut row = vec![0.0; points.len()];
    let sample = vertices.iter().step_by(vertices.len().div_ceil(20_000));
    for &x in sample {
        let solution = coordinates.lme().weights(x, &mut scratch, &mut row);
        iterations[(solution.iterations as usize / 2).min(7)] += 1;
    }
    println!("Newton steps of the scalar path (0-1, 2-3, ..., 14+): {iterations:?}");
    for point in 0..points.len() {
        let column = weights.column(point);
        let reached = column.iter().filter(|&&w| w.abs() > NEGLIGIBLE).count();
        let blocks = column.chunks(32);
        let (count, negligible) = (
            blocks.len(),
            blocks
                .filter(|b| b.iter().all(|w| w.abs() <= NEGLIGIBLE))
                .count(),
        );
        println!(
            "point {point:2}: above 1e-9 at {:5.1}% of vertices; negligible in {:5.1}% of blocks",
            100.0 * reached as f64 / column.len() as f64,
            100.0 * negligible as f64 / count as f64
        );
    }
    Ok(())
}
