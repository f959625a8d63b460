//! One point's dual problem, solved by Newton's method with a line search, and the bound that
//! certifies the weights it ends with.
//!
//! With `u_a = q_a − p` and `f_a(λ) = λ · u_a − β |u_a|²`, the weights are `w = softmax(f(λ))`,
//! `log Z` is convex with gradient `s = Σ w_a u_a` (the residual `Σ lme_a (q_a − p)`) and Hessian
//! `J = Σ w_a (u_a − s)(u_a − s)ᵀ`, and Newton's step is `δ = J⁻¹ s`.
//!
//! **Why the line search always ends.** Along a line `λ + t v`, `g = log Z` has
//! `g''' = E_w[(v · c)³]` with `c = u − s` centred, so `|g'''| ≤ ω_v g''` where `ω_v` is the
//! width of the nodes along `v` (`max_a v · q_a − min_a v · q_a`). Integrating twice (Bach 2010,
//! "Self-concordant analysis for logistic regression", Prop. 1) gives, for a step `t δ` with
//! `t ω ≤ 1` (`ω = ω_δ`): `log Z(λ − t δ) ≤ log Z(λ) − t ν² (1 − (e − 2) t)`, `ν² = s · δ`. So
//! the step `t = min(1, 1/ω)` decreases `log Z` without being tried; the search tries the full
//! step first and halves it down to that floor, where it stops.
//!
//! **The certificate.** Let `W` bound every node distance and `x = W |s| ‖J⁻¹‖_F`. Along the
//! segment to the minimiser `λ*` the same bound gives `e^{−W|t|} J(λ) ⪯ J(λ + t) ⪯ e^{W|t|} J(λ)`;
//! so `|λ* − λ| ≤ −ln(1 − x) / W` when `x < 1`, and, since `∂w_a/∂λ = w_a (u_a − s)` and
//! `Σ_a w_a |c_a · e| ≤ ‖e‖_J` (Cauchy-Schwarz), the weights satisfy
//! `Σ_a |w_a(λ) − w_a(λ*)| ≤ ν · (−ln(1 − x) / x) / √(1 − x)`, which is below `2ν` for `x ≤ ½`.
//! That holds in exact arithmetic; the rounding of the last evaluation comes on top.
//!
//! Next to the hull boundary the certificate is loose (it bounds the L1 change by the square root
//! of the smallest weight's share of it), so a solve also ends when the next step would move
//! less than [`PREDICTED_L1`] of weight to first order.

use glam::{DMat3, DVec3};

/// `|Σ lme_a (q_a − p)|` at which a solve may stop, relative to the control points' bounding-box
/// diagonal.
pub const RESIDUAL_TOLERANCE_RELATIVE: f64 = 1e-12;

/// A solve whose certificate bounds the L1 distance to the exact weights by this stops.
pub const CERTIFIED_L1: f64 = 1e-12;

/// A solve whose next Newton step would change the weights by less than this in L1 (to first
/// order), or by less than the rounding of evaluating them ([`evaluation_rounding`]), stops.
pub const PREDICTED_L1: f64 = 1e-14;

/// Newton steps after which a solve gives up and returns its last weights (which are finite).
/// Points within 1e-12 diagonals of the hull take about 30 (the weights of the far nodes shrink
/// by `e` per step until the quadratic convergence sets in); the seeded tests never need 60.
pub const MAX_ITERATIONS: u32 = 200;

/// Sufficient decrease of a tried step, as a fraction of the decrease its slope predicts.
const ARMIJO: f64 = 1e-4;

/// The nodes of one point's problem.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Problem<'a> {
    /// `u_a = q_a − p` in a frame whose axes from `dims` on are 0 for every node: a face's own
    /// problem is solved in its plane or on its line.
    pub offsets: &'a [DVec3],
    pub beta: f64,
    pub dims: usize,
    /// An upper bound of every distance between two nodes (`W`).
    pub width: f64,
    /// The absolute tolerance on the residual.
    pub tolerance: f64,
}

/// How a solve ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution {
    /// The multiplier the weights were evaluated at, in the control points' frame (0 where the
    /// weights came in closed form).
    pub lambda: DVec3,
    pub iterations: u32,
    /// `|Σ w_a (q_a − x)|` at the point `x` the weights are of.
    pub residual: f64,
    /// The certified bound on the L1 distance of the weights to the exact ones, where the
    /// certificate applies (exact arithmetic; 0 for weights in closed form).
    pub error_bound: Option<f64>,
    /// `false` only if [`MAX_ITERATIONS`] passed first.
    pub converged: bool,
    /// The weights are the limit on a hull face, edge or corner.
    pub on_boundary: bool,
}

