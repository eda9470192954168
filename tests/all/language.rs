//! The model language as the seed writes its models: the 3D n-body pendulum
//! of section 1.20 built with lists, conditions and kinematics in loops
//! (against SymPy at the seed's own initial state, where the relative angles
//! are exactly zero), `pydy.models`' options, massless bodies, rates of
//! specified inputs, models of kinematics alone, velocity constraints from
//! configuration constraints, and the kinematics' singularities. Expected
//! values come from SymPy/PyDy (`tests/reference/make_reference.py`) or from
//! closed forms worked out in the comments.

use crate::models::nbody_seed::{seed_constants, seed_initial_state, NBodyPendulum, NBodyPendulumState};
use crate::models::*;
use crate::reference::{nums, plain, reference, reorder};
use approx::relative_eq;
use rudy::{Method, Simulation};
use serde_json::Value;

pub(crate) fn close(got: f64, want: f64, tol: f64, what: &str) {
    assert!(relative_eq!(got, want, epsilon = tol, max_relative = tol), "{what}: rudy {got:e}, SymPy {want:e}");
}

/// The reference's names with `rename` applied (`T1` -> `T0`: PyDy counts
/// some arrays from 1), as a JSON list for `reorder`.
pub(crate) fn renamed(names: &Value, rename: &[(&str, &str)]) -> Value {
    let list = names.as_array().unwrap().iter().map(|n| {
        let n = plain(n.as_str().unwrap());
        let ours = rename.iter().find(|(theirs, _)| *theirs == n).map_or(n.clone(), |(_, o)| o.to_string());
        Value::String(ours)
    });
    Value::Array(list.collect())
}

/// rhs against a reference file's sample points, every quantity matched by
/// name (the state order may differ from SymPy's).
macro_rules! rhs_by_name {
    ($model:ident, $params:ident, $state:ident, $inputs:ident, $file:expr, $rename:expr) => {{
        let r = reference($file);
        let (states, constants) = (&r["states"], &r["constants"]);
        let specifieds = renamed(&r["specifieds"], $rename);
        for (k, pt) in r["points"].as_array().unwrap().iter().enumerate() {
            let x: [f64; $state::LEN] = reorder(states, &nums(&pt["state"]), &$state::NAMES).try_into().unwrap();
            let p =
                $params::from_array(&reorder(constants, &nums(&pt["constants"]), &$params::NAMES).try_into().unwrap());
            let inputs = $inputs::from_array(
                &reorder(&specifieds, &nums(&pt["specifieds"]), &$inputs::NAMES).try_into().unwrap(),
            );
            let want = reorder(states, &nums(&pt["rhs"]), &$state::NAMES);
            let got = $model::rhs(0.0, &x, &inputs, &p).unwrap();
            for i in 0..$state::LEN {
                close(got[i], want[i], 1e-12, &format!("{} point {k}: {}'", $file, $state::NAMES[i]));
            }
        }
    }};
}

pub(crate) use rhs_by_name;

#[test]
fn the_seeds_n_body_pendulum_at_its_initial_state() {
    let r = reference("nbody_seed3.json");
    let seed = &r["seed_initial_state"];
    let order = &seed["order"];
    // The reference's initial state is the seed's own list.
    let x = seed_initial_state().to_array();
    assert_eq!(reorder(order, &nums(&seed["state"]), &NBodyPendulumState::NAMES), x.to_vec());
    let want = reorder(order, &nums(&seed["rhs"]), &NBodyPendulumState::NAMES);
    let c = seed_constants();
    let energies = [("kinetic", "kinetic_energy"), ("potential", "potential_energy"), ("spring", "spring_energy")];
    // The example, and the library family: the same model.
    let example = NBodyPendulum::rhs(0.0, &x, &Default::default(), &c).unwrap();
    let family_constants = Seed3Constants::from_array(&c.to_array());
    let family = Seed3::rhs(0.0, &x, &Default::default(), &family_constants).unwrap();
    for i in 0..18 {
        let name = NBodyPendulumState::NAMES[i];
        close(example[i], want[i], 1e-12, &format!("example {name}'"));
        close(family[i], want[i], 1e-12, &format!("family {name}'"));
    }
    let out = NBodyPendulum::outputs(0.0, &x, &Default::default(), &c);
    for (ours, theirs) in energies {
        let k = NBodyPendulum::OUTPUT_NAMES.iter().position(|n| *n == ours).unwrap();
        close(out[k], crate::reference::num(&seed[theirs]), 1e-12, ours);
    }
}

