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
    definite_integral, inertia_of_point_mass, integrate, simplify, symbol_ids, with, Definite, Dyadic, Error,
    Evaluation, Expr, Point, ReferenceFrame, Vector,
};
use std::fmt;

use crate::sym::{self, Arena, Derivation, Func, Id, MathError, Node, Number, SymId};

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

    fn name(self) -> &'static str {
        match self {
            Extent::Curve => "curve",
            Extent::Surface => "surface",
            Extent::Solid => "solid",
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

/// Why a mass distribution is not one (in [`Error::Distribution`]).
#[derive(Clone, Debug, PartialEq)]
pub enum DistributionError {
    /// Not one limit per coordinate of the extent.
    LimitCount {
        /// The extent's name (`curve`, `surface`, `solid`).
        extent: &'static str,
        /// Its coordinates.
        coordinates: usize,
        /// The limits given.
        limits: usize,
    },
    /// The position does not depend on a coordinate: no length, area or
    /// volume.
    Independent {
        /// The coordinate.
        coordinate: String,
        /// What the matter lacks (`length`, `area`, `volume`).
        measure: &'static str,
    },
    /// The density is negative at a sample point.
    NegativeDensity {
        /// The density, printed.
        density: String,
        /// Its value there.
        value: f64,
        /// The point, described by its coordinates.
        at: String,
    },
    /// The density or the parametrization's Jacobian is not finite at a
    /// sample point.
    NotFinite {
        /// The density times the Jacobian, printed.
        element: String,
        /// The point.
        at: String,
    },
    /// The Jacobian vanishes on a set of positive measure.
    Degenerate {
        /// The Jacobian, printed.
        element: String,
        /// The sample points where it vanishes.
        vanishing: usize,
        /// The sample points inside the limits.
        samples: usize,
    },
    /// The Jacobian changes sign: the parametrization folds over itself.
    Folds {
        /// The Jacobian, printed.
        element: String,
    },
    /// The inertia matrix is not finite at the values given.
    InertiaNotFinite,
    /// Not three principal axes.
    PrincipalAxes,
    /// No eigenvalue is a rational combination of the entries' monomials.
    NoSymbolicRoots,
}

impl fmt::Display for DistributionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DistributionError::LimitCount { extent, coordinates, limits } => {
                write!(f, "a {extent} has {coordinates} coordinates, {limits} limits given")
            }
            DistributionError::Independent { coordinate, measure } => write!(
                f,
                "the position does not depend on `{coordinate}`: its Jacobian vanishes everywhere, the matter has no {measure}"
            ),
            DistributionError::NegativeDensity { density, value, at } => {
                write!(f, "the density `{density}` is negative ({value}) at {at}")
            }
            DistributionError::NotFinite { element, at } => {
                write!(f, "the density or the parametrization's Jacobian `{element}` is not finite at {at}")
            }
            DistributionError::Degenerate { element, vanishing, samples } => write!(
                f,
                "the parametrization's Jacobian `{element}` vanishes at {vanishing} of {samples} sample points inside the limits: it is degenerate on a set of positive measure"
            ),
            DistributionError::Folds { element } => write!(
                f,
                "the parametrization's Jacobian `{element}` changes sign inside the limits: the parametrization folds over itself"
            ),
            DistributionError::InertiaNotFinite => write!(f, "the inertia matrix is not finite at the values given"),
            DistributionError::PrincipalAxes => write!(f, "three principal axes were expected"),
            DistributionError::NoSymbolicRoots => write!(
                f,
                "the characteristic polynomial has no root that is a rational combination of the entries' monomials: use principal_axes for numbers"
            ),
        }
    }
}

impl std::error::Error for DistributionError {}

