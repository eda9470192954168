//! Seed 1.15.1-1.15.4 (Kane & Levinson, Exercises 5.1, 5.4, 5.8 and 5.12)
//! with `rudy::symbolic` at run time: mass centers and inertia vectors by
//! integration over curves, surfaces and solids, composites of parts, and a
//! moment of inertia about a line. Each exercise prints what the seed
//! prints; `tests/all/kane_levinson_5.rs` checks the results against it.

use rudy::symbolic::prelude::*;

/// Exercise 5.1's results: (a) the cut cylinder's surface mass center and
/// the body's, (b) the solid's, the Jacobian determinant of the
/// parametrization `x A.x + r B.y` in `(x, r, theta)`, and `R`.
pub struct MassCenters {
    pub jacobian: Expr,
    pub cut_surface: Vector,
    pub surface: Vector,
    pub cut_solid: Vector,
    pub solid: Vector,
    pub frame: ReferenceFrame,
    pub radius: Expr,
}

/// Exercise 5.1: a body of matter spread (a) over the surface of a
/// cylinder of radius R along A.x from 0 to 1 joined to one cut obliquely
/// (x from 1 to 3, y below R (2 - x)), (b) through the same solid.
pub fn exercise_5_1() -> Result<MassCenters, Error> {
    let [m, big_r] = symbols(["m", "R"]);
    let [theta, r, x, y, z] = symbols(["theta", "r", "x", "y", "z"]);
    let a = ReferenceFrame::new("A");
    let o = Point::new("O");
    let one = Expr::from(1);

    // (a) The parametrization's Jacobian, as the seed forms it.
    let b = a.orientnew_axis("B", theta, &a.x())?;
    let p = x * a.x() + r * b.y();
    let c = p.to_matrix(&a)?;
    let jacobian = simplify(Matrix::jacobian(&c, &[x, r, theta]).det()?);

    // The surface: total area 2 (2 pi R); the cut part's angle between
    // acos(1 - x) and 2 pi - acos(1 - x), x from the cut's start.
    let rho_a = m.checked_div(Expr::from(4) * pi() * big_r)?;
    let lo = (one - x).acos();
    let hi = Expr::from(2) * pi() - lo;
    let position = (x + one) * a.x() + big_r * b.y();
    let cut = Distribution::new(Extent::Surface, &a, &o, position, &[(theta, lo, hi), (x, 0.into(), 2.into())], rho_a)?;
    let cut_a = cut.properties()?;
    let plain = MassProperties::particle(&a, &o, rho_a * Expr::from(2) * pi() * big_r, a.x() / Expr::from(2));
    let whole_a = plain.plus(&cut_a)?;

    // (b) The solid with R = 1, the seed's bounds: z within the circle, y
    // from -R to R (1 - x).
    let rho_b = m.checked_div(Expr::from(2) * pi())?;
    let h = (one - y * y).sqrt();
    let solid = Distribution::new(
        Extent::Solid,
        &a,
        &o,
        (x + one) * a.x() + y * a.y() + z * a.z(),
        &[(z, -h, h), (y, Expr::from(-1), one - x), (x, 0.into(), 2.into())],
        rho_b,
    )?;
    let cut_b = solid.properties()?;
    let plain_b = MassProperties::particle(&a, &o, rho_b * pi(), a.x() / Expr::from(2));
    let whole_b = plain_b.plus(&cut_b)?;
    Ok(MassCenters {
        jacobian,
        cut_surface: cut_a.center,
        surface: whole_a.center.subs(&[(big_r, one)])?.simplify()?,
        cut_solid: cut_b.center,
        solid: whole_b.center,
        frame: a,
        radius: big_r,
    })
}

/// Exercise 5.4's mass centers `[A*, B*, C*, D*]` (each from its part's
/// origin) and the assembly's `m*`, with `a` and `b`.
pub struct Assembly {
    pub parts: [Vector; 4],
    pub assembly: Vector,
    pub frame: ReferenceFrame,
    pub a: Expr,
    pub b: Expr,
}

