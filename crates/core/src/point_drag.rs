//! Eq. 2 while a single control point moves, as in a drag.
//!
//! A dragging frame re-reads every weight of every vertex, about 50 bytes per vertex, although
//! only one point moved. Splitting the sum, `p' = Σ_{i≠k} q'_i α_i(p) + q'_k α_k(p)`, the first
//! part is fixed during the drag; each frame adds the moving point's column to it, reading 16
//! bytes per vertex. The fixed part is the frame drawn before the drag minus that column, so
//! starting a drag costs less than one full eq. 2. The result is eq. 2 summed in another order:
//! it can differ from [`Coordinates::deform_into`] in the last bits of `f32`, and callers that
//! want the fixed-order frame (for identical images) redraw with that one when the drag ends.
//! The normals of the drag's frames are linear in the moving point ([`LinearNormals`]): they
//! are summed once at the start too.

use crate::coordinates::Coordinates;
use crate::error::CageError;
use crate::huge_pages::filled_vec;
use crate::normals::{LinearNormals, VertexNormals};
use crate::packed_normal::PackedNormal;
use glam::{DVec3, Vec3};
use rayon::prelude::*;

/// Vertices per parallel work item.
const CHUNK: usize = 4096;

/// One control point's drag: the fixed part of eq. 2, the moving point's column and the
/// normals' sums. Its buffers are reused by the next [`PointDrag::start`], so a new drag does
/// not fault in fresh memory.
#[derive(Clone, Debug, Default)]
pub struct PointDrag {
    point: usize,
    /// The effective control points at the start, `point`'s own set to zero.
    others: Vec<DVec3>,
    /// `Σ_{i≠point} q'_i α_i` per vertex.
    fixed: Vec<Vec3>,
    /// `α_point` per vertex.
    column: Vec<f32>,
    /// The normals of positions `fixed + column q`.
    normals: LinearNormals,
}

impl PointDrag {
    /// Starts dragging `point` from a pose already drawn: `drawn` is eq. 2 of `coordinates` for
    /// `effective` (the points after the handle mode, [`crate::Deformer::effective_points`]).
    /// `vertex_normals` are the mesh's patches, which sum the normals (about two normal passes).
    pub fn start(
        &mut self,
        coordinates: &Coordinates,
        vertex_normals: &VertexNormals,
        effective: &[DVec3],
        drawn: &[Vec3],
        point: usize,
    ) -> Result<(), CageError> {
        let count = coordinates.point_count();
        if effective.len() != count {
            return Err(CageError::WrongPointCount {
                expected: count,
                actual: effective.len(),
            });
        }
        if point >= count {
            return Err(CageError::NoSuchPoint {
                index: point,
                count,
            });
        }
        if drawn.len() != coordinates.vertex_count() {
            return Err(CageError::WrongVertexCount {
                expected: coordinates.vertex_count(),
                actual: drawn.len(),
            });
        }
        self.point = point;
        self.others.clear();
        self.others.extend_from_slice(effective);
        self.others[point] = DVec3::ZERO;
        if self.fixed.len() != drawn.len() {
            // The first drag of a mesh: 16 bytes per vertex of fresh memory, faulted in on huge
            // pages by both threads rather than 4 KiB at a time by one.
            self.fixed = filled_vec(drawn.len(), Vec3::ZERO);
            self.column = filled_vec(drawn.len(), 0.0);
        }
        coordinates.column_f32_into(point, &mut self.column);
        let q = effective[point].as_vec3();
        self.fixed
            .par_iter_mut()
            .zip(drawn)
            .zip(&self.column)
            .with_min_len(CHUNK)
            .for_each(|((fixed, &p), &w)| *fixed = p - q * w);
        vertex_normals.start_linear(&self.fixed, &self.column, &mut self.normals);
        Ok(())
    }

    /// The point being dragged.
    pub fn point(&self) -> usize {
        self.point
    }

    /// Eq. 2 into `out` when `effective` differs from the drag's start in `point` alone; returns
    /// `false` and leaves `out` as it was otherwise (start another drag, or run full eq. 2).
    pub fn deform_into(&self, effective: &[DVec3], out: &mut [Vec3]) -> bool {
        let only_point_moved = effective.len() == self.others.len()
            && effective
                .iter()
                .zip(&self.others)
                .enumerate()
                .all(|(i, (p, fixed))| i == self.point || p == fixed);
        if !only_point_moved || out.len() != self.fixed.len() {
            return false;
        }
        let q = effective[self.point].as_vec3();
        out.par_chunks_mut(CHUNK)
            .zip(self.fixed.par_chunks(CHUNK))
            .zip(self.column.par_chunks(CHUNK))
            .for_each(|((out, fixed), column)| {
                for ((out, &fixed), &w) in out.iter_mut().zip(fixed).zip(column) {
                    *out = fixed + q * w;
                }
            });
        true
    }

