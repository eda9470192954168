//! Mass distributions and their inertia, in the vocabulary of Kane &
//! Levinson's chapters 5 and 6 (seed 1.15).
//!
//! A [`Distribution`] is matter along a curve, over a surface or through a
//! solid: a position `r(u, v, w)` from a point, over iterated limits, with a
//! density per unit length, area or volume. The element of the integrals is
//! formed for the user: `|∂r/∂u|` for a curve, `|∂r/∂u × ∂r/∂v|` for a
//! surface, `|det ∂(x, y, z)/∂(u, v, w)|` for a solid (each simplified, a
//! perfect square's root taken exactly). Then
//!
//! - mass `m = ∫ ρ dV`, mass center `r* = ∫ ρ r dV / m`,
//! - inertia about a point `P`: `I = ∫ ρ (|p|² U - p p) dV`, `p = r - r_P`,
//!   and K&L's inertia vector `I_a = ∫ ρ p × (n_a × p) dV`,
//!
//! each by [`integrate`] (exact) or, with values for the symbols,
//! [`Distribution::properties_at`] (exact where it can, quadrature where it
//! cannot, saying which).
//!
//! [`MassProperties`] (mass, mass center, central inertia) compose: a sum of
//! bodies, a solid with a hole (`minus`), a particle, with the parallel-axis
//! theorem `I_P = I* + m (|d|² U - d d)`, `d` from `P` to the mass center.
//! The inertia utilities: [`moment_of_inertia`] about a line, the
//! [`product_of_inertia`] for two directions, [`radius_of_gyration`],
//! [`principal_moments`] (exact when the characteristic polynomial has a
//! root that is a rational combination of the entries' monomials, the other
//! two then by the quadratic formula) and [`principal_axes`] (numeric, by
//! nalgebra's symmetric eigen decomposition, the axes as vectors in the
//! body's frame).
//!
//! # Checks
//! A distribution is sampled on a 4-per-coordinate grid inside its limits,
//! with every symbol that is not a coordinate at 1 (lengths, masses and
//! densities are positive) or at the values given: a negative density, an
//! element that vanishes at every sample (the parametrization does not
//! depend on a coordinate, or is degenerate on a set of positive measure),
//! or one that changes sign (the parametrization folds over itself) is
//! [`Error::Distribution`], naming which. An element negative at every
//! sample (a left-handed order of the coordinates) is negated.

use crate::session::{
    definite_integral, inertia_of_point_mass, integrate, simplify, with, Definite, Dyadic, Error, Expr, Method, Point,
    ReferenceFrame, Vector,
};
use crate::sym::{MathError, Node, Number};

/// What a [`Distribution`]'s coordinates span.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Extent {
    /// One coordinate: a wire, a helix.
    Curve,
    /// Two: a shell, a plate.
    Surface,
    /// Three: a solid.
    Solid,
}

impl Extent {
    fn dimension(self) -> usize {
        match self {
            Extent::Curve => 1,
            Extent::Surface => 2,
            Extent::Solid => 3,
        }
    }

    fn measure(self) -> &'static str {
        match self {
            Extent::Curve => "length",
            Extent::Surface => "area",
            Extent::Solid => "volume",
        }
    }
}

/// Matter spread along a curve, over a surface or through a solid.
#[derive(Clone, Debug)]
pub struct Distribution {
    pub extent: Extent,
    pub frame: ReferenceFrame,
    pub origin: Point,
    /// The matter's point from `origin`, in the coordinates.
    pub position: Vector,
    /// `(coordinate, lo, hi)`, innermost first.
    pub limits: Vec<(Expr, Expr, Expr)>,
    /// Per unit length, area or volume.
    pub density: Expr,
    /// The Jacobian factor of the integrals (always positive inside).
    pub element: Expr,
}

