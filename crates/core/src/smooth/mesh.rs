//! The smooth mode's coordinates of a mesh, as the engine holds them: the stored `f32` rows eq. 2
//! and drags read, the prepared points for the `f64` weights files and analysis get, and the
//! interpolating handles.
//!
//! Every vertex's weights depend on every control point (through `λ*` and through `β`, which
//! follows the points' mean spacing), so an edit of the points recomputes them all: a build.

use crate::coordinates::paper::{OutputPrecision, StoredWeights};
use crate::hull::ConvexHull;
use crate::smooth::coordinates::SmoothPointCoordinates;
use crate::smooth::error::SmoothError;
use crate::smooth::handles::SmoothHandles;
use crate::smooth::locality::Locality;
use crate::smooth::weights::{SmoothWeightBuffers, SmoothWeightRows};
use glam::{DVec3, Vec3};
use std::sync::Arc;

/// Smooth coordinates of every vertex of a mesh for one set of control points.
#[derive(Clone, Debug)]
pub struct SmoothMeshCoordinates {
    vertices: Arc<[DVec3]>,
    locality: Locality,
    coordinates: SmoothPointCoordinates,
    weights: SmoothWeightRows,
    /// Solved with the weights; an error where the interior points' system is singular, which
    /// only interpolating handles need.
    handles: Result<SmoothHandles, SmoothError>,
}

impl SmoothMeshCoordinates {
    /// The coordinates of `vertices` for `points`, whose hull is `hull`, at `locality`, into
    /// the memory `buffers` keeps.
    pub fn compute(
        vertices: Arc<[DVec3]>,
        points: &[DVec3],
        hull: &ConvexHull,
        locality: Locality,
        buffers: &Arc<SmoothWeightBuffers>,
    ) -> Result<Self, SmoothError> {
        let coordinates = SmoothPointCoordinates::new(points, hull, locality.get())?;
        let (weights, handles) = rayon::join(
            || SmoothWeightRows::compute(&vertices, &coordinates, buffers),
            || coordinates.interpolating_handles(&hull.interior_points()),
        );
        Ok(Self {
            vertices,
            locality,
            coordinates,
            weights,
            handles,
        })
    }

    /// The coordinates of the same vertices at the same locality for other `points` (after an
    /// edit of them), into the memory `buffers` keeps.
    pub fn recomputed(
        &self,
        points: &[DVec3],
        hull: &ConvexHull,
        buffers: &Arc<SmoothWeightBuffers>,
    ) -> Result<Self, SmoothError> {
        let vertices = Arc::clone(&self.vertices);
        Self::compute(vertices, points, hull, self.locality, buffers)
    }

    pub fn vertices(&self) -> &Arc<[DVec3]> {
        &self.vertices
    }

    pub fn locality(&self) -> Locality {
        self.locality
    }

    #[cfg(test)]
    pub fn coordinates(&self) -> &SmoothPointCoordinates {
        &self.coordinates
    }

    /// The stored `f32` weights.
    pub fn weights(&self) -> &SmoothWeightRows {
        &self.weights
    }

    /// The interpolating handles, or why the interior points' system cannot be solved.
    pub fn handles(&self) -> Result<&SmoothHandles, SmoothError> {
        self.handles.as_ref().map_err(Clone::clone)
    }

    /// The dense N x M matrix in `f64`, row-major.
    pub fn to_dense(&self) -> Vec<f64> {
        self.coordinates.weights_of(&self.vertices)
    }

    /// The `f64` weights of vertex `vertex`, one per control point.
    #[cfg(test)]
    pub fn row(&self, vertex: usize, row: &mut [f64]) {
        row.copy_from_slice(&self.coordinates.weights_of(&[self.vertices[vertex]]));
    }

    /// Heap bytes held (not counting the shared rest positions).
    pub fn memory_bytes(&self) -> usize {
        self.weights.memory_bytes()
    }
}

impl StoredWeights for SmoothMeshCoordinates {
    fn deform_exactly<P: OutputPrecision>(&self, deformed_points: &[DVec3], out: &mut [P]) {
        let vertices = &self.vertices;
        self.coordinates
            .fill_rows(vertices, out, 1, |rows, lane, out| {
                let p: DVec3 = rows
                    .iter()
                    .zip(deformed_points)
                    .map(|(row, &q)| q * row[lane])
                    .sum();
                out[0] = P::round(p);
            });
    }

    fn deform_f32(&self, deformed_points: &[DVec3], out: &mut [Vec3]) {
        self.weights.deform_f32(deformed_points, out);
    }
}