    /// The normals of the frame [`Self::deform_into`] drew for `effective`, with the patches the
    /// drag was started with; no pass over the triangles.
    pub fn normals_into(
        &self,
        effective: &[DVec3],
        vertex_normals: &mut VertexNormals,
        out: &mut [PackedNormal],
    ) {
        vertex_normals.compute_linear(&self.normals, effective[self.point].as_vec3(), out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Deformer;
    use crate::HandleMode;
    use crate::layout::benchmark_points;
    use crate::normals::vertex_normals;
    use crate::packed_normal::{PACKED_Z, unpack_normal};

    /// A seeded cloud of vertices inside and around a benchmark layout, with triangles (each
    /// joining three of the random vertices) for the normals, and their patches.
    fn scene(seed: u64) -> (Deformer, Vec<DVec3>, Vec<[u32; 3]>, VertexNormals) {
        let mut rng = fastrand::Rng::with_seed(seed);
        let vertices: Vec<DVec3> = (0..3000)
            .map(|_| DVec3::new(rng.f64(), rng.f64(), rng.f64()) * 2.0 - 0.5)
            .collect();
        let triangles: Vec<[u32; 3]> = (0..1000u32).map(|t| [t, t + 1000, t + 2000]).collect();
        let points = benchmark_points(DVec3::ZERO, DVec3::ONE, seed);
        let deformer = Deformer::new(&vertices, &points).unwrap();
        assert!(
            deformer.outside_count() > 0,
            "some vertices outside the hull"
        );
        let patches = VertexNormals::new(&triangles, vertices.len());
        (deformer, points, triangles, patches)
    }

    fn full_eq2(deformer: &Deformer, effective: &[DVec3]) -> Vec<Vec3> {
        let mut out = vec![Vec3::ZERO; deformer.coordinates().vertex_count()];
        deformer.coordinates().deform_into(effective, &mut out);
        out
    }

    #[test]
    fn every_frame_of_a_drag_is_eq2() {
        for (seed, mode) in [(0, HandleMode::Paper), (1, HandleMode::Interpolating)] {
            let (deformer, mut targets, triangles, mut patches) = scene(seed);
            let mut rng = fastrand::Rng::with_seed(seed);
            for p in &mut targets {
                *p += DVec3::new(rng.f64(), rng.f64(), rng.f64()) * 0.2;
            }
            let mut frame = deformer.effective_points(&targets, mode).unwrap();
            let mut drawn = full_eq2(&deformer, &frame);
            // One drag object for every point, hull and interior, each drag starting from the
            // frame the previous one drew.
            let mut drag = PointDrag::default();
            for point in 0..targets.len() {
                drag.start(deformer.coordinates(), &patches, &frame, &drawn, point)
                    .unwrap();
                for step in 1..4 {
                    frame[point] += DVec3::new(0.3, -0.2, 0.1) * f64::from(step);
                    drawn.fill(Vec3::NAN);
                    assert!(drag.deform_into(&frame, &mut drawn));
                    for (got, want) in drawn.iter().zip(full_eq2(&deformer, &frame)) {
                        assert!(
                            (*got - want).abs().max_element() < 1e-5,
                            "seed {seed}, point {point}: {got} vs {want}"
                        );
                    }
                    // The normals are those of the positions drawn (to packing precision).
                    let mut normals = vec![PACKED_Z; drawn.len()];
                    drag.normals_into(&frame, &mut patches, &mut normals);
                    for (got, want) in normals.iter().zip(vertex_normals(&drawn, &triangles)) {
                        let (got, want) = (unpack_normal(*got), unpack_normal(want));
                        assert!(
                            (got - want).length() < 1e-3,
                            "seed {seed}, point {point}: normal {got} vs {want}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn another_point_moving_ends_the_drag() {
        let (deformer, targets, _, patches) = scene(7);
        let before = full_eq2(&deformer, &targets);
        let mut drag = PointDrag::default();
        drag.start(deformer.coordinates(), &patches, &targets, &before, 2)
            .unwrap();
        let mut out = before.clone();
        let mut moved = targets.clone();
        moved[3] += DVec3::X;
        assert!(!drag.deform_into(&moved, &mut out));
        assert!(!drag.deform_into(&targets[1..], &mut out));
        assert_eq!(out, before, "a refused frame leaves the output alone");
    }

    #[test]
    fn bad_input_is_refused() {
        let (deformer, targets, _, patches) = scene(1);
        let drawn = full_eq2(&deformer, &targets);
        let count = targets.len();
        let coordinates = deformer.coordinates();
        let mut drag = PointDrag::default();
        assert!(matches!(
            drag.start(coordinates, &patches, &targets, &drawn, count),
            Err(CageError::NoSuchPoint { index, count: c }) if index == count && c == count
        ));
        assert!(matches!(
            drag.start(coordinates, &patches, &targets[1..], &drawn, 0),
            Err(CageError::WrongPointCount { .. })
        ));
        assert!(matches!(
            drag.start(coordinates, &patches, &targets, &drawn[1..], 0),
            Err(CageError::WrongVertexCount { .. })
        ));
    }
}