/// Matter spread along a curve, over a surface or through a solid.
#[derive(Clone, Debug)]
pub struct Distribution {
    /// Curve, surface or solid: what `density` is per.
    pub extent: Extent,
    /// The frame of `position`'s components, and of the inertia.
    pub frame: ReferenceFrame,
    /// The point `position` is measured from.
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
        let components = position.to_matrix(frame)?.map(|e| e.0);
        let element = with(|m| {
            let shape = Shape::new(m, extent, components, limits)?;
            shape.element(&mut m.arena, density.0, &[])
        })?;
        Ok(Distribution {
            extent,
            frame: *frame,
            origin: *origin,
            position,
            limits: limits.to_vec(),
            density,
            element: Expr(element),
        })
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
        Ok(d)
    }

    fn shape(&self, m: &mut crate::mech::Mechanics) -> Result<Shape, Error> {
        let components = m.components_in(&self.position.0, self.frame.0)?;
        Shape::new(m, self.extent, components, &self.limits)
    }

    /// The checks with `values` for the symbols that are not coordinates.
    pub fn check(&self, values: &[(Expr, f64)]) -> Result<(), Error> {
        with(|m| {
            let values: Vec<(crate::sym::SymId, f64)> = values
                .iter()
                .filter_map(|(s, v)| match m.arena.node(s.0) {
                    Node::Sym(s) => Some((*s, *v)),
                    _ => None,
                })
                .collect();
            let shape = self.shape(m)?;
            shape.element(&mut m.arena, self.density.0, &values).map(|_| ())
        })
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

    /// The mass: the density integrated over the limits.
    pub fn mass(&self) -> Result<Expr, Error> {
        self.integral(Expr::from(1))
    }

    /// The mass center's position from `origin`.
    pub fn mass_center(&self) -> Result<Vector, Error> {
        Ok(self.properties()?.center)
    }

    /// The inertia dyadic about `point`, in the distribution's frame.
    pub fn inertia(&self, point: &Point) -> Result<Dyadic, Error> {
        self.properties()?.inertia_about(point)
    }

    /// Kane & Levinson's inertia vector of the matter about `point` for the
    /// unit vector `n`: `I_a = ∫ ρ p × (n × p) dV`.
    pub fn inertia_vector(&self, point: &Point, n: &Vector) -> Result<Vector, Error> {
        let p = &self.position - &point.pos_from(&self.origin)?;
        self.integral_vector(&p.cross(&n.cross(&p)?)?)
    }

    /// Mass, mass center and central inertia, exactly.
    pub fn properties(&self) -> Result<MassProperties, Error> {
        let Moments { mass, center, central } = with(|m| {
            let shape = self.shape(m)?;
            let weight = m.arena.mul(self.density.0, self.element.0);
            shape.moments(&mut m.arena, weight).map_err(Error::from)
        })?;
        let basis = self.frame.basis();
        let mut c = Vector::zero();
        for (x, e) in center.iter().zip(&basis) {
            c = c + Expr(*x) * e;
        }
        let central = Dyadic::from_matrix(&self.frame, central.map(|r| r.map(Expr)));
        Ok(MassProperties { frame: self.frame, origin: self.origin, mass: Expr(mass), center: c, central })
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
            let Definite { value, evaluation } =
                definite_integral(&(self.density * self.element * f), &self.limits, values, tolerance)?;
            if matches!(evaluation, Evaluation::Quadrature(_)) {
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
        let central = central_from_moments(mass, center, |i, j| second[i][j]);
        Ok(MassNumbers { mass, center, central, by_quadrature })
    }
}

/// `I* = ∫ ρ (|p|² U - p p)`, `p = r - r*`, from the mass, the center and
/// the second moments `S_ij = ∫ ρ r_i r_j`: with `M_ij = S_ij - m r*_i r*_j`,
/// `I*_ii = tr M - M_ii` and `I*_ij = -M_ij`.
fn central_from_moments<
    T: Copy
        + std::ops::Add<Output = T>
        + std::ops::Sub<Output = T>
        + std::ops::Mul<Output = T>
        + std::ops::Neg<Output = T>,
>(
    mass: T,
    center: [T; 3],
    second: impl Fn(usize, usize) -> T,
) -> [[T; 3]; 3] {
    let moment = |i: usize, j: usize| second(i, j) - mass * center[i] * center[j];
    let trace = moment(0, 0) + moment(1, 1) + moment(2, 2);
    let mut out = [[trace; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] = if i == j { trace - moment(i, i) } else { -moment(i, j) };
        }
    }
    out
}

