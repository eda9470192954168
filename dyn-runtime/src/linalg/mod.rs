//! Fixed-size solves for generated code: no allocation, sizes known at
//! compile time.

use crate::real::Real;

pub mod constrained;
pub mod impact;

/// A matrix that could not be factored: the column of that matrix where
/// elimination found no usable pivot. A model's functions turn it into a
/// [`crate::RhsError`] naming the quantity of that column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SingularMatrix {
    /// The column (of the matrix factored) with no pivot.
    pub column: usize,
}

impl core::fmt::Display for SingularMatrix {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "singular matrix: no pivot in column {}", self.column)
    }
}

impl core::error::Error for SingularMatrix {}

/// Which part of a constrained system ([`ConstrainedSolver`]) is singular.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SingularSystem {
    /// The velocity constraints' block in the dependent speeds: they do not
    /// determine this dependent speed.
    Constraints {
        /// The dependent speed's position among all speeds.
        speed: usize,
    },
    /// The mass matrix reduced to the independent speeds has no pivot for
    /// this speed.
    MassMatrix {
        /// The speed's position among all speeds.
        speed: usize,
    },
}

impl core::fmt::Display for SingularSystem {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SingularSystem::Constraints { speed } => {
                write!(f, "the velocity constraints do not determine dependent speed {speed}")
            }
            SingularSystem::MassMatrix { speed } => {
                write!(f, "the reduced mass matrix has no pivot for speed {speed}")
            }
        }
    }
}

impl core::error::Error for SingularSystem {}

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
pub fn cholesky_solve<S: Real, const N: usize>(a: [[S; N]; N], mut b: [S; N]) -> Option<[S; N]> {
    let l = cholesky_factor(a)?;
    cholesky_solve_factored(&l, &mut b);
    Some(b)
}

/// The lower Cholesky factor `a = L L^T` (in the lower triangle); `None`
/// when `a` is not (numerically) positive definite.
#[inline]
pub fn cholesky_factor<S: Real, const N: usize>(mut a: [[S; N]; N]) -> Option<[[S; N]; N]> {
    for j in 0..N {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k];
        }
        // `!(d > 0)` also rejects NaN.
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
    Some(a)
}

/// Solves `L L^T x = b` in place.
#[inline]
pub fn cholesky_solve_factored<S: Real, const N: usize>(l: &[[S; N]; N], b: &mut [S; N]) {
    for i in 0..N {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i][k] * b[k];
        }
        b[i] = s / l[i][i];
    }
    for i in (0..N).rev() {
        let mut s = b[i];
        for k in i + 1..N {
            s -= l[k][i] * b[k];
        }
        b[i] = s / l[i][i];
    }
}

