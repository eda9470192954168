//! Mass distributions against a handbook's table: Meriam & Kraige,
//! *Engineering Mechanics: Dynamics* (7th ed., 2012), Appendix D, Table D/4
//! "Properties of homogeneous solids" (thin rod, ring and disc, solid and
//! thick-walled cylinders, cylindrical shell, sphere and spherical shell,
//! hemisphere, right circular cone, rectangular block), each body's mass,
//! mass center and central inertia formed by `Distribution::uniform` from
//! its parametrization and compared symbolically (the difference simplifies
//! to 0); then the bad input of the issue: a negative density, a
//! parametrization whose Jacobian vanishes, a singular integrand.

#![allow(clippy::needless_range_loop)]

use dyn_symbolic::prelude::*;

struct Case {
    frame: ReferenceFrame,
    origin: Point,
    mass: Expr,
    symbols: Vec<Expr>,
}

fn case(names: &[&str]) -> Case {
    let frame = ReferenceFrame::new("N");
    let origin = Point::new("O");
    let [mass] = symbols(["m"]);
    let mut syms = vec![mass];
    for n in names {
        let [s] = symbols([*n]);
        syms.push(s);
    }
    Case { frame, origin, mass, symbols: syms }
}

impl Case {
    fn e(&self, text: &str) -> Expr {
        parse(text, &self.symbols).unwrap()
    }

    /// The body's central inertia is `diag(ixx, iyy, izz)` and its mass
    /// center `center`, both from the handbook.
    fn check(&self, d: &Distribution, center: [&str; 3], moments: [&str; 3]) {
        let p = d.properties().unwrap();
        assert_eq!(simplify(p.mass - self.mass).to_string(), "0", "mass {}", p.mass);
        let c = p.center.to_matrix(&self.frame).unwrap();
        for k in 0..3 {
            assert_eq!(simplify(c[k] - self.e(center[k])).to_string(), "0", "center {k}: {}", c[k]);
        }
        let i = p.central.to_matrix(&self.frame).unwrap();
        for r in 0..3 {
            for s in 0..3 {
                let expected = if r == s { self.e(moments[r]) } else { Expr::from(0) };
                assert_eq!(simplify(i[r][s] - expected).to_string(), "0", "I[{r}][{s}] = {}", i[r][s]);
            }
        }
    }

    fn uniform(&self, extent: Extent, position: Vector, limits: &[(Expr, Expr, Expr)]) -> Distribution {
        Distribution::uniform(extent, &self.frame, &self.origin, position, limits, self.mass).unwrap()
    }
}

/// `s cos(t) N.x + s sin(t) N.y + z N.z`.
fn cylindrical(n: &ReferenceFrame, s: Expr, t: Expr, z: Expr) -> Vector {
    s * t.cos() * n.x() + s * t.sin() * n.y() + z * n.z()
}

/// `r sin(p) cos(t) N.x + r sin(p) sin(t) N.y + r cos(p) N.z`.
fn spherical(n: &ReferenceFrame, r: Expr, p: Expr, t: Expr) -> Vector {
    r * p.sin() * t.cos() * n.x() + r * p.sin() * t.sin() * n.y() + r * p.cos() * n.z()
}

#[test]
fn thin_rod() {
    let c = case(&["l", "x"]);
    let (l, x) = (c.symbols[1], c.symbols[2]);
    let half = l / Expr::from(2);
    let d = c.uniform(Extent::Curve, x * c.frame.x(), &[(x, -half, half)]);
    c.check(&d, ["0", "0", "0"], ["0", "m*l^2/12", "m*l^2/12"]);
    // About an end: m l^2 / 3.
    let end = c.origin.locatenew("E", half * c.frame.x());
    let i = d.inertia(&end).unwrap().to_matrix(&c.frame).unwrap();
    assert_eq!(simplify(i[1][1] - c.e("m*l^2/3")).to_string(), "0");
}

