//! Fixed-size state vectors and matrices for generic numerical code: what an
//! integrator needs of `[f64; N]` without naming `N` (a model's state length
//! is an associated constant, which stable Rust cannot use as an array
//! length in generic code).

use crate::linalg::{self, SingularMatrix};
use core::fmt::Debug;
use core::ops::{Index, IndexMut};

/// A fixed-size vector of `f64` (in practice `[f64; N]`) with its square
/// matrix and the LU solves the implicit integrators need.
pub trait StateVector:
    Copy + Debug + PartialEq + AsRef<[f64]> + AsMut<[f64]> + Index<usize, Output = f64> + IndexMut<usize> + 'static
{
    /// The number of entries, `N`.
    const LEN: usize;
    /// Row-major square matrix; `m[i][j]`.
    type Matrix: Copy + Debug + Index<usize, Output = Self> + IndexMut<usize>;
    /// Row permutation of an LU factorization.
    type Pivots: Copy + Debug;

    /// Every entry zero.
    fn zeros() -> Self;
    /// Every entry `v`.
    fn filled(v: f64) -> Self;
    /// The `N x N` zero matrix.
    fn zero_matrix() -> Self::Matrix;
    /// LU with partial pivoting, in place.
    fn lu_factor(m: &mut Self::Matrix) -> Result<Self::Pivots, SingularMatrix>;
    /// Solves in place with the factors.
    fn lu_solve(lu: &Self::Matrix, piv: &Self::Pivots, b: &mut Self);
    /// Complex LU of `re + i im`, in place.
    fn complex_lu_factor(re: &mut Self::Matrix, im: &mut Self::Matrix) -> Result<Self::Pivots, SingularMatrix>;
    /// Solves `(re + i im) z = br + i bi` with the factors of
    /// [`StateVector::complex_lu_factor`], `z` written over `br` and `bi`.
    fn complex_lu_solve(re: &Self::Matrix, im: &Self::Matrix, piv: &Self::Pivots, br: &mut Self, bi: &mut Self);
}

impl<const N: usize> StateVector for [f64; N] {
    const LEN: usize = N;
    type Matrix = [[f64; N]; N];
    type Pivots = [usize; N];

    #[inline]
    fn zeros() -> Self {
        [0.0; N]
    }
    #[inline]
    fn filled(v: f64) -> Self {
        [v; N]
    }
    #[inline]
    fn zero_matrix() -> Self::Matrix {
        [[0.0; N]; N]
    }
    fn lu_factor(m: &mut Self::Matrix) -> Result<Self::Pivots, SingularMatrix> {
        linalg::lu_factor(m)
    }
    fn lu_solve(lu: &Self::Matrix, piv: &Self::Pivots, b: &mut Self) {
        linalg::lu_solve_factored(lu, piv, b)
    }
    fn complex_lu_factor(re: &mut Self::Matrix, im: &mut Self::Matrix) -> Result<Self::Pivots, SingularMatrix> {
        linalg::complex_lu_factor(re, im)
    }
    fn complex_lu_solve(re: &Self::Matrix, im: &Self::Matrix, piv: &Self::Pivots, br: &mut Self, bi: &mut Self) {
        linalg::complex_lu_solve_factored(re, im, piv, br, bi)
    }
}

/// `y = x + a * d`, elementwise.
#[inline]
pub fn axpy<V: StateVector>(x: &V, a: f64, d: &V) -> V {
    let mut y = *x;
    for i in 0..V::LEN {
        y[i] += a * d[i];
    }
    y
}