/// Solves `a X = B` for a symmetric `a` and `K` right-hand sides (the
/// columns of `b`), factoring once.
pub fn solve_symmetric_columns<const N: usize, const K: usize>(
    a: [[f64; N]; N],
    mut b: [[f64; K]; N],
) -> Result<[[f64; K]; N], SingularMatrix> {
    let mut column = [0.0; N];
    match cholesky_factor(a) {
        Some(l) => {
            for c in 0..K {
                for i in 0..N {
                    column[i] = b[i][c];
                }
                cholesky_solve_factored(&l, &mut column);
                for i in 0..N {
                    b[i][c] = column[i];
                }
            }
        }
        None => {
            let mut lu = a;
            let piv = lu_factor(&mut lu)?;
            for c in 0..K {
                for i in 0..N {
                    column[i] = b[i][c];
                }
                lu_solve_factored(&lu, &piv, &mut column);
                for i in 0..N {
                    b[i][c] = column[i];
                }
            }
        }
    }
    Ok(b)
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

/// LU factorization with partial pivoting, in place: `a` holds `L` (unit
/// diagonal, below) and `U`; the pivots record the row swaps.
pub fn lu_factor<S: Real, const N: usize>(a: &mut [[S; N]; N]) -> Result<[usize; N], SingularMatrix> {
    let mut piv = [0usize; N];
    for col in 0..N {
        let mut p = col;
        let mut best = a[col][col].abs();
        for r in col + 1..N {
            if a[r][col].abs() > best {
                best = a[r][col].abs();
                p = r;
            }
        }
        piv[col] = p;
        // `!(best > 0)` also rejects NaN.
        if !(best > S::ZERO) || !best.is_finite() {
            return Err(SingularMatrix { column: col });
        }
        a.swap(p, col);
        let inv = S::ONE / a[col][col];
        for r in col + 1..N {
            let factor = a[r][col] * inv;
            a[r][col] = factor;
            if factor != S::ZERO {
                for c in col + 1..N {
                    let t = factor * a[col][c];
                    a[r][c] -= t;
                }
            }
        }
    }
    Ok(piv)
}

/// Solves with the factors of [`lu_factor`], in place.
pub fn lu_solve_factored<S: Real, const N: usize>(lu: &[[S; N]; N], piv: &[usize; N], b: &mut [S; N]) {
    for i in 0..N {
        b.swap(i, piv[i]);
        for k in 0..i {
            let t = lu[i][k] * b[k];
            b[i] -= t;
        }
    }
    for i in (0..N).rev() {
        for k in i + 1..N {
            let t = lu[i][k] * b[k];
            b[i] -= t;
        }
        b[i] /= lu[i][i];
    }
}

/// Complex LU with partial pivoting on `re + i im`, in place.
pub fn complex_lu_factor<const N: usize>(
    re: &mut [[f64; N]; N],
    im: &mut [[f64; N]; N],
) -> Result<[usize; N], SingularMatrix> {
    let mut piv = [0usize; N];
    for col in 0..N {
        let mut p = col;
        // Pivot on |re| + |im|: as good for pivoting and needs no libm.
        let mut best = re[col][col].abs() + im[col][col].abs();
        for r in col + 1..N {
            let v = re[r][col].abs() + im[r][col].abs();
            if v > best {
                best = v;
                p = r;
            }
        }
        piv[col] = p;
        if !(best > 0.0) || !best.is_finite() {
            return Err(SingularMatrix { column: col });
        }
        re.swap(p, col);
        im.swap(p, col);
        // 1 / (a + ib) = (a - ib) / (a^2 + b^2)
        let (a, b) = (re[col][col], im[col][col]);
        let d = a * a + b * b;
        let (ir, ii) = (a / d, -b / d);
        for r in col + 1..N {
            let (xr, xi) = (re[r][col], im[r][col]);
            let (fr, fi) = (xr * ir - xi * ii, xr * ii + xi * ir);
            re[r][col] = fr;
            im[r][col] = fi;
            for c in col + 1..N {
                let (ur, ui) = (re[col][c], im[col][c]);
                re[r][c] -= fr * ur - fi * ui;
                im[r][c] -= fr * ui + fi * ur;
            }
        }
    }
    Ok(piv)
}

/// Solves `(re + i im) x = br + i bi` with the factors of
/// [`complex_lu_factor`], in place.
pub fn complex_lu_solve_factored<const N: usize>(
    re: &[[f64; N]; N],
    im: &[[f64; N]; N],
    piv: &[usize; N],
    br: &mut [f64; N],
    bi: &mut [f64; N],
) {
    for i in 0..N {
        br.swap(i, piv[i]);
        bi.swap(i, piv[i]);
        for k in 0..i {
            let (lr, li) = (re[i][k], im[i][k]);
            let (xr, xi) = (br[k], bi[k]);
            br[i] -= lr * xr - li * xi;
            bi[i] -= lr * xi + li * xr;
        }
    }
    for i in (0..N).rev() {
        for k in i + 1..N {
            let (ur, ui) = (re[i][k], im[i][k]);
            let (xr, xi) = (br[k], bi[k]);
            br[i] -= ur * xr - ui * xi;
            bi[i] -= ur * xi + ui * xr;
        }
        let (a, b) = (re[i][i], im[i][i]);
        let d = a * a + b * b;
        let (xr, xi) = (br[i], bi[i]);
        br[i] = (xr * a + xi * b) / d;
        bi[i] = (xi * a - xr * b) / d;
    }
}

#[cfg(test)]
mod factored_tests {
    use super::*;

    #[test]
    fn lu_factors_solve_a_general_system() {
        let a0 = [[2.0, 1.0, -1.0], [-3.0, -1.0, 2.0], [-2.0, 1.0, 2.0]];
        let mut a = a0;
        let piv = lu_factor(&mut a).unwrap();
        let mut b = [8.0, -11.0, -3.0];
        lu_solve_factored(&a, &piv, &mut b);
        // The textbook solution (2, 3, -1).
        for (x, want) in b.iter().zip([2.0, 3.0, -1.0]) {
            assert!((x - want).abs() < 1e-14);
        }
    }

    #[test]
    fn transposed_lu_solve() {
        // A^T x = b with b formed from a chosen x; rows that need pivoting.
        let a = [[0.0, 2.0, 1.0], [3.0, -1.0, 0.5], [1.0, 1.0, 4.0]];
        let x = [0.3, -1.1, 0.7];
        let mut b = [0.0; 3];
        for i in 0..3 {
            for j in 0..3 {
                b[i] += a[j][i] * x[j];
            }
        }
        let mut lu = a;
        let piv = lu_factor(&mut lu).unwrap();
        lu_solve_transposed(&lu, &piv, &mut b);
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14, "{b:?}");
        }
    }

    /// A particle in the plane held on the line `u1 = u2` (`B = [1, -1]`):
    /// by hand, `a1 = a2 = (f1 + f2) / (m1 + m2)` and `lambda` balances the
    /// first equation, `m1 a1 - f1 = lambda`.
    #[test]
    fn constrained_solve_and_multipliers_by_hand() {
        let (m1, m2, f1, f2) = (2.0, 3.0, 1.5, -4.0);
        let m = [[m1, 0.0], [0.0, m2]];
        let b = [[1.0, -1.0]];
        let solver = ConstrainedSolver::new(&m, &b, &[0], &[1]).unwrap();
        let a = solver.solve(&m, &[f1, f2], &[0.0]);
        let want = (f1 + f2) / (m1 + m2);
        assert!((a[0] - want).abs() < 1e-15 && (a[1] - want).abs() < 1e-15);
        let lambda = solver.multipliers(&m, &[f1, f2], &a);
        assert!((lambda[0] - (m1 * want - f1)).abs() < 1e-15);
        // A rheonomic right-hand side: B a = -h gives a1 - a2 = -h.
        let a = solver.solve(&m, &[f1, f2], &[0.5]);
        assert!((a[0] - a[1] + 0.5).abs() < 1e-15 && (m1 * a[0] + m2 * a[1] - f1 - f2).abs() < 1e-14);
    }

    #[test]
    fn complex_lu_solves_a_complex_system() {
        // A x = b with b formed from a chosen x; the solve must give x back.
        let (mut re, mut im) = ([[1.0, 2.0], [0.0, 1.0]], [[1.0, 0.0], [-1.0, -1.0]]);
        let (x_re, x_im) = ([0.7, -1.2], [0.3, 0.5]);
        let mut br = [0.0; 2];
        let mut bi = [0.0; 2];
        for i in 0..2 {
            for j in 0..2 {
                br[i] += re[i][j] * x_re[j] - im[i][j] * x_im[j];
                bi[i] += re[i][j] * x_im[j] + im[i][j] * x_re[j];
            }
        }
        let piv = complex_lu_factor(&mut re, &mut im).unwrap();
        complex_lu_solve_factored(&re, &im, &piv, &mut br, &mut bi);
        for i in 0..2 {
            assert!((br[i] - x_re[i]).abs() < 1e-14 && (bi[i] - x_im[i]).abs() < 1e-14);
        }
    }
}