/// 1e-9 rad on every relative angle: the kinematics near zero keep their
/// accuracy (SymPy at 30 digits).
#[test]
fn the_seeds_n_body_pendulum_near_its_initial_state() {
    let r = reference("nbody_seed3.json");
    let nudged = &r["nudged_state"];
    let order = &r["seed_initial_state"]["order"];
    let x: [f64; 18] = reorder(order, &nums(&nudged["state"]), &NBodyPendulumState::NAMES).try_into().unwrap();
    let want = reorder(order, &nums(&nudged["rhs"]), &NBodyPendulumState::NAMES);
    let got = NBodyPendulum::rhs(0.0, &x, &Default::default(), &seed_constants()).unwrap();
    for i in 0..18 {
        close(got[i], want[i], 1e-12, NBodyPendulumState::NAMES[i]);
    }
}

#[test]
fn the_seeds_n_body_pendulum_at_seeded_states() {
    rhs_by_name!(Seed3, Seed3Constants, Seed3State, Seed3Specifieds, "nbody_seed3.json", &[]);
    // The recursive form (absolute speeds, particles, collision springs)
    // against the same SymPy points.
    rhs_by_name!(
        Seed3Recursive,
        Seed3RecursiveConstants,
        Seed3RecursiveState,
        Seed3RecursiveSpecifieds,
        "nbody_seed3.json",
        &[]
    );
}

/// The seed's run from its initial state to its end time (2 s) against
/// odeint at 1e-12 (good to about 1e-10: DOP853 at 1e-13 agrees to 8e-11).
#[test]
fn the_seeds_n_body_pendulum_simulates_as_sympys() {
    let r = reference("nbody_seed3.json");
    let tr = &r["trajectory"];
    let x0: [f64; 18] = reorder(&r["states"], &nums(&tr["x0"]), &NBodyPendulumState::NAMES).try_into().unwrap();
    assert_eq!(x0, seed_initial_state().to_array());
    let times = nums(&tr["times"]);
    for method in [Method::Radau, Method::Dop853] {
        let traj = Simulation::new(NBodyPendulum, seed_constants(), NBodyPendulumState::from(x0))
            .times(times.clone())
            .method(method)
            .tolerances(1e-12, 1e-12)
            .run()
            .unwrap();
        for (k, row) in tr["states"].as_array().unwrap().iter().enumerate() {
            let want = reorder(&r["states"], &nums(row), &NBodyPendulumState::NAMES);
            for (i, want) in want.iter().enumerate() {
                let what = format!("{method:?} {} at t = {}", NBodyPendulumState::NAMES[i], times[k]);
                close(traj.states()[k][i], *want, 1e-7, &what);
            }
        }
        // No friction: the total energy stays (the seed's Radau at its
        // default tolerances kept it to 0.04 %).
        let energy = traj.column("energy").unwrap();
        let drift = energy.iter().map(|e| (e - energy[0]).abs()).fold(0.0, f64::max) / energy[0];
        assert!(drift < 1e-8, "{method:?}: energy drift {drift:e}");
    }
}

/// `pydy.models.n_link_pendulum_on_cart(2, cart_force=True,
/// joint_torques=True)` and `multi_mass_spring_damper(2, apply_gravity=True,
/// apply_external_forces=True)`.
#[test]
fn the_pydy_models_options() {
    rhs_by_name!(
        Cart2Options,
        Cart2OptionsConstants,
        Cart2OptionsState,
        Cart2OptionsSpecifieds,
        "pend2_options.json",
        &[("T1", "T0"), ("T2", "T1")]
    );
    rhs_by_name!(
        Springs2Options,
        Springs2OptionsConstants,
        Springs2OptionsState,
        Springs2OptionsSpecifieds,
        "mmsd2_options.json",
        &[]
    );
}