/// A shape's mass, mass center (components in its frame, from its origin)
/// and central inertia (matrix in its frame).
#[derive(Clone, Copy, Debug)]
pub struct Moments {
    /// The mass.
    pub mass: Id,
    /// The mass center's components in the frame, from the origin.
    pub center: [Id; 3],
    /// The inertia about the mass center, as a matrix in the frame.
    pub central: [[Id; 3]; 3],
}

/// The engine-level shape of a distribution: its position's components in
/// one frame and its limits, what the `model!` macro's `RigidBody::from_*`
/// and [`Distribution`] both integrate over.
pub struct Shape {
    /// Curve, surface or solid.
    pub extent: Extent,
    /// The matter's point from the origin, components in one frame, as
    /// expressions in the coordinates of `limits`.
    pub position: [Id; 3],
    /// `(coordinate, lo, hi)`, innermost first.
    pub limits: Vec<(SymId, Id, Id)>,
}

impl Shape {
    fn new(
        m: &crate::mech::Mechanics,
        extent: Extent,
        position: [Id; 3],
        limits: &[(Expr, Expr, Expr)],
    ) -> Result<Shape, Error> {
        let coordinates = symbol_ids(m, &limits.iter().map(|l| l.0).collect::<Vec<_>>())?;
        Shape::from_ids(
            extent,
            position,
            coordinates.into_iter().zip(limits).map(|(s, l)| (s, l.1 .0, l.2 .0)).collect(),
        )
    }

    /// A shape of `extent` with one limit per coordinate.
    pub fn from_ids(extent: Extent, position: [Id; 3], limits: Vec<(SymId, Id, Id)>) -> Result<Shape, Error> {
        if limits.len() != extent.dimension() {
            return Err(Error::Distribution(DistributionError::LimitCount {
                extent: extent.name(),
                coordinates: extent.dimension(),
                limits: limits.len(),
            }));
        }
        Ok(Shape { extent, position, limits })
    }

    /// The element of the integrals (`|∂r/∂u|`, `|∂r/∂u × ∂r/∂v|` or
    /// `det ∂r/∂(u, v, w)`), its sign made positive after the checks of the
    /// module's doc at the sample grid; `values` for the other symbols
    /// (default 1).
    pub fn element(&self, a: &mut Arena, density: Id, values: &[(SymId, f64)]) -> Result<Id, Error> {
        let mut partials = Vec::new();
        for &(s, _, _) in &self.limits {
            let mut d = Derivation::wrt(a, s);
            let p = [0, 1, 2].map(|k| d.apply(a, self.position[k]).map(|x| sym::simplify(a, x)));
            let p = [p[0].clone()?, p[1].clone()?, p[2].clone()?];
            if p.iter().all(|&c| a.is_zero(c)) {
                return Err(Error::Distribution(DistributionError::Independent {
                    coordinate: a.symbol_name(s).to_string(),
                    measure: self.extent.measure(),
                }));
            }
            partials.push(p);
        }
        let cross = |a: &mut Arena, u: [Id; 3], v: [Id; 3]| -> [Id; 3] {
            [0, 1, 2].map(|i| {
                let (j, k) = ((i + 1) % 3, (i + 2) % 3);
                let (x, y) = (a.mul(u[j], v[k]), a.mul(u[k], v[j]));
                a.sub(x, y)
            })
        };
        let norm_squared = |a: &mut Arena, u: [Id; 3]| -> Id {
            let sq = u.map(|x| a.mul(x, x));
            let s = a.add_all(sq);
            sym::simplify(a, s)
        };
        let element = match self.extent {
            Extent::Curve => {
                let n = norm_squared(a, partials[0]);
                root(a, n)?
            }
            Extent::Surface => {
                let n = cross(a, partials[0], partials[1]);
                let n = norm_squared(a, n);
                root(a, n)?
            }
            Extent::Solid => {
                let n = cross(a, partials[1], partials[2]);
                let terms = [0, 1, 2].map(|k| a.mul(partials[0][k], n[k]));
                let det = a.add_all(terms);
                sym::simplify(a, det)
            }
        };
        self.oriented(a, element, density, values)
    }

