//! Correctness at the edges (issue 31), against SymPy 1.14
//! (`tests/reference/edges.json`, from `make_edges.py`) and closed forms:
//! SymPy's test_kane5 disc, whose contact-point speeds move no mass and are
//! fixed by the constraints, compiles and matches; two methods formed over
//! the same frames and points each give SymPy's equations and leave the
//! points' velocities as they were; `frstar` holds the inertia forces
//! alone; a constrained run refuses an initial state off its constraints;
//! a NaN constant is an error naming it; a singular mass matrix names its
//! speed.

use crate::reference::{nums, reference};
use rudy::prelude::*;
use rudy::symbolic::prelude as sym;

fn close(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() <= 1e-11 * b.abs().max(1.0), "{what}: rudy {a} vs SymPy {b}");
}

fn states(case: &str) -> Vec<serde_json::Value> {
    reference("edges.json")[case]["states"].as_array().unwrap().clone()
}

rudy::model! {
    /// SymPy's test_kane5 rolling disc as that test writes it: the contact
    /// point at (q4, q5) with speeds u4, u5 that the no-slip constraints
    /// make dependent, the mass center's velocity `w x r` (free of u4, u5),
    /// and implicit kinematic equations from the angular velocity in the
    /// angles' rates.
    pub struct Kane5Disc;
    constants { g, r, m }
    coordinates { q1, q2, q3, q4, q5 }
    speeds { u1, u2, u3; dependent u4, u5 }
    let N = ReferenceFrame::newtonian();
    let I = N.orientnew_body_fixed(q1, q2, 0, "zxy");
    let D = I.orientnew_axis(q3, I.y);
    let g_w_d = D.ang_vel_in(N);
    D.set_ang_vel(N, u1 * D.x + u2 * D.y + u3 * D.z);
    let O = Point::fixed_in(N);
    let cp = O.locatenew(q4 * N.x + q5 * N.y);
    cp.set_vel(N, u4 * N.x + u5 * N.y);
    let Dmc = cp.locatenew(r * I.z);
    Dmc.set_vel(N, D.ang_vel_in(N).cross(Dmc.pos_from(cp)));
    kinematics {
        g_w_d.dot(D.x) == u1;
        g_w_d.dot(D.y) == u2;
        g_w_d.dot(D.z) == u3;
        q4.dt() == u4;
        q5.dt() == u5;
    }
    let v0 = cp.vel(N) + D.ang_vel_in(I).cross(cp.pos_from(Dmc));
    constraints {
        velocity: v0.dot(N.x) == 0;
                  v0.dot(N.y) == 0;
    }
    RigidBody::new(Dmc, D, m, inertia(D, m * r.powi(2) / 4, m * r.powi(2) / 2, m * r.powi(2) / 4));
    load(Dmc, -m * g * N.z);
}

#[test]
fn sympys_kane5_disc_compiles_and_matches_sympy() {
    let p = Kane5DiscConstants { g: 9.81, r: 0.26, m: 3.43 };
    let r = Kane5DiscSpecifieds {};
    for row in states("kane5_disc") {
        let (q, u) = (nums(&row["q"]), nums(&row["u"]));
        // The dependent speeds from the constraints, as SymPy's `_Ars`.
        let guess: [f64; 10] = std::array::from_fn(|i| {
            if i < 5 {
                q[i]
            } else if i < 8 {
                u[i - 5]
            } else {
                0.0
            }
        });
        let x = Kane5Disc::complete_state(&guess, &r, &p).unwrap();
        for k in 0..2 {
            close(x[8 + k], u[3 + k], "the dependent speed");
        }
        let xd = Kane5Disc::rhs_checked(0.0, &x, &r, &p).unwrap();
        for (i, e) in nums(&row["xd"]).iter().enumerate() {
            close(xd[i], *e, &format!("x'[{i}] ({})", Kane5Disc::STATE_NAMES[i]));
        }
    }
}

/// SymPy's double pendulum of `two_methods`: frames, points, particles and
/// loads in the workspace.
struct DoublePendulum {
    n: sym::ReferenceFrame,
    q: [sym::Expr; 2],
    constants: [sym::Expr; 3],
    p: sym::Point,
    q_point: sym::Point,
    bodies: Vec<sym::Body>,
    loads: Vec<sym::Load>,
}

