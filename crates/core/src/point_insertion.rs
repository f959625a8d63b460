//! Where a control point inserted into a posed scene goes in each pose: the current pose and
//! every key of its animation.
//!
//! The rule keeps each pose's shape. A point inserted strictly inside the hull, once partition 1
//! has cells, by the paper's split (the cell containing it into four) changes only that cell: the hull and its mean value coordinates stay,
//! and barycentric coordinates in the split cells refine the old cell's,
//! `λ_j(p) = λ'_j(p) + λ'_new(p) λ_j(rest)` (both sides are the affine coordinates of `p`). So if
//! the new point's *effective* position (what eq. 2 multiplies, see [`HandleMode`]) is where the
//! pose's piecewise-linear map of partition 1 sends its rest position, `Σ_j λ_j(rest) q'_j` over
//! the corners of its cell, eq. 2 gives every mesh vertex the position it had, in every pose.
//! With paper handles the target is that position. With interpolating handles it is eq. 2 at the
//! rest position, `½ (Σ_h mvc_h(rest) t_h + Σ_j λ_j(rest) q'_j)`, which the interpolating solve
//! `q' = 2 t − Σ_h mvc_h(rest) t_h` turns back into that effective position.
//!
//! Other insertions change the coordinates of the mesh whatever the new point's targets: one on
//! or outside the hull changes the hull, and the first interior point replaces the hull's mean
//! value coordinates (partition 1 was the hull itself) by barycentric ones in its cones. There
//! the target is eq. 2 at the rest position, `Σ_h mvc_h(rest) t_h`: the point is carried where
//! the pose carries the point of space it was placed at, and each pose's shape changes a little,
//! as a structural edit of a posed scene without keys does.
//!
//! A point near a face or an edge of its cell is inserted as if on it, splitting the neighbours
//! across that face or around that edge too (see [`crate::partition`]). Its target is still
//! where its cell's map sends it, the continuous extension of the exact case, but the
//! neighbours' maps disagree with that one off the face by the point's small distance to it:
//! each pose's shape moves a little there, and [`PointInsertion::keeps_shapes`] says so.

use crate::coordinates::HandleMode;
use crate::deformer::Deformer;
use crate::error::DeformationError;
use crate::hull::validate_points;
use crate::mvc::{HullMvc, MvcScratch};
use glam::DVec3;

/// A control point about to be appended at `rest` to a scene's points, with what it takes to
/// place it in any pose of those points.
#[derive(Clone, Debug)]
pub struct PointInsertion {
    handles: HandleMode,
    /// The points before the insertion, without mesh vertices: their hull, partition 1 and
    /// interpolating solve.
    before: Deformer,
    /// Hull columns (control-point indices) and the hull's mean value coordinates of `rest`.
    hull_weights: Vec<(usize, f64)>,
    /// The corners of the cell of partition 1 containing `rest`, with its barycentric
    /// coordinates there, when the insertion only splits cells.
    cell: Option<[(usize, f64); 4]>,
    /// Whether the insertion is the paper's split of that cell alone.
    splits_one_cell: bool,
}

impl PointInsertion {
    /// Plans appending a point at `rest` to `rest_points` (in insertion order) under `handles`.
    /// Fails when the points with the new one cannot carry a deformation.
    pub fn new(
        rest_points: &[DVec3],
        handles: HandleMode,
        rest: DVec3,
    ) -> Result<Self, DeformationError> {
        let mut after = rest_points.to_vec();
        after.push(rest);
        validate_points(&after)?;
        let before = Deformer::new(&[], rest_points)?;
        let hull_mvc = HullMvc::new(before.hull(), rest_points);
        let mut weights = vec![0.0; hull_mvc.columns().len()];
        hull_mvc.weights(rest, &mut MvcScratch::default(), &mut weights);
        let hull_weights = hull_mvc
            .columns()
            .iter()
            .map(|&column| column as usize)
            .zip(weights)
            .collect();
        let partition = before.partition();
        let cell = partition
            .any_cell()
            .filter(|_| before.hull().strictly_contains(rest_points, rest))
            .and_then(|start| {
                let location = partition.locate(rest, start);
                let corners = partition.cell(location.cell)?;
                Some(std::array::from_fn(|j| {
                    (corners[j] as usize, location.weights[j])
                }))
            });
        let splits_one_cell = cell.is_some() && {
            let change = before.clone().insert_point(rest)?;
            change.cells.removed.len() == 1
        };
        Ok(Self {
            handles,
            before,
            hull_weights,
            cell,
            splits_one_cell,
        })
    }

    /// Whether the insertion leaves the mesh's shape unchanged in every pose (see the module
    /// documentation for when it does).
    pub fn keeps_shapes(&self) -> bool {
        self.splits_one_cell
    }

    /// The new point's target in the pose where the points before it have `targets`.
    pub fn target_in(&self, targets: &[DVec3]) -> Result<DVec3, DeformationError> {
        let effective = self.before.effective_points(targets, self.handles)?;
        // Hull points are their own targets under both handle modes.
        let hull_image: DVec3 = self
            .hull_weights
            .iter()
            .map(|&(point, weight)| targets[point] * weight)
            .sum();
        let Some(cell) = self.cell else {
            return Ok(hull_image);
        };
        let cell_image: DVec3 = cell
            .iter()
            .map(|&(point, weight)| effective[point] * weight)
            .sum();
        Ok(match self.handles {
            HandleMode::Paper => cell_image,
            HandleMode::Interpolating => 0.5 * (hull_image + cell_image),
        })
    }
}
