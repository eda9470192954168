//! The model language reference (`src/language.md`, the documentation of
//! `rudy::model!`) checked: its examples are the lines of these seven
//! models, each against a closed form worked out in its comment, and every
//! builtin of the macro's table (`dyn-macros/src/validate/builtins.rs`) has
//! an entry in the reference.
//!
//! Between them the models use 92 of the 94 builtins; `RigidBody::from_surface`
//! and `RigidBody::from_solid` are `tests/all/shapes.rs`'s (whose models the
//! reference quotes).

use approx::relative_eq;
use rudy::Shape;

fn close(got: f64, want: f64, what: &str) {
    assert!(relative_eq!(got, want, epsilon = 1e-12, max_relative = 1e-12), "{what}: {got:e}, want {want:e}");
}

rudy::model! {
    /// A point mass on a massless rod of length `l`, hanging straight down
    /// at `q = 0`; its energy, kinematics and a few functions as outputs.
    pub struct RefPendulum;
    constants {
        /// the bob's mass [kg]
        m,
        /// the rod's length [m]
        l,
        /// gravity [m/s^2]
        g,
    }
    coordinates { q }
    speeds { u }
    kinematics { q.dt() == u }

    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q, N.z);
    let O = Point::fixed_in(N);
    let P = O.locatenew(-l * A.y());
    P.v2pt_theory(O, N, A);
    let bob = Particle::new("bob", P, m);
    gravity(-g * N.y);

    outputs {
        energy = kinetic_energy(N) + potential_energy(O);
        position = P.pos_from(O).express(N);
        along = express(P.pos_from(O).dt(N), A).dot(A.x);
        speed = P.vel(N).magnitude() + magnitude(P.vel(N));
        tangential = P.acc(N).dot(A.x);
        centripetal = P.a2pt_theory(O, N, A).dot(A.y);
        alpha = A.ang_acc_in(N).dot(N.z);
        omega = A.ang_vel_in(N).dot(N.z());
        rate = u.dt();
        down = dot(P.pos_from(O).normalize(), N.y) + normalize(P.pos_from(O)).dot(N.y);
        lever = cross(N.x, A.x).dot(N.z) + N.x.cross(A.x).dot(N.z);
        trig = sin(q) + q.sin() + cos(q) + q.cos() + tan(q) + q.tan();
        inverse = asin(q) + q.asin() + acos(q) + q.acos() + atan(q) + q.atan() + atan2(q, l) + q.atan2(l);
        growth = exp(q) + q.exp() + ln(l) + l.ln();
        roots = sqrt(l) + l.sqrt() + l.powf(1.5) + q.powi(3);
        steps = abs(-q) + (-q).abs() + sign(-q) + q.sign() + signum(q) + (-q).signum() + heaviside(q) + (-q).heaviside();
        clock = pi * t;
    }

    visuals {
        origin(O);
        Sphere::new("bob", 0.05).color("red").at(A, P);
        Cylinder::new("rod", l, 0.01).material("metal").at(A, O.locatenew(-l / 2 * A.y));
        Sphere::new(0.02).on(bob);
        PointLight::new("lamp").at(N, O);
    }
}