    fn oriented(&self, a: &mut Arena, element: Id, density: Id, values: &[(SymId, f64)]) -> Result<Id, Error> {
        let samples = self.samples(a, &[element, density], values);
        let (mut positive, mut negative, mut zero) = (0, 0, 0);
        for point in &samples {
            let [j, rho] = crate::sym::evaluate(a, &[element, density], point)[..] else { unreachable!("two roots") };
            if rho < 0.0 {
                return Err(Error::Distribution(DistributionError::NegativeDensity {
                    density: a.print(density),
                    value: rho,
                    at: self.describe(a, point),
                }));
            }
            if !(j.is_finite() && rho.is_finite()) {
                return Err(Error::Distribution(DistributionError::NotFinite {
                    element: a.print(element),
                    at: self.describe(a, point),
                }));
            }
            if j > 1e-12 {
                positive += 1;
            } else if j < -1e-12 {
                negative += 1;
            } else {
                zero += 1;
            }
        }
        if zero > 0 {
            return Err(Error::Distribution(DistributionError::Degenerate {
                element: a.print(element),
                vanishing: zero,
                samples: samples.len(),
            }));
        }
        match (positive, negative) {
            (_, 0) => Ok(element),
            (0, _) => Ok(a.neg(element)),
            _ => Err(Error::Distribution(DistributionError::Folds { element: a.print(element) })),
        }
    }

    /// Points inside the limits, as values indexed by symbol: for each
    /// coordinate, outermost first, 1/8, 3/8, 5/8 and 7/8 of the way between
    /// its bounds at the outer ones; every other symbol of `exprs` and the
    /// bounds at its value in `values`, else 1.
    fn samples(&self, a: &Arena, exprs: &[Id], values: &[(SymId, f64)]) -> Vec<Vec<f64>> {
        let mut base = vec![f64::NAN; a.symbol_count()];
        let mut roots = exprs.to_vec();
        roots.extend(self.limits.iter().flat_map(|l| [l.1, l.2]));
        for &r in &roots {
            for s in a.free(r).iter() {
                base[s.0 as usize] = values.iter().find(|v| v.0 == s).map_or(1.0, |v| v.1);
            }
        }
        let mut points = vec![base];
        for &(s, lo, hi) in self.limits.iter().rev() {
            let mut next = Vec::with_capacity(4 * points.len());
            for p in &points {
                let [l, h] = crate::sym::evaluate(a, &[lo, hi], p)[..] else { unreachable!("two roots") };
                for k in [1.0, 3.0, 5.0, 7.0] {
                    let mut q = p.clone();
                    q[s.0 as usize] = l + (h - l) * k / 8.0;
                    next.push(q);
                }
            }
            points = next;
        }
        points
    }

