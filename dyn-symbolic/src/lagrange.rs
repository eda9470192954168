//! Lagrange's method at run time, as SymPy's `LagrangesMethod(L, q,
//! forcelist, hol_coneqs, nonhol_coneqs)` over the session's workspace.
//!
//! With `L(q, q', t)`, the generalized forces `Q_r = sum F . dv/dq'_r` of
//! the loads and the constraints `C q' + c = 0` (the holonomic ones'
//! derivatives first, then the nonholonomic ones), Lagrange's equations of
//! the second kind read
//!
//! `d/dt(dL/dq') - dL/dq - Q + C^T lambda = 0`,
//!
//! SymPy's `eom` (its `lam_coeffs` is `-C`). Linear in `q''`: `M q'' = f -
//! C^T lambda`, and with the constraints differentiated, `C q'' = f_c`, the
//! quantities SymPy names `mass_matrix` (`[M | -C^T]`), `forcing` (`f`),
//! `mass_matrix_full` and `forcing_full` (the state `[q, q']` and the
//! multipliers, whose sign in those two is SymPy's opposite:
//! `solve_multipliers` gives the `lambda` of `eom`).

use crate::session::{dynamicsymbols_range, solve_linear, Body, Error, Expr, Load, ReferenceFrame};

/// SymPy's `Lagrangian(frame, *bodies)`: the bodies' kinetic energy in
/// `frame` minus the system's potential energy `potential` (SymPy reads each
/// body's `potential_energy` attribute; rudy's bodies have none, so it is
/// one argument: `Body::potential_energy` gives gravity's).
#[allow(non_snake_case)]
pub fn Lagrangian(frame: &ReferenceFrame, bodies: &[Body], potential: Expr) -> Result<Expr, Error> {
    let mut t = Expr::from(0);
    for b in bodies {
        t = t + b.kinetic_energy(frame)?;
    }
    Ok(t - potential)
}

/// Lagrange's method (see the module docs).
pub struct LagrangesMethod {
    lagrangian: Expr,
    q: Vec<Expr>,
    /// The loads and the frame of their velocities.
    forcelist: Option<(Vec<Load>, ReferenceFrame)>,
    holonomic: Vec<Expr>,
    nonholonomic: Vec<Expr>,
    formed: Option<Formed>,
}

struct Formed {
    eom: Vec<Expr>,
    /// `n x n`, and the multipliers' coefficients `-C^T` (`n x m`).
    mass: Vec<Vec<Expr>>,
    lam_coeffs: Vec<Vec<Expr>>,
    forcing: Vec<Expr>,
    /// The constraints differentiated: `m_cd q'' = f_cd`.
    m_cd: Vec<Vec<Expr>>,
    f_cd: Vec<Expr>,
    lam: Vec<Expr>,
}

impl LagrangesMethod {
    /// `lagrangian` in the coordinates `q` ([`crate::session::dynamicsymbols`])
    /// and their rates `q.dt()`.
    pub fn new(lagrangian: Expr, q: &[Expr]) -> LagrangesMethod {
        LagrangesMethod {
            lagrangian,
            q: q.to_vec(),
            forcelist: None,
            holonomic: Vec::new(),
            nonholonomic: Vec::new(),
            formed: None,
        }
    }

    /// SymPy's `forcelist` and `frame`: the loads whose generalized forces
    /// join the equations (velocities in `frame`).
    pub fn forcelist(mut self, loads: &[Load], frame: &ReferenceFrame) -> LagrangesMethod {
        self.forcelist = Some((loads.to_vec(), *frame));
        self
    }

    /// SymPy's `hol_coneqs`: configuration constraints, expressions in `q`
    /// equal to zero (differentiated here).
    pub fn hol_coneqs(mut self, constraints: &[Expr]) -> LagrangesMethod {
        self.holonomic = constraints.to_vec();
        self
    }

    /// SymPy's `nonhol_coneqs`: velocity constraints linear in `q'`.
    pub fn nonhol_coneqs(mut self, constraints: &[Expr]) -> LagrangesMethod {
        self.nonholonomic = constraints.to_vec();
        self
    }

    /// Forms and returns SymPy's `eom`, one per coordinate.
    pub fn form_lagranges_equations(&mut self) -> Result<Vec<Expr>, Error> {
        let n = self.q.len();
        let qd: Vec<Expr> = self.q.iter().map(|q| q.dt()).collect();
        let qdd: Vec<Expr> = qd.iter().map(|q| q.dt()).collect();
        let zero_qdd: Vec<(Expr, Expr)> = qdd.iter().map(|&a| (a, Expr::from(0))).collect();
        let constraints: Vec<Expr> =
            self.holonomic.iter().map(|c| c.dt()).chain(self.nonholonomic.iter().copied()).collect();
        let m = constraints.len();
        let lam = if m == 0 { Vec::new() } else { dynamicsymbols_range("lam", 1..m + 1) };
        let lam_coeffs: Vec<Vec<Expr>> = constraints.iter().map(|c| qd.iter().map(|&v| -c.diff(v)).collect()).collect();
        // Q_r = sum F . dv/dq'_r.
        let mut generalized = vec![Expr::from(0); n];
        if let Some((loads, frame)) = &self.forcelist {
            for load in loads {
                let (v, f) = match load {
                    Load::Force(p, f) => (p.vel(frame)?, f),
                    Load::Torque(b, t) => (b.ang_vel_in(frame)?, t),
                };
                for (r, &rate) in qd.iter().enumerate() {
                    generalized[r] = generalized[r] + f.dot(&v.diff(rate, frame)?)?;
                }
            }
        }
        let l = self.lagrangian;
        let mut without_lam = Vec::with_capacity(n);
        for r in 0..n {
            without_lam.push(l.diff(qd[r]).dt() - l.diff(self.q[r]) - generalized[r]);
        }
        let mass: Vec<Vec<Expr>> = without_lam.iter().map(|e| qdd.iter().map(|&a| e.diff(a)).collect()).collect();
        let forcing = without_lam.iter().map(|e| Ok(-e.subs(&zero_qdd)?)).collect::<Result<Vec<_>, Error>>()?;
        let eom: Vec<Expr> =
            (0..n).map(|r| (0..m).fold(without_lam[r], |acc, i| acc - lam_coeffs[i][r] * lam[i])).collect();
        let diffed: Vec<Expr> = constraints.iter().map(|c| c.dt()).collect();
        let m_cd: Vec<Vec<Expr>> = diffed.iter().map(|e| qdd.iter().map(|&a| e.diff(a)).collect()).collect();
        let f_cd = diffed.iter().map(|e| Ok(-e.subs(&zero_qdd)?)).collect::<Result<Vec<_>, Error>>()?;
        self.formed = Some(Formed { eom: eom.clone(), mass, lam_coeffs, forcing, m_cd, f_cd, lam });
        Ok(eom)
    }