fn double_pendulum() -> DoublePendulum {
    use sym::*;
    let [q1, q2] = dynamicsymbols(["q1", "q2"]);
    let [l, m, g] = symbols(["l", "m", "g"]);
    let n = ReferenceFrame::new("N");
    let a = n.orientnew_axis("A", q1, &n.z()).unwrap();
    let b = n.orientnew_axis("B", q2, &n.z()).unwrap();
    let o = Point::new("O");
    o.set_vel(&n, Vector::zero()).unwrap();
    let p = o.locatenew("P", l * a.x());
    let q = p.locatenew("Q", l * b.x());
    p.v2pt_theory(&o, &n, &a).unwrap();
    q.v2pt_theory(&p, &n, &b).unwrap();
    let bodies = vec![
        Body::Particle { name: "pa".into(), point: p, mass: m },
        Body::Particle { name: "pb".into(), point: q, mass: m },
    ];
    let loads = vec![Load::Force(p, -m * g * n.y()), Load::Force(q, -m * g * n.y())];
    DoublePendulum { n, q: [q1, q2], constants: [l, m, g], p, q_point: q, bodies, loads }
}

#[test]
fn two_methods_over_the_same_points_each_give_sympys_equations() {
    use sym::*;
    reset();
    let d = double_pendulum();
    let [q1, q2] = d.q;
    let [u1, u2, w1, w2] = dynamicsymbols(["u1", "u2", "w1", "w2"]);
    let mut first = KanesMethod::new(&d.n, &d.q, &[u1, u2], &[u1 - q1.dt(), u2 - q2.dt()]).unwrap();
    first.kanes_equations(&d.bodies, &d.loads).unwrap();
    let mut second = KanesMethod::new(&d.n, &d.q, &[w1, w2], &[q1.dt() - 2 * w1, q2.dt() - (w1 + w2)]).unwrap();
    second.kanes_equations(&d.bodies, &d.loads).unwrap();
    let [l, m, g] = d.constants;
    // SymPy's potential_energy attributes: m g times each bob's height
    // above O along N.y.
    let heights = m * g * (l * q1.sin()) + m * g * (l * q1.sin() + l * q2.sin());
    let mut lagrange = LagrangesMethod::new(Lagrangian(&d.n, &d.bodies, heights).unwrap(), &d.q);
    lagrange.form_lagranges_equations().unwrap();
    let constants = [(l, 0.8), (m, 1.7), (g, 9.81)];
    for row in states("two_methods") {
        let (q, u, w, qd) = (nums(&row["q"]), nums(&row["u"]), nums(&row["w"]), nums(&row["qd"]));
        let base: Vec<(Expr, f64)> = constants.iter().copied().chain([(q1, q[0]), (q2, q[1])]).collect();
        let at = |extra: [(Expr, f64); 2]| -> Vec<(Expr, f64)> { base.iter().copied().chain(extra).collect() };
        let cases = [
            (
                "first",
                first.mass_matrix().unwrap().to_vec(),
                first.forcing().unwrap().to_vec(),
                at([(u1, u[0]), (u2, u[1])]),
            ),
            (
                "second",
                second.mass_matrix().unwrap().to_vec(),
                second.forcing().unwrap().to_vec(),
                at([(w1, w[0]), (w2, w[1])]),
            ),
            (
                "lagrange",
                lagrange.mass_matrix().unwrap(),
                lagrange.forcing().unwrap().to_vec(),
                at([(q1.dt(), qd[0]), (q2.dt(), qd[1])]),
            ),
        ];
        for (name, mm, f, values) in cases {
            for (i, want) in row[format!("{name}_mass_matrix")].as_array().unwrap().iter().enumerate() {
                for (j, e) in nums(want).iter().enumerate() {
                    close(mm[i][j].evalf(&values).unwrap(), *e, &format!("{name} M[{i}][{j}]"));
                }
            }
            for (i, e) in nums(&row[format!("{name}_forcing")]).iter().enumerate() {
                close(f[i].evalf(&values).unwrap(), *e, &format!("{name} f[{i}]"));
            }
        }
        // The points' velocities are still in q' after all three.
        let values = at([(q1.dt(), qd[0]), (q2.dt(), qd[1])]);
        for (point, key) in [(&d.p, "P_vel_N"), (&d.q_point, "Q_vel_N")] {
            let v = point.vel(&d.n).unwrap().to_matrix(&d.n).unwrap();
            for (i, e) in nums(&row[key]).iter().enumerate() {
                close(v[i].evalf(&values).unwrap(), *e, &format!("{key}[{i}]"));
            }
        }
    }
}