/// Constants in PyDy's order: the seed's codegen example (1.4.3) evaluates
/// `rhs([1, 2], p = [m, c, k] = [1, 2, 3])` to `[2, -7]`.
#[test]
fn the_mass_spring_damper_takes_pydys_constant_order() {
    assert_eq!(Springs1Constants::NAMES, ["m0", "c0", "k0"]);
    let p = Springs1Constants::from_array(&[1.0, 2.0, 3.0]);
    assert_eq!(Springs1::rhs(0.0, &[1.0, 2.0], &Default::default(), &p).unwrap(), [2.0, -7.0]);
}

rudy::model! {
    /// A pendulum carrying a massless rotor (a gyrostat's wheel: spin
    /// inertia `J`, no mass) that turns freely about the pendulum's axis.
    pub struct Gyrostat;
    constants { m, l, g, J }
    coordinates { theta, phi }
    speeds { w, s }
    kinematics { theta.dt() == w; phi.dt() == s }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(theta, N.z);
    A.set_ang_vel(N, w * N.z);
    let O = Point::fixed_in(N);
    let P = O.locatenew(l * A.x);
    P.v2pt_theory(O, N, A);
    Particle::new(P, m);
    let B = A.orientnew_axis(phi, A.z);
    B.set_ang_vel(A, s * A.z);
    RigidBody::new("rotor", P, B, 0, inertia(B, 0, 0, J));
    gravity(-g * N.y);
}

/// Lagrange by hand: T = m l^2 w^2 / 2 + J (w + s)^2 / 2, V = m g l sin
/// theta, so (m l^2 + J) w' + J s' = -m g l cos theta and J (w' + s') = 0:
/// w' = -g cos(theta) / l and s' = -w', whatever J.
#[test]
fn a_massless_rotor_adds_only_its_inertia() {
    for (theta, j) in [(0.3, 0.05), (-1.2, 2.0)] {
        let p = GyrostatConstants { m: 1.5, l: 0.8, g: 9.81, J: j };
        let dx = Gyrostat::rhs(0.0, &[theta, 0.4, 0.7, -3.0], &Default::default(), &p).unwrap();
        let w_dot = -9.81 * f64::cos(theta) / 0.8;
        for (got, want) in dx.iter().zip([0.7, -3.0, w_dot, -w_dot]) {
            close(*got, want, 1e-13, "gyrostat");
        }
    }
}

rudy::model! {
    /// A rocket on a line: its mass `m` a given function of time, its rate
    /// given with it; the exhaust leaves at `c` backwards, a thrust
    /// `-c m'` (m' < 0 while it burns).
    pub struct Rocket;
    constants { c }
    specified { m; rates m }
    coordinates { x }
    speeds { v }
    kinematics { x.dt() == v }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P = O.locatenew(x * N.x);
    P.set_vel(N, v * N.x);
    Particle::new(P, m);
    load(P, -c * m.dt() * N.x);
}

