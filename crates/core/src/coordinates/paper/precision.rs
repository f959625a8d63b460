//! The output precision of eq. 2, a strategy picked by the output's type.

use super::PaperMeshCoordinates;
use glam::{DVec3, Vec3};

/// The precision eq. 2 is computed in, picked by the type of the output: `f64` for files and
/// analysis (from the `f64` weights), `f32` for the GPU (from the `f32` weights, which is
/// faster and what runs every frame).
pub trait OutputPrecision: Send + Sized {
    /// `p` rounded to this precision.
    fn round(p: DVec3) -> Self;

    /// Eq. 2 into `out` (computed in `f64` unless the type has a faster path).
    fn deform<W: StoredWeights>(weights: &W, deformed_points: &[DVec3], out: &mut [Self]) {
        weights.deform_exactly(deformed_points, out);
    }
}

/// Stored weights that eq. 2 sums, in `f64` (recomputed) or in `f32` (as stored, every frame):
/// the paper's [`PaperMeshCoordinates`] and the smooth mode's [`crate::smooth::SmoothMeshCoordinates`].
pub trait StoredWeights {
    /// Eq. 2 in `f64`, rounded to `P` at the end.
    fn deform_exactly<P: OutputPrecision>(&self, deformed_points: &[DVec3], out: &mut [P]);
    /// Eq. 2 in `f32` from the stored weights.
    fn deform_f32(&self, deformed_points: &[DVec3], out: &mut [Vec3]);
}

impl StoredWeights for PaperMeshCoordinates {
    fn deform_exactly<P: OutputPrecision>(&self, deformed_points: &[DVec3], out: &mut [P]) {
        PaperMeshCoordinates::deform_exactly(self, deformed_points, out);
    }

    fn deform_f32(&self, deformed_points: &[DVec3], out: &mut [Vec3]) {
        PaperMeshCoordinates::deform_f32(self, deformed_points, out);
    }
}

impl OutputPrecision for DVec3 {
    fn round(p: DVec3) -> Self {
        p
    }
}

impl OutputPrecision for Vec3 {
    fn round(p: DVec3) -> Self {
        p.as_vec3()
    }

    /// In `f32` from weights rounded to `f32`: the GPU draws in `f32`, and this runs every frame.
    fn deform<W: StoredWeights>(weights: &W, deformed_points: &[DVec3], out: &mut [Self]) {
        weights.deform_f32(deformed_points, out);
    }
}