impl Distribution {
    /// Matter at `position` (from `origin`, components in `frame`'s
    /// connected frames) over `limits` with `density`; see the module's
    /// checks.
    pub fn new(
        extent: Extent,
        frame: &ReferenceFrame,
        origin: &Point,
        position: Vector,
        limits: &[(Expr, Expr, Expr)],
        density: Expr,
    ) -> Result<Distribution, Error> {
        if limits.len() != extent.dimension() {
            return Err(Error::Distribution(format!(
                "a {extent:?} has {} coordinates, {} limits given",
                extent.dimension(),
                limits.len()
            )));
        }
        let partials: Vec<Vector> =
            limits.iter().map(|l| position.diff(l.0, frame)).collect::<Result<Vec<_>, Error>>()?;
        for (p, l) in partials.iter().zip(limits) {
            if p.to_matrix(frame)?.iter().all(|c| simplify(*c).to_string() == "0") {
                return Err(Error::Distribution(format!(
                    "the position does not depend on `{}`: its Jacobian vanishes everywhere, the matter has no {}",
                    l.0.to_sympy(),
                    extent.measure()
                )));
            }
        }
        let element = match extent {
            Extent::Curve => root(simplify(partials[0].dot(&partials[0])?))?,
            Extent::Surface => {
                let n = partials[0].cross(&partials[1])?;
                root(simplify(n.dot(&n)?))?
            }
            Extent::Solid => {
                let c: Vec<[Expr; 3]> = partials.iter().map(|p| p.to_matrix(frame)).collect::<Result<_, _>>()?;
                let rows: Vec<Vec<Expr>> = (0..3).map(|i| (0..3).map(|j| c[j][i]).collect()).collect();
                simplify(crate::matrix::Matrix::new(rows)?.det()?)
            }
        };
        let mut d =
            Distribution { extent, frame: *frame, origin: *origin, position, limits: limits.to_vec(), density, element };
        d.element = d.oriented(&[])?;
        Ok(d)
    }

    /// A uniform distribution of total `mass` (density `mass` over the
    /// length, area or volume).
    pub fn uniform(
        extent: Extent,
        frame: &ReferenceFrame,
        origin: &Point,
        position: Vector,
        limits: &[(Expr, Expr, Expr)],
        mass: Expr,
    ) -> Result<Distribution, Error> {
        let mut d = Distribution::new(extent, frame, origin, position, limits, Expr::from(1))?;
        let measure = simplify(integrate(&d.element, &d.limits)?);
        d.density = mass.checked_div(measure)?;
        d.check(&[])?;
        Ok(d)
    }

    /// The element with its sign made positive, after the density and
    /// element checks at the sample grid (`values` for the other symbols).
    fn oriented(&self, values: &[(Expr, f64)]) -> Result<Expr, Error> {
        let samples = self.samples(values)?;
        let (mut positive, mut negative, mut zero) = (0, 0, 0);
        for point in &samples {
            let rho = self.density.evalf(point)?;
            if rho < 0.0 {
                return Err(Error::Distribution(format!(
                    "the density `{}` is negative ({rho}) at {}",
                    self.density.to_sympy(),
                    describe(point)
                )));
            }
            let j = self.element.evalf(point)?;
            if j > 1e-12 {
                positive += 1;
            } else if j < -1e-12 {
                negative += 1;
            } else {
                zero += 1;
            }
        }
        if zero == samples.len() || 2 * zero > samples.len() {
            return Err(Error::Distribution(format!(
                "the parametrization's Jacobian `{}` vanishes at {zero} of {} sample points: it is degenerate on a set of positive measure",
                self.element.to_sympy(),
                samples.len()
            )));
        }
        match (positive, negative) {
            (_, 0) => Ok(self.element),
            (0, _) => Ok(-self.element),
            _ => Err(Error::Distribution(format!(
                "the parametrization's Jacobian `{}` changes sign inside the limits: the parametrization folds over itself",
                self.element.to_sympy()
            ))),
        }
    }

    /// The checks with `values` for the symbols that are not coordinates.
    pub fn check(&self, values: &[(Expr, f64)]) -> Result<(), Error> {
        self.oriented(values).map(|_| ())
    }