#[test]
fn frstar_holds_the_inertia_forces_alone_as_sympys() {
    use sym::*;
    // test_kane.py's test_aux: two KanesMethods over one disc, the
    // auxiliary speeds by hand and then as `auxiliary_speeds`.
    reset();
    let [q1, q2, q3, u1, u2, u3] = dynamicsymbols(["q1", "q2", "q3", "u1", "u2", "u3"]);
    let [u4, u5, f1, f2] = dynamicsymbols(["u4", "u5", "f1", "f2"]);
    let [r, m, g] = symbols(["r", "m", "g"]);
    let n = ReferenceFrame::new("N");
    let y = n.orientnew_axis("Y", q1, &n.z()).unwrap();
    let l = y.orientnew_axis("L", q2, &y.x()).unwrap();
    let rf = l.orientnew_axis("R", q3, &l.y()).unwrap();
    let w_r_n_qd = rf.ang_vel_in(&n).unwrap();
    rf.set_ang_vel(&n, u1 * l.x() + u2 * l.y() + u3 * l.z());
    let c = Point::new("C");
    c.set_vel(&n, u4 * l.x() + u5 * y.z().cross(&l.x()).unwrap()).unwrap();
    let dmc = c.locatenew("Dmc", r * l.z());
    dmc.v2pt_theory(&c, &n, &rf).unwrap();
    let i = inertia(
        &l,
        [m / 4 * r.powi(2), m / 2 * r.powi(2), m / 4 * r.powi(2)],
        [Expr::from(0), Expr::from(0), Expr::from(0)],
    );
    let kd: Vec<Expr> = l.basis().iter().map(|e| (&rf.ang_vel_in(&n).unwrap() - &w_r_n_qd).dot(e).unwrap()).collect();
    let loads = [Load::Force(dmc, -m * g * y.z()), Load::Force(c, f1 * l.x() + f2 * y.z().cross(&l.x()).unwrap())];
    let body = Body::RigidBody { name: "BodyD".into(), point: dmc, frame: rf, mass: m, inertia: i };
    let mut by_hand = KanesMethod::new(&n, &[q1, q2, q3], &[u1, u2, u3, u4, u5], &kd).unwrap();
    let (fr, frstar) = by_hand.kanes_equations(std::slice::from_ref(&body), &loads).unwrap();
    let mut auxiliary =
        KanesMethod::new(&n, &[q1, q2, q3], &[u1, u2, u3], &kd).unwrap().auxiliary_speeds(&[u4, u5]).unwrap();
    let (fr2, frstar2) = auxiliary.kanes_equations(std::slice::from_ref(&body), &loads).unwrap();
    let constants = [(r, 0.3), (m, 2.0), (g, 9.81)];
    for row in states("test_aux") {
        let (q, u, ud, f) = (nums(&row["q"]), nums(&row["u"]), nums(&row["ud"]), nums(&row["f"]));
        let mut values: Vec<(Expr, f64)> = constants.to_vec();
        values.extend([q1, q2, q3].into_iter().zip(q.iter().copied()));
        values.extend([u1, u2, u3].into_iter().zip(u.iter().copied()));
        values.extend([u1.dt(), u2.dt(), u3.dt()].into_iter().zip(ud.iter().copied()));
        values.extend([(u4, 0.0), (u5, 0.0), (u4.dt(), 0.0), (u5.dt(), 0.0), (f1, f[0]), (f2, f[1])]);
        for (key, got) in [("fr", &fr), ("frstar", &frstar), ("fr_auxiliary", &fr2), ("frstar_auxiliary", &frstar2)] {
            for (k, e) in nums(&row[key]).iter().enumerate() {
                close(got[k].evalf(&values).unwrap(), *e, &format!("{key}[{k}]"));
            }
        }
    }
    // Gravity is a load: it is in fr, and frstar has none of it.
    for e in frstar.iter().chain(&frstar2) {
        assert!(!e.free_symbols().contains(&g), "frstar depends on g: {e}");
    }
}