#[test]
fn thin_ring_and_disc() {
    let c = case(&["r", "s", "t"]);
    let (r, s, t) = (c.symbols[1], c.symbols[2], c.symbols[3]);
    let two_pi = Expr::from(2) * pi();
    let ring = c.uniform(Extent::Curve, cylindrical(&c.frame, r, t, 0.into()), &[(t, 0.into(), two_pi)]);
    c.check(&ring, ["0", "0", "0"], ["m*r^2/2", "m*r^2/2", "m*r^2"]);
    let disc =
        c.uniform(Extent::Surface, cylindrical(&c.frame, s, t, 0.into()), &[(s, 0.into(), r), (t, 0.into(), two_pi)]);
    c.check(&disc, ["0", "0", "0"], ["m*r^2/4", "m*r^2/4", "m*r^2/2"]);
}

#[test]
fn cylinders_solid_thick_walled_and_shell() {
    let c = case(&["r", "r1", "r2", "l", "s", "t", "z"]);
    let [_, r, r1, r2, l, s, t, z] = c.symbols[..] else { unreachable!() };
    let two_pi = Expr::from(2) * pi();
    let half = l / Expr::from(2);
    let solid = c.uniform(
        Extent::Solid,
        cylindrical(&c.frame, s, t, z),
        &[(s, 0.into(), r), (t, 0.into(), two_pi), (z, -half, half)],
    );
    c.check(&solid, ["0", "0", "0"], ["m*(3*r^2 + l^2)/12", "m*(3*r^2 + l^2)/12", "m*r^2/2"]);
    let thick = c.uniform(
        Extent::Solid,
        cylindrical(&c.frame, s, t, z),
        &[(s, r1, r2), (t, 0.into(), two_pi), (z, -half, half)],
    );
    let side = "m*(3*r1^2 + 3*r2^2 + l^2)/12";
    c.check(&thick, ["0", "0", "0"], [side, side, "m*(r1^2 + r2^2)/2"]);
    let shell = c.uniform(Extent::Surface, cylindrical(&c.frame, r, t, z), &[(t, 0.into(), two_pi), (z, -half, half)]);
    c.check(&shell, ["0", "0", "0"], ["m*(6*r^2 + l^2)/12", "m*(6*r^2 + l^2)/12", "m*r^2"]);
}

#[test]
fn sphere_shell_and_hemisphere() {
    let c = case(&["r", "s", "p", "t"]);
    let [_, r, s, p, t] = c.symbols[..] else { unreachable!() };
    let two_pi = Expr::from(2) * pi();
    let ball = c.uniform(
        Extent::Solid,
        spherical(&c.frame, s, p, t),
        &[(s, 0.into(), r), (p, 0.into(), pi()), (t, 0.into(), two_pi)],
    );
    c.check(&ball, ["0", "0", "0"], ["2*m*r^2/5", "2*m*r^2/5", "2*m*r^2/5"]);
    let shell = c.uniform(Extent::Surface, spherical(&c.frame, r, p, t), &[(p, 0.into(), pi()), (t, 0.into(), two_pi)]);
    c.check(&shell, ["0", "0", "0"], ["2*m*r^2/3", "2*m*r^2/3", "2*m*r^2/3"]);
    // The upper half: center 3r/8 above the flat face, central moments
    // 83 m r^2/320 about a diameter, 2 m r^2/5 about the axis.
    let half = c.uniform(
        Extent::Solid,
        spherical(&c.frame, s, p, t),
        &[(s, 0.into(), r), (p, 0.into(), pi() / Expr::from(2)), (t, 0.into(), two_pi)],
    );
    c.check(&half, ["0", "0", "3*r/8"], ["83*m*r^2/320", "83*m*r^2/320", "2*m*r^2/5"]);
}