    /// Points inside the limits: for each coordinate, outermost first, 1/8,
    /// 3/8, 5/8 and 7/8 of the way between its bounds at the outer ones.
    fn samples(&self, values: &[(Expr, f64)]) -> Result<Vec<Vec<(Expr, f64)>>, Error> {
        let coordinates: Vec<Expr> = self.limits.iter().map(|l| l.0).collect();
        let mut others: Vec<(Expr, f64)> = Vec::new();
        let mut exprs = vec![self.density, self.element];
        for l in &self.limits {
            exprs.extend([l.1, l.2]);
        }
        for e in exprs {
            for s in e.free_symbols() {
                if !coordinates.contains(&s) && !others.iter().any(|o| o.0 == s) {
                    let v = values.iter().find(|v| v.0 == s).map_or(1.0, |v| v.1);
                    others.push((s, v));
                }
            }
        }
        let mut points = vec![others];
        for l in self.limits.iter().rev() {
            let mut next = Vec::with_capacity(4 * points.len());
            for p in &points {
                let (lo, hi) = (l.1.evalf(p)?, l.2.evalf(p)?);
                for k in [1.0, 3.0, 5.0, 7.0] {
                    let mut q = p.clone();
                    q.push((l.0, lo + (hi - lo) * k / 8.0));
                    next.push(q);
                }
            }
            points = next;
        }
        Ok(points)
    }

    /// `∫ ρ f dV`, exactly.
    pub fn integral(&self, f: Expr) -> Result<Expr, Error> {
        Ok(simplify(integrate(&(self.density * self.element * f), &self.limits)?))
    }

    /// `∫ ρ v dV`, each component in the distribution's frame.
    fn integral_vector(&self, v: &Vector) -> Result<Vector, Error> {
        let mut out = Vector::zero();
        for (c, e) in v.to_matrix(&self.frame)?.into_iter().zip(self.frame.basis()) {
            out = out + self.integral(c)? * e;
        }
        Ok(out)
    }

    pub fn mass(&self) -> Result<Expr, Error> {
        self.integral(Expr::from(1))
    }

    /// The mass center's position from `origin`.
    pub fn mass_center(&self) -> Result<Vector, Error> {
        let m = self.mass()?;
        let first = self.integral_vector(&self.position)?;
        let c = first.to_matrix(&self.frame)?;
        let mut out = Vector::zero();
        for (x, e) in c.into_iter().zip(self.frame.basis()) {
            out = out + simplify(x.checked_div(m)?) * e;
        }
        Ok(out)
    }

    /// The inertia dyadic about `point`, in the distribution's frame.
    pub fn inertia(&self, point: &Point) -> Result<Dyadic, Error> {
        let p = &self.position - &point.pos_from(&self.origin)?;
        let c = p.to_matrix(&self.frame)?;
        let r2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        let mut m = [[Expr::from(0); 3]; 3];
        for i in 0..3 {
            for j in i..3 {
                let e = if i == j { r2 - c[i] * c[j] } else { -(c[i] * c[j]) };
                m[i][j] = self.integral(e)?;
                m[j][i] = m[i][j];
            }
        }
        Ok(Dyadic::from_matrix(&self.frame, m))
    }

    /// Kane & Levinson's inertia vector of the matter about `point` for the
    /// unit vector `n`: `I_a = ∫ ρ p × (n × p) dV`.
    pub fn inertia_vector(&self, point: &Point, n: &Vector) -> Result<Vector, Error> {
        let p = &self.position - &point.pos_from(&self.origin)?;
        self.integral_vector(&p.cross(&n.cross(&p)?)?)
    }

    /// Mass, mass center and central inertia, exactly.
    pub fn properties(&self) -> Result<MassProperties, Error> {
        let mass = self.mass()?;
        let center = self.mass_center()?;
        let about_origin = self.inertia(&self.origin)?;
        let shift = inertia_of_point_mass(mass, &center, &self.frame)?;
        let central = (about_origin - shift).simplify(&self.frame)?;
        Ok(MassProperties { frame: self.frame, origin: self.origin, mass, center, central })
    }

