//! Interpolating handles in smooth mode: the effective control points that put the mesh point at
//! each interior point's rest position on that point's target.
//!
//! In the paper's mode `α(q_k)` is `½ mvc_hull(q_k) + ½ e_k`, so each interior point is solved
//! for alone. In smooth mode the local maximum-entropy half is not interpolating
//! (`lme_k(q_k) < 1`, and other points weigh in at `q_k`), so the `n` interior points' effective
//! positions `q'` solve the dense `n x n` system
//! `Σ_{j interior} α_j(q_k) q'_j = t_k − Σ_{h not interior} α_h(q_k) t_h` for every interior `k`.
//! Hull points are interpolated already (every coordinate is 1 at a hull corner), so their
//! effective positions are their targets.
//!
//! The system depends on the rest positions only, so it is inverted once:
//! `q'_j = Σ_i G_ji t_i` over all control points `i`, and a frame costs `n · m` products.

use crate::smooth::error::SmoothError;
use glam::DVec3;

/// Condition numbers (1-norm) above which the handles are refused: the effective points would
/// amplify the targets' rounding by more than this.
const MAX_CONDITION: f64 = 1e10;

/// The linear map from targets to effective control points.
#[derive(Clone, Debug, PartialEq)]
pub struct SmoothHandles {
    interior: Vec<u32>,
    point_count: usize,
    /// Row `j`: the weights of every target in interior point `interior[j]`'s effective
    /// position.
    map: Vec<f64>,
}

impl SmoothHandles {
    /// The handles of the interior points `interior` (control-point indices), from their
    /// coordinates at their rest positions: row `k` of `at_interior` (row-major,
    /// `interior.len() x point_count`) is `α(q_{interior[k]})`.
    pub fn solve(
        interior: &[u32],
        at_interior: &[f64],
        point_count: usize,
    ) -> Result<Self, SmoothError> {
        let n = interior.len();
        let m = point_count;
        // A = the interior columns of the rows; the right-hand side for target i is
        // e_i on the interior columns minus the rows' other columns.
        let mut a: Vec<f64> = (0..n * n)
            .map(|kj| at_interior[kj / n * m + interior[kj % n] as usize])
            .collect();
        let is_interior = {
            let mut flags = vec![false; m];
            for &i in interior {
                flags[i as usize] = true;
            }
            flags
        };
        let mut rhs: Vec<f64> = (0..n * m)
            .map(|ki| {
                let (k, i) = (ki / m, ki % m);
                match is_interior[i] {
                    true => f64::from(u8::from(interior[k] as usize == i)),
                    false => -at_interior[k * m + i],
                }
            })
            .collect();
        let norm = one_norm(&a, n);
        let inverse_norm = solve_in_place(&mut a, &mut rhs, n, m)?;
        let condition = norm * inverse_norm;
        if condition.is_nan() || condition > MAX_CONDITION {
            return Err(SmoothError::SingularHandles { condition });
        }
        Ok(Self {
            interior: interior.to_vec(),
            point_count: m,
            map: rhs,
        })
    }

    /// The control-point positions eq. 2 uses for the dragged `targets` (one per control point).
    pub fn effective_points(&self, targets: &[DVec3]) -> Vec<DVec3> {
        let mut effective = targets.to_vec();
        for (&j, weights) in self.interior.iter().zip(self.map.chunks(self.point_count)) {
            effective[j as usize] = weights.iter().zip(targets).map(|(&g, &t)| t * g).sum();
        }
        effective
    }
}

/// The largest column sum of absolute values of the `n x n` row-major matrix `a`.
fn one_norm(a: &[f64], n: usize) -> f64 {
    (0..n)
        .map(|j| (0..n).map(|k| a[k * n + j].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Gauss-Jordan elimination with partial pivoting: `rhs` (`n x m`) becomes `A⁻¹ rhs`; returns
/// `‖A⁻¹‖₁`, computed from `A⁻¹` itself (the identity carried along).
fn solve_in_place(a: &mut [f64], rhs: &mut [f64], n: usize, m: usize) -> Result<f64, SmoothError> {
    let mut inverse: Vec<f64> = (0..n * n)
        .map(|kj| f64::from(u8::from(kj / n == kj % n)))
        .collect();
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&x, &y| a[x * n + col].abs().total_cmp(&a[y * n + col].abs()))
            .unwrap_or(col);
        let pivot_size = a[pivot * n + col].abs();
        if pivot_size.is_nan() || pivot_size == 0.0 {
            return Err(SmoothError::SingularHandles {
                condition: f64::INFINITY,
            });
        }
        for (width, matrix) in [(n, &mut *a), (m, &mut *rhs), (n, &mut inverse[..])] {
            for i in 0..width {
                matrix.swap(col * width + i, pivot * width + i);
            }
        }
        let scale = 1.0 / a[col * n + col];
        let factors: Vec<f64> = (0..n).map(|k| a[k * n + col]).collect();
        for (width, matrix) in [(n, &mut *a), (m, &mut *rhs), (n, &mut inverse[..])] {
            for i in 0..width {
                matrix[col * width + i] *= scale;
            }
            for (k, &factor) in factors.iter().enumerate() {
                if k != col && factor != 0.0 {
                    for i in 0..width {
                        matrix[k * width + i] -= factor * matrix[col * width + i];
                    }
                }
            }
        }
    }
    Ok(one_norm(&inverse, n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rest_positions_land_on_their_targets_for_a_known_system() {
        // Two interior points (1, 2) and one hull point (0): α(q_1) = (0.5, 0.3, 0.2),
        // α(q_2) = (0.4, 0.1, 0.5).
        let rows = [0.5, 0.3, 0.2, 0.4, 0.1, 0.5];
        let handles = SmoothHandles::solve(&[1, 2], &rows, 3).unwrap();
        let targets = [
            DVec3::new(1.0, 2.0, 3.0),
            DVec3::X,
            DVec3::new(0.0, -1.0, 4.0),
        ];
        let q = handles.effective_points(&targets);
        assert_eq!(q[0], targets[0]);
        for (k, row) in rows.chunks(3).enumerate() {
            let landed: DVec3 = row.iter().zip(&q).map(|(&w, &p)| p * w).sum();
            assert!(landed.distance(targets[k + 1]) < 1e-14, "{landed}");
        }
    }

    #[test]
    fn a_singular_system_is_refused_with_its_condition() {
        let rows = [0.5, 0.25, 0.25, 0.5, 0.25, 0.25];
        assert!(matches!(
            SmoothHandles::solve(&[1, 2], &rows, 3),
            Err(SmoothError::SingularHandles { .. })
        ));
        let nearly = [0.5, 0.25, 0.25, 0.5, 0.25, 0.25 + 1e-13];
        assert!(matches!(
            SmoothHandles::solve(&[1, 2], &nearly, 3),
            Err(SmoothError::SingularHandles { condition }) if condition > MAX_CONDITION
        ));
    }
}
