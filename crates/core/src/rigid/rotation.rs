//! The rotation nearest a 3x3 matrix `A`: the rotation `R` that maximises `tr(Rᵀ A)`, the
//! rotation of `A`'s polar decomposition. As a quaternion `q`, `tr(Rᵀ A) = qᵀ N q` for a
//! symmetric 4x4 matrix `N` built from `A` (Horn, "Closed-form solution of absolute orientation
//! using unit quaternions", 1987), so `q` is the eigenvector of `N`'s largest eigenvalue, found
//! here by Jacobi's method to rounding. Unlike an SVD of `A` it needs no care for reflections,
//! and it stays well defined for the rank-2 matrices of flat one-rings.

use glam::{DMat3, DQuat};

/// Jacobi sweeps at most; each squares the off-diagonal once it is small (5 to 7 suffice).
const MAX_SWEEPS: usize = 16;

/// The rotation nearest `a`; `fallback` where `a` has no nearest one (rank 0 or 1, where every
/// rotation about some axis fits as well).
pub(super) fn nearest_rotation(a: &DMat3, fallback: DQuat) -> DQuat {
    // S[x][y] = A's row x, column y.
    let s = |row: usize, column: usize| a.col(column)[row];
    let (sxx, sxy, sxz) = (s(0, 0), s(0, 1), s(0, 2));
    let (syx, syy, syz) = (s(1, 0), s(1, 1), s(1, 2));
    let (szx, szy, szz) = (s(2, 0), s(2, 1), s(2, 2));
    let mut n = [
        [sxx + syy + szz, szy - syz, sxz - szx, syx - sxy],
        [szy - syz, sxx - syy - szz, sxy + syx, sxz + szx],
        [sxz - szx, sxy + syx, -sxx + syy - szz, syz + szy],
        [syx - sxy, sxz + szx, syz + szy, -sxx - syy + szz],
    ];
    let mut vectors = [[0.0; 4]; 4];
    for (i, row) in vectors.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    let size: f64 = n.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
    if !(size.is_finite() && size > 0.0) {
        return fallback;
    }
    for _ in 0..MAX_SWEEPS {
        let off: f64 = (0..4)
            .flat_map(|p| (p + 1..4).map(move |q| (p, q)))
            .map(|(p, q)| n[p][q] * n[p][q])
            .sum();
        if off <= (1e-17 * size).powi(2) {
            break;
        }
        for p in 0..4 {
            for q in p + 1..4 {
                rotate(&mut n, &mut vectors, p, q);
            }
        }
    }
    let (largest, second) = eigenvalue_order(&n);
    // Rank 0 or 1: the two largest eigenvalues are equal, any mix of their vectors fits.
    if n[largest][largest] - n[second][second] <= 1e-12 * size {
        return fallback;
    }
    let v = |row: usize| vectors[row][largest];
    DQuat::from_xyzw(v(1), v(2), v(3), v(0)).normalize()
}

/// One Jacobi rotation zeroing `n[p][q]`, applied to the eigenvectors' columns too.
fn rotate(n: &mut [[f64; 4]; 4], vectors: &mut [[f64; 4]; 4], p: usize, q: usize) {
    if n[p][q] == 0.0 {
        return;
    }
    let theta = (n[q][q] - n[p][p]) / (2.0 * n[p][q]);
    let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
    let t = if theta == 0.0 { 1.0 } else { t };
    let c = 1.0 / (t * t + 1.0).sqrt();
    let s = t * c;
    for row in n.iter_mut() {
        let (kp, kq) = (row[p], row[q]);
        row[p] = c * kp - s * kq;
        row[q] = s * kp + c * kq;
    }
    let (row_p, row_q) = (n[p], n[q]);
    n[p] = std::array::from_fn(|k| c * row_p[k] - s * row_q[k]);
    n[q] = std::array::from_fn(|k| s * row_p[k] + c * row_q[k]);
    for row in vectors.iter_mut() {
        let (vp, vq) = (row[p], row[q]);
        row[p] = c * vp - s * vq;
        row[q] = s * vp + c * vq;
    }
}

/// The indices of the largest and second largest diagonal entries.
fn eigenvalue_order(n: &[[f64; 4]; 4]) -> (usize, usize) {
    let mut order = [0, 1, 2, 3];
    order.sort_by(|&i, &j| n[j][j].total_cmp(&n[i][i]));
    (order[0], order[1])
}