    /// Mass, mass center (from `origin`) and central inertia as numbers,
    /// with `values` for the symbols: each integral exact where
    /// [`definite_integral`] finds a closed form, by quadrature where not.
    pub fn properties_at(
        &self,
        values: &[(Expr, f64)],
        tolerance: crate::quadrature::Tolerance,
    ) -> Result<MassNumbers, Error> {
        self.check(values)?;
        let mut by_quadrature = 0;
        let mut integral = |f: Expr| -> Result<f64, Error> {
            let Definite { value, method } =
                definite_integral(&(self.density * self.element * f), &self.limits, values, tolerance)?;
            if matches!(method, Method::Quadrature(_)) {
                by_quadrature += 1;
            }
            Ok(value)
        };
        let mass = integral(Expr::from(1))?;
        let c = self.position.to_matrix(&self.frame)?;
        let mut center = [0.0; 3];
        for k in 0..3 {
            center[k] = integral(c[k])? / mass;
        }
        let mut second = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in i..3 {
                second[i][j] = integral(c[i] * c[j])?;
                second[j][i] = second[i][j];
            }
        }
        // I* = ∫ ρ (|p|² U - p p) with p = r - r*: from the second moments.
        let mut central = [[0.0; 3]; 3];
        let moment = |i: usize, j: usize| second[i][j] - mass * center[i] * center[j];
        let trace = moment(0, 0) + moment(1, 1) + moment(2, 2);
        for i in 0..3 {
            for j in 0..3 {
                central[i][j] = if i == j { trace - moment(i, i) } else { -moment(i, j) };
            }
        }
        Ok(MassNumbers { mass, center, central, by_quadrature })
    }
}

/// [`Distribution::properties_at`]'s numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct MassNumbers {
    pub mass: f64,
    /// From the distribution's origin, in its frame.
    pub center: [f64; 3],
    /// About the mass center, in the distribution's frame.
    pub central: [[f64; 3]; 3],
    /// How many of the integrals needed quadrature (0: all exact).
    pub by_quadrature: usize,
}

fn describe(point: &[(Expr, f64)]) -> String {
    point.iter().map(|(s, v)| format!("{} = {v:.4}", s.to_sympy())).collect::<Vec<_>>().join(", ")
}

/// `sqrt(e)` with the square factors of `e` taken out: `sqrt(k X² Y) =
/// sqrt(k) X sqrt(Y)` for a rational `k >= 0`, `X` the even powers of `e`'s
/// factors (of every term's, for a sum: their common factor), `Y` the rest.
/// The sign of `X` is the caller's (its samples, or a positive symbol).
pub(crate) fn root(e: Expr) -> Result<Expr, Error> {
    with(|m| {
        let a = &mut m.arena;
        let (mut k, mut body) = a.split_coefficient(e.0);
        if k.is_negative() {
            return Ok(Expr(a.sqrt(e.0)?));
        }
        // A sum's rational content moves into k: 35/576 - sqrt(241)/576 is
        // 1/576 (35 - sqrt(241)).
        if let Node::Add(c, terms) = a.node(body).clone() {
            let coefficients: Vec<Number> =
                terms.iter().map(|t| t.1).chain((!c.is_zero()).then_some(c)).collect();
            if let Some(g) = content(&coefficients) {
                let inv = Number::ONE.div(g).ok_or(MathError::DivisionByZero)?;
                body = a.scale(body, inv);
                k = k.mul(g);
            }
        }
        let factors_of = |a: &crate::sym::Arena, t: crate::sym::Id| -> Vec<(crate::sym::Id, Number)> {
            match a.node(t) {
                Node::Mul(fs) => fs.to_vec(),
                Node::Num(_) => Vec::new(),
                _ => vec![(t, Number::ONE)],
            }
        };
        // The factors common to every term, at their smallest exponent.
        let common: Vec<(crate::sym::Id, Number)> = match a.node(body).clone() {
            Node::Add(c, terms) if c.is_zero() => {
                let mut common = factors_of(a, terms[0].0);
                for (t, _) in terms.iter().skip(1) {
                    let fs = factors_of(a, *t);
                    common = common
                        .into_iter()
                        .filter_map(|(b, x)| {
                            fs.iter().find(|f| f.0 == b).map(|f| (b, if f.1.to_f64() < x.to_f64() { f.1 } else { x }))
                        })
                        .collect();
                }
                common
            }
            Node::Add(..) => Vec::new(),
            _ => factors_of(a, body),
        };
        let mut outside = vec![a.num(Number::ONE)];
        let mut divide = Vec::new();
        for (b, x) in common {
            if let Some(n) = x.as_integer() {
                let even = n - n.rem_euclid(2);
                if even > 0 {
                    outside.push(a.powi(b, even / 2)?);
                    divide.push(a.powi(b, -even)?);
                }
            }
        }
        // sqrt(n/d) = s_n/(s_d d') sqrt(n' d') with n = s_n² n', d = s_d² d'.
        let mut kk = a.num(k);
        if let Number::Rational(num, den) = k {
            let (sn, n1) = square_part(num);
            let (sd, d1) = square_part(den);
            if let Some(outer) = Number::ratio(sn as i128, (sd * d1) as i128) {
                outside.push(a.num(outer));
                kk = a.int(n1 * d1);
            }
        }
        let inside = a.mul_all(divide.into_iter().chain([body, kk]));
        let inside = crate::session::expand_id(a, inside, &mut crate::sym::FxMap::default());
        let r = a.sqrt(inside)?;
        outside.push(r);
        Ok(Expr(a.mul_all(outside)))
    })
}

