//! Dense linear algebra on small fixed-size matrices: the 8 x 8 shooting Jacobians, the
//! bordered 9 x 9 systems of pseudo-arclength continuation and the players' 6 x 6 reply
//! fields (`solve/shoot`).
//!
//! Shaped like nalgebra's `linalg/lu.rs`: a decomposition value ([`Lu`]) with
//! [`Lu::solve`] and [`Lu::determinant`].
//!
//! Written here rather than taken from `nalgebra`, after measuring: nalgebra 0.33's
//! `SMatrix::lu` + `solve` + `determinant` is about 15 % faster on these sizes (0.52 vs
//! 0.60 us at 8 x 8, 0.70 vs 0.80 us at 9 x 9, a loaded 2-core machine), which is
//! immaterial beside the path integration of every Newton iteration (about 1 ms). What
//! decides is the pivoting: this one is *scaled* partial pivoting with a relative
//! singularity threshold ([`Lu::new`] refuses a pivot below 1e-13 of its row's scale),
//! which is what the shooting solver reports as a singular Jacobian
//! (`Termination::Singular`); nalgebra pivots on unscaled magnitudes and fails only on an
//! exact zero, so it would answer differently near folds and change the Newton iterates
//! in their last bits. The matrices stay `[[f64; N]; N]` on the stack (no allocation, no
//! conversion), the factorisation is about 40 lines, tested on constructed matrices below,
//! and the core does not take nalgebra's dependency tree for it.
//!
//! ```
//! use dogfight_core::linalg::{det, Lu};
//! let a = [[4.0, 3.0], [6.0, 3.0]];
//! let lu = Lu::new(&a).unwrap();
//! let x = lu.solve(&[10.0, 12.0]);
//! assert!((x[0] - 1.0).abs() < 1e-15 && (x[1] - 2.0).abs() < 1e-15);
//! assert!((lu.determinant() + 6.0).abs() < 1e-14 && (det(&a) + 6.0).abs() < 1e-14);
//! ```

/// LU factors of an N x N matrix with scaled partial pivoting: P A = L U, L unit lower
/// triangular (stored below the diagonal), U upper triangular.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lu<const N: usize> {
    a: [[f64; N]; N],
    perm: [usize; N],
    /// The sign of the permutation.
    sign: f64,
}

impl<const N: usize> Lu<N> {
    /// The relative pivot threshold of [`Lu::new`].
    pub const SINGULAR_PIVOT: f64 = 1e-13;

    /// `None` when a pivot is below [`Lu::SINGULAR_PIVOT`] of its row's scale (numerically
    /// singular), or a row is zero or non-finite.
    pub fn new(m: &[[f64; N]; N]) -> Option<Self> {
        Self::with_tolerance(m, Self::SINGULAR_PIVOT)
    }

    /// `None` when a pivot is below `tol` of its row's scale, or zero.
    #[allow(clippy::needless_range_loop)]
    pub fn with_tolerance(m: &[[f64; N]; N], tol: f64) -> Option<Self> {
        let mut a = *m;
        let scale: [f64; N] =
            core::array::from_fn(|i| a[i].iter().fold(0.0f64, |s, v| s.max(v.abs())));
        if scale.iter().any(|&s| !(s > 0.0 && s.is_finite())) {
            return None;
        }
        let mut perm: [usize; N] = core::array::from_fn(|i| i);
        let mut sign = 1.0;
        for k in 0..N {
            let p = (k..N)
                .max_by(|&i, &j| {
                    (a[i][k].abs() / scale[perm[i]]).total_cmp(&(a[j][k].abs() / scale[perm[j]]))
                })
                .unwrap_or(k);
            let pivot = a[p][k].abs() / scale[perm[p]];
            if pivot < tol || pivot == 0.0 || pivot.is_nan() {
                return None;
            }
            if p != k {
                a.swap(k, p);
                perm.swap(k, p);
                sign = -sign;
            }
            for i in k + 1..N {
                let f = a[i][k] / a[k][k];
                a[i][k] = f;
                for j in k + 1..N {
                    a[i][j] -= f * a[k][j];
                }
            }
        }
        Some(Lu { a, perm, sign })
    }

    /// x with A x = b.
    pub fn solve(&self, b: &[f64; N]) -> [f64; N] {
        let mut x: [f64; N] = core::array::from_fn(|i| b[self.perm[i]]);
        for i in 0..N {
            for j in 0..i {
                x[i] -= self.a[i][j] * x[j];
            }
        }
        for i in (0..N).rev() {
            for j in i + 1..N {
                x[i] -= self.a[i][j] * x[j];
            }
            x[i] /= self.a[i][i];
        }
        x
    }

    /// det A: the sign of the permutation times the product of U's diagonal.
    pub fn determinant(&self) -> f64 {
        (0..N).fold(self.sign, |d, k| d * self.a[k][k])
    }
}