/// Tsiolkovsky: with m = m0 - b t, v(t) = v0 + c ln(m0 / m(t)) and
/// x(t) = x0 + v0 t + c t ln m0 - c/b [m0 (ln m0 - 1) - m (ln m - 1)].
#[test]
fn a_rate_of_a_specified_input_is_given_with_it() {
    assert_eq!(RocketSpecifieds::NAMES, ["m", "m_dt"]);
    let (m0, b, c, v0) = (10.0, 1.5, 300.0, 2.0);
    let mass = |t: f64| RocketSpecifieds { m: m0 - b * t, m_dt: -b };
    let exact = |t: f64| {
        let m: f64 = m0 - b * t;
        let x = v0 * t + c * t * m0.ln() - c / b * (m0 * (m0.ln() - 1.0) - m * (m.ln() - 1.0));
        [x, v0 + c * (m0 / m).ln()]
    };
    let dx = Rocket::rhs(0.0, &[0.0, v0], &mass(0.0), &RocketConstants { c }).unwrap();
    close(dx[1], c * b / m0, 1e-14, "thrust / mass");
    let times = rudy::linspace(0.0, 4.0, 9);
    let by_closure = Simulation::new(Rocket, RocketConstants { c }, RocketState { x: 0.0, v: v0 })
        .specifieds_fn(move |t, _| mass(t))
        .times(times.clone())
        .tolerances(1e-12, 1e-12)
        .run()
        .unwrap();
    // Sampled inputs, linear between the samples: exact for this burn.
    let sampled = Simulation::new(Rocket, RocketConstants { c }, RocketState { x: 0.0, v: v0 })
        .specifieds_sampled(times.clone(), times.iter().map(|&t| mass(t)).collect())
        .unwrap()
        .times(times.clone())
        .tolerances(1e-12, 1e-12)
        .run()
        .unwrap();
    for (k, &t) in times.iter().enumerate() {
        for i in 0..2 {
            close(by_closure.states()[k][i], exact(t)[i], 1e-9, &format!("closure, t = {t}"));
            close(sampled.states()[k][i], exact(t)[i], 1e-9, &format!("samples, t = {t}"));
        }
    }
}

// A Kane & Levinson style exercise: a configuration's velocities, no
// bodies and so no equations of motion (the note is a deprecation warning).
#[allow(deprecated)]
mod exercise {
    rudy::model! {
        /// An arm of length `l` turning about `N.z`: the velocity of its tip.
        pub struct Arm;
        constants { l }
        coordinates { q }
        speeds { u }
        kinematics { q.dt() == 2 * u }
        let N = ReferenceFrame::newtonian();
        let A = N.orientnew_axis(q, N.z);
        let O = Point::fixed_in(N);
        let P = O.locatenew(l * A.x);
        P.v2pt_theory(O, N, A);
        outputs {
            vx = P.vel(N).dot(N.x);
            vy = P.vel(N).dot(N.y);
            speed = P.vel(N).magnitude();
            omega = A.ang_vel_in(N).dot(N.z);
        }
    }

    rudy::model! {
        /// No speeds at all: a configuration's geometry.
        pub struct Triangle;
        constants { a, b }
        coordinates { q }
        let N = ReferenceFrame::newtonian();
        let A = N.orientnew_axis(q, N.z);
        let O = Point::fixed_in(N);
        let P = O.locatenew(a * N.x);
        let Q = P.locatenew(b * A.x);
        outputs { distance = Q.pos_from(O).magnitude(); }
    }
}

/// q' = 2 u, so the tip moves at l q' = 2 l u along A.y: v = 2 l u (-sin q,
/// cos q); and the law of cosines for the triangle.
#[test]
fn models_of_kinematics_alone_give_their_outputs() {
    use exercise::*;
    let (q, u, l): (f64, f64, f64) = (0.6, -1.3, 0.7);
    let p = ArmConstants { l };
    assert_eq!(Arm::coordinate_rates(&[q, u], &Default::default(), &p), [2.0 * u]);
    let out = Arm::outputs(0.0, &[q, u], &Default::default(), &p);
    let want = [-2.0 * l * u * q.sin(), 2.0 * l * u * q.cos(), 2.0 * l * u.abs(), 2.0 * u];
    for (k, name) in Arm::OUTPUT_NAMES.iter().enumerate() {
        close(out[k], want[k], 1e-14, name);
    }
    let (a, b) = (2.0, 1.5);
    let d = Triangle::outputs(0.0, &[q], &Default::default(), &TriangleConstants { a, b })[0];
    close(d, (a * a + b * b + 2.0 * a * b * q.cos()).sqrt(), 1e-14, "distance");
}

// `L` appears only in the constraint: it is used (no warning).
#[deny(deprecated)]
mod cartesian {
    rudy::model! {
        /// A pendulum in Cartesian coordinates: `x` free, `y` dependent
        /// through the rod's length; the velocity constraint is the
        /// configuration constraint's rate.
        pub struct Cartesian;
        constants { m, g, L }
        coordinates { x; dependent y }
        speeds { u; dependent v }
        kinematics { x.dt() == u; y.dt() == v }
        let N = ReferenceFrame::newtonian();
        let O = Point::fixed_in(N);
        let P = O.locatenew(x * N.x + y * N.y);
        P.set_vel(N, u * N.x + v * N.y);
        Particle::new(P, m);
        gravity(-g * N.y);
        constraints { configuration: x.powi(2) + y.powi(2) == L.powi(2); }
    }
}