/// `(s, r)` with `n = s² r` and `r` free of squares (`n` small enough to
/// factor by trial division; beyond 10^12, `(1, n)`).
fn square_part(n: i64) -> (i64, i64) {
    if !(1..=1_000_000_000_000).contains(&n) {
        return (1, n);
    }
    let (mut s, mut r, mut p) = (1, n, 2);
    while p * p <= r {
        while r % (p * p) == 0 {
            r /= p * p;
            s *= p;
        }
        p += 1;
    }
    (s, r)
}

/// The positive rational `g` with every coefficient an integer multiple of
/// it and those integers coprime; `None` for floats or no coefficients.
fn content(coefficients: &[Number]) -> Option<Number> {
    let gcd = |mut a: i128, mut b: i128| {
        while b != 0 {
            (a, b) = (b, a % b);
        }
        a.abs()
    };
    let (mut num, mut den) = (0i128, 1i128);
    for c in coefficients {
        let Number::Rational(n, d) = *c else { return None };
        num = gcd(num, n as i128);
        den = den / gcd(den, d as i128) * d as i128;
    }
    if num == 0 {
        return None;
    }
    Number::ratio(num, den)
}

/// Mass, mass center and central inertia of a body, a particle or a
/// composite; `center` is from `origin`, the inertia in `frame`.
#[derive(Clone, Debug)]
pub struct MassProperties {
    pub frame: ReferenceFrame,
    pub origin: Point,
    pub mass: Expr,
    pub center: Vector,
    pub central: Dyadic,
}

impl MassProperties {
    /// A body of `mass` with its mass center at `center` from `origin` and
    /// central inertia `central`.
    pub fn body(frame: &ReferenceFrame, origin: &Point, mass: Expr, center: Vector, central: Dyadic) -> MassProperties {
        MassProperties { frame: *frame, origin: *origin, mass, center, central }
    }

    /// A particle: no central inertia.
    pub fn particle(frame: &ReferenceFrame, origin: &Point, mass: Expr, at: Vector) -> MassProperties {
        MassProperties::body(frame, origin, mass, at, Dyadic::zero())
    }

    /// The inertia about `point` (the parallel-axis theorem).
    pub fn inertia_about(&self, point: &Point) -> Result<Dyadic, Error> {
        let d = &self.center - &point.pos_from(&self.origin)?;
        Ok(&self.central + &inertia_of_point_mass(self.mass, &d, &self.frame)?)
    }

