//! The coordinates of every mesh vertex in the scene's [`CoordinateMode`], read the same way by
//! everything above them: eq. 2 (in `f32` every frame, in `f64` for files), a drag's columns,
//! heatmaps and the dense matrix.
//!
//! Both modes store what eq. 2 reads per block of vertices as rows of `f32` weights: the paper's
//! `h + 4` rows and a cell per vertex, the smooth mode's one row per control point. A drag of
//! point `k` copies row `k` of every block in both, so its frames cost the same.

use crate::coordinates::CoordinateMode;
use crate::coordinates::paper::{OutputPrecision, PaperCoordinateBuffers, PaperMeshCoordinates};
use crate::error::ContractError;
use crate::smooth::{SmoothMeshCoordinates, SmoothWeightBuffers};
use glam::DVec3;
use std::sync::Arc;

/// The memory of dropped coordinates of either mode, for the next ones computed into: owned by
/// whoever computes them again and again (an engine on every edit that recomputes them, the
/// bench building a mesh's coordinates run after run, through
/// [`BuildOptions`](crate::posing::BuildOptions)). Cloning shares the pools.
#[derive(Clone, Debug, Default)]
pub struct CoordinateBuffers {
    paper: Arc<PaperCoordinateBuffers>,
    smooth: Arc<SmoothWeightBuffers>,
}

impl CoordinateBuffers {
    /// The paper mode's pools.
    pub fn paper(&self) -> &Arc<PaperCoordinateBuffers> {
        &self.paper
    }

    /// The smooth mode's pools.
    pub fn smooth(&self) -> &Arc<SmoothWeightBuffers> {
        &self.smooth
    }
}

/// The stored coordinates of a mesh, in one mode.
#[derive(Clone, Debug)]
pub enum MeshCoordinates {
    Paper(PaperMeshCoordinates),
    Smooth(SmoothMeshCoordinates),
}

impl MeshCoordinates {
    /// The mode they are in (the smooth mode with its locality).
    pub fn mode(&self) -> CoordinateMode {
        match self {
            Self::Paper(_) => CoordinateMode::Paper,
            Self::Smooth(smooth) => CoordinateMode::Smooth {
                locality: smooth.locality(),
            },
        }
    }

    /// The paper's coordinates (their cells), none in smooth mode.
    pub fn paper(&self) -> Option<&PaperMeshCoordinates> {
        match self {
            Self::Paper(paper) => Some(paper),
            Self::Smooth(_) => None,
        }
    }

    /// The rest positions the coordinates are of.
    pub fn vertices(&self) -> &Arc<[DVec3]> {
        match self {
            Self::Paper(paper) => paper.vertices(),
            Self::Smooth(smooth) => smooth.vertices(),
        }
    }

    pub fn vertex_count(&self) -> usize {
        self.vertices().len()
    }

    pub fn point_count(&self) -> usize {
        match self {
            Self::Paper(paper) => paper.point_count(),
            Self::Smooth(smooth) => smooth.weights().point_count(),
        }
    }

    /// Number of mesh vertices outside the hull of the control points.
    pub fn outside_count(&self) -> usize {
        match self {
            Self::Paper(paper) => paper.outside_count(),
            Self::Smooth(smooth) => smooth.weights().outside_count(),
        }
    }

    #[cfg(test)]
    pub fn is_outside(&self, vertex: usize) -> bool {
        match self {
            Self::Paper(paper) => paper.is_outside(vertex),
            Self::Smooth(smooth) => smooth.weights().is_outside(vertex),
        }
    }

    /// The `f64` row of vertex `vertex`: one weight per control point, in control-point order.
    #[cfg(test)]
    pub fn row(&self, vertex: usize, row: &mut [f64]) {
        match self {
            Self::Paper(paper) => paper.row(vertex, row),
            Self::Smooth(smooth) => smooth.row(vertex, row),
        }
    }

    /// The dense N x M matrix in `f64`, row-major (rows = vertices, columns = control points).
    pub fn to_dense(&self) -> Vec<f64> {
        match self {
            Self::Paper(paper) => paper.to_dense(),
            Self::Smooth(smooth) => smooth.to_dense(),
        }
    }

    /// The coordinate of every vertex w.r.t. control point `point` (a heatmap), from the `f32`
    /// weights eq. 2 draws with.
    pub fn column(&self, point: usize) -> Vec<f64> {
        let mut column = Vec::new();
        self.column_f32_into(point, &mut column);
        column.into_iter().map(f64::from).collect()
    }

    /// [`Self::column`] as eq. 2 sums it, in `f32`, into `column` (replacing its contents,
    /// reusing its memory): what a drag of `point` adds up.
    pub fn column_f32_into(&self, point: usize, column: &mut Vec<f32>) {
        match self {
            Self::Paper(paper) => paper.column_f32_into(point, column),
            Self::Smooth(smooth) => smooth.weights().column_into(point, column),
        }
    }

    /// Eq. 2: `p' = Σ q'_i α_i(p)` for every vertex, in parallel (in `f32` from the stored
    /// weights for `Vec3`, in `f64` for `DVec3`). Checks both lengths before writing anything,
    /// so a refused call leaves `out` as it was.
    pub fn deform_into<P: OutputPrecision>(
        &self,
        deformed_points: &[DVec3],
        out: &mut [P],
    ) -> Result<(), ContractError> {
        ContractError::check_eq2_lengths(
            self.point_count(),
            self.vertex_count(),
            deformed_points.len(),
            out.len(),
        )?;
        match self {
            Self::Paper(paper) => P::deform(paper, deformed_points, out),
            Self::Smooth(smooth) => P::deform(smooth, deformed_points, out),
        }
        Ok(())
    }

    /// Heap bytes held (not counting the shared rest positions).
    pub fn memory_bytes(&self) -> usize {
        match self {
            Self::Paper(paper) => paper.memory_bytes(),
            Self::Smooth(smooth) => smooth.memory_bytes(),
        }
    }
}