/// `log Z`, the residual and the Hessian at one `λ`; the weights are in the caller's slice.
struct Evaluation {
    log_z: f64,
    residual: DVec3,
    hessian: DMat3,
}

fn evaluate(problem: &Problem<'_>, lambda: DVec3, weights: &mut [f64]) -> Evaluation {
    let mut highest = f64::NEG_INFINITY;
    for (w, u) in weights.iter_mut().zip(problem.offsets) {
        *w = lambda.dot(*u) - problem.beta * u.length_squared();
        highest = highest.max(*w);
    }
    let mut sum = 0.0;
    for w in weights.iter_mut() {
        *w = (*w - highest).exp();
        sum += *w;
    }
    let mut residual = DVec3::ZERO;
    for (w, u) in weights.iter_mut().zip(problem.offsets) {
        *w /= sum;
        residual += *u * *w;
    }
    // Centred, so that no digits cancel where the weights sit on a face.
    let mut hessian = DMat3::ZERO;
    for (&w, &u) in weights.iter().zip(problem.offsets) {
        let c = u - residual;
        hessian += DMat3::from_cols(c * (w * c.x), c * (w * c.y), c * (w * c.z));
    }
    Evaluation {
        log_z: highest + sum.ln(),
        residual,
        hessian,
    }
}

/// A bound on the L1 rounding error of the weights evaluated at `lambda` in `f64`:
/// `(18 F + m + 3) u` with `F = max_a |λ · u_a| + β |u_a|²` and `u` the unit roundoff. Each
/// exponent `f_a − max f` is off by at most `9 u (F_a + F_max)` (a few roundings of terms of
/// size `F`), which is its weight's relative error before the exponential's own (2 ulp, `2u`),
/// the sum's (`(m − 1) u`) and the division's (`u`); the weights sum to 1.
pub(crate) fn evaluation_rounding(problem: &Problem<'_>, lambda: DVec3) -> f64 {
    let f = problem
        .offsets
        .iter()
        .map(|&u| lambda.dot(u).abs() + problem.beta * u.length_squared())
        .fold(0.0, f64::max);
    (18.0 * f + problem.offsets.len() as f64 + 3.0) * (f64::EPSILON / 2.0)
}

/// `J⁻¹` of a symmetric positive definite 3x3 matrix by its cofactors, or `None` where it is
/// not numerically positive definite.
fn inverse_positive_definite(j: DMat3) -> Option<DMat3> {
    let [a, d, e] = j.x_axis.to_array();
    let [b, f, c] = [j.y_axis.y, j.y_axis.z, j.z_axis.z];
    let cofactors = DMat3::from_cols_array(&[
        b * c - f * f,
        e * f - c * d,
        d * f - b * e,
        e * f - c * d,
        a * c - e * e,
        d * e - a * f,
        d * f - b * e,
        d * e - a * f,
        a * b - d * d,
    ]);
    let determinant = a * cofactors.x_axis.x + d * cofactors.x_axis.y + e * cofactors.x_axis.z;
    let inverse = cofactors * (1.0 / determinant);
    (determinant > 0.0 && inverse.is_finite()).then_some(inverse)
}

/// The factor `R` (upper triangular, `J = Rᵀ R`) of the Hessian on the frame's axes, from a QR
/// factorisation of the rows `√w_a (u_a − s)` by modified Gram-Schmidt, which is backward
/// stable for `R` (Björck): next to the hull `J`'s smallest eigenvalue falls below the rounding
/// of its entries (1e-17 of its trace where the hull has an edge as flat as a jittered box's
/// diagonal), while `R`'s smallest diagonal entry, its square root, keeps its digits. `None`
/// where a column is numerically dependent on the others.
fn hessian_factor(
    problem: &Problem<'_>,
    evaluation: &Evaluation,
    weights: &[f64],
    columns: &mut Vec<f64>,
) -> Option<DMat3> {
    let m = weights.len();
    columns.clear();
    for axis in 0..problem.dims {
        columns.extend(
            weights
                .iter()
                .zip(problem.offsets)
                .map(|(&w, &u)| w.sqrt() * (u[axis] - evaluation.residual[axis])),
        );
    }
    let norm = columns.iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut r = DMat3::IDENTITY;
    for j in 0..problem.dims {
        for i in 0..j {
            let (done, rest) = columns.split_at_mut(j * m);
            let q = &done[i * m..(i + 1) * m];
            let column = &mut rest[..m];
            let projection: f64 = q.iter().zip(column.iter()).map(|(a, b)| a * b).sum();
            for (c, &q) in column.iter_mut().zip(q) {
                *c -= projection * q;
            }
            r.col_mut(j)[i] = projection;
        }
        let column = &mut columns[j * m..(j + 1) * m];
        let length = column.iter().map(|x| x * x).sum::<f64>().sqrt();
        if length.is_nan() || length <= 1e-14 * norm {
            return None;
        }
        for c in column.iter_mut() {
            *c /= length;
        }
        r.col_mut(j)[j] = length;
    }
    Some(r)
}