    /// The composite of `self` and `other` with `other`'s mass counted
    /// `sign` times (-1: a hole).
    fn join(&self, other: &MassProperties, sign: i64) -> Result<MassProperties, Error> {
        let k = Expr::from(sign);
        let mass = simplify(self.mass + k * other.mass);
        let r_other = (&other.center + &other.origin.pos_from(&self.origin)?).express(&self.frame)?;
        let apart = (&r_other - &self.center).to_matrix(&self.frame)?;
        // Centers that coincide (a hole at the middle) stay where they are:
        // dividing the weighted sum by the mass would leave a quotient that
        // does not cancel by itself.
        let center = if apart.iter().all(|c| simplify(*c).to_string() == "0") {
            self.center.clone()
        } else {
            let weighted = self.mass * &self.center + (k * other.mass) * &r_other;
            let mut center = Vector::zero();
            for (c, e) in weighted.to_matrix(&self.frame)?.into_iter().zip(self.frame.basis()) {
                center = center + simplify(c.checked_div(mass)?) * e;
            }
            center
        };
        // Each part's central inertia shifted to the composite's center.
        let shift = |part: &MassProperties, at: &Vector| -> Result<Dyadic, Error> {
            let d = at - &center;
            Ok(&part.central.express(&self.frame)? + &inertia_of_point_mass(part.mass, &d, &self.frame)?)
        };
        let central = (shift(self, &self.center)? + k * shift(other, &r_other)?).simplify(&self.frame)?;
        Ok(MassProperties { frame: self.frame, origin: self.origin, mass, center, central })
    }

    /// `self` and `other` as one body.
    pub fn plus(&self, other: &MassProperties) -> Result<MassProperties, Error> {
        self.join(other, 1)
    }

    /// `self` with `other` cut out of it (a hole).
    pub fn minus(&self, other: &MassProperties) -> Result<MassProperties, Error> {
        self.join(other, -1)
    }
}

/// The moment of inertia of `inertia` about the line along `n` through its
/// point: `n . I . n / (n . n)`.
pub fn moment_of_inertia(inertia: &Dyadic, n: &Vector) -> Result<Expr, Error> {
    let v = n.dot(&inertia.dot(n)?)?;
    Ok(simplify(v.checked_div(simplify(n.dot(n)?))?))
}

/// The inertia product for the unit vectors `a` and `b`: `a . I . b`
/// (Kane & Levinson's `I_ab`, the off-diagonal entry of the inertia matrix).
pub fn product_of_inertia(inertia: &Dyadic, a: &Vector, b: &Vector) -> Result<Expr, Error> {
    Ok(simplify(a.dot(&inertia.dot(b)?)?))
}

/// `k` with `moment = mass k²`.
pub fn radius_of_gyration(moment: Expr, mass: Expr) -> Result<Expr, Error> {
    root(simplify(moment.checked_div(mass)?))
}

/// A principal moment of inertia and its axis (a unit vector in the
/// inertia's frame).
#[cfg(feature = "eigen")]
#[derive(Clone, Debug)]
pub struct Principal {
    pub moment: f64,
    pub axis: Vector,
    /// The axis's components in the frame.
    pub components: [f64; 3],
}

/// The principal moments and axes of `inertia` in `frame` with `values`
/// for its symbols, smallest moment first: nalgebra's symmetric eigen
/// decomposition of the inertia matrix.
#[cfg(feature = "eigen")]
pub fn principal_axes(inertia: &Dyadic, frame: &ReferenceFrame, values: &[(Expr, f64)]) -> Result<[Principal; 3], Error> {
    let c = inertia.to_matrix(frame)?;
    let mut m = nalgebra::Matrix3::zeros();
    for i in 0..3 {
        for j in 0..3 {
            m[(i, j)] = c[i][j].evalf(values)?;
        }
    }
    if m.iter().any(|v| !v.is_finite()) {
        return Err(Error::Distribution("the inertia matrix is not finite at the values given".into()));
    }
    let eigen = nalgebra::SymmetricEigen::new(m);
    let mut order = [0, 1, 2];
    order.sort_by(|&i, &j| eigen.eigenvalues[i].total_cmp(&eigen.eigenvalues[j]));
    let basis = frame.basis();
    Ok(order.map(|k| {
        let v = eigen.eigenvectors.column(k);
        let components = [v[0], v[1], v[2]];
        let axis = Expr::from(v[0]) * &basis[0] + Expr::from(v[1]) * &basis[1] + Expr::from(v[2]) * &basis[2];
        Principal { moment: eigen.eigenvalues[k], axis, components }
    }))
}