/// Exercise 5.4: an assembly of four parts of steel, a plastic, aluminium
/// and brass, each made of sectors, prisms and wedges; the centroid of a
/// circular sector of radius R and half angle theta is `2 R sin(theta) / (3
/// theta)` from its center, and the wedge's part of A is integrated over
/// its height as the seed does.
pub fn exercise_5_4() -> Result<Assembly, Error> {
    let [a, b, big_r] = symbols(["a", "b", "R"]);
    let [theta, z] = symbols(["theta", "z"]);
    let n = ReferenceFrame::new("N");
    let one = Expr::from(1);
    let quarter = pi() / Expr::from(4);
    let s45 = quarter.sin();
    let centroid_sector = |radius: Expr, half_angle: Expr| -> Result<Expr, Error> {
        (Expr::from(2) * radius * half_angle.sin()).checked_div(Expr::from(3) * half_angle)
    };
    let sector_pi_4 = centroid_sector(a, quarter)?;
    // R and theta of the tapering sector at height z.
    let tapering = [(theta, quarter * (one - z.checked_div(a)?)), (big_r, a)];

    // A: a quarter cylinder and a tapering wedge on top of it.
    let vol_a1 = pi() * a * a * b / Expr::from(4);
    let vol_a2 = pi() * a * a * a / Expr::from(8);
    let vol_a = vol_a1 + vol_a2;
    let pa0 = Point::new("A_0");
    let pas1 = pa0.locatenew("A*_1", b / Expr::from(2) * n.z() + sector_pi_4 * s45 * (n.x() + n.y()));
    let wedge_z = integrate(&(theta * big_r * big_r * z).subs(&tapering)?, &[(z, 0.into(), a)])?;
    let wedge_x = integrate(
        &(theta * big_r * big_r * theta.cos() * centroid_sector(big_r, theta)?).subs(&tapering)?,
        &[(z, 0.into(), a)],
    )?;
    let wedge_y = integrate(
        &(Expr::from(2) * big_r.powi(3) / Expr::from(3) * Expr::from(4) * a / pi() * theta.sin().powi(2))
            .subs(&[(big_r, a)])?,
        &[(theta, 0.into(), quarter)],
    )?;
    let pas2 = pa0.locatenew(
        "A*_2",
        b * n.z()
            + wedge_z.checked_div(vol_a2)? * n.z()
            + wedge_x.checked_div(vol_a2)? * n.x()
            + wedge_y.checked_div(vol_a2)? * n.y(),
    );
    let a_star = (vol_a1 * pas1.pos_from(&pa0)? + vol_a2 * pas2.pos_from(&pa0)?) / vol_a;

    // B: a half disc and a triangle.
    let vol_b1 = pi() * a * a / Expr::from(2);
    let vol_b2 = a * a / Expr::from(2);
    let vol_b = vol_b1 + vol_b2;
    let half_disc = (big_r * theta.sin().checked_div(theta)? * s45).subs(&[(theta, quarter), (big_r, a)])?;
    let b1 = a * (n.x() + n.z()) + a / Expr::from(2) * n.y() + half_disc * (n.z() - n.x());
    let b2 = a * n.y() + a * n.z() - (a / Expr::from(3) * n.y() + a / Expr::from(3) * n.z());
    let b_star = (vol_b1 * b1 + vol_b2 * b2) / vol_b;

    // C: two prisms and a cube, less a quarter cylinder.
    let vols_c = [Expr::from(2) * a * a * b, a * a * a / Expr::from(2), a * a * a, -(pi() * a * a * a / Expr::from(4))];
    let centers_c = [
        a * n.x() + a / Expr::from(2) * n.y() + b / Expr::from(2) * n.z(),
        a * n.x() + b * n.z() + (a / Expr::from(3) * n.x() + a / Expr::from(2) * n.y() + a / Expr::from(3) * n.z()),
        b * n.z() + a / Expr::from(2) * (n.x() + n.y() + n.z()),
        (a + b) * n.z() + a / Expr::from(2) * n.y() + sector_pi_4 * s45 * (n.x() - n.z()),
    ];
    let vol_c = vols_c[0] + vols_c[1] + vols_c[2] + vols_c[3];
    let mut weighted_c = Vector::zero();
    for (v, c) in vols_c.iter().zip(&centers_c) {
        weighted_c = weighted_c + *v * c;
    }
    let c_star = weighted_c / vol_c;

    // D: a quarter cylinder.
    let vol_d = pi() * a * a * a / Expr::from(4);
    let d_star = a * n.z() + a / Expr::from(2) * n.y() + sector_pi_4 * s45 * (n.x() - n.z());

    // The assembly: each part's origin from 0, and its density.
    let origins = [
        Expr::from(2) * a * n.x() - (a + b) * n.z(),
        Expr::from(2) * a * n.x() - a * n.z(),
        -((a + b) * n.z()),
        -(a * n.z()),
    ];
    let masses = [vol_a * Expr::from(7800), vol_b * Expr::from(17), vol_c * Expr::from(2700), vol_d * Expr::from(8400)];
    let stars = [a_star, b_star, c_star, d_star];
    let mut weighted = Vector::zero();
    let mut total = Expr::from(0);
    for ((o, s), m) in origins.iter().zip(&stars).zip(&masses) {
        weighted = weighted + *m * &(o + s);
        total = total + *m;
    }
    let assembly = weighted / total;
    Ok(Assembly { parts: stars, assembly, frame: n, a, b })
}