/// l q'' = -g sin q; T + V = m l^2 u^2 / 2 - m g l cos q; the bob at
/// (l sin q, -l cos q); its acceleration l q'' along A.x and l u^2 toward O.
#[test]
fn pendulum_and_its_outputs() {
    let c = RefPendulumConstants { m: 1.5, l: 0.8, g: 9.81 };
    let (q, u): (f64, f64) = (0.3, -1.3);
    let r = RefPendulumSpecifieds {};
    let dx = RefPendulum::rhs(0.0, &[q, u], &r, &c).unwrap();
    let qdd = -c.g / c.l * q.sin();
    close(dx[0], u, "q'");
    close(dx[1], qdd, "q''");
    assert_eq!(RefPendulum::STATE_NAMES, ["q", "u"]);
    assert_eq!(RefPendulum::CONSTANT_NAMES, ["m", "l", "g"]);

    let t = 0.25;
    let out = RefPendulum::outputs(t, &[q, u], &r, &c);
    let names = RefPendulum::OUTPUT_NAMES;
    let get = |name: &str| out[names.iter().position(|n| *n == name).unwrap()];
    close(get("energy"), c.m * c.l * c.l * u * u / 2.0 - c.m * c.g * c.l * q.cos(), "energy");
    close(get("position_x"), c.l * q.sin(), "x");
    close(get("position_y"), -c.l * q.cos(), "y");
    close(get("position_z"), 0.0, "z");
    close(get("along"), c.l * u, "along");
    close(get("speed"), 2.0 * c.l * u.abs(), "speed");
    close(get("tangential"), c.l * qdd, "tangential");
    close(get("centripetal"), c.l * u * u, "centripetal");
    close(get("alpha"), qdd, "alpha");
    close(get("omega"), u, "omega");
    close(get("rate"), qdd, "u'");
    close(get("down"), -2.0 * q.cos(), "down");
    close(get("lever"), 2.0 * q.sin(), "lever");
    close(get("trig"), 2.0 * (q.sin() + q.cos() + q.tan()), "trig");
    close(get("inverse"), 2.0 * (q.asin() + q.acos() + q.atan() + q.atan2(c.l)), "inverse");
    close(get("growth"), 2.0 * (q.exp() + c.l.ln()), "growth");
    close(get("roots"), 2.0 * c.l.sqrt() + c.l.powf(1.5) + q.powi(3), "roots");
    // |q| twice, sign -1 + 1 + 1 - 1, Heaviside 1 + 0.
    close(get("steps"), 2.0 * q + 1.0, "steps");
    close(get("clock"), std::f64::consts::PI * t, "clock");

    let names: Vec<_> = RefPendulum::VISUALS.iter().map(|v| (v.name, v.shape, v.color, v.material)).collect();
    assert_eq!(
        names,
        [
            ("bob", Shape::Sphere, "red", "default"),
            ("rod", Shape::Cylinder, "grey", "metal"),
            ("sphere2", Shape::Sphere, "grey", "default"),
            ("lamp", Shape::PointLight, "white", "default"),
        ]
    );
    let dims = RefPendulum::visual_dimensions(&c);
    assert_eq!(dims[1], [0.8, 0.01, 0.0]);
    // Column-major 4x4 poses from O: the bob's translation.
    let poses = RefPendulum::visual_transforms(&[q, u], &r, &c);
    let near =
        |got: f32, want: f64, what: &str| assert!((f64::from(got) - want).abs() < 1e-6, "{what}: {got}, want {want}");
    near(poses[0][12], c.l * q.sin(), "bob's pose x");
    near(poses[0][13], -c.l * q.cos(), "bob's pose y");
    near(poses[1][13], -c.l / 2.0 * q.cos(), "rod's pose y");
}

rudy::model! {
    /// `n` blocks on a line, each tied to the one before by a spring (the
    /// first to the wall), a force `F` on the last; lists and branches built
    /// at compile time.
    #[no_jacobian]
    pub struct RefChain;
    const n = 2;
    const damped = false;
    constants { m[n], k[n] }
    if damped {
        constants { c }
    }
    coordinates { x[n] }
    speeds { v[n] }
    specified { F }
    for i in 0..n {
        kinematics { x[i].dt() == v[i] }
    }

    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let mut blocks = Vec::new();
    let mut points = [O; n];
    for i in 0..n {
        let P = O.locatenew(x[i] * N.x);
        P.set_vel(N, v[i] * N.x);
        blocks.push(Particle::new(P, m[i]));
        points[i] = P;
        visual(Cube::new(0.1).at(N, P));
    }
    for i in 0..n {
        let stretch = if i > 0 { x[i] - x[i - 1] } else { x[i] };
        load(blocks[i], -k[i] * stretch * N.x);
        if i > 0 && (n > 1 || damped) {
            load(points[i - 1], k[i] * stretch * N.x);
        }
        if damped {
            load(points[i], -c * v[i] * N.x);
        }
    }
    load(points[blocks.len() - 1], F * N.x);
}