/// The principal moments of `inertia` in `frame`, exactly: a root `λ1` of
/// the characteristic polynomial found as a rational combination of the
/// monomials of the matrix's entries (fitted to numeric eigenvalues at
/// sample values of the symbols, then verified symbolically), the other two
/// from the quadratic left by dividing it out. An error when no such root
/// exists (use [`principal_axes`]).
#[cfg(feature = "eigen")]
pub fn principal_moments(inertia: &Dyadic, frame: &ReferenceFrame) -> Result<[Expr; 3], Error> {
    // pi becomes a symbol for the fit (a coefficient pi r^4 would be
    // proportional to r^4 at every sample), and pi again in the result.
    let [pi_symbol] = crate::session::symbols(["pi"]);
    let (pi_id, symbol_id) = (crate::session::pi().0, pi_symbol.0);
    let c = inertia
        .to_matrix(frame)?
        .map(|r| r.map(|e| simplify(Expr(with(|m| replace(&mut m.arena, e.0, pi_id, symbol_id, &mut Default::default()))))));
    let back = [(pi_symbol, crate::session::pi())];
    let moments = principal_moments_of(&c, frame)?;
    Ok([moments[0].subs(&back)?, moments[1].subs(&back)?, moments[2].subs(&back)?].map(simplify))
}

/// `id` with the node `from` replaced by `to` everywhere.
#[cfg(feature = "eigen")]
fn replace(
    a: &mut crate::sym::Arena,
    id: crate::sym::Id,
    from: crate::sym::Id,
    to: crate::sym::Id,
    memo: &mut crate::sym::FxMap<crate::sym::Id, crate::sym::Id>,
) -> crate::sym::Id {
    if id == from {
        return to;
    }
    if let Some(&done) = memo.get(&id) {
        return done;
    }
    let mut children = Vec::new();
    a.for_each_child(id, |c| children.push(c));
    let map: crate::sym::FxMap<crate::sym::Id, crate::sym::Id> =
        children.into_iter().map(|c| (c, replace(a, c, from, to, memo))).collect();
    let out = a.rebuild(id, &|c| map.get(&c).copied().unwrap_or(c)).unwrap_or(id);
    memo.insert(id, out);
    out
}

#[cfg(feature = "eigen")]
fn principal_moments_of(c: &[[Expr; 3]; 3], frame: &ReferenceFrame) -> Result<[Expr; 3], Error> {
    let inertia = Dyadic::from_matrix(frame, *c);
    let inertia = &inertia;
    // Characteristic polynomial det(λ U - I) = λ³ - p2 λ² + p1 λ - p0.
    let p2 = simplify(c[0][0] + c[1][1] + c[2][2]);
    let minor = |i: usize, j: usize| c[i][i] * c[j][j] - c[i][j] * c[j][i];
    let p1 = simplify(minor(0, 1) + minor(1, 2) + minor(0, 2));
    let rows: Vec<Vec<Expr>> = c.iter().map(|r| r.to_vec()).collect();
    let p0 = simplify(crate::matrix::Matrix::new(rows)?.det()?);
    let symbols: Vec<Expr> = {
        let mut s = Vec::new();
        for e in c.iter().flatten() {
            for x in e.free_symbols() {
                if !s.contains(&x) {
                    s.push(x);
                }
            }
        }
        s
    };
    let monomials = monomials_of(c);
    let not_found = || {
        Error::Distribution(
            "the characteristic polynomial has no root that is a rational combination of the entries' monomials: use principal_axes for numbers"
                .into(),
        )
    };
    // Sample points near one another keep the eigenvalues' order.
    let samples: Vec<Vec<(Expr, f64)>> = (0..monomials.len() + 2)
        .map(|k| symbols.iter().enumerate().map(|(i, &s)| (s, 1.0 + 0.037 * ((k * 7 + i * 3) % 11) as f64)).collect())
        .collect();
    let mut eigen_at = Vec::new();
    for point in &samples {
        let p = principal_axes(inertia, frame, point)?;
        let basis: Vec<f64> = monomials.iter().map(|m| m.evalf(point)).collect::<Result<_, _>>()?;
        eigen_at.push((p.map(|q| q.moment), basis));
    }
    for k in 0..3 {
        let Some(first) = fit(&eigen_at, k, &monomials) else { continue };
        // Verified: λ1 is a first of the characteristic polynomial.
        let residual = simplify(
            first.powi(3)? - p2 * first.powi(2)? + p1 * first - p0,
        );
        if residual.to_string() != "0" {
            continue;
        }
        // λ² - (p2 - λ1) λ + p0/λ1 = 0, by Vieta: sum s = p2 - λ1, product q = p1 - λ1 s.
        let s = simplify(p2 - first);
        let q = simplify(p1 - first * s);
        let disc = simplify(s * s - Expr::from(4) * q);
        let r = root(disc)?;
        let half = Expr::from(1) / Expr::from(2);
        return Ok([first, simplify(half * (s - r)), simplify(half * (s + r))]);
    }
    Err(not_found())
}

