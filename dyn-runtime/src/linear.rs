//! Conveniences for linear models `x' = A x + B r` (from a model's
//! `linearize`): eigenvalues and stability, the first questions asked of one.

use nalgebra::{Complex, DMatrix, SMatrix, Schur};
use std::vec::Vec;

/// The eigenvalues of `a`, sorted by real part (then imaginary part); `None`
/// when the Schur iteration does not converge in 10,000 sweeps or `a` has a
/// non-finite entry. Allocates (a dynamic copy of `a`): for analysis, not a
/// control loop.
pub fn eigenvalues<const N: usize>(a: &SMatrix<f64, N, N>) -> Option<Vec<Complex<f64>>> {
    if a.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let d = DMatrix::from_fn(N, N, |i, j| a[(i, j)]);
    let schur = Schur::try_new(d, f64::EPSILON, 10_000)?;
    let mut e: Vec<Complex<f64>> = schur.complex_eigenvalues().iter().copied().collect();
    e.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    Some(e)
}

/// Whether every eigenvalue has a real part below `-margin` (asymptotic
/// stability for `margin = 0`).
pub fn is_stable(eigenvalues: &[Complex<f64>], margin: f64) -> bool {
    eigenvalues.iter().all(|e| e.re < -margin)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvalues_of_a_rotation_and_a_decay() {
        // Blocks with known spectra: [[0, w], [-w, 0]] has +-iw, and -2.
        let a = SMatrix::<f64, 3, 3>::new(0.0, 3.0, 0.0, -3.0, 0.0, 0.0, 0.0, 0.0, -2.0);
        let e = eigenvalues(&a).unwrap();
        assert!((e[0].re + 2.0).abs() < 1e-14 && e[0].im.abs() < 1e-14);
        assert!(e[1].re.abs() < 1e-14 && (e[1].im + 3.0).abs() < 1e-14);
        assert!(e[2].re.abs() < 1e-14 && (e[2].im - 3.0).abs() < 1e-14);
        assert!(!is_stable(&e, 0.0));
        assert!(eigenvalues(&SMatrix::<f64, 1, 1>::new(f64::NAN)).is_none());
    }
}