#[test]
fn the_chaos_pendulums_frstar_is_sympys() {
    use sym::*;
    reset();
    let [ma, mb, lb, w, h, g] = symbols(["mA", "mB", "lB", "w", "h", "g"]);
    let [theta, phi, omega, alpha] = dynamicsymbols(["theta", "phi", "omega", "alpha"]);
    let n = ReferenceFrame::new("N");
    let a = n.orientnew_axis("A", theta, &n.y()).unwrap();
    let b = a.orientnew_axis("B", phi, &a.z()).unwrap();
    let no = Point::new("No");
    let la = (lb - h / 2) / 2;
    let ao = no.locatenew("Ao", la * a.z());
    let bo = no.locatenew("Bo", lb * a.z());
    a.set_ang_vel(&n, omega * n.y());
    b.set_ang_vel(&a, alpha * a.z());
    no.set_vel(&n, Vector::zero()).unwrap();
    ao.v2pt_theory(&no, &n, &a).unwrap();
    bo.v2pt_theory(&no, &n, &a).unwrap();
    let zero = Expr::from(0);
    let iaxx = ma * (2 * la).powi(2) / 12;
    let rod = Body::RigidBody {
        name: "rod".into(),
        point: ao,
        frame: a,
        mass: ma,
        inertia: inertia(&a, [iaxx, iaxx, zero], [zero, zero, zero]),
    };
    let plate = Body::RigidBody {
        name: "plate".into(),
        point: bo,
        frame: b,
        mass: mb,
        inertia: inertia(
            &b,
            [mb * h.powi(2) / 12, mb * (w.powi(2) + h.powi(2)) / 12, mb * w.powi(2) / 12],
            [zero, zero, zero],
        ),
    };
    let loads = [Load::Force(ao, ma * g * n.z()), Load::Force(bo, mb * g * n.z())];
    let mut kane =
        KanesMethod::new(&n, &[theta, phi], &[omega, alpha], &[omega - theta.dt(), alpha - phi.dt()]).unwrap();
    let (fr, frstar) = kane.kanes_equations(&[rod, plate], &loads).unwrap();
    let constants = [(ma, 0.01), (mb, 0.1), (lb, 0.2), (w, 0.2), (h, 0.1), (g, 9.81)];
    for row in states("chaos_frstar") {
        let (q, u, ud) = (nums(&row["q"]), nums(&row["u"]), nums(&row["ud"]));
        let mut values: Vec<(Expr, f64)> = constants.to_vec();
        values.extend([(theta, q[0]), (phi, q[1]), (omega, u[0]), (alpha, u[1])]);
        values.extend([(omega.dt(), ud[0]), (alpha.dt(), ud[1])]);
        for (key, got) in [("fr", &fr), ("frstar", &frstar)] {
            for (k, e) in nums(&row[key]).iter().enumerate() {
                close(got[k].evalf(&values).unwrap(), *e, &format!("{key}[{k}]"));
            }
        }
    }
    for e in &frstar {
        assert!(!e.free_symbols().contains(&g), "frstar depends on g: {e}");
    }
}

rudy::model! {
    /// A bob on a rod of length `l` in Cartesian coordinates (the README's).
    pub struct CartesianRod;
    constants { m, l, g }
    coordinates { x; dependent y }
    speeds { u; dependent v }
    kinematics { x.dt() == u; y.dt() == v }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P = O.locatenew(x * N.x + y * N.y);
    P.set_vel(N, u * N.x + v * N.y);
    Particle::new(P, m);
    gravity(-g * N.y);
    constraints {
        configuration: x.powi(2) + y.powi(2) == l.powi(2);
        velocity: x * u + y * v == 0;
    }
}

#[test]
fn a_run_started_off_its_constraints_is_an_error_unless_completed() {
    // |r| = 1 with l = 0.7: the issue's case.
    let p = CartesianRodConstants { m: 1.0, l: 0.7, g: 9.81 };
    let x0 = CartesianRodState { x: 0.6, y: -0.8, u: 0.0, v: 0.0 };
    let err = Simulation::new(CartesianRod, p, x0).times(linspace(0.0, 0.1, 3)).run().err().unwrap();
    match &err {
        SimError::InitialConstraint { constraint, residual } => {
            assert_eq!(constraint, "x.powi(2) + y.powi(2) == l.powi(2)");
            // x^2 + y^2 - l^2 = 1 - 0.49.
            assert!((residual - 0.51).abs() < 1e-12, "{residual}");
        }
        other => panic!("{other}"),
    }
    assert!(err.to_string().contains(".complete_initial_state()"), "{err}");
    // On the position constraint but moving off the velocity one.
    let moving = CartesianRodState { x: 0.42, y: -0.56, u: 1.0, v: 0.0 };
    match Simulation::new(CartesianRod, p, moving).times(linspace(0.0, 0.1, 3)).run().err().unwrap() {
        SimError::InitialConstraint { constraint, residual } => {
            assert_eq!(constraint, "x * u + y * v == 0");
            assert!((residual - 0.42).abs() < 1e-12, "{residual}");
        }
        other => panic!("{other}"),
    }
    // Asked to, the run solves y from x (Newton from y = -0.8) and v from u.
    let run = Simulation::new(CartesianRod, p, x0).complete_initial_state().times(linspace(0.0, 0.1, 3)).run().unwrap();
    let first = run.state(0);
    assert!((first.y + (0.49f64 - 0.36).sqrt()).abs() < 1e-12, "{first:?}");
    assert!((first.x * first.u + first.y * first.v).abs() < 1e-12);
    assert_eq!(CartesianRod::CONSTRAINT_NAMES, ["x.powi(2) + y.powi(2) == l.powi(2)", "x * u + y * v == 0"]);
}