/// The distinct monomials (products of symbols' powers, coefficients
/// dropped) of the entries' terms.
#[cfg(feature = "eigen")]
fn monomials_of(c: &[[Expr; 3]; 3]) -> Vec<Expr> {
    with(|m| {
        let a = &mut m.arena;
        let mut out: Vec<crate::sym::Id> = Vec::new();
        for e in c.iter().flatten() {
            let e = crate::session::expand_id(a, e.0, &mut crate::sym::FxMap::default());
            let terms: Vec<crate::sym::Id> = match a.node(e) {
                Node::Add(_, t) => t.iter().map(|x| x.0).collect(),
                Node::Num(_) => Vec::new(),
                _ => vec![e],
            };
            for t in terms {
                // Numeric factors (sqrt(3)) belong to the coefficient.
                let fs: Vec<(crate::sym::Id, Number)> = match a.node(t) {
                    Node::Mul(fs) => fs.to_vec(),
                    _ => vec![(t, Number::ONE)],
                };
                let symbolic: Vec<(crate::sym::Id, Number)> =
                    fs.into_iter().filter(|(b, _)| a.as_number(*b).is_none()).collect();
                let kept: Vec<crate::sym::Id> = symbolic.into_iter().map(|(b, x)| a.powr(b, x).unwrap_or(b)).collect();
                let mono = a.mul_all(kept);
                if !out.contains(&mono) {
                    out.push(mono);
                }
            }
        }
        out.into_iter().map(Expr).collect()
    })
}

/// `Σ c_j m_j` fitted by least squares to the `k`-th eigenvalue at the
/// samples, each `c_j` rounded to a rational of denominator at most 720;
/// `None` when the fit is not exact to 1e-9.
#[cfg(feature = "eigen")]
fn fit(eigen_at: &[([f64; 3], Vec<f64>)], k: usize, monomials: &[Expr]) -> Option<Expr> {
    let n = monomials.len();
    let a = nalgebra::DMatrix::from_fn(eigen_at.len(), n, |i, j| eigen_at[i].1[j]);
    let b = nalgebra::DVector::from_fn(eigen_at.len(), |i, _| eigen_at[i].0[k]);
    let svd = a.clone().svd(true, true);
    let x = svd.solve(&b, 1e-12).ok()?;
    if (&a * &x - &b).norm() > 1e-9 * b.norm().max(1.0) {
        return None;
    }
    let mut sum = Expr::from(0);
    for (j, &v) in x.iter().enumerate() {
        let (num, den) = rational(v)?;
        if num != 0 {
            sum = sum + Expr::from(num) / Expr::from(den) * monomials[j];
        }
    }
    Some(simplify(sum))
}

/// `v` as `num/den` with `den <= 720`, if within 1e-9.
#[cfg(feature = "eigen")]
fn rational(v: f64) -> Option<(i64, i64)> {
    (1..=720).find_map(|d| {
        let n = (v * d as f64).round();
        ((v - n / d as f64).abs() < 1e-9).then_some((n as i64, d))
    })
}
