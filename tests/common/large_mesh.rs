//! A generated closed mesh with the counts of the largest benchmark mesh (bunny-sub2: 557,330
//! vertices, 1,114,656 triangles), for the tests that check scale: the suite reads nothing
//! outside the repository, and 21 MB of scan do not belong in it.

use cagefree_core::Mesh;
use glam::DVec3;
use std::f64::consts::{PI, TAU};

/// The unit sphere with bunny-sub2's counts: 683 rings of 816 vertices and the two poles make
/// `683 · 816 + 2` vertices and `2 · 816 · 683` triangles (`2 V − 4`, as for any closed genus-0
/// mesh).
pub fn large_sphere() -> Mesh {
    uv_sphere(683, 816)
}

/// The unit sphere as `rings` circles of `segments` vertices between two poles, its triangles
/// counter-clockwise seen from outside, every coordinate exactly an `f32` (as binary PLY keeps it).
fn uv_sphere(rings: u32, segments: u32) -> Mesh {
    let on_sphere = |polar: f64, azimuth: f64| {
        DVec3::new(
            polar.sin() * azimuth.cos(),
            polar.cos(),
            polar.sin() * azimuth.sin(),
        )
        .as_vec3()
        .as_dvec3()
    };
    let mut positions = vec![DVec3::Y];
    for ring in 1..=rings {
        let polar = PI * f64::from(ring) / f64::from(rings + 1);
        positions.extend(
            (0..segments).map(|s| on_sphere(polar, TAU * f64::from(s) / f64::from(segments))),
        );
    }
    let south = positions.len() as u32;
    positions.push(-DVec3::Y);
    let at = |ring: u32, s: u32| 1 + ring * segments + s % segments;
    let mut triangles = Vec::with_capacity(2 * (rings * segments) as usize);
    for s in 0..segments {
        triangles.push([0, at(0, s + 1), at(0, s)]);
        for ring in 0..rings - 1 {
            let (a, b) = (at(ring, s), at(ring, s + 1));
            let (c, d) = (at(ring + 1, s), at(ring + 1, s + 1));
            triangles.extend([[a, b, d], [a, d, c]]);
        }
        triangles.push([at(rings - 1, s), at(rings - 1, s + 1), south]);
    }
    Mesh {
        positions,
        triangles,
    }
}