/// Newton's method on the configuration constraints did not converge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NotConverged {
    /// The Newton iterations taken.
    pub iterations: usize,
    /// The largest constraint residual at the last iterate.
    pub residual: f64,
}

impl core::fmt::Display for NotConverged {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "the configuration constraints were not solved: residual {:e} after {} Newton iterations",
            self.residual, self.iterations
        )
    }
}

impl core::error::Error for NotConverged {}

/// The accelerations of a model with velocity constraints `B u = 0`, from
/// the unconstrained mass matrix `m`, forcing `f` (all speeds), the
/// constraint matrix `b` and the rest of the constraints' time derivative
/// `bu = B' u`. Kane's equations for the independent speeds, solved
/// numerically (the alternative to the macro's symbolic elimination); see
/// [`ConstrainedSolver`].
pub fn constrained_accelerations<S: Real, const NU: usize, const NI: usize, const ND: usize>(
    m: &[[S; NU]; NU],
    f: &[S; NU],
    b: &[[S; NU]; ND],
    bu: &[S; ND],
    independent: &[usize; NI],
    dependent: &[usize; ND],
) -> Result<[S; NU], SingularSystem> {
    Ok(ConstrainedSolver::new(m, b, independent, dependent)?.solve(m, f, bu))
}

/// The saddle system `M a - f = B^T lambda`, `B a = -h` of a model with
/// velocity constraints, factored once for several right-hand sides (the
/// accelerations, then each column of their Jacobian).
///
/// With `C = -B_d^-1 B_i` and `T = [I; C]` (rows in the speeds' order),
/// `a = T a_i + w` where `w` is zero in the independent speeds and
/// `B_d^-1 (-h)` in the dependent ones, and `T^T M T a_i = T^T (f - M w)`:
/// Kane's equations for the independent speeds.
pub struct ConstrainedSolver<S: Real, const NU: usize, const NI: usize, const ND: usize> {
    independent: [usize; NI],
    dependent: [usize; ND],
    /// LU of `B_d` and its pivots.
    bd: [[S; ND]; ND],
    bd_piv: [usize; ND],
    /// `C`, `ND x NI`.
    c: [[S; NI]; ND],
    /// The factors of `T^T M T`: Cholesky's `L` (positive definite, as a
    /// physical model's is) or else LU with its pivots.
    reduced: [[S; NI]; NI],
    reduced_piv: [usize; NI],
    definite: bool,
}