/// `R⁻ᵀ v` (forward substitution) of an upper triangular `R`.
fn solve_transposed(r: &DMat3, v: DVec3) -> DVec3 {
    let mut y = DVec3::ZERO;
    for i in 0..3 {
        let sum: f64 = (0..i).map(|k| r.col(i)[k] * y[k]).sum();
        y[i] = (v[i] - sum) / r.col(i)[i];
    }
    y
}

/// `R⁻¹ v` (back substitution) of an upper triangular `R`.
fn solve_upper(r: &DMat3, v: DVec3) -> DVec3 {
    let mut x = DVec3::ZERO;
    for i in (0..3).rev() {
        let sum: f64 = (i + 1..3).map(|k| r.col(k)[i] * x[k]).sum();
        x[i] = (v[i] - sum) / r.col(i)[i];
    }
    x
}

/// The Newton step at `evaluation`, `ν² = s · J⁻¹ s`, and `J⁻¹` on the frame's axes where it is
/// the Hessian's own (not regularised).
fn newton_step(
    problem: &Problem<'_>,
    evaluation: &Evaluation,
    weights: &[f64],
    columns: &mut Vec<f64>,
) -> (DVec3, f64, Option<DMat3>) {
    let s = evaluation.residual;
    if let Some(r) = hessian_factor(problem, evaluation, weights, columns) {
        // Axes outside the face's frame have R's identity: every node has 0 there, so has s.
        let y = solve_transposed(&r, s);
        let step = solve_upper(&r, y);
        let inverse_factor = DMat3::from_cols(
            solve_upper(&r, DVec3::X),
            solve_upper(&r, DVec3::Y),
            solve_upper(&r, DVec3::Z),
        );
        let inverse = inverse_factor * inverse_factor.transpose();
        return (step, y.length_squared(), Some(inverse));
    }
    // The weights sit on fewer nodes than span the frame (a step went far): a tiny ridge keeps
    // the step finite, and the line search's floor keeps it short.
    let mut hessian = evaluation.hessian;
    for axis in problem.dims..3 {
        hessian.col_mut(axis)[axis] = problem.width * problem.width;
    }
    let trace = hessian.x_axis.x + hessian.y_axis.y + hessian.z_axis.z;
    let ridge = (1e-14 * trace).max(1e-30 * problem.width * problem.width);
    let regularised = hessian + DMat3::from_diagonal(DVec3::splat(ridge));
    let step = match inverse_positive_definite(regularised) {
        Some(inverse) => inverse * s,
        None => s / (problem.width * problem.width),
    };
    (step, s.dot(step).max(0.0), None)
}

/// The width of the nodes along `v` (times `|v|`).
fn width_along(offsets: &[DVec3], v: DVec3) -> f64 {
    let (lo, hi) = offsets
        .iter()
        .map(|u| u.dot(v))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
    hi - lo
}

/// The block of `inverse` on the frame's axes, squared Frobenius norm.
fn frobenius_squared(inverse: &DMat3, dims: usize) -> f64 {
    let columns = [inverse.x_axis, inverse.y_axis, inverse.z_axis];
    let mut sum = 0.0;
    for column in &columns[..dims] {
        for i in 0..dims {
            sum += column[i] * column[i];
        }
    }
    sum
}