    fn formed(&self) -> Result<&Formed, Error> {
        self.formed.as_ref().ok_or(Error::NotFormed)
    }

    /// SymPy's `mass_matrix`: `M`, with the multipliers' coefficients
    /// `-C^T` as further columns when there are constraints (`n x (n+m)`).
    pub fn mass_matrix(&self) -> Result<Vec<Vec<Expr>>, Error> {
        let f = self.formed()?;
        Ok((0..self.q.len())
            .map(|r| f.mass[r].iter().copied().chain(f.lam_coeffs.iter().map(|c| c[r])).collect())
            .collect())
    }

    /// SymPy's `forcing`: `f` of `M q'' = f` (the multipliers' terms apart).
    pub fn forcing(&self) -> Result<&[Expr], Error> {
        Ok(&self.formed()?.forcing)
    }

    /// SymPy's `mass_matrix_full`: `[[I, 0, 0], [0, M, -C^T], [0, m_cd, 0]]`
    /// for `[q', q'', -lambda]`.
    pub fn mass_matrix_full(&self) -> Result<Vec<Vec<Expr>>, Error> {
        let f = self.formed()?;
        let (n, m) = (self.q.len(), f.lam.len());
        let zero = Expr::from(0);
        let mass = self.mass_matrix()?;
        let mut rows = Vec::with_capacity(2 * n + m);
        for i in 0..n {
            rows.push((0..2 * n + m).map(|j| if i == j { Expr::from(1) } else { zero }).collect());
        }
        for row in mass {
            rows.push(std::iter::repeat_n(zero, n).chain(row).collect());
        }
        for row in &f.m_cd {
            rows.push(
                std::iter::repeat_n(zero, n).chain(row.iter().copied()).chain(std::iter::repeat_n(zero, m)).collect(),
            );
        }
        Ok(rows)
    }

    /// SymPy's `forcing_full`: `[q', f, f_cd]`.
    pub fn forcing_full(&self) -> Result<Vec<Expr>, Error> {
        let f = self.formed()?;
        Ok(self.q.iter().map(|q| q.dt()).chain(f.forcing.iter().copied()).chain(f.f_cd.iter().copied()).collect())
    }

    /// SymPy's `lam_vec`: the multipliers `lam1, lam2, ..`.
    pub fn lam_vec(&self) -> Result<&[Expr], Error> {
        Ok(&self.formed()?.lam)
    }

    /// SymPy's `eom`.
    pub fn eom(&self) -> Result<&[Expr], Error> {
        Ok(&self.formed()?.eom)
    }

    /// `[q'', lambda]` solved from `eom = 0` and the differentiated
    /// constraints `m_cd q'' = f_cd`, at `op_point`.
    fn solve(&self, op_point: &[(Expr, Expr)]) -> Result<Vec<Expr>, Error> {
        let f = self.formed()?;
        let unknowns: Vec<Expr> = self.q.iter().map(|q| q.dt().dt()).chain(f.lam.iter().copied()).collect();
        let mut equations = f.eom.clone();
        for (row, rest) in f.m_cd.iter().zip(&f.f_cd) {
            equations.push(row.iter().zip(&unknowns).fold(-*rest, |acc, (&c, &a)| acc + c * a));
        }
        let equations = equations.iter().map(|e| e.subs(op_point)).collect::<Result<Vec<_>, Error>>()?;
        solve_linear(&equations, &unknowns)
    }

    /// SymPy's `solve_multipliers(op_point)`: the multipliers (the sign of
    /// `eom`) in the states, after substituting `op_point`.
    pub fn solve_multipliers(&self, op_point: &[(Expr, Expr)]) -> Result<Vec<Expr>, Error> {
        if self.formed()?.lam.is_empty() {
            return Err(Error::NoMultipliers);
        }
        Ok(self.solve(op_point)?[self.q.len()..].to_vec())
    }

    /// SymPy's `rhs()`: `[q', q'', lambda]` solved from the full equations
    /// (the multipliers in `eom`'s sign).
    pub fn rhs(&self) -> Result<Vec<Expr>, Error> {
        let solution = self.solve(&[])?;
        Ok(self.q.iter().map(|q| q.dt()).chain(solution).collect())
    }
}