impl<S: Real, const NU: usize, const NI: usize, const ND: usize> ConstrainedSolver<S, NU, NI, ND> {
    /// Factors `B_d` and the reduced mass matrix: an error naming the speed
    /// where either is singular.
    #[inline]
    pub fn new(
        m: &[[S; NU]; NU],
        b: &[[S; NU]; ND],
        independent: &[usize; NI],
        dependent: &[usize; ND],
    ) -> Result<Self, SingularSystem> {
        let mut solver = ConstrainedSolver {
            independent: *independent,
            dependent: *dependent,
            bd: [[S::ZERO; ND]; ND],
            bd_piv: [0; ND],
            c: [[S::ZERO; NI]; ND],
            reduced: [[S::ZERO; NI]; NI],
            reduced_piv: [0; NI],
            definite: false,
        };
        let mut w = [[S::ZERO; NI]; ND];
        let mut col = [S::ZERO; ND];
        solver.definite = constrained::factor(
            constrained::Speeds { count: NU, independent, dependent },
            m.as_flattened(),
            b.as_flattened(),
            constrained::FactorsMut {
                bd: solver.bd.as_flattened_mut(),
                bd_piv: &mut solver.bd_piv,
                c: solver.c.as_flattened_mut(),
                reduced: solver.reduced.as_flattened_mut(),
                reduced_piv: &mut solver.reduced_piv,
            },
            w.as_flattened_mut(),
            &mut col,
        )?;
        Ok(solver)
    }