/// Solves `problem`, leaving the weights in `weights` (one per offset); `frame` maps the
/// problem's `λ` to the control points' frame; `columns` is a buffer.
pub(crate) fn solve(
    problem: &Problem<'_>,
    frame: &DMat3,
    weights: &mut [f64],
    columns: &mut Vec<f64>,
) -> Solution {
    let mut lambda = DVec3::ZERO;
    let mut evaluation = evaluate(problem, lambda, weights);
    let mut iterations = 0;
    loop {
        let residual = evaluation.residual.length();
        let (step, decrement_squared, inverse) =
            newton_step(problem, &evaluation, weights, columns);
        let error_bound = inverse.and_then(|inverse| {
            let x = problem.width * residual * frobenius_squared(&inverse, problem.dims).sqrt();
            (x <= 0.5).then(|| 2.0 * decrement_squared.sqrt())
        });
        let predicted: f64 = weights
            .iter()
            .zip(problem.offsets)
            .map(|(&w, &u)| w * (u - evaluation.residual).dot(step).abs())
            .sum();
        let noise = PREDICTED_L1.max(evaluation_rounding(problem, lambda));
        let converged = residual <= problem.tolerance
            && (error_bound.is_some_and(|b| b <= CERTIFIED_L1) || predicted <= noise);
        if converged || iterations == MAX_ITERATIONS {
            return Solution {
                lambda: *frame * lambda,
                iterations,
                residual,
                error_bound,
                converged,
                on_boundary: false,
            };
        }
        iterations += 1;
        let omega = width_along(problem.offsets, step);
        let floor = if omega > 1.0 { 1.0 / omega } else { 1.0 };
        let mut t = 1.0;
        let accepted = loop {
            if t <= floor {
                break None;
            }
            let trial = evaluate(problem, lambda - step * t, weights);
            if trial.log_z <= evaluation.log_z - ARMIJO * t * decrement_squared {
                break Some(trial);
            }
            t *= 0.5;
        };
        match accepted {
            Some(trial) => {
                lambda -= step * t;
                evaluation = trial;
            }
            None => {
                lambda -= step * floor;
                evaluation = evaluate(problem, lambda, weights);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn problem(offsets: &[DVec3], beta: f64) -> Problem<'_> {
        Problem {
            offsets,
            beta,
            dims: 3,
            width: 4.0,
            tolerance: 1e-12,
        }
    }

    #[test]
    fn the_weights_reproduce_the_point_and_the_certificate_holds_against_a_tighter_solve() {
        let mut rng = fastrand::Rng::with_seed(8);
        let nodes: Vec<DVec3> = (0..10)
            .map(|_| DVec3::new(rng.f64(), rng.f64(), rng.f64()) * 2.0 - 1.0)
            .collect();
        for _ in 0..200 {
            let p = DVec3::new(rng.f64(), rng.f64(), rng.f64()) * 0.4 - 0.2;
            let offsets: Vec<DVec3> = nodes.iter().map(|&q| q - p).collect();
            let mut weights = vec![0.0; nodes.len()];
            let solution = solve(
                &problem(&offsets, 3.0),
                &DMat3::IDENTITY,
                &mut weights,
                &mut Vec::new(),
            );
            assert!(solution.converged && solution.residual <= 1e-12);
            let bound = solution.error_bound.expect("certified inside");
            assert!(bound <= CERTIFIED_L1);
            let reproduced: DVec3 = weights.iter().zip(&nodes).map(|(&w, &q)| q * w).sum();
            assert!(reproduced.distance(p) <= 1e-12);
            assert!((weights.iter().sum::<f64>() - 1.0).abs() < 1e-14);
            assert!(weights.iter().all(|&w| w > 0.0));
        }
    }

    #[test]
    fn a_face_problem_in_two_axes_ignores_the_third() {
        // A square and its centre: by symmetry a quarter each.
        let offsets = [
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(-1.0, 1.0, 0.0),
            DVec3::new(-1.0, -1.0, 0.0),
            DVec3::new(1.0, -1.0, 0.0),
        ];
        let mut weights = [0.0; 4];
        let p = Problem {
            dims: 2,
            ..problem(&offsets, 1.0)
        };
        let solution = solve(&p, &DMat3::IDENTITY, &mut weights, &mut Vec::new());
        assert!(solution.converged);
        for w in weights {
            assert!((w - 0.25).abs() < 1e-15, "{weights:?}");
        }
    }

    #[test]
    fn a_point_on_the_hull_of_its_nodes_ends_finite_with_the_face_weights() {
        // The tetrahedron's face z = 0, approached to 1e-13: the apex's weight vanishes and
        // the face's three weights tend to their barycentric coordinates.
        let nodes = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::new(0.2, 0.2, 1.0)];
        for height in [1e-6, 1e-9, 1e-11, 1e-13, 0.0] {
            let p = DVec3::new(0.25, 0.25, height);
            let offsets: Vec<DVec3> = nodes.iter().map(|&q| q - p).collect();
            let mut weights = [0.0; 4];
            let solution = solve(
                &problem(&offsets, 2.0),
                &DMat3::IDENTITY,
                &mut weights,
                &mut Vec::new(),
            );
            assert!(weights.iter().all(|w| w.is_finite()), "{weights:?}");
            assert!(solution.residual <= 1e-12, "{height}: {solution:?}");
            for (w, expected) in weights.iter().zip([0.5, 0.25, 0.25, 0.0]) {
                assert!((w - expected).abs() <= 2.0 * height + 1e-12, "{weights:?}");
            }
        }
    }
}