#[test]
fn a_constant_that_is_not_finite_is_an_error_naming_it() {
    let p = CartesianRodConstants { m: 1.0, l: 0.7, g: f64::NAN };
    let x: [f64; 4] = CartesianRodState { x: 0.0, y: -0.7, u: 0.0, v: 0.0 }.into();
    let r = CartesianRodSpecifieds {};
    let e = CartesianRod::rhs_checked(0.0, &x, &r, &p).unwrap_err();
    assert!(matches!(e, RhsError::NonFinite { input: rudy::Input::Constant(q), .. } if q.name == "g" && q.index == 2));
    assert_eq!(e.to_string(), "the constant `g` is NaN: every input must be finite");
    let err = Simulation::new(CartesianRod, p, x.into()).times(linspace(0.0, 1.0, 3)).run().err().unwrap();
    assert!(
        matches!(err, SimError::Rhs { t: 0.0, error: RhsError::NonFinite { input, .. } } if input == rudy::Input::Constant(rudy::Quantity { index: 2, name: "g" })),
        "{err:?}"
    );
    let infinite = CartesianRodConstants { m: f64::INFINITY, ..p };
    assert_eq!(
        CartesianRod::rhs_checked(0.0, &x, &r, &infinite).unwrap_err().to_string(),
        "the constant `m` is inf: every input must be finite"
    );
    // A NaN state or time likewise, before any constant.
    let bad = [0.0, f64::NAN, 0.0, 0.0];
    assert_eq!(
        CartesianRod::rhs_checked(0.0, &bad, &r, &p).unwrap_err().to_string(),
        "the state `y` is NaN: every input must be finite"
    );
    assert!(matches!(
        CartesianRod::rhs_checked(f64::NAN, &x, &r, &p),
        Err(RhsError::NonFinite { input: rudy::Input::Time, .. })
    ));
}

rudy::model! {
    /// A spherical pendulum on body-fixed z-x angles: hanging straight down
    /// (q2 = 0) the first angle turns the bob about its own rod, which moves
    /// no mass, so the mass matrix is singular there.
    pub struct Spherical;
    constants { m, l, g }
    coordinates { q1, q2 }
    speeds { u1, u2 }
    kinematics { q1.dt() == u1; q2.dt() == u2 }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q1, N.z);
    let B = A.orientnew_axis(q2, A.x);
    let O = Point::fixed_in(N);
    let P = O.locatenew(-l * B.z);
    P.v2pt_theory(O, N, B);
    Particle::new(P, m);
    gravity(-g * N.z);
}

#[test]
fn a_singular_mass_matrix_names_its_speed() {
    let p = SphericalConstants { m: 1.0, l: 1.0, g: 9.81 };
    let r = SphericalSpecifieds {};
    // Away from the axis the mass matrix is diag(m l^2 sin^2 q2, m l^2).
    let dx = Spherical::rhs(0.0, &[0.0, 0.5, 0.0, 0.0], &r, &p).unwrap();
    assert!((dx[3] + 9.81 * 0.5f64.sin()).abs() < 1e-12, "{dx:?}");
    let e = Spherical::rhs(0.0, &[0.3, 0.0, 0.1, 0.2], &r, &p).unwrap_err();
    assert!(matches!(e, RhsError::SingularMassMatrix { speed } if speed.name == "u1" && speed.index == 0), "{e:?}");
    assert!(e.to_string().starts_with("the mass matrix is singular: no pivot for the speed `u1`"), "{e}");
    let err =
        Simulation::new(Spherical, p, [0.3, 0.0, 0.1, 0.2].into()).times(linspace(0.0, 1.0, 3)).run().err().unwrap();
    assert!(err.to_string().starts_with("at t = 0: the mass matrix is singular: no pivot for the speed `u1`"), "{err}");
}