/// Solves a x = b (the bordered systems of pseudo-arclength continuation); `None` if a pivot
/// is zero or the solution is not finite.
pub fn solve_dense<const N: usize>(a: [[f64; N]; N], b: [f64; N]) -> Option<[f64; N]> {
    let x = Lu::with_tolerance(&a, 0.0)?.solve(&b);
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Determinant of a square matrix by its LU factors (0 if a pivot is zero): the shooting
/// Jacobians (8 x 8) and the players' reply fields (6 x 6).
pub fn det<const N: usize>(m: &[[f64; N]; N]) -> f64 {
    Lu::with_tolerance(m, 0.0).map_or(0.0, |lu| lu.determinant())
}

/// The left singular vectors of the `M` smallest singular values of `j` (unit vectors u
/// with j j^T u = sigma^2 u), by subspace inverse iteration with (j j^T)^-1 (two LU
/// solves per vector and sweep, 30 sweeps, Gram-Schmidt; deterministic starting vectors),
/// smallest first; `None` if `j` is singular.
pub fn smallest_left_singular<const N: usize, const M: usize>(
    j: &[[f64; N]; N],
) -> Option<[[f64; N]; M]> {
    let lu = Lu::new(j)?;
    let jt: [[f64; N]; N] = core::array::from_fn(|r| core::array::from_fn(|c| j[c][r]));
    let lut = Lu::new(&jt)?;
    // Starting vectors: rows of a Hadamard-like sign pattern (independent for M <= 8).
    let mut u: [[f64; N]; M] = core::array::from_fn(|i| {
        core::array::from_fn(
            |k| if (k >> (i % 3)) & 1 == 0 { 1.0 } else { -1.0 } + 0.1 * (i * k) as f64,
        )
    });
    let dot = |a: &[f64; N], b: &[f64; N]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    for _ in 0..30 {
        let prev = u;
        for (i, v) in prev.iter().enumerate() {
            // (j j^T)^-1 v = j^-T (j^-1 v)
            u[i] = lut.solve(&lu.solve(v));
        }
        for i in 0..M {
            for p in 0..i {
                let c = dot(&u[i], &u[p]);
                let up = u[p];
                for (a, b) in u[i].iter_mut().zip(&up) {
                    *a -= c * b;
                }
            }
            let n = dot(&u[i], &u[i]).sqrt();
            if !(n > 0.0 && n.is_finite()) {
                return None;
            }
            for a in &mut u[i] {
                *a /= n;
            }
        }
    }
    Some(u)
}

#[cfg(test)]
mod tests {
    use super::*;

    const N: usize = 8;

    /// The Householder reflection I - 2 v v^T / (v^T v).
    fn reflection<const N: usize>(v: [f64; N]) -> [[f64; N]; N] {
        let n2: f64 = v.iter().map(|x| x * x).sum();
        core::array::from_fn(|i| {
            core::array::from_fn(|j| f64::from(u8::from(i == j)) - 2.0 * v[i] * v[j] / n2)
        })
    }

    fn mul<const N: usize>(a: &[[f64; N]; N], b: &[[f64; N]; N]) -> [[f64; N]; N] {
        core::array::from_fn(|i| core::array::from_fn(|j| (0..N).map(|k| a[i][k] * b[k][j]).sum()))
    }

    #[test]
    fn lu_solves_and_determinants_are_exact_on_constructed_matrices() {
        // J = Q1 diag(sigma) Q2 with reflections: |det J| = prod sigma, sign -1 * -1 = +1.
        let sigma = [5.0, 4.0, 3.0, 2.0, 1.5, 1.0, 0.1, 0.01];
        let q1 = reflection([1.0, -2.0, 0.5, 3.0, -1.0, 0.25, 2.0, -0.5]);
        let q2 = reflection([0.3, 1.0, -1.0, 0.2, 2.0, -0.7, 0.1, 1.5]);
        let d: [[f64; N]; N] =
            core::array::from_fn(|i| core::array::from_fn(|j| if i == j { sigma[i] } else { 0.0 }));
        let j = mul(&mul(&q1, &d), &q2);
        let want: f64 = sigma.iter().product();
        assert!(
            (det(&j) - want).abs() <= 1e-12 * want,
            "{} vs {want}",
            det(&j)
        );
        assert_eq!(Lu::new(&j).unwrap().determinant(), det(&j));
        // A row swap flips the sign; a zero row gives 0.
        let mut s = j;
        s.swap(0, 5);
        assert!((det(&s) + want).abs() <= 1e-12 * want);
        let mut z = j;
        z[3] = [0.0; N];
        assert_eq!(det(&z), 0.0);
        assert!(Lu::new(&z).is_none());
        // Solve: J x = J x0 recovers x0.
        let x0 = [1.0, -1.0, 2.0, 0.5, -3.0, 0.25, 4.0, -2.0];
        let b: [f64; N] = core::array::from_fn(|i| (0..N).map(|k| j[i][k] * x0[k]).sum());
        let x = solve_dense(j, b).unwrap();
        let lu = Lu::new(&j).unwrap().solve(&b);
        for k in 0..N {
            assert!((x[k] - x0[k]).abs() <= 1e-11, "{k}: {} vs {}", x[k], x0[k]);
            assert!((lu[k] - x0[k]).abs() <= 1e-11);
        }
        // The two smallest left singular vectors are Q1's columns 7 and 6 (up to sign).
        let u = smallest_left_singular::<N, 2>(&j).unwrap();
        for (m, col) in [(0, 7), (1, 6)] {
            let c: f64 = (0..N).map(|i| u[m][i] * q1[i][col]).sum();
            assert!(
                (c.abs() - 1.0).abs() <= 1e-10,
                "vector {m}: |u . q| = {}",
                c.abs()
            );
        }
    }

    #[test]
    fn a_nearly_singular_matrix_is_refused_by_the_relative_pivot_threshold() {
        // Rows (1, 1) and (1, 1 + 1e-14): the second pivot is 1e-14 of its row's scale.
        let a = [[1.0, 1.0], [1.0, 1.0 + 1e-14]];
        assert!(Lu::new(&a).is_none());
        // Without the threshold it factors, with the determinant of the rounded matrix.
        let lu = Lu::with_tolerance(&a, 0.0).unwrap();
        assert!((lu.determinant() - 1e-14).abs() <= 2e-16);
        // Scaling a row does not change the decision (scaled pivoting).
        let b = [[1e6, 1.0], [1.0, 1e-6]];
        assert!(Lu::new(&b).is_none(), "rank one after row scaling");
        assert!(Lu::new(&[[1e6, 0.0], [0.0, 1e-6]]).is_some());
    }
}