/// x = L sin th, y = -L cos th with th'' = -(g / L) sin th: x'' = L (cos th
/// th'' - sin th th'^2), y'' = L (sin th th'' + cos th th'^2).
#[test]
fn a_configuration_constraint_alone_gives_its_velocity_constraint() {
    use cartesian::*;
    let (m, g, l, th, w): (f64, f64, f64, f64, f64) = (1.2, 9.81, 0.9, 0.7, 0.4);
    let p = CartesianConstants { m, g, L: l };
    let guess = CartesianState { x: l * th.sin(), y: -1.0, u: l * th.cos() * w, v: 0.0 };
    let x = Cartesian::complete_state(&guess.into(), &Default::default(), &p).unwrap();
    close(x[1], -l * th.cos(), 1e-12, "y from the constraint");
    close(x[3], l * th.sin() * w, 1e-12, "v from the constraint's rate");
    let dx = Cartesian::rhs(0.0, &x, &Default::default(), &p).unwrap();
    let th_dd = -g / l * th.sin();
    let want = [
        l * th.cos() * w,
        l * th.sin() * w,
        l * (th.cos() * th_dd - th.sin() * w * w),
        l * (th.sin() * th_dd + th.cos() * w * w),
    ];
    for i in 0..4 {
        close(dx[i], want[i], 1e-12, CartesianState::NAMES[i]);
    }
}

rudy::model! {
    /// A free rigid body on body-fixed X-Y-X (proper Euler) angles, the
    /// speeds its angular velocity in its own axes: the kinematic equations
    /// are singular where the middle angle is 0.
    pub struct Tumbler;
    constants { I1, I2, I3 }
    coordinates { q1, q2, q3 }
    speeds { w1, w2, w3 }
    let N = ReferenceFrame::newtonian();
    let A = ReferenceFrame::new();
    A.orient_body_fixed(N, (q1, q2, q3), "XYX");
    let rot = A.ang_vel_in(N);
    A.set_ang_vel(N, w1 * A.x + w2 * A.y + w3 * A.z);
    kinematics { rot.dot(A.x) == w1; rot.dot(A.y) == w2; rot.dot(A.z) == w3; }
    let O = Point::fixed_in(N);
    RigidBody::new(O, A, 1, inertia(A, I1, I2, I3));
}

#[test]
fn a_gimbal_lock_is_an_error_naming_the_coordinate() {
    let p = TumblerConstants { I1: 1.0, I2: 2.0, I3: 3.0 };
    let lock = TumblerState { q1: 0.3, q2: 0.0, q3: 0.2, w1: 0.1, w2: 0.2, w3: 0.3 };
    // Away from the lock the rates are finite; at it, an error, not NaN.
    let mut away = lock;
    away.q2 = 0.5;
    assert!(Tumbler::rhs(0.0, &away.into(), &Default::default(), &p).unwrap().iter().all(|v| v.is_finite()));
    let e = Tumbler::rhs(0.0, &lock.into(), &Default::default(), &p).unwrap_err();
    assert!(matches!(e, rudy::RhsError::SingularKinematics { coordinate } if coordinate.name == "q1"), "{e:?}");
    assert!(
        e.to_string().starts_with("the kinematic equations are singular: they do not determine the rate of `q1`"),
        "{e}"
    );
    let Err(error) = Simulation::new(Tumbler, p, lock).times(rudy::linspace(0.0, 1.0, 3)).run() else {
        panic!("the run through the gimbal lock succeeded");
    };
    let message = error.to_string();
    assert!(
        matches!(error, rudy::SimError::Rhs { t: 0.0, error: rudy::RhsError::SingularKinematics { .. } }),
        "{error:?}"
    );
    assert!(message.contains("kinematic equations are singular") && message.contains("`q1`"), "{message}");
}
