//! Fixed-size solves for generated code: no allocation, sizes known at
//! compile time.

use crate::real::Real;

/// A matrix that could not be factored: the column where elimination found
/// no usable pivot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SingularMatrix {
    pub column: usize,
}

impl core::fmt::Display for SingularMatrix {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "singular matrix: no pivot in column {}", self.column)
    }
}

#[cfg(feature = "std")]
impl std::error::Error for SingularMatrix {}

/// Solves `a x = b` for a symmetric matrix: Cholesky (the mass matrix of a
/// physical model is positive definite), falling back to LU with partial
/// pivoting when it is not.
#[inline]
pub fn solve_symmetric<S: Real, const N: usize>(a: [[S; N]; N], b: [S; N]) -> Result<[S; N], SingularMatrix> {
    match cholesky_solve(a, b) {
        Some(x) => Ok(x),
        None => lu_solve(a, b),
    }
}

/// `None` when `a` is not (numerically) positive definite.
#[inline]
pub fn cholesky_solve<S: Real, const N: usize>(mut a: [[S; N]; N], mut b: [S; N]) -> Option<[S; N]> {
    // Lower factor in place: a = L L^T.
    for j in 0..N {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        // `!(d > 0)` also rejects NaN.
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        if !(d > S::ZERO) || !d.is_finite() {
            return None;
        }
        let l = d.sqrt();
        a[j][j] = l;
        let inv = S::ONE / l;
        for i in j + 1..N {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k];
            }
            a[i][j] = s * inv;
        }
    }
    for i in 0..N {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i][k] * b[k];
        }
        b[i] = s / a[i][i];
    }
    for i in (0..N).rev() {
        let mut s = b[i];
        for k in i + 1..N {
            s -= a[k][i] * b[k];
        }
        b[i] = s / a[i][i];
    }
    Some(b)
}

/// LU with partial pivoting.
#[inline]
pub fn lu_solve<S: Real, const N: usize>(mut a: [[S; N]; N], mut b: [S; N]) -> Result<[S; N], SingularMatrix> {
    for col in 0..N {
        let mut p = col;
        let mut best = a[col][col].abs();
        for r in col + 1..N {
            let v = a[r][col].abs();
            if v > best {
                best = v;
                p = r;
            }
        }
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        if !(best > S::ZERO) || !best.is_finite() {
            return Err(SingularMatrix { column: col });
        }
        if p != col {
            a.swap(p, col);
            b.swap(p, col);
        }
        let inv = S::ONE / a[col][col];
        for r in col + 1..N {
            let factor = a[r][col] * inv;
            if factor != S::ZERO {
                for c in col + 1..N {
                    let v = a[col][c];
                    a[r][c] -= factor * v;
                }
                let v = b[col];
                b[r] -= factor * v;
            }
        }
    }
    for i in (0..N).rev() {
        let mut s = b[i];
        for k in i + 1..N {
            s -= a[i][k] * b[k];
        }
        b[i] = s / a[i][i];
    }
    Ok(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn residual<const N: usize>(a: &[[f64; N]; N], x: &[f64; N], b: &[f64; N]) -> f64 {
        (0..N).map(|i| ((0..N).map(|j| a[i][j] * x[j]).sum::<f64>() - b[i]).abs()).fold(0.0, f64::max)
    }

    #[test]
    fn cholesky_on_a_positive_definite_matrix() {
        let a = [[4.0, 1.0, 0.5], [1.0, 3.0, 0.2], [0.5, 0.2, 2.0]];
        let b = [1.0, -2.0, 0.5];
        let x = solve_symmetric(a, b).unwrap();
        assert!(residual(&a, &x, &b) < 1e-14);
    }

    #[test]
    fn indefinite_falls_back_to_lu_and_singular_is_an_error() {
        let a = [[0.0, 1.0], [1.0, 0.0]];
        let x = solve_symmetric(a, [2.0, 3.0]).unwrap();
        assert_eq!(x, [3.0, 2.0]);
        let s = [[1.0, 2.0], [2.0, 4.0]];
        assert_eq!(solve_symmetric(s, [1.0, 1.0]), Err(SingularMatrix { column: 1 }));
    }
}
