//! Seed 1.15.5-1.15.9 (Kane & Levinson, Exercises 6.6, 6.7, 6.10, 6.13 and
//! 6.14) with `rudy::symbolic` at run time: parallel-axis shifts, an
//! assembly's radius of gyration and the angle that makes it stationary,
//! principal axes, central inertia of composites and a plate's inertia by
//! integration with its exact principal moments. Each exercise prints what
//! the seed prints; `tests/all/kane_levinson_6.rs` checks the results
//! against it.

use rudy::symbolic::prelude::*;

fn q(n: i64, d: i64) -> Expr {
    Expr::from(n) / Expr::from(d)
}

/// Exercise 6.6's dyadics (about O, of B* about O, central, of B* about Q,
/// about Q), the moment about the line through Q along `n_a`, and `m`.
pub struct Shifts {
    pub about_o: Dyadic,
    pub point_about_o: Dyadic,
    pub central: Dyadic,
    pub point_about_q: Dyadic,
    pub about_q: Dyadic,
    pub moment: Expr,
    pub mass: Expr,
    pub frame: ReferenceFrame,
}

/// Exercise 6.6: B's inertia about O (in units of m / 12 kg), its mass
/// center B* at -3 N.x + 2 N.y - 4 N.z, Q at -4 N.z.
pub fn exercise_6_6() -> Result<Shifts, Error> {
    let [m] = symbols(["m"]);
    let n = ReferenceFrame::new("N");
    let o = Point::new("O");
    let b_star = o.locatenew("B*", Expr::from(-3) * n.x() + Expr::from(2) * n.y() - Expr::from(4) * n.z());
    let k = m / Expr::from(12);
    let about_o = inertia(
        &n,
        [Expr::from(260) * k, Expr::from(325) * k, Expr::from(169) * k],
        [Expr::from(72) * k, Expr::from(96) * k, Expr::from(-144) * k],
    );
    let point_about_o = inertia_of_point_mass(m, &b_star.pos_from(&o)?, &n)?;
    let central = (&about_o - &point_about_o).simplify(&n)?;
    let pq = o.locatenew("Q", Expr::from(-4) * n.z());
    let point_about_q = inertia_of_point_mass(m, &b_star.pos_from(&pq)?, &n)?;
    let about_q = (&central + &point_about_q).simplify(&n)?;
    let n_a = q(3, 5) * n.x() - q(4, 5) * n.z();
    let moment = moment_of_inertia(&about_q, &n_a)?;
    Ok(Shifts { about_o, point_about_o, central, point_about_q, about_q, moment, mass: m, frame: n })
}

/// Exercise 6.7's moment about the line L, radius of gyration, its
/// derivative, the angles where that vanishes (degrees) with the radius
/// there (in units of b), and `[b, m, theta]`.
pub struct Gyration {
    pub moment: Expr,
    pub radius: Expr,
    pub derivative: Expr,
    pub stationary: Vec<(f64, f64)>,
    pub symbols: [Expr; 3],
}