    fn factors(&self) -> constrained::Factors<'_, S> {
        constrained::Factors {
            speeds: constrained::Speeds { count: NU, independent: &self.independent, dependent: &self.dependent },
            bd: self.bd.as_flattened(),
            bd_piv: &self.bd_piv,
            c: self.c.as_flattened(),
            reduced: self.reduced.as_flattened(),
            reduced_piv: &self.reduced_piv,
            definite: self.definite,
        }
    }

    /// The `a` of `M a - f = B^T lambda`, `B a = -h`.
    #[inline]
    pub fn solve(&self, m: &[[S; NU]; NU], f: &[S; NU], h: &[S; ND]) -> [S; NU] {
        let (mut a, mut g, mut y) = ([S::ZERO; NU], [S::ZERO; ND], [S::ZERO; NI]);
        let mut rest = *f;
        self.factors().solve(m.as_flattened(), h, &mut rest, &mut g, &mut y, &mut a);
        a
    }

    /// [`Self::solve`] for each of `K` columns of `f` and `h`.
    pub fn solve_columns<const K: usize>(&self, m: &[[S; NU]; NU], f: &[[S; K]; NU], h: &[[S; K]; ND]) -> [[S; K]; NU] {
        let mut out = [[S::ZERO; K]; NU];
        for k in 0..K {
            let fk: [S; NU] = core::array::from_fn(|r| f[r][k]);
            let hk: [S; ND] = core::array::from_fn(|i| h[i][k]);
            let a = self.solve(m, &fk, &hk);
            for r in 0..NU {
                out[r][k] = a[r];
            }
        }
        out
    }

    /// The multipliers `lambda` of `M a - f = B^T lambda` at a solution `a`,
    /// from the dependent rows: `B_d^T lambda = (M a - f)_d`.
    pub fn multipliers(&self, m: &[[S; NU]; NU], f: &[S; NU], a: &[S; NU]) -> [S; ND] {
        let mut lambda = [S::ZERO; ND];
        self.factors().multipliers(m.as_flattened(), f, a, &mut lambda);
        lambda
    }
}

/// Solves `A^T x = b` with the LU factors of `A` from [`lu_factor`].
pub fn lu_solve_transposed<S: Real, const N: usize>(lu: &[[S; N]; N], piv: &[usize; N], b: &mut [S; N]) {
    // U^T z = b (forward).
    for i in 0..N {
        let mut v = b[i];
        for k in 0..i {
            let x = lu[k][i] * b[k];
            v -= x;
        }
        b[i] = v / lu[i][i];
    }
    // L^T v = z (backward, unit diagonal).
    for i in (0..N).rev() {
        let mut v = b[i];
        for k in i + 1..N {
            let x = lu[k][i] * b[k];
            v -= x;
        }
        b[i] = v;
    }
    // Undo the row interchanges, last first.
    for i in (0..N).rev() {
        if piv[i] != i {
            b.swap(i, piv[i]);
        }
    }
}

/// A basis of the tangent space of the constraint manifold: with `phi` the
/// Jacobian of the constraint residuals (`NC` rows, one column per state),
/// the `NX x NI` matrix `T` with `T x_i` the state change that keeps
/// `phi dx = 0` for a change `x_i` of the independent states
/// (`dx_d = -phi_d^-1 phi_i x_i`). An error where `phi_d` is singular.
pub fn tangent_basis<const NX: usize, const NC: usize, const NI: usize>(
    phi: &[[f64; NX]; NC],
    independent: &[usize; NI],
    dependent: &[usize; NC],
) -> Result<[[f64; NI]; NX], SingularMatrix> {
    let mut pd = [[0.0; NC]; NC];
    for i in 0..NC {
        for j in 0..NC {
            pd[i][j] = phi[i][dependent[j]];
        }
    }
    let piv = lu_factor(&mut pd).map_err(|e| SingularMatrix { column: dependent[e.column] })?;
    let mut t = [[0.0; NI]; NX];
    for k in 0..NI {
        let mut col: [f64; NC] = core::array::from_fn(|i| -phi[i][independent[k]]);
        lu_solve_factored(&pd, &piv, &mut col);
        t[independent[k]][k] = 1.0;
        for i in 0..NC {
            t[dependent[i]][k] = col[i];
        }
    }
    Ok(t)
}
