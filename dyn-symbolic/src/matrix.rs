//! Small symbolic matrices, SymPy's `Matrix` for the sizes mechanics
//! prints: built from rows or as the Jacobian of expressions, transposed,
//! multiplied, substituted, evaluated, and their determinants.
//!
//! The determinant expands by minors over column subsets (each minor once,
//! `n 2^n` products): exact and free of divisions, so that a determinant of
//! trigonometric entries stays a polynomial in them, as SymPy's `det()`
//! (Bareiss) gives before simplification.

use crate::session::{Error, Expr};
use std::collections::HashMap;
use std::fmt;
use std::ops::Index;

/// A matrix of expressions, row-major.
#[derive(Clone, Debug, PartialEq)]
pub struct Matrix {
    rows: usize,
    cols: usize,
    data: Vec<Expr>,
}

/// The largest square [`Matrix::det`] expands (`n 2^n` minors: 24,576 at 12).
pub const DET_MAX: usize = 12;

impl Matrix {
    /// From rows of equal length (an error names the first that differs).
    pub fn new(rows: Vec<Vec<Expr>>) -> Result<Matrix, Error> {
        let cols = rows.first().map_or(0, Vec::len);
        if let Some(r) = rows.iter().position(|r| r.len() != cols) {
            return Err(Error::RaggedRows { row: r, len: rows[r].len(), first: cols });
        }
        Ok(Matrix { rows: rows.len(), cols, data: rows.into_iter().flatten().collect() })
    }

    /// `d exprs_i / d symbols_j` (SymPy's `Matrix(exprs).jacobian(symbols)`).
    pub fn jacobian(exprs: &[Expr], symbols: &[Expr]) -> Matrix {
        let data = exprs.iter().flat_map(|e| symbols.iter().map(move |&s| e.diff(s))).collect();
        Matrix { rows: exprs.len(), cols: symbols.len(), data }
    }

    /// `(rows, columns)`.
    pub fn shape(&self) -> (usize, usize) {
        (self.rows, self.cols)
    }

    /// Row `i`: its `cols` entries (the storage is row-major).
    pub fn row(&self, i: usize) -> &[Expr] {
        &self.data[i * self.cols..(i + 1) * self.cols]
    }

    /// The transpose (SymPy's `.T`).
    pub fn transpose(&self) -> Matrix {
        let data =
            (0..self.cols).flat_map(|j| (0..self.rows).map(move |i| (i, j))).map(|(i, j)| self[(i, j)]).collect();
        Matrix { rows: self.cols, cols: self.rows, data }
    }

    /// `self other`; an error when the inner sizes differ.
    pub fn mul(&self, other: &Matrix) -> Result<Matrix, Error> {
        if self.cols != other.rows {
            return Err(Error::ProductShapes { left: (self.rows, self.cols), right: (other.rows, other.cols) });
        }
        let mut data = Vec::with_capacity(self.rows * other.cols);
        for i in 0..self.rows {
            for j in 0..other.cols {
                data.push((0..self.cols).fold(Expr::from(0), |acc, k| acc + self[(i, k)] * other[(k, j)]));
            }
        }
        Ok(Matrix { rows: self.rows, cols: other.cols, data })
    }

    /// Every entry with each symbol `from` replaced by `to`.
    pub fn subs(&self, pairs: &[(Expr, Expr)]) -> Result<Matrix, Error> {
        let data = self.data.iter().map(|e| e.subs(pairs)).collect::<Result<_, _>>()?;
        Ok(Matrix { data, ..*self })
    }

    /// The numbers, row by row, with every symbol bound in `values`.
    pub fn evalf(&self, values: &[(Expr, f64)]) -> Result<Vec<Vec<f64>>, Error> {
        (0..self.rows).map(|i| self.row(i).iter().map(|e| e.evalf(values)).collect()).collect()
    }