/// Exercise 6.7: three uniform square plates of side b and mass m, the
/// third turned by theta about N.z; the assembly's radius of gyration about
/// the line L through O along (N.x + N.z)/sqrt(2).
pub fn exercise_6_7() -> Result<Gyration, Error> {
    let [b, m, theta] = symbols(["b", "m", "theta"]);
    let n = ReferenceFrame::new("N");
    let n2 = n.orientnew_axis("N2", theta, &n.z())?;
    let o = Point::new("O");
    let half = b / Expr::from(2);
    let centers = [
        half * (n.x() + n.y()),
        half * (Expr::from(2) * n.x() + n.y() + n.z()),
        half * ((Expr::from(2) + theta.sin()) * n.x() + (Expr::from(2) - theta.cos()) * n.y() + n.z()),
    ];
    let plate = m * b * b / Expr::from(12);
    let zero = Expr::from(0);
    let central = [
        inertia(&n, [plate, plate, Expr::from(2) * plate], [zero; 3]),
        inertia(&n, [Expr::from(2) * plate, plate, plate], [zero; 3]),
        inertia(&n2, [Expr::from(2) * plate, plate, plate], [zero; 3]).express(&n)?,
    ];
    let mut assembly = MassProperties::particle(&n, &o, zero, Vector::zero());
    for (c, i) in centers.iter().zip(&central) {
        assembly = assembly.plus(&MassProperties::body(&n, &o, m, c.clone(), i.clone()))?;
    }
    let about_o = assembly.inertia_about(&o)?;
    let n_a = Expr::from(2).sqrt() / Expr::from(2) * (n.x() + n.z());
    let moment = moment_of_inertia(&about_o, &n_a)?;
    let radius = radius_of_gyration(moment, Expr::from(3) * m)?;
    let derivative = simplify(radius.diff(theta));
    let unit = [(b, 1.0), (m, 1.0)];
    let roots = roots_in(&derivative, theta, -std::f64::consts::PI, std::f64::consts::PI, &unit)?;
    let stationary = roots
        .iter()
        .map(|r| Ok((r.value.to_degrees(), radius.evalf(&[(b, 1.0), (m, 1.0), (theta, r.value)])?)))
        .collect::<Result<_, Error>>()?;
    Ok(Gyration { moment, radius, derivative, stationary, symbols: [b, m, theta] })
}

/// Exercise 6.10's inertia of C about A, its exact principal moments, and
/// the principal axes with their angles to line AB (degrees, at rho = r =
/// 1: they depend on neither), and `[rho, r]`.
pub struct Plate {
    pub about_a: Dyadic,
    pub moments: [Expr; 3],
    /// The exact principal directions (not normalized).
    pub directions: [Vector; 3],
    pub axes: Vec<([f64; 3], f64)>,
    pub symbols: [Expr; 2],
    pub frame: ReferenceFrame,
}