/// Exercise 5.8's inertia vectors of a uniform helix about its axis's
/// start for `N.x` and `N.y`, and `[a, b, L, m]`.
pub fn exercise_5_8() -> Result<([Vector; 2], ReferenceFrame, [Expr; 4]), Error> {
    let [a, b, big_l, m] = symbols(["a", "b", "L", "m"]);
    let [l] = symbols(["l"]);
    let n = ReferenceFrame::new("N");
    let o = Point::new("O");
    // The helix of radius a and pitch b, one turn over its parameter l.
    let theta = Expr::from(2) * pi() * l / big_l;
    let h = b * l / big_l;
    let position = h * n.x() + a * theta.cos() * n.y() + a * theta.sin() * n.z();
    let helix = Distribution::uniform(Extent::Curve, &n, &o, position, &[(l, 0.into(), big_l)], m)?;
    let i1 = helix.inertia_vector(&o, &n.x())?.simplify()?;
    let i2 = helix.inertia_vector(&o, &n.y())?.simplify()?;
    Ok(([i1, i2], n, [a, b, big_l, m]))
}

/// Exercise 5.12: the moment of inertia of B about the line through O
/// parallel to PQ, `n_a = 4/5 e1 + 3/5 e2`.
pub fn exercise_5_12() -> Result<Expr, Error> {
    let e = ReferenceFrame::new("E");
    let i = inertia(&e, [169.into(), 260.into(), 325.into()], [144.into(), 72.into(), (-96).into()]);
    let n_a = Expr::from(4) / Expr::from(5) * e.x() + Expr::from(3) / Expr::from(5) * e.y();
    moment_of_inertia(&i, &n_a)
}

/// Components in `frame` as numbers at `values`, printed as a vector.
pub fn numeric(v: &Vector, frame: &ReferenceFrame, values: &[(Expr, f64)]) -> Result<Vector, Error> {
    let c = v.to_matrix(frame)?;
    let mut out = Vector::zero();
    for (x, e) in c.iter().zip(frame.basis()) {
        out = out + Expr::from(x.evalf(values)?) * e;
    }
    Ok(out)
}

fn main() -> Result<(), Error> {
    println!("Exercise 5.1");
    println!("a) mass center of surface area");
    let r = exercise_5_1()?;
    println!("dJ = {}", r.jacobian);
    println!("cm = {}", r.cut_surface);
    println!("center of mass = {}", r.surface);
    println!("b) mass center of volume");
    println!("cm = {}", r.cut_solid);
    println!("center of mass = {}", r.solid);

    println!("\nExercise 5.4");
    let s = exercise_5_4()?;
    let ab = [(s.a, 0.3), (s.b, 0.3)];
    for (name, v) in ["A*", "B*", "C*", "D*"].iter().zip(&s.parts) {
        println!("{name} = {}", numeric(v, &s.frame, &ab)?);
    }
    println!("\nm* = {}", numeric(&s.assembly, &s.frame, &ab)?);

    println!("\nExercise 5.8");
    let ([i1, i2], _, _) = exercise_5_8()?;
    println!("I_1 = {i1}");
    println!("I_2 = {i2}");

    println!("\nExercise 5.12");
    println!("Moment of inertia of B with respect to a line that is parallel to");
    println!("line PQ and passes through point O.");
    println!("{} kg m**2", exercise_5_12()?);
    Ok(())
}