    fn describe(&self, a: &Arena, point: &[f64]) -> String {
        self.limits
            .iter()
            .map(|l| format!("{} = {:.4}", a.symbol_name(l.0), point[l.0 .0 as usize]))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// `∫ f` over the limits, simplified; the factors of `f` free of the
    /// coordinates stay outside (a uniform density `m / V` then cancels
    /// against the integral `V` instead of dividing each of its terms).
    pub fn integral(&self, a: &mut Arena, f: Id) -> Result<Id, crate::integral::IntegrateError> {
        let (k, body) = a.split_coefficient(f);
        let factors = crate::integral::factors(a, body);
        let moving = |a: &Arena, b: Id| self.limits.iter().any(|l| a.depends_on(b, l.0));
        let (mut outside, mut inside) = (vec![a.num(k)], Vec::new());
        for (b, e) in factors {
            let p = a.powr(b, e)?;
            if moving(a, b) {
                inside.push(p);
            } else {
                outside.push(p);
            }
        }
        let mut g = a.mul_all(inside);
        for &(s, lo, hi) in &self.limits {
            g = crate::integral::definite(a, g, s, lo, hi)?;
        }
        let g = sym::simplify(a, g);
        outside.push(g);
        Ok(a.mul_all(outside))
    }

    /// Mass, mass center (components) and central inertia (matrix) of the
    /// matter with `weight` = density times element.
    pub fn moments(&self, a: &mut Arena, weight: Id) -> Result<Moments, crate::integral::IntegrateError> {
        let mass = self.integral(a, weight)?;
        let inv = a.recip(mass)?;
        let mut center = [a.zero; 3];
        for k in 0..3 {
            let f = a.mul(weight, self.position[k]);
            let first = self.integral(a, f)?;
            let c = a.mul(first, inv);
            let c = sym::simplify(a, c);
            center[k] = cancel(a, c);
        }
        let mut second = [[a.zero; 3]; 3];
        for i in 0..3 {
            for j in i..3 {
                let f = a.mul_all([weight, self.position[i], self.position[j]]);
                second[i][j] = self.integral(a, f)?;
                second[j][i] = second[i][j];
            }
        }
        let central = central_from_ids(a, mass, center, second);
        Ok(Moments { mass, center, central })
    }
}

/// [`central_from_moments`] on the arena.
fn central_from_ids(a: &mut Arena, mass: Id, center: [Id; 3], second: [[Id; 3]; 3]) -> [[Id; 3]; 3] {
    let mut m = [[a.zero; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let p = a.mul_all([mass, center[i], center[j]]);
            m[i][j] = a.sub(second[i][j], p);
        }
    }
    let trace = a.add_all([m[0][0], m[1][1], m[2][2]]);
    let mut out = [[a.zero; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let e = if i == j { a.sub(trace, m[i][i]) } else { a.neg(m[i][j]) };
            let e = sym::simplify(a, e);
            out[i][j] = cancel(a, e);
        }
    }
    out
}

/// [`Distribution::properties_at`]'s numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct MassNumbers {
    /// The mass.
    pub mass: f64,
    /// From the distribution's origin, in its frame.
    pub center: [f64; 3],
    /// About the mass center, in the distribution's frame.
    pub central: [[f64; 3]; 3],
    /// How many of the integrals needed quadrature (0: all exact).
    pub by_quadrature: usize,
}