#[test]
fn sympys_kane5_disc_in_the_symbolic_library_matches_sympy() {
    use sym::*;
    reset();
    let [q1, q2, q3, q4, q5] = dynamicsymbols(["q1", "q2", "q3", "q4", "q5"]);
    let [u1, u2, u3, u4, u5] = dynamicsymbols(["u1", "u2", "u3", "u4", "u5"]);
    let [g, r, m] = symbols(["g", "r", "m"]);
    let ground = ReferenceFrame::new("ground");
    let disc = ReferenceFrame::new("disk");
    let int_frame = ReferenceFrame::new("int_frame");
    int_frame.orient_body_fixed(&ground, [q1, q2, Expr::from(0)], [2, 0, 1]).unwrap();
    disc.orient_axis(&int_frame, q3, &int_frame.y()).unwrap();
    let g_w_d = disc.ang_vel_in(&ground).unwrap();
    disc.set_ang_vel(&ground, u1 * disc.x() + u2 * disc.y() + u3 * disc.z());
    let origin = Point::new("ground_masscenter");
    origin.set_vel(&ground, Vector::zero()).unwrap();
    let cp = origin.locatenew("contact_point", q4 * ground.x() + q5 * ground.y());
    cp.set_vel(&ground, u4 * ground.x() + u5 * ground.y()).unwrap();
    let mc = cp.locatenew("disk_masscenter", r * int_frame.z());
    let w = disc.ang_vel_in(&ground).unwrap();
    mc.set_vel(&ground, w.cross(&mc.pos_from(&cp).unwrap()).unwrap()).unwrap();
    let kd = [
        g_w_d.dot(&disc.x()).unwrap() - u1,
        g_w_d.dot(&disc.y()).unwrap() - u2,
        g_w_d.dot(&disc.z()).unwrap() - u3,
        q4.dt() - u4,
        q5.dt() - u5,
    ];
    let v0 =
        &cp.vel(&ground).unwrap() + &disc.ang_vel_in(&int_frame).unwrap().cross(&cp.pos_from(&mc).unwrap()).unwrap();
    let fnh = [v0.dot(&ground.x()).unwrap(), v0.dot(&ground.y()).unwrap()];
    let zero = Expr::from(0);
    let moments = [m * r.powi(2) / 4, m * r.powi(2) / 2, m * r.powi(2) / 4];
    let body = Body::RigidBody {
        name: "disk".into(),
        point: mc,
        frame: disc,
        mass: m,
        inertia: inertia(&disc, moments, [zero; 3]),
    };
    let mut kane = KanesMethod::new(&ground, &[q1, q2, q3, q4, q5], &[u1, u2, u3], &kd)
        .unwrap()
        .dependent_speeds(&[u4, u5], &fnh)
        .unwrap();
    let (_, frstar) = kane.kanes_equations(&[body], &[Load::Force(mc, -m * g * ground.z())]).unwrap();
    assert!(frstar.iter().all(|e| !e.free_symbols().contains(&g)), "frstar holds gravity");
    let (mm, ff) = (kane.mass_matrix_full().unwrap(), kane.forcing_full().unwrap());
    for row in states("kane5_disc") {
        let (q, u) = (nums(&row["q"]), nums(&row["u"]));
        let mut values: Vec<(Expr, f64)> = vec![(g, 9.81), (r, 0.26), (m, 3.43)];
        values.extend([q1, q2, q3, q4, q5].into_iter().zip(q.iter().copied()));
        values.extend([u1, u2, u3, u4, u5].into_iter().zip(u.iter().copied()));
        let a = rudy::nalgebra::DMatrix::from_fn(10, 10, |i, j| mm[i][j].evalf(&values).unwrap());
        let b = rudy::nalgebra::DVector::from_fn(10, |i, _| ff[i].evalf(&values).unwrap());
        let xd = a.lu().solve(&b).expect("SymPy's matrices are regular here");
        for (i, e) in nums(&row["xd"]).iter().enumerate() {
            assert!((xd[i] - e).abs() <= 1e-10 * e.abs().max(1.0), "x'[{i}]: rudy {} vs SymPy {e}", xd[i]);
        }
    }
}