/// m0 x0'' = -k0 x0 + k1 (x1 - x0), m1 x1'' = -k1 (x1 - x0) + F.
#[test]
fn chain_built_in_loops() {
    let c = RefChainConstants { m: [1.5, 0.5], k: [10.0, 4.0] };
    let r = RefChainSpecifieds { F: 0.7 };
    let x = [0.1, 0.3, -0.2, 0.4];
    let dx = RefChain::rhs(0.0, &x, &r, &c).unwrap();
    assert_eq!(RefChain::STATE_NAMES, ["x0", "x1", "v0", "v1"]);
    assert_eq!(RefChain::CONSTANT_NAMES, ["m0", "m1", "k0", "k1"]);
    close(dx[0], x[2], "x0'");
    close(dx[1], x[3], "x1'");
    close(dx[2], (-c.k[0] * x[0] + c.k[1] * (x[1] - x[0])) / c.m[0], "x0''");
    close(dx[3], (-c.k[1] * (x[1] - x[0]) + r.F) / c.m[1], "x1''");
    assert_eq!(RefChain::VISUALS.map(|v| v.name), ["cube0", "cube1"]);
}

rudy::model! {
    /// A mass on a spring given by its Lagrangian alone: no frame, no bodies.
    pub struct RefOscillator;
    constants { m, k }
    coordinates { q }
    speeds { u }
    kinematics { q.dt() == u }
    lagrangian(m * u.powi(2) / 2 - k * q.powi(2) / 2);
}

/// m q'' = -k q.
#[test]
fn oscillator_by_its_lagrangian() {
    let c = RefOscillatorConstants { m: 2.0, k: 5.0 };
    let dx = RefOscillator::rhs(0.0, &[0.3, 0.1], &RefOscillatorSpecifieds {}, &c).unwrap();
    assert_eq!(RefOscillator::METHOD, "lagrange");
    close(dx[0], 0.1, "q'");
    close(dx[1], -c.k / c.m * 0.3, "q''");
}

rudy::model! {
    /// A bob at (x, y) held at `l` from O: a dependent coordinate and speed,
    /// both kinds of constraint, and the rod's multiplier as an output.
    pub struct RefCartesian;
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
    outputs { lam = multipliers()[0]; }
}

/// M u' = f - B^T lambda with B = [x, y]: m u' = -lambda x, m v' = -m g -
/// lambda y, and the constraint's second derivative x u' + y v' + u^2 + v^2
/// = 0 gives lambda = m (u^2 + v^2 - g y) / l^2.
#[test]
fn cartesian_pendulum_and_its_multiplier() {
    let c = RefCartesianConstants { m: 1.2, l: 2.0, g: 9.81 };
    let r = RefCartesianSpecifieds {};
    let (x, y, u) = (0.6, -(4.0f64 - 0.36).sqrt(), 0.5);
    let v = -x * u / y;
    let s = [x, y, u, v];
    let lam = c.m * (u * u + v * v - c.g * y) / (c.l * c.l);
    let dx = RefCartesian::rhs(0.0, &s, &r, &c).unwrap();
    close(dx[2], -lam * x / c.m, "u'");
    close(dx[3], -c.g - lam * y / c.m, "v'");
    close(RefCartesian::outputs(0.0, &s, &r, &c)[0], lam, "multipliers()[0]");
    close(RefCartesian::constraint_forces(0.0, &s, &r, &c).unwrap()[0], lam, "constraint_forces");
}

rudy::model! {
    /// The pendulum's pivot force, by auxiliary speeds at the pivot.
    pub struct RefPivot;
    constants { m, l, g }
    coordinates { q }
    speeds { u; auxiliary ua1, ua2 }
    reactions { R1, R2 }
    kinematics { q.dt() == u }

    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q, N.z);
    let O = Point::new();
    O.set_vel(N, ua1 * A.x + ua2 * A.y);
    let P = O.locatenew(l * A.x);
    P.v2pt_theory(O, N, A);
    Particle::new(P, m);
    gravity(g * N.x);
    load(O, R1 * A.x + R2 * A.y);
    outputs { tension = -R1; }
}

/// The rod pulls the bob toward O with m (g cos q + l u^2).
#[test]
fn pivot_force_by_auxiliary_speeds() {
    let c = RefPivotConstants { m: 2.0, l: 0.5, g: 9.81 };
    let (q, u): (f64, f64) = (0.3, 1.5);
    let tension = c.m * (c.g * q.cos() + c.l * u * u);
    let [r1, r2] = RefPivot::reactions(0.0, &[q, u], &RefPivotSpecifieds {}, &c).unwrap();
    assert_eq!(RefPivot::REACTION_NAMES, ["R1", "R2"]);
    close(r1, -tension, "R1");
    close(r2, 0.0, "R2");
    close(RefPivot::outputs(0.0, &[q, u], &RefPivotSpecifieds {}, &c)[0], tension, "tension");
}