#[test]
fn cone_and_block() {
    let c = case(&["r", "h", "a", "b", "w", "s", "t", "z", "x", "y"]);
    let [_, r, h, a, b, w, s, t, z, x, y] = c.symbols[..] else { unreachable!() };
    let two_pi = Expr::from(2) * pi();
    // Apex at O, axis N.z, base of radius r at height h.
    let cone = c.uniform(
        Extent::Solid,
        cylindrical(&c.frame, s, t, z),
        &[(s, 0.into(), r * z / h), (t, 0.into(), two_pi), (z, 0.into(), h)],
    );
    c.check(&cone, ["0", "0", "3*h/4"], ["3*m*(4*r^2 + h^2)/80", "3*m*(4*r^2 + h^2)/80", "3*m*r^2/10"]);
    let half = |e: Expr| e / Expr::from(2);
    let block = c.uniform(
        Extent::Solid,
        x * c.frame.x() + y * c.frame.y() + z * c.frame.z(),
        &[(x, -half(a), half(a)), (y, -half(b), half(b)), (z, -half(w), half(w))],
    );
    c.check(&block, ["0", "0", "0"], ["m*(b^2 + w^2)/12", "m*(a^2 + w^2)/12", "m*(a^2 + b^2)/12"]);
}

#[test]
fn a_negative_density_is_an_error() {
    let c = case(&["x", "l"]);
    let (x, l) = (c.symbols[1], c.symbols[2]);
    let e = Distribution::new(
        Extent::Curve,
        &c.frame,
        &c.origin,
        x * c.frame.x(),
        &[(x, 0.into(), l)],
        x - l / Expr::from(2),
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("the density `x - 1/2*l` is negative"), "{e}");
}

#[test]
fn a_parametrization_that_ignores_a_coordinate_is_an_error() {
    let c = case(&["x", "y", "z"]);
    let [_, x, y, z] = c.symbols[..] else { unreachable!() };
    let one = Expr::from(1);
    let e = Distribution::uniform(
        Extent::Solid,
        &c.frame,
        &c.origin,
        x * c.frame.x() + y * c.frame.y(),
        &[(x, 0.into(), one), (y, 0.into(), one), (z, 0.into(), one)],
        c.mass,
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("the position does not depend on `z`: its Jacobian vanishes everywhere"), "{e}");
}

#[test]
fn a_jacobian_vanishing_on_part_of_the_domain_is_an_error() {
    // The plate is flattened onto a line for x < 0: y stretches by
    // heaviside(x), so the area element vanishes on half the domain.
    let c = case(&["x", "y"]);
    let [_, x, y] = c.symbols[..] else { unreachable!() };
    let one = Expr::from(1);
    let step = parse("heaviside(x)", &c.symbols).unwrap();
    let e = Distribution::uniform(
        Extent::Surface,
        &c.frame,
        &c.origin,
        x * c.frame.x() + y * step * c.frame.y(),
        &[(x, Expr::from(-1), one), (y, 0.into(), one)],
        c.mass,
    )
    .unwrap_err();
    assert!(e.to_string().contains("vanishes at 8 of 16 sample points inside the limits"), "{e}");
}

#[test]
fn a_folding_parametrization_is_an_error() {
    // x^2 on [-1, 1] covers [0, 1] twice: the solid's Jacobian 2x changes sign.
    let c = case(&["x", "y", "z"]);
    let [_, x, y, z] = c.symbols[..] else { unreachable!() };
    let one = Expr::from(1);
    let e = Distribution::new(
        Extent::Solid,
        &c.frame,
        &c.origin,
        x * x * c.frame.x() + y * c.frame.y() + z * c.frame.z(),
        &[(x, Expr::from(-1), one), (y, 0.into(), one), (z, 0.into(), one)],
        one,
    )
    .unwrap_err();
    assert!(e.to_string().contains("changes sign inside the limits: the parametrization folds over itself"), "{e}");
}

#[test]
fn a_singular_density_gives_no_number() {
    let c = case(&["x"]);
    let x = c.symbols[1];
    let one = Expr::from(1);
    // 1/(x - 1/2) is negative below 1/2: a density must not be; 1/|x - 1/2|
    // is positive and not integrable across 1/2.
    let rho = one.checked_div((x - one / Expr::from(2)).powi(2)).unwrap();
    let d = Distribution::new(Extent::Curve, &c.frame, &c.origin, x * c.frame.x(), &[(x, 0.into(), one)], rho).unwrap();
    assert!(d.mass().is_err());
    assert!(d.properties_at(&[], Tolerance::default()).is_err());
}
