//! The locality of the smooth coordinates: `β = γ / h̄²`, `h̄` the mean over the control points
//! of the distance to the nearest other one, so that γ means the same at every scale and
//! density of the points (Arroyo and Ortiz's choice).

use crate::smooth::error::SmoothError;
use glam::DVec3;

/// The default γ: local enough that a point mostly moves its own neighbourhood, smooth enough
/// that the mesh bends without creases (docs/coordinates.md shows it beside the paper's mode).
pub const DEFAULT_LOCALITY: f64 = 2.0;

/// The largest γ accepted. Beyond it the Newton solves slow down sharply: as γ grows `log Z`
/// tends to a maximum of affine functions, whose minimiser lies farther from any start, and
/// far from it Newton's quadratic model is poor, so the line search takes short steps
/// (bunny-sub2 with the bench's points: γ = 8 took 1.7 times the CPU time of γ = 2, γ = 16 five
/// times, γ = 64 five hundred times). At γ = 8 an interior point's weight is already below
/// 1e-9 on a third of the mesh.
pub const MAX_LOCALITY: f64 = 8.0;

/// A usable γ: greater than 0 and at most [`MAX_LOCALITY`] (never NaN, so it compares as a
/// value). Scenes, the engine and the editor carry it checked, so a mode cannot hold a locality
/// that would fail later.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Locality(f64);

impl Eq for Locality {}

impl Default for Locality {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl Locality {
    pub const DEFAULT: Self = Self(DEFAULT_LOCALITY);

    /// `locality` if it is usable, else an error that gives the range.
    pub fn new(locality: f64) -> Result<Self, SmoothError> {
        match locality > 0.0 && locality <= MAX_LOCALITY {
            true => Ok(Self(locality)),
            false => Err(SmoothError::InvalidLocality {
                locality,
                max: MAX_LOCALITY,
            }),
        }
    }

    pub fn get(self) -> f64 {
        self.0
    }
}

/// `β` for the control points `points` (at least two, distinct) and locality `locality`.
pub fn beta(points: &[DVec3], locality: f64) -> Result<f64, SmoothError> {
    let locality = Locality::new(locality)?.get();
    let spacing = mean_nearest_distance(points);
    Ok(locality / (spacing * spacing))
}

/// `h̄`: the mean over `points` of the distance to the nearest other point.
pub fn mean_nearest_distance(points: &[DVec3]) -> f64 {
    let nearest = points.iter().enumerate().map(|(i, p)| {
        points
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != i)
            .map(|(_, q)| p.distance(*q))
            .fold(f64::INFINITY, f64::min)
    });
    nearest.sum::<f64>() / points.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spacing_is_the_mean_nearest_distance_and_beta_scales_with_it() {
        let points = [DVec3::ZERO, DVec3::X, DVec3::X * 3.0];
        // Nearest distances 1, 1 and 2.
        assert!((mean_nearest_distance(&points) - 4.0 / 3.0).abs() < 1e-15);
        let scaled: Vec<DVec3> = points.iter().map(|&p| p * 10.0).collect();
        let (b, b_scaled) = (beta(&points, 2.0).unwrap(), beta(&scaled, 2.0).unwrap());
        assert!((b / b_scaled - 100.0).abs() < 1e-12);
    }

    #[test]
    fn locality_outside_its_range_is_refused_with_the_range() {
        let points = [DVec3::ZERO, DVec3::X];
        for locality in [0.0, -1.0, f64::NAN, f64::INFINITY, MAX_LOCALITY * 2.0] {
            assert!(matches!(
                beta(&points, locality),
                Err(SmoothError::InvalidLocality {
                    max: MAX_LOCALITY,
                    ..
                })
            ));
        }
        assert!(beta(&points, MAX_LOCALITY).is_ok());
    }
}