rudy::model! {
    /// A uniform rod (its inertia integrated from its shape) on a hinge, a
    /// disc at its tip (inertia given about the hinge) and a rotor spinning
    /// in the rod about the hinge's axis; a torque `T` on the rod. The other
    /// frames are the rod's orientation written every other way.
    #[method(kane)]
    pub struct RefCompound;
    constants { m, l, m2, j2, J, g }
    coordinates { q, p }
    speeds { u, w }
    specified { T }
    kinematics { q.dt() == u; p.dt() == w }

    let N = ReferenceFrame::newtonian();
    let B = ReferenceFrame::new();
    B.orient_axis(N, q, N.z);
    let O = Point::fixed_in(N);
    RigidBody::from_curve("rod", B, m, O, |s| (-s * B.y, [(s, 0, l)]));
    let E = Point::new();
    E.set_pos(O, -l * B.y);
    E.set_vel(B, 0);
    E.v1pt_theory(O, N, B);
    let about_o = inertia_of_point_mass(m2, E.pos_from(O), B) + inertia(B, 0, 0, j2, 0, 0, 0);
    RigidBody::new("disc", E, B, m2, (about_o, O));
    let R = B.orientnew_axis(p, B.z);
    Rotor::new(E, R, J, B.z);
    gravity(-g * N.y);
    load(B, T * N.z);

    let C1 = N.orientnew_body(q, 0, 0, "zxz");
    let C2 = N.orientnew_body_fixed((0, 0, q), "xyz");
    let C3 = N.orientnew_space(q, 0, 0, "ZXY");
    let C4 = N.orientnew_space_fixed(0, 0, q, "313");
    let C5 = N.orientnew_quaternion(cos(q / 2), 0, 0, sin(q / 2));
    let C6 = N.orientnew_dcm([[cos(q), -sin(q), 0], [sin(q), cos(q), 0], [0, 0, 1]]);
    let C7 = N.orientnew_explicit([[cos(q), -sin(q), 0], [sin(q), cos(q), 0], [0, 0, 1]]);
    let D1 = ReferenceFrame::new();
    D1.orient_body_fixed(N, q, 0, 0, "zyx");
    let D2 = ReferenceFrame::new();
    D2.orient_space_fixed(N, 0, 0, q, "xyz");
    let D3 = ReferenceFrame::new();
    D3.orient_quaternion(N, cos(q / 2), 0, 0, sin(q / 2));
    D3.set_ang_vel(N, 3 * u * N.z);
    let D4 = ReferenceFrame::new();
    D4.orient_explicit(N, [[cos(q), -sin(q), 0], [sin(q), cos(q), 0], [0, 0, 1]]);

    outputs {
        orientations = C1.x.dot(N.y) + C2.x.dot(N.y) + C3.x.dot(N.y) + C4.x.dot(N.y) + C5.x.dot(N.y)
            + C6.x.dot(N.y) + C7.x.dot(N.y) + D1.x.dot(N.y) + D2.x.dot(N.y) + D3.x.dot(N.y) + D4.x.dot(N.y);
        spins = C5.ang_vel_in(N).dot(N.z) + C6.ang_vel_in(N).dot(N.z) + D3.ang_vel_in(N).dot(N.z);
        i_tip = B.z.dot(about_o).dot(B.z) + inertia(B, 1, 2, 3, 0, 0, 0).dot(B.z).dot(B.z);
        tip = E.a1pt_theory(O, N, B).dot(B.x);
    }
}