    /// The determinant of a square matrix of at most [`DET_MAX`] rows, by
    /// minors along the rows.
    pub fn det(&self) -> Result<Expr, Error> {
        if self.rows != self.cols {
            return Err(Error::NotSquare { rows: self.rows, cols: self.cols });
        }
        if self.rows > DET_MAX {
            return Err(Error::DeterminantTooLarge { rows: self.rows, max: DET_MAX });
        }
        let mut memo = HashMap::new();
        Ok(self.minor(0, (1u32 << self.cols) - 1, &mut memo))
    }

    /// The determinant of rows `row..` and the columns in `columns`.
    fn minor(&self, row: usize, columns: u32, memo: &mut HashMap<u32, Expr>) -> Expr {
        if row == self.rows {
            return Expr::from(1);
        }
        if let Some(&d) = memo.get(&columns) {
            return d;
        }
        let mut acc = Expr::from(0);
        let mut sign = 1;
        for j in (0..self.cols).filter(|j| columns & (1 << j) != 0) {
            let a = self[(row, j)];
            if a != Expr::from(0) {
                let term = a * self.minor(row + 1, columns & !(1 << j), memo);
                acc = if sign > 0 { acc + term } else { acc - term };
            }
            sign = -sign;
        }
        memo.insert(columns, acc);
        acc
    }
}

impl Index<(usize, usize)> for Matrix {
    type Output = Expr;
    fn index(&self, (i, j): (usize, usize)) -> &Expr {
        &self.data[i * self.cols + j]
    }
}

/// As SymPy prints it: `Matrix([[a, b], [c, d]])`.
impl fmt::Display for Matrix {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("Matrix([")?;
        for i in 0..self.rows {
            let row: Vec<String> = self.row(i).iter().map(Expr::to_string).collect();
            write!(f, "{}[{}]", if i > 0 { ", " } else { "" }, row.join(", "))?;
        }
        f.write_str("])")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::session::{dynamicsymbols, symbols};

    #[test]
    fn jacobians_and_determinants_are_the_closed_forms() {
        let [a, b, c, d] = symbols(["a", "b", "c", "d"]);
        let m = Matrix::new(vec![vec![a, b], vec![c, d]]).unwrap();
        assert_eq!(m.det().unwrap().evalf(&[(a, 2.0), (b, 3.0), (c, 5.0), (d, 7.0)]).unwrap(), 2.0 * 7.0 - 3.0 * 5.0);
        assert_eq!(m.to_string(), "Matrix([[a, b], [c, d]])");
        // The polar map's Jacobian has determinant r.
        let [r, theta] = dynamicsymbols(["r", "theta"]);
        let j = Matrix::jacobian(&[r * theta.cos(), r * theta.sin()], &[r, theta]);
        let det = j.det().unwrap();
        for (rv, tv) in [(0.7, 0.3), (1.9, -2.2)] {
            assert!((det.evalf(&[(r, rv), (theta, tv)]).unwrap() - rv).abs() < 1e-14);
        }
        // A 4x4 against its numbers: the Vandermonde determinant.
        let x = [1.0, 2.0, 4.0, 7.0];
        let xs = symbols(["x0", "x1", "x2", "x3"]);
        let v = Matrix::new(xs.iter().map(|&s| (0..4).map(|k| s.powi(k)).collect()).collect()).unwrap();
        let values: Vec<(Expr, f64)> = xs.iter().copied().zip(x).collect();
        let want: f64 = (0..4).flat_map(|i| (i + 1..4).map(move |j| x[j] - x[i])).product();
        assert!((v.det().unwrap().evalf(&values).unwrap() - want).abs() < 1e-9);
        assert_eq!(v.transpose().mul(&v).unwrap().shape(), (4, 4));
        assert!(matches!(m.mul(&Matrix::new(vec![vec![a]]).unwrap()), Err(Error::ProductShapes { .. })));
        assert!(matches!(Matrix::new(vec![vec![a, b], vec![c]]), Err(Error::RaggedRows { row: 1, len: 1, first: 2 })));
    }
}