/// The smaller angle (degrees) between the lines along `u` and `v`.
pub fn angle_between(u: [f64; 3], v: [f64; 3]) -> f64 {
    let dot = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    let norm = |w: [f64; 3]| (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
    let angle = (dot / (norm(u) * norm(v))).clamp(-1.0, 1.0).acos().to_degrees();
    angle.min(180.0 - angle)
}

/// Exercise 6.10: a 4r x 6r plate of density rho with a hole of radius r
/// at its center P*, 3r N.x - 2r N.y from the corner A.
pub fn exercise_6_10() -> Result<Plate, Error> {
    let [rho, r] = symbols(["rho", "r"]);
    let n = ReferenceFrame::new("N");
    let a = Point::new("A");
    let center = Expr::from(3) * r * n.x() - Expr::from(2) * r * n.y();
    let m_r = rho * Expr::from(24) * r * r;
    let m_c = rho * pi() * r * r;
    let zero = Expr::from(0);
    let rectangle = inertia(
        &n,
        [
            m_r * (Expr::from(4) * r).powi(2) / Expr::from(12),
            m_r * (Expr::from(6) * r).powi(2) / Expr::from(12),
            m_r * ((Expr::from(4) * r).powi(2) + (Expr::from(6) * r).powi(2)) / Expr::from(12),
        ],
        [zero; 3],
    );
    let disc =
        inertia(&n, [m_c * r * r / Expr::from(4), m_c * r * r / Expr::from(4), m_c * r * r / Expr::from(2)], [zero; 3]);
    let plate = MassProperties::body(&n, &a, m_r, center.clone(), rectangle)
        .minus(&MassProperties::body(&n, &a, m_c, center, disc))?;
    let about_a = plate.inertia_about(&a)?;
    let moments = principal_moments(&about_a, &n)?;
    let directions = principal_directions(&about_a, &n)?.map(|(_, v)| v);
    let axes = principal_axes(&about_a, &n, &[(rho, 1.0), (r, 1.0)])?
        .iter()
        .map(|p| (p.components, angle_between([1.0, 0.0, 0.0], p.components)))
        .collect();
    Ok(Plate { about_a, moments, directions, axes, symbols: [rho, r], frame: n })
}

/// Exercise 6.13's mass center, central inertia, the smallest central
/// principal moment's radius of gyration (m = 1), the angle of its axis to
/// line OP (degrees), `[m]` and N.
pub struct Particles {
    pub center: Vector,
    pub central: Dyadic,
    pub radius: f64,
    pub angle: f64,
    pub symbols: [Expr; 1],
    pub frame: ReferenceFrame,
}

/// Exercise 6.13: four particles of mass m at O, P = -3 N.y, Q = -4 N.z,
/// R = 2 N.x.
pub fn exercise_6_13() -> Result<Particles, Error> {
    let [m] = symbols(["m"]);
    let n = ReferenceFrame::new("N");
    let o = Point::new("O");
    let at = [Vector::zero(), Expr::from(-3) * n.y(), Expr::from(-4) * n.z(), Expr::from(2) * n.x()];
    let mut body = MassProperties::particle(&n, &o, Expr::from(0), Vector::zero());
    for r in &at {
        body = body.plus(&MassProperties::particle(&n, &o, m, r.clone()))?;
    }
    let [smallest, _, _] = principal_axes(&body.central, &n, &[(m, 1.0)])?;
    let k = (smallest.moment / 4.0).sqrt();
    let angle = angle_between([0.0, 1.0, 0.0], smallest.components);
    Ok(Particles { center: body.center, central: body.central, radius: k, angle, symbols: [m], frame: n })
}

/// Exercise 6.14's results: the triangle's inertia vector for N.z, the
/// assembly's mass center and central inertia, its principal moments, and
/// for a/b = 2 and 1/2 the moments with the smallest's radius of gyration
/// `k = n b`; `[m, a, b]`.
pub struct Triangles {
    pub i3: Vector,
    pub center: Vector,
    pub central: Dyadic,
    pub moments: [Expr; 3],
    pub ratios: Vec<(Expr, [Expr; 3], Expr, Expr)>,
    pub symbols: [Expr; 3],
    pub frame: ReferenceFrame,
}

/// Exercise 6.14: two right triangular plates of mass m, legs b (along
/// N.x) and a, the second turned 120 degrees about N.x.
pub fn exercise_6_14() -> Result<Triangles, Error> {
    let [m, a, b, c] = symbols(["m", "a", "b", "c"]);
    let [x, y] = symbols(["x", "y"]);
    let n = ReferenceFrame::new("N");
    let o = Point::new("O");
    let one = Expr::from(1);
    // The triangle's I_3 by integration (K&L give only I_11, I_12, I_22).
    let rho = m.checked_div(b * c / Expr::from(2))?;
    let triangle = Distribution::new(
        Extent::Surface,
        &n,
        &o,
        x * n.x() + y * n.y(),
        &[(x, 0.into(), b * (one - y.checked_div(c)?)), (y, 0.into(), c)],
        rho,
    )?;
    let c_star = o.locatenew("C*", b / Expr::from(3) * n.x() + c / Expr::from(3) * n.y());
    let i3 = triangle.inertia_vector(&c_star, &n.z())?.simplify()?;
    let i3z = i3.dot(&n.z())?;
    let triangle_inertia = |frame: &ReferenceFrame, b_: Expr, c_: Expr| -> Result<Dyadic, Error> {
        let d = inertia(
            frame,
            [m * c * c / Expr::from(18), m * b * b / Expr::from(18), i3z],
            [m * b * c / Expr::from(36), i3.dot(&n.y())?, i3.dot(&n.x())?],
        );
        d.subs(&[(b, b_), (c, c_)])
    };
    let theta = Expr::from(120) * pi() / Expr::from(180);
    let n2 = n.orientnew_axis("N2", theta, &n.x())?;
    let c1 = (a * n.y() + b * n.x()) / Expr::from(3);
    let c2 = (a * n2.y() + b * n2.x()) / Expr::from(3);
    let plates = MassProperties::body(&n, &o, m, c1, triangle_inertia(&n, b, a)?).plus(&MassProperties::body(
        &n,
        &o,
        m,
        c2,
        triangle_inertia(&n2, b, a)?.express(&n)?,
    ))?;
    let moments = principal_moments(&plates.central, &n)?;
    let mut ratios = Vec::new();
    for ratio in [Expr::from(2), q(1, 2)] {
        let at = plates.central.subs(&[(a, ratio * b)])?;
        let e = principal_moments(&at, &n)?;
        let unit = [(m, 1.0), (b, 1.0)];
        let mut smallest = e[0];
        for v in &e[1..] {
            if v.evalf(&unit)? < smallest.evalf(&unit)? {
                smallest = *v;
            }
        }
        let k = radius_of_gyration(smallest, Expr::from(2) * m)?;
        let n_k = simplify(k / b);
        ratios.push((ratio, e, k, n_k));
    }
    Ok(Triangles {
        i3,
        center: plates.center.express(&n)?,
        central: plates.central,
        moments,
        ratios,
        symbols: [m, a, b],
        frame: n,
    })
}

fn main() -> Result<(), Error> {
    println!("Exercise 6.6");
    let s = exercise_6_6()?;
    println!("I_B_rel_0 = {}", s.about_o);
    println!("\nI_B*_rel_0 = {}", s.point_about_o);
    println!("\nI_B_rel_B* = {}", s.central);
    println!("\nI_B*_rel_Q = {}", s.point_about_q);
    println!("\nI_B_rel_Q = {}", s.about_q);
    println!("\nI_a_a_B_Q = {} = {}", s.moment, s.moment.subs(&[(s.mass, 12.into())])?);

    println!("\nExercise 6.7");
    let g = exercise_6_7()?;
    println!("I_a_a_B_rel_0 = {}", g.moment);
    println!("\nk_a = {}", g.radius);
    println!("\ndk_a/dtheta = {}", g.derivative);
    println!();
    for (angle, k) in &g.stationary {
        println!("k_a({angle}) = {k}*b");
    }

    println!("\nExercise 6.10");
    let p = exercise_6_10()?;
    println!("I_C_rel_A = {}", p.about_a);
    println!("\nprincipal moments: {}, {}, {}", p.moments[0], p.moments[1], p.moments[2]);
    println!("\nVectors parallel to the principal axis for point A of Body C and the");
    println!("corresponding angle between the principal axis and line AB (degrees):");
    for (v, angle) in &p.axes {
        // Scaled as the seed prints them: N.y's component 1 where it has one.
        let s = if v[1].abs() > 1e-12 { 1.0 / v[1] } else { 1.0 / v[2] };
        println!("[{:.15}, {:.15}, {:.15}]\t{angle}", v[0] * s, v[1] * s, v[2] * s);
    }

    println!("\nExercise 6.13");
    let p = exercise_6_13()?;
    println!("{}", p.center);
    println!("I_C_Cs = {}", p.central);
    println!("\nradius of gyration, k = {} m", p.radius);
    println!("\nangle between associated principal axis and line OP = {}°", p.angle);

    println!("\nExercise 6.14");
    let t = exercise_6_14()?;
    println!("I_3 = {}", t.i3);
    println!("\nB* = {}", t.center);
    println!("\nI_B_Bs = {}", t.central);
    println!("\neigenvalues:");
    for e in &t.moments {
        println!("{e}");
    }
    let [m, _, b] = t.symbols;
    for (ratio, e, k, n_k) in &t.ratios {
        println!("\nfor r = {ratio}");
        println!("eigenvalues:");
        for v in e {
            println!("{v} = {}*b**2*m", v.evalf(&[(m, 1.0), (b, 1.0)])?);
        }
        println!("k = {k}");
        println!("n = {n_k}");
    }
    println!("\nResults in text: n = 1/3, sqrt(35 - sqrt(241))/24");
    Ok(())
}