/// I q'' = T - (m l / 2 + m2 l) g sin q with I = m l^2 / 3 + m2 l^2 + j2 (the
/// rotor's angular momentum J (u + w) about N.z is conserved, so p'' = -q''
/// and the rotor adds nothing to the rod's equation).
#[test]
fn compound_pendulum_rotor_and_orientations() {
    let c = RefCompoundConstants { m: 1.5, l: 0.8, m2: 0.4, j2: 0.05, J: 0.02, g: 9.81 };
    let r = RefCompoundSpecifieds { T: 0.3 };
    let (q, p, u, w): (f64, f64, f64, f64) = (0.4, 0.1, -0.7, 2.0);
    let dx = RefCompound::rhs(0.0, &[q, p, u, w], &r, &c).unwrap();
    let i = c.m * c.l * c.l / 3.0 + c.m2 * c.l * c.l + c.j2;
    let qdd = (r.T - (c.m * c.l / 2.0 + c.m2 * c.l) * c.g * q.sin()) / i;
    close(dx[2], qdd, "q''");
    close(dx[3], -qdd, "p''");
    let out = RefCompound::outputs(0.0, &[q, p, u, w], &r, &c);
    close(out[0], 11.0 * q.sin(), "eleven orientations");
    close(out[1], 5.0 * u, "angular velocities");
    close(out[2], c.m2 * c.l * c.l + c.j2 + 3.0, "inertias");
    close(out[3], c.l * qdd, "tip acceleration");
}

rudy::model! {
    /// A particle of variable mass `m(t)` ejecting its material backwards
    /// at speed `c` relative to it.
    pub struct RefRocket;
    constants { c }
    coordinates { x }
    speeds { v }
    specified { m; rates m }
    kinematics { x.dt() == v }

    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P = O.locatenew(x * N.x);
    P.set_vel(N, v * N.x);
    Particle::new(P, m);
    thrust(P, -c * N.x);
}

/// m v' = -c m' (Tsiolkovsky's equation).
#[test]
fn rocket_by_its_thrust() {
    let c = RefRocketConstants { c: 300.0 };
    let r = RefRocketSpecifieds { m: 2.0, m_dt: -0.1 };
    assert_eq!(RefRocket::SPECIFIED_NAMES, ["m", "m_dt"]);
    let dx = RefRocket::rhs(0.0, &[0.0, 1.0], &r, &c).unwrap();
    close(dx[1], -c.c * r.m_dt / r.m, "v'");
}

/// Every builtin of the macro's table has an entry in the reference: a
/// `####` heading holding the call as the reference writes it, on a
/// receiver named as its kind's (`sin(`, `N.orientnew_axis(`, `P.vel(`,
/// `v.dot(`, `x.powi(`, `I.dot(`, `list.push(`). The table is read from the
/// macro's source (skipped where the source is not beside this crate, as in
/// a published package).
#[test]
fn every_builtin_is_in_the_reference() {
    let root = env!("CARGO_MANIFEST_DIR");
    let Ok(source) = std::fs::read_to_string(format!("{root}/dyn-macros/src/validate/builtins.rs")) else { return };
    let reference = include_str!("../../src/language.md");
    let headings: Vec<&str> = reference.lines().filter(|l| l.starts_with("#### ")).collect();
    let start = source.find("pub static BUILTINS").unwrap();
    let table = &source[start..start + source[start..].find("\n];").unwrap()];
    let mut count = 0;
    let mut missing = Vec::new();
    for entry in table.split("On::").skip(1) {
        let (kind, rest) = entry.split_once(',').unwrap();
        let name = rest.split('"').nth(1).unwrap();
        let receivers: &[&str] = match kind {
            "Constructor" | "Function" => &[""],
            "Frame" => &["A.", "B.", "N."],
            "Point" => &["P.", "O.", "E."],
            "Vector" => &["v."],
            "Scalar" => &["x.", "y."],
            "Dyadic" => &["I."],
            "Array" => &["list."],
            other => panic!("a new kind of receiver, `On::{other}`: give it a name here and in the reference"),
        };
        // A frame's unit vectors are fields: `A.x`.
        let open = if kind == "Frame" && ["x", "y", "z"].contains(&name) { "" } else { "(" };
        let calls: Vec<String> = receivers.iter().map(|r| format!("`{r}{name}{open}")).collect();
        count += 1;
        if !headings.iter().any(|h| calls.iter().any(|c| h.contains(c.as_str()))) {
            missing.push(calls[0].clone());
        }
    }
    assert_eq!(count, 94, "BUILTINS changed: update the reference (src/language.md) and this count");
    assert!(missing.is_empty(), "builtins without an entry in src/language.md: {missing:?}");
}
