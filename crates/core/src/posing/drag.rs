//! Eq. 2 while a few control points move and the others stay: a drag of one point, a transform
//! of a selection, a hull point under interpolating handles (which moves every interior point's
//! effective position with it).
//!
//! A full frame re-reads every weight of every vertex (about 50 bytes per vertex) although only
//! some points moved. Eq. 2 is linear in the points, so with the set `S` of moving points fixed,
//! `p' = p_start + Σ_{k∈S} α_k(p) (q'_k − q_k)`: the frame the drag started from plus each moving
//! point's column times its displacement, `12 + 4|S|` bytes per vertex. Displacements rather
//! than positions keep the terms as small as the motion, wherever the mesh sits. The result is
//! eq. 2 summed in another order: it can differ from the full sum in the last bits of `f32`, so
//! callers that want a pose drawn the same however it was reached redraw with the full sum
//! when the gesture ends. The normals follow the same split ([`crate::normals`]'s drag sums)
//! for up to three points, and take the patches' pass over the triangles beyond.

use crate::buffer_pool::filled_vec;
use crate::coordinates::mesh::MeshCoordinates;
use crate::error::ContractError;
use crate::normals::{DragNormals, VertexNormals};
use crate::packed_normal::PackedNormal;
use glam::{DVec3, Vec3};
use rayon::prelude::*;

/// Vertices per parallel work item: the chunk's positions (48 KiB) stay in L2 while each moving
/// point's column is added to them.
const CHUNK: usize = 4096;

/// The most moving points a drag takes: as many as the normals' drag sums take. Beyond, the
/// normals take the patches' pass as a full frame does, and the full eq. 2, which reads the
/// weights in their SIMD block layout, is faster than four or more separate columns (the
/// transform of 10 points of `cagefree bench`, `transform_deform_ms`, took several times as
/// long by columns).
pub const MAX_DRAG_POINTS: usize = crate::normals::MAX_MOVING;

/// One drag: the frame it started from, the moving points' columns and the normals' sums. Its
/// buffers are reused by the next drag, so a new drag does not fault in fresh memory.
#[derive(Clone, Debug, Default)]
pub(crate) struct Drag {
    /// The engine state it was started on ([`super::PosedMesh`]); 0 for none.
    state: u64,
    /// The effective control points of the start frame.
    base: Vec<DVec3>,
    /// The moving effective points, ascending.
    points: Vec<usize>,
    /// The start frame's positions.
    start: Vec<Vec3>,
    /// `α_k` per vertex for each moving point (as many as `points`; spare ones after them keep
    /// their memory for a later drag of more points).
    columns: Vec<Vec<f32>>,
    /// The normals' sums, for up to three points (empty for more).
    normals: DragNormals,
}

impl Drag {
    /// Starts a drag of `points` (effective indices, ascending, at most [`MAX_DRAG_POINTS`])
    /// on engine state `state`, from a frame that drew eq. 2 of `coordinates` for `base` at
    /// `positions`. `patches` sum the normals (about two normal passes per point).
    pub(crate) fn start(
        &mut self,
        state: u64,
        (coordinates, patches): (&MeshCoordinates, &VertexNormals),
        (base, positions): (&[DVec3], &[Vec3]),
        points: &[usize],
    ) {
        self.state = state;
        self.base.clear();
        self.base.extend_from_slice(base);
        self.points.clear();
        self.points.extend_from_slice(points);
        if self.start.len() != positions.len() {
            // The first drag of a mesh: fresh memory, faulted in on huge pages by both threads
            // rather than 4 KiB at a time by one.
            self.start = filled_vec(positions.len(), Vec3::ZERO);
            self.columns.clear();
        }
        self.start
            .par_chunks_mut(CHUNK)
            .zip(positions.par_chunks(CHUNK))
            .for_each(|(to, from)| to.copy_from_slice(from));
        while self.columns.len() < points.len() {
            self.columns.push(filled_vec(positions.len(), 0.0));
        }
        for (&point, column) in points.iter().zip(&mut self.columns) {
            coordinates.column_f32_into(point, column);
        }
        // Refused (left empty) beyond `MAX_MOVING` points, whose frames take the patches.
        patches.start_drag(
            &self.start,
            &self.columns[..points.len()],
            &mut self.normals,
        );
    }

    /// How many effective points move.
    pub(crate) fn moving(&self) -> usize {
        self.points.len()
    }

    /// Forgets the drag (its buffers stay for the next one).
    pub(crate) fn end(&mut self) {
        self.state = 0;
    }

    /// Whether the drag was started on `state` and moves exactly `points` from `base`'s pose,
    /// or `base` is a pose it can draw: then starting it again would change nothing.
    pub(crate) fn is(&self, state: u64, points: &[usize], base: &[DVec3]) -> bool {
        self.points == points && self.draws(state, base)
    }

    /// Whether the drag can draw `effective` on engine state `state`: they differ from its
    /// start in its moving points alone.
    pub(crate) fn draws(&self, state: u64, effective: &[DVec3]) -> bool {
        let mut moving = self.points.iter().peekable();
        self.state != 0
            && self.state == state
            && effective.len() == self.base.len()
            && effective
                .iter()
                .zip(&self.base)
                .enumerate()
                .all(|(i, (p, q))| {
                    if moving.peek() == Some(&&i) {
                        moving.next();
                        true
                    } else {
                        p == q
                    }
                })
    }

    /// Eq. 2 for `effective` (which [`Self::draws`]) into `positions`, then its normals into
    /// `normals`, by a pass of `patches` over the triangles where the drag has no normal sums.
    /// Returns the milliseconds of each half.
    pub(crate) fn draw(
        &self,
        effective: &[DVec3],
        patches: &mut VertexNormals,
        (positions, normals): (&mut [Vec3], &mut [PackedNormal]),
    ) -> Result<(f64, f64), ContractError> {
        let timer = std::time::Instant::now();
        let d: Vec<Vec3> = self
            .points
            .iter()
            .map(|&k| (effective[k] - self.base[k]).as_vec3())
            .collect();
        let columns = &self.columns[..d.len()];
        positions
            .par_chunks_mut(CHUNK)
            .zip(self.start.par_chunks(CHUNK))
            .enumerate()
            .for_each(|(chunk, (out, start))| {
                let at = chunk * CHUNK..chunk * CHUNK + out.len();
                let mut terms = columns.iter().zip(&d);
                match terms.next() {
                    // The first column is added on the copy of the start frame.
                    Some((column, &d)) => {
                        for ((out, &start), &w) in
                            out.iter_mut().zip(start).zip(&column[at.clone()])
                        {
                            *out = start + d * w;
                        }
                    }
                    None => out.copy_from_slice(start),
                }
                for (column, &d) in terms {
                    for (out, &w) in out.iter_mut().zip(&column[at.clone()]) {
                        *out += d * w;
                    }
                }
            });
        let positions_ms = timer.elapsed().as_secs_f64() * 1e3;
        let timer = std::time::Instant::now();
        if !patches.compute_drag(&self.normals, &d, normals) {
            patches.compute(positions, normals)?;
        }
        Ok((positions_ms, timer.elapsed().as_secs_f64() * 1e3))
    }
}