/// `sqrt(e)` with the square factors of `e` taken out: `sqrt(k X² Y) =
/// sqrt(k) X sqrt(Y)` for a rational `k >= 0`, `X` the even powers of `e`'s
/// factors (of every term's, for a sum: their common factor), `Y` the rest.
/// The sign of `X` is the caller's (its samples, or a positive symbol).
pub(crate) fn root(a: &mut Arena, e: Id) -> Result<Id, MathError> {
    {
        let (mut k, mut body) = a.split_coefficient(e);
        if k.is_negative() {
            return a.sqrt(e);
        }
        // A sum's rational content moves into k: 35/576 - sqrt(241)/576 is
        // 1/576 (35 - sqrt(241)).
        if let Node::Add(c, terms) = a.node(body).clone() {
            let coefficients: Vec<Number> = terms.iter().map(|t| t.1).chain((!c.is_zero()).then_some(c)).collect();
            if let Some(g) = content(&coefficients) {
                let inv = Number::ONE.div(g).ok_or(MathError::DivisionByZero)?;
                body = a.scale(body, inv);
                k = k.mul(g);
            }
        }
        // The factors common to every term, at their smallest exponent.
        let common: Vec<(crate::sym::Id, Number)> = match a.node(body).clone() {
            Node::Add(c, terms) if c.is_zero() => {
                let mut common = crate::integral::factors(a, terms[0].0);
                for (t, _) in terms.iter().skip(1) {
                    let fs = crate::integral::factors(a, *t);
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
            _ => crate::integral::factors(a, body),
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
        let inside = sym::expand(a, inside);
        let inside = reduce_sines(a, inside)?;
        let r = a.sqrt(inside)?;
        outside.push(r);
        Ok(a.mul_all(outside))
    }
}

/// `id` expanded, with a sum's terms over one common divisor `D` (a sum)
/// divided out when `D` divides their numerator exactly: `(r2^4 - r1^4) /
/// (r2^2 - r1^2)` is `r2^2 + r1^2`. Long division in a symbol of `D` whose
/// leading coefficient in it is a single term; anything else stays.
pub(crate) fn cancel(a: &mut Arena, id: Id) -> Id {
    let e = sym::expand(a, id);
    let Node::Add(constant, terms) = a.node(e).clone() else { return e };
    let divisor = terms.iter().find_map(|&(t, _)| match a.node(t) {
        Node::Mul(fs) => {
            fs.iter().find(|(b, x)| *x == Number::MINUS_ONE && matches!(a.node(*b), Node::Add(..))).map(|f| f.0)
        }
        _ => None,
    });
    let Some(d) = divisor else { return e };
    let (mut over, mut rest) = (Vec::new(), vec![a.num(constant)]);
    for (t, k) in terms {
        let has = matches!(a.node(t), Node::Mul(fs) if fs.iter().any(|f| f.0 == d && f.1 == Number::MINUS_ONE));
        let scaled = a.scale(t, k);
        if has {
            let times = a.mul(scaled, d);
            over.push(times);
        } else {
            rest.push(scaled);
        }
    }
    let numerator = a.add_all(over);
    let candidates: Vec<SymId> = a.free(d).iter().collect();
    for v in candidates {
        if let Some(q) = divide(a, numerator, d, v) {
            rest.push(q);
            let sum = a.add_all(rest);
            return sym::expand(a, sum);
        }
    }
    e
}

/// `n / d` as polynomials in `v` when the division is exact.
fn divide(a: &mut Arena, n: Id, d: Id, v: SymId) -> Option<Id> {
    let mut num = crate::integral::polynomial(a, n, v)?;
    let den = crate::integral::polynomial(a, d, v)?;
    let lead = *den.last()?;
    if den.len() < 2 || matches!(a.node(lead), Node::Add(..)) || num.len() < den.len() {
        return None;
    }
    let inv = a.recip(lead).ok()?;
    let vs = a.sym(v);
    let mut quotient = Vec::new();
    for k in (0..=num.len() - den.len()).rev() {
        let c = a.mul(num[k + den.len() - 1], inv);
        let c = sym::expand(a, c);
        for (j, &dj) in den.iter().enumerate() {
            let t = a.mul(c, dj);
            let diff = a.sub(num[k + j], t);
            num[k + j] = sym::expand(a, diff);
        }
        let p = a.powi(vs, k as i64).ok()?;
        quotient.push(a.mul(c, p));
    }
    if num.iter().all(|&r| sym::simplify(a, r) == a.zero) {
        Some(a.add_all(quotient))
    } else {
        None
    }
}

/// `id` expanded with every `sin(u)^k`, `k >= 2`, written `sin(u)^(k mod 2)
/// (1 - cos(u)^2)^(k div 2)`: a form in which a sum that the Pythagorean
/// identity makes a number (`sin⁴ + 2 sin² cos² + cos⁴`) is that number.
fn reduce_sines(a: &mut Arena, id: Id) -> Result<Id, MathError> {
    fn walk(a: &mut Arena, id: Id, memo: &mut crate::sym::FxMap<Id, Id>) -> Result<Id, MathError> {
        if let Some(&done) = memo.get(&id) {
            return Ok(done);
        }
        let mut children = Vec::new();
        a.for_each_child(id, |c| children.push(c));
        let mut map = crate::sym::FxMap::default();
        for c in children {
            let r = walk(a, c, memo)?;
            map.insert(c, r);
        }
        let out = match a.node(id).clone() {
            Node::Mul(fs) => {
                let mut parts = Vec::with_capacity(fs.len());
                for (b, e) in fs.iter() {
                    let b = map.get(b).copied().unwrap_or(*b);
                    match (a.node(b).clone(), e.as_integer()) {
                        (Node::Call(Func::Sin, u), Some(k)) if k >= 2 => {
                            let cos = a.call(Func::Cos, u)?;
                            let c2 = a.powi(cos, 2)?;
                            let one_minus = a.sub(a.one, c2);
                            let p = a.powi(one_minus, k / 2)?;
                            let rest = a.powi(b, k % 2)?;
                            parts.push(a.mul(p, rest));
                        }
                        _ => parts.push(a.powr(b, *e)?),
                    }
                }
                a.mul_all(parts)
            }
            _ => a.rebuild(id, &|c| map.get(&c).copied().unwrap_or(c))?,
        };
        memo.insert(id, out);
        Ok(out)
    }
    let r = walk(a, id, &mut Default::default())?;
    Ok(sym::expand(a, r))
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
    /// The frame `center` and `central` are in.
    pub frame: ReferenceFrame,
    /// The point `center` is measured from.
    pub origin: Point,
    /// The mass.
    pub mass: Expr,
    /// The mass center, from `origin`.
    pub center: Vector,
    /// The inertia dyadic about the mass center.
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

/// The parallel-axis theorem: the inertia about a point `P` of a body of
/// `mass` and central inertia `central`, `r` the mass center's position from
/// `P`: `I_P = I* + mass (|r|² U - r r)`, in `frame`.
pub fn parallel_axis(central: &Dyadic, mass: Expr, r: &Vector, frame: &ReferenceFrame) -> Result<Dyadic, Error> {
    (central + &inertia_of_point_mass(mass, r, frame)?).simplify(frame)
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
    let k = simplify(moment.checked_div(mass)?);
    with(|m| Ok(Expr(root(&mut m.arena, k.0)?)))
}

/// A principal moment of inertia and its axis (a unit vector in the
/// inertia's frame).
#[cfg(feature = "eigen")]
#[derive(Clone, Debug)]
pub struct Principal {
    /// The principal moment (mass times length squared).
    pub moment: f64,
    /// The principal axis, a unit vector in the frame.
    pub axis: Vector,
    /// The axis's components in the frame.
    pub components: [f64; 3],
}

/// The principal moments and axes of `inertia` in `frame` with `values`
/// for its symbols, smallest moment first: nalgebra's symmetric eigen
/// decomposition of the inertia matrix.
#[cfg(feature = "eigen")]
pub fn principal_axes(
    inertia: &Dyadic,
    frame: &ReferenceFrame,
    values: &[(Expr, f64)],
) -> Result<[Principal; 3], Error> {
    let c = inertia.to_matrix(frame)?;
    let mut m = nalgebra::Matrix3::zeros();
    for i in 0..3 {
        for j in 0..3 {
            m[(i, j)] = c[i][j].evalf(values)?;
        }
    }
    if m.iter().any(|v| !v.is_finite()) {
        return Err(Error::Distribution(DistributionError::InertiaNotFinite));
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
    let c = inertia.to_matrix(frame)?.map(|r| {
        r.map(|e| simplify(Expr(with(|m| replace(&mut m.arena, e.0, pi_id, symbol_id, &mut Default::default())))))
    });
    let back = [(pi_symbol, crate::session::pi())];
    let moments = principal_moments_of(&c, frame)?;
    Ok([moments[0].subs(&back)?, moments[1].subs(&back)?, moments[2].subs(&back)?].map(simplify))
}

/// [`principal_moments`] with their axes, exactly: for each moment `λ`, a
/// vector along the null space of `I - λ U` (the cross product of two of its
/// rows that are not parallel; for a repeated moment, whose rows are all
/// parallel, two vectors across them), not normalized, in `frame`.
#[cfg(feature = "eigen")]
pub fn principal_directions(inertia: &Dyadic, frame: &ReferenceFrame) -> Result<[(Expr, Vector); 3], Error> {
    let moments = principal_moments(inertia, frame)?;
    let c = inertia.to_matrix(frame)?;
    let basis = frame.basis();
    let vector = |v: [Expr; 3]| -> Vector {
        let mut out = Vector::zero();
        for (x, e) in v.iter().zip(&basis) {
            out = out + *x * e;
        }
        out
    };
    let cross = |u: [Expr; 3], v: [Expr; 3]| -> [Expr; 3] {
        [0, 1, 2].map(|i| {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            simplify(u[j] * v[k] - u[k] * v[j])
        })
    };
    // Zero when it vanishes at a sample of the symbols: a cross product of
    // rows that are parallel only through a square root's value does not
    // simplify to 0.
    let mut sample: Vec<(Expr, f64)> = Vec::new();
    for e in c.iter().flatten() {
        for x in e.free_symbols() {
            if !sample.iter().any(|s| s.0 == x) {
                sample.push((x, 1.0 + 0.1 * sample.len() as f64));
            }
        }
    }
    let scale = c.iter().flatten().map(|e| e.evalf(&sample).map(f64::abs)).sum::<Result<f64, Error>>()?.max(1e-300);
    let size =
        |v: &[Expr; 3]| -> f64 { v.iter().map(|x| x.evalf(&sample).map_or(f64::NAN, |y| y * y)).sum::<f64>().sqrt() };
    // A NaN size (a symbol without a sample) counts as zero.
    let is_zero = |v: &[Expr; 3]| size(v).partial_cmp(&(1e-9 * scale * scale)) != Some(std::cmp::Ordering::Greater);
    let mut out: Vec<(Expr, Vector)> = Vec::new();
    let mut previous: Option<(Expr, [Expr; 3])> = None;
    for lambda in moments {
        let rows: Vec<[Expr; 3]> =
            (0..3).map(|i| [0, 1, 2].map(|j| if i == j { simplify(c[i][j] - lambda) } else { c[i][j] })).collect();
        let candidates = [cross(rows[0], rows[1]), cross(rows[1], rows[2]), cross(rows[0], rows[2])];
        let best = candidates.iter().copied().max_by(|u, v| size(u).total_cmp(&size(v)));
        let axis = if let Some(v) = best.filter(|v| !is_zero(v)) {
            v
        } else {
            // A repeated moment: every row along one direction r (or none).
            let r = rows.iter().find(|r| !is_zero(r)).copied();
            let units = [0, 1, 2].map(|k| [0, 1, 2].map(|j| Expr::from(i64::from(j == k))));
            match (r, &previous) {
                (Some(r), Some((p, v))) if simplify(*p - lambda).to_string() == "0" => cross(r, *v),
                (Some(r), _) => *units
                    .iter()
                    .map(|e| cross(r, *e))
                    .collect::<Vec<_>>()
                    .iter()
                    .find(|v| !is_zero(v))
                    .unwrap_or(&units[0]),
                (None, _) => units[out.len()],
            }
        };
        previous = Some((lambda, axis));
        out.push((lambda, vector(axis)));
    }
    let [a, b, c] =
        <[(Expr, Vector); 3]>::try_from(out).map_err(|_| Error::Distribution(DistributionError::PrincipalAxes))?;
    Ok([a, b, c])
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
    let not_found = || Error::Distribution(DistributionError::NoSymbolicRoots);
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
        let residual = simplify(first.powi(3) - p2 * first.powi(2) + p1 * first - p0);
        if residual.to_string() != "0" {
            continue;
        }
        // λ² - (p2 - λ1) λ + p0/λ1 = 0, by Vieta: sum s = p2 - λ1, product q = p1 - λ1 s.
        let s = simplify(p2 - first);
        let q = simplify(p1 - first * s);
        let disc = simplify(s * s - Expr::from(4) * q);
        let r = with(|m| root(&mut m.arena, disc.0)).map(Expr)?;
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
            let e = sym::expand(a, e.0);
            let terms: Vec<crate::sym::Id> = match a.node(e) {
                Node::Add(_, t) => t.iter().map(|x| x.0).collect(),
                Node::Num(_) => Vec::new(),
                _ => vec![e],
            };
            for t in terms {
                // Numeric factors (sqrt(3)) belong to the coefficient.
                let fs = crate::integral::factors(a, t);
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
