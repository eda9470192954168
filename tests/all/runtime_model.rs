//! Models built at run time (`rudy::symbolic`, then `RuntimeModel`) and
//! integrated by the same `Simulation` as a `model!`: the seed's bicycle
//! against the Basu-Mandal benchmark and PyDy's rhs, the chaos pendulum
//! against PyDy's odeint trajectory, and a pendulum chain built in a loop
//! over its length against the macro's own family member.

use crate::reference::{nums, reference};
use dyn_symbolic::prelude::*;
use rudy::{Dynamics, Method, RuntimeModel, Simulation};

#[allow(dead_code)]
#[path = "../../dyn-symbolic/tests/support/bicycle.rs"]
pub mod bicycle;
#[allow(dead_code)]
#[path = "../../dyn-symbolic/tests/support/chaos.rs"]
mod chaos;
#[path = "../../dyn-symbolic/tests/support/pendulum_on_cart.rs"]
mod pendulum_on_cart;
use pendulum_on_cart::pendulum_on_cart;

/// The seed's bicycle at run time, with the benchmark's parameters.
fn bicycle_model() -> (RuntimeModel, rudy::symbolic::model::Constants, bicycle::Bicycle) {
    let bike = bicycle::bicycle();
    let model: RuntimeModel = RuntimeModel::new(&bike.kane).unwrap();
    let b = reference("bicycle/basu_mandal_2007.json");
    let values: Vec<(Expr, f64)> =
        bike.constants.iter().map(|&(name, s)| (s, b["moore_parameters"][name].as_f64().unwrap())).collect();
    let constants = model.constants(&values).unwrap();
    (model, constants, bike)
}

#[test]
fn the_bicycle_built_at_run_time_meets_the_basu_mandal_benchmark() {
    let (model, p, bike) = bicycle_model();
    let b = reference("bicycle/basu_mandal_2007.json");
    let input = &b["moore_input_from_basu"];
    let expected = &b["moore_expected_derivatives"]["values"];
    let names = model.constant_names();
    assert_eq!(names.len(), 26);
    // The independent state; complete_state solves the pitch (from a guess)
    // and the dependent speeds.
    let state =
        |name: &str| bike.kane.q().iter().chain(bike.kane.u()).copied().find(|s| s.to_string() == name).unwrap();
    let given: Vec<(Expr, f64)> = ["q3", "q4", "q7", "u4", "u6", "u7"]
        .iter()
        .map(|&n| (state(n), input[n].as_f64().unwrap()))
        .chain([(state("q5"), 0.3)])
        .collect();
    let guess = model.state(&given).unwrap();
    let r = [0.0; 32];
    let x = model.complete_state(&guess, &r, &p).unwrap();
    let slot = |name: &str| (0..model.state_count()).find(|&i| model.state_name(i) == name).unwrap();
    let close = |got: f64, want: f64, what: &str, tol: f64| {
        assert!((got - want).abs() <= tol * want.abs().max(1e-3), "{what}: rudy {got} benchmark {want}");
    };
    close(x[slot("q5")], input["q5"].as_f64().unwrap(), "pitch q5", 1e-10);
    for u in ["u3", "u5", "u8"] {
        close(x[slot(u)], expected[u].as_f64().unwrap(), u, 1e-9);
    }
    let dx = model.rhs(0.0, &x, &r, &p).unwrap();
    // The table gives 13 significant digits; PyDy checks to 1e-7.
    for u in ["u4", "u6", "u7", "u3", "u5", "u8"] {
        close(dx[slot(u)], expected[&format!("{u}p")].as_f64().unwrap(), u, 1e-11);
    }
}

#[test]
fn the_bicycle_built_at_run_time_has_pydys_rhs() {
    let (model, _, bike) = bicycle_model();
    // With the `jit` feature the programs are machine code (this test then
    // checks Cranelift's against PyDy), else the interpreter.
    assert_eq!(model.is_compiled(), cfg!(feature = "jit"));
    let pydy = reference("pydy/bicycle.json");
    let mut worst = 0.0f64;
    for point in pydy["points"].as_array().unwrap() {
        let mut x = [0.0; 32];
        x[..10].copy_from_slice(&nums(&point["state"]));
        let values: Vec<(Expr, f64)> = bike.constants.iter().map(|c| c.1).zip(nums(&point["constants"])).collect();
        let p = model.constants(&values).unwrap();
        let torques: Vec<(Expr, f64)> = bike.specifieds.into_iter().zip(nums(&point["specifieds"])).collect();
        let r = model.specifieds(&torques).unwrap();
        let dx = model.rhs(0.0, &x, &r, &p).unwrap();
        let expected = nums(&point["rhs"]);
        let scale = expected.iter().fold(1.0f64, |s, v| s.max(v.abs()));
        for (i, want) in expected.iter().enumerate() {
            let e = (dx[i] - want).abs() / scale;
            assert!(e < 1e-11, "{}' = {} vs PyDy's {want}", model.state_name(i), dx[i]);
            worst = worst.max(e);
        }
        assert!(dx[10..].iter().all(|&v| v == 0.0), "the padding stays zero");
    }
    eprintln!("run-time bicycle vs PyDy's rhs: {worst:.1e} of the largest entry");
}

#[test]
fn threads_share_a_run_time_model_or_clone_it() {
    fn shared<T: Send + Sync>(_: &T) {}
    let (model, _, bike) = bicycle_model();
    shared(&model);
    let pydy = reference("pydy/bicycle.json");
    // The inputs bound by symbol here (the symbols are this thread's).
    let inputs: Vec<_> = pydy["points"]
        .as_array()
        .unwrap()
        .iter()
        .take(4)
        .map(|point| {
            let mut x = [0.0; 32];
            x[..10].copy_from_slice(&nums(&point["state"]));
            let values: Vec<(Expr, f64)> = bike.constants.iter().map(|c| c.1).zip(nums(&point["constants"])).collect();
            let torques: Vec<(Expr, f64)> = bike.specifieds.into_iter().zip(nums(&point["specifieds"])).collect();
            (x, model.constants(&values).unwrap(), model.specifieds(&torques).unwrap(), nums(&point["rhs"]))
        })
        .collect();
    let clone = model.clone();
    // Each thread's rhs at its own PyDy point, through the shared model and
    // through a clone: PyDy's values either way.
    std::thread::scope(|scope| {
        for (k, (x, p, r, expected)) in inputs.iter().enumerate() {
            let model = if k % 2 == 0 { &model } else { &clone };
            scope.spawn(move || {
                for _ in 0..50 {
                    let dx = model.rhs(0.0, x, r, p).unwrap();
                    let scale = expected.iter().fold(1.0f64, |s, v| s.max(v.abs()));
                    for (i, want) in expected.iter().enumerate() {
                        assert!((dx[i] - want).abs() / scale < 1e-11, "thread {k}: {}'", model.state_name(i));
                    }
                }
            });
        }
    });
}

#[test]
fn the_chaos_pendulum_built_at_run_time_integrates_as_pydys_odeint() {
    let c = chaos::chaos();
    let model: RuntimeModel<8> = RuntimeModel::new(&c.kane).unwrap();
    let [theta, phi, _, _, ma, mb, lb, w, h, g] = c.symbols;
    let pydy = reference("pydy/chaos.json");
    let t = &pydy["trajectory"];
    // PyDy's constants by name, sorted: g, h, lB, mA, mB, w.
    let values: Vec<(Expr, f64)> = [g, h, lb, ma, mb, w].into_iter().zip(nums(&t["constants"])).collect();
    let p = model.constants(&values).unwrap();
    let x0 = nums(&t["x0"]);
    let initial = model.state(&[(theta, x0[0]), (phi, x0[1])]).unwrap();
    let times = nums(&t["times"]);
    let run = Simulation::new(model, p, initial)
        .times(times.clone())
        .method(Method::Dop853)
        .tolerances(1e-12, 1e-12)
        .run()
        .unwrap();
    for (k, want) in t["states"].as_array().unwrap().iter().enumerate() {
        let want = nums(want);
        for (i, (got, want)) in run.states()[k].iter().zip(&want).enumerate() {
            assert!((got - want).abs() < 1e-9, "t = {}: state {i} = {got}, PyDy's odeint {want}", times[k]);
        }
    }
}

#[test]
fn pendulums_built_in_a_loop_over_their_length_have_pydys_rhs() {
    for (n, file) in [(1, "pydy/pend1.json"), (3, "pydy/pend3.json"), (10, "pydy/pend10.json")] {
        let kane = pendulum_on_cart(n);
        let model: RuntimeModel = RuntimeModel::new(&kane).unwrap();
        let pydy = reference(file);
        let names: Vec<String> = (0..model.state_count()).map(|i| format!("{}(t)", model.state_name(i))).collect();
        let expected: Vec<String> =
            pydy["states"].as_array().unwrap().iter().map(|v| v.as_str().unwrap().to_string()).collect();
        assert_eq!(names, expected);
        let constants: Vec<String> =
            pydy["constants"].as_array().unwrap().iter().map(|v| v.as_str().unwrap().to_string()).collect();
        // Both alphabetical: the constants line up by position.
        assert_eq!(model.constant_names(), constants);
        assert_eq!(model.specified_names(), ["F"]);
        for point in pydy["points"].as_array().unwrap() {
            let mut x = [0.0; 32];
            let state = nums(&point["state"]);
            x[..state.len()].copy_from_slice(&state);
            let mut r = [0.0; 32];
            r[0] = nums(&point["specifieds"])[0];
            let symbols: Vec<Expr> = kane_constants(&kane);
            let p = model.constants(&symbols.into_iter().zip(nums(&point["constants"])).collect::<Vec<_>>()).unwrap();
            let dx = model.rhs(0.0, &x, &r, &p).unwrap();
            let want = nums(&point["rhs"]);
            let scale = want.iter().fold(1.0f64, |s, v| s.max(v.abs()));
            for (i, w) in want.iter().enumerate() {
                assert!((dx[i] - w).abs() < 1e-11 * scale, "pend{n} {}' = {} vs PyDy's {w}", names[i], dx[i]);
            }
        }
    }
}

/// The constants of `kane`'s equations, alphabetical (the model's order).
fn kane_constants(kane: &KanesMethod) -> Vec<Expr> {
    let mut all: Vec<Expr> = kane
        .forcing_full()
        .unwrap()
        .into_iter()
        .chain(kane.mass_matrix_full().unwrap().into_iter().flatten())
        .flat_map(|e| e.free_symbols())
        .collect();
    all.sort_by_key(|s| s.to_string());
    all.dedup();
    all
}

#[test]
fn run_time_models_report_bad_input() {
    let [q, u] = dynamicsymbols(["q", "u"]);
    let [m, k] = symbols(["m", "k"]);
    let n = ReferenceFrame::new("N");
    let o = Point::new("O");
    o.set_vel(&n, Vector::zero()).unwrap();
    let p = o.locatenew("P", q * n.x());
    p.set_vel(&n, u * n.x()).unwrap();
    let mut kane = KanesMethod::new(&n, &[q], &[u], &[q.dt() - u]).unwrap();
    assert_eq!(kane.mass_matrix().err(), Some(Error::NotFormed));
    assert!(RuntimeModel::<8>::new(&kane).is_err(), "no equations yet");
    let bodies = [Body::Particle { name: "P".into(), point: p, mass: m }];
    kane.kanes_equations(&bodies, &[Load::Force(p, -k * q * n.x())]).unwrap();
    let model: RuntimeModel<8> = RuntimeModel::new(&kane).unwrap();
    let err = model.constants(&[(m, 1.0)]).unwrap_err();
    assert_eq!(err.to_string(), "no value given for `k`");
    let [stranger] = symbols(["stranger"]);
    assert_eq!(model.state(&[(stranger, 1.0)]).unwrap_err(), Error::NotInModel { symbol: "stranger".into() });
    assert_eq!(
        model.state(&[(m, 1.0)]).unwrap_err(),
        Error::NotInModel { symbol: "m".into() },
        "a constant is not a state"
    );
    // Two states do not fit a capacity of one.
    let err = RuntimeModel::<1>::new(&kane).err().unwrap();
    assert!(err.to_string().contains("capacity 1"), "{err}");
    // A singular mass matrix names the time and the speed.
    let p0 = model.constants(&[(m, 0.0), (k, 1.0)]).unwrap();
    let x0 = model.state(&[(q, 1.0)]).unwrap();
    let err = Simulation::new(model, p0, x0).times(vec![0.0, 1.0]).run().err().unwrap();
    assert_eq!(err.to_string(), "at t = 0: the mass matrix is singular: no pivot for the speed `u` (it moves no mass or inertia that the other speeds do not, at this state)");
    // Dependent speeds need as many constraints.
    let err = KanesMethod::new(&n, &[q], &[u], &[q.dt() - u]).unwrap().dependent_speeds(&[u], &[]).err();
    assert_eq!(err, Some(Error::Count { equations: 0, unknowns: 1 }));
}

/// A pendulum built at run time striking a wall through a closure impact:
/// the run-time model's mass matrix gives the impacts SciPy's `solve_ivp`
/// events give the same ODE (`tests/reference/make_events.py`).
#[test]
fn a_run_time_pendulum_strikes_the_wall_as_scipy_does() {
    let r = reference("events.json");
    let w = &r["pendulum_wall"];
    let number = |v: &serde_json::Value| v.as_str().map_or_else(|| v.as_f64().unwrap(), |s| s.parse().unwrap());
    let (gv, lv, e, qw) = (
        number(&w["constants"]["g"]),
        number(&w["constants"]["l"]),
        number(&w["constants"]["e"]),
        number(&w["q_wall"]),
    );
    let [m, l, g] = symbols(["m", "l", "g"]);
    let [q, u] = dynamicsymbols(["q", "u"]);
    let n = ReferenceFrame::new("N");
    let a = n.orientnew_axis("A", q, &n.z()).unwrap();
    a.set_ang_vel(&n, u * n.z());
    let o = Point::new("O");
    o.set_vel(&n, Vector::zero()).unwrap();
    let p = o.locatenew("P", -l * a.y());
    p.v2pt_theory(&o, &n, &a).unwrap();
    let bob = Body::Particle { name: "P".into(), point: p, mass: m };
    let mut kane = KanesMethod::new(&n, &[q], &[u], &[q.dt() - u]).unwrap();
    kane.kanes_equations(&[bob], &[Load::Force(p, -m * g * n.y())]).unwrap();
    let model: RuntimeModel = RuntimeModel::new(&kane).unwrap();
    let constants = model.constants(&[(m, 1.3), (l, lv), (g, gv)]).unwrap();
    let x0 = model.state(&[(q, number(&w["q0"]))]).unwrap();
    // The bob moves along N.x at l u cos q.
    let wall = rudy::Event::new("wall", move |_, x: &[f64; 32]| x[0] - qw)
        .falling()
        .impact(rudy::Impact::new(move |_, x: &[f64; 32], v: &mut [f64]| v[0] = lv * x[1] * x[0].cos(), &[e]));
    let run = Simulation::new(model, constants, x0)
        .times(rudy::linspace(0.0, number(&w["t_end"]), 61))
        .method(Method::Dop853)
        .tolerances(1e-12, 1e-12)
        .event(wall)
        .run()
        .unwrap();
    let impacts = w["impacts"].as_array().unwrap();
    assert_eq!(run.events().len(), impacts.len());
    for (ev, want) in run.events().iter().zip(impacts) {
        assert!((ev.t - number(&want["t"])).abs() < 1e-9, "t = {} vs SciPy's {}", ev.t, number(&want["t"]));
        assert!((ev.after[1] - number(&want["u_after"])).abs() < 1e-9);
    }
}

/// The bicycle built at run time, linearized with its exact Jacobian about
/// upright rolling at forward speed `v`: the roll/steer eigenvalues of
/// Meijaard et al.'s benchmark (2007, the published matrices) to 1e-9.
#[test]
fn the_run_time_bicycle_linearizes_to_the_meijaard_benchmark() {
    let (model, p, bike) = bicycle_model();
    assert!(model.has_exact_jacobian());
    let b = reference("bicycle/basu_mandal_2007.json");
    let rr = b["moore_parameters"]["rr"].as_f64().unwrap();
    let meijaard = reference("bicycle/meijaard_2007.json");
    let state =
        |name: &str| bike.kane.q().iter().chain(bike.kane.u()).copied().find(|s| s.to_string() == name).unwrap();
    let r = [0.0; 32];
    for v in [0.5, 2.0, 4.3, 5.0, 6.1, 9.0] {
        let guess = model.state(&[(state("q5"), 0.3), (state("u6"), -v / rr)]).unwrap();
        let x = model.complete_state(&guess, &r, &p).unwrap();
        let lin = model.linearize(&x, &r, &p).unwrap();
        let names: Vec<&str> = lin.states.iter().map(|&k| model.state_name(k)).collect();
        assert_eq!(names, ["q3", "q4", "q7", "u4", "u6", "u7"]);
        let at = |n: &str| names.iter().position(|m| *m == n).unwrap();
        let keep = [at("q4"), at("q7"), at("u4"), at("u7")];
        let a = lin.a_matrix();
        let roll_steer = rudy::nalgebra::Matrix4::from_fn(|i, j| a[(keep[i], keep[j])]);
        let got = rudy::linear::eigenvalues(&roll_steer).unwrap();
        let want = crate::bicycle_linear::sorted(
            crate::bicycle_linear::benchmark_a(&meijaard, v).complex_eigenvalues().iter().copied().collect(),
        );
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).norm() < 1e-9 * w.norm().max(1.0), "v = {v}: eigenvalue {g} vs the benchmark's {w}");
        }
    }
}

/// A pendulum on a cart (PyDy's `n_link_pendulum_on_cart(1)`) linearized
/// about hanging straight down, against the closed form: with
/// `theta = q1 + pi/2`, `x'' = (F + m1 g theta)/m0` and
/// `theta'' = -(F + (m0 + m1) g theta)/(m0 l)`.
#[test]
fn a_run_time_cart_pendulum_linearizes_to_the_closed_form() {
    let kane = pendulum_on_cart(1);
    let model: RuntimeModel = RuntimeModel::new(&kane).unwrap();
    assert!(model.has_exact_jacobian());
    let (g, l, m0, m1) = (9.81, 0.7, 2.0, 0.4);
    // Alphabetical: g, l0, m0, m1.
    let p = model.constants(&kane_constants(&kane).into_iter().zip([g, l, m0, m1]).collect::<Vec<_>>()).unwrap();
    let mut x = [0.0; 32];
    x[1] = -std::f64::consts::FRAC_PI_2;
    let lin = model.linearize(&x, &[0.0; 32], &p).unwrap();
    let want_a = [
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [0.0, m1 * g / m0, 0.0, 0.0],
        [0.0, -(m0 + m1) * g / (m0 * l), 0.0, 0.0],
    ];
    let want_b = [0.0, 0.0, 1.0 / m0, -1.0 / (m0 * l)];
    for (i, row) in want_a.iter().enumerate() {
        for (j, want) in row.iter().enumerate() {
            assert!((lin.a[i * 4 + j] - want).abs() < 1e-12, "A[{i}][{j}] = {}", lin.a[i * 4 + j]);
        }
        assert!((lin.b[i] - want_b[i]).abs() < 1e-12, "B[{i}] = {}", lin.b[i]);
    }
}

/// The exact Jacobian against central differences of the rhs (itself
/// PyDy's to 1e-11) on the bicycle (constrained, reduced at run time) and
/// the 10-link pendulum on a cart, at a state off every symmetry.
#[test]
fn run_time_jacobians_are_the_derivatives_of_the_rhs() {
    let (bike_model, bike_p, _) = bicycle_model();
    let pend = pendulum_on_cart(10);
    let pend_model: RuntimeModel = RuntimeModel::new(&pend).unwrap();
    let pend_p = pend_model
        .constants(&kane_constants(&pend).into_iter().zip((0..22).map(|k| 0.5 + 0.1 * k as f64)).collect::<Vec<_>>())
        .unwrap();
    for (model, p) in [(&bike_model, &bike_p), (&pend_model, &pend_p)] {
        assert!(model.has_exact_jacobian());
        let n = model.state_count();
        let mut x = [0.0; 32];
        for (k, v) in x.iter_mut().take(n).enumerate() {
            *v = 0.3 * (k as f64 + 1.0).sin();
        }
        let r = [0.0; 32];
        let mut jac = [[0.0; 32]; 32];
        assert!(model.jacobian(0.0, &x, &r, p, &mut jac).unwrap());
        for j in 0..n {
            let h = 1e-6;
            let (mut xp, mut xm) = (x, x);
            xp[j] += h;
            xm[j] -= h;
            let (fp, fm) = (model.rhs(0.0, &xp, &r, p).unwrap(), model.rhs(0.0, &xm, &r, p).unwrap());
            for i in 0..n {
                let want = (fp[i] - fm[i]) / (2.0 * h);
                assert!(
                    (jac[i][j] - want).abs() < 1e-6 * want.abs().max(1.0),
                    "d{}'/d{} = {} vs differences {want}",
                    model.state_name(i),
                    model.state_name(j),
                    jac[i][j]
                );
            }
        }
    }
}

/// Radau, on the exact Jacobian, follows PyDy's odeint trajectory of the
/// chaos pendulum as DOP853 does.
#[test]
fn radau_on_the_exact_jacobian_follows_pydys_chaos_pendulum() {
    let c = chaos::chaos();
    let model: RuntimeModel<8> = RuntimeModel::new(&c.kane).unwrap();
    assert!(model.has_exact_jacobian());
    let [theta, phi, _, _, ma, mb, lb, w, h, g] = c.symbols;
    let t = &reference("pydy/chaos.json")["trajectory"];
    let values: Vec<(Expr, f64)> = [g, h, lb, ma, mb, w].into_iter().zip(nums(&t["constants"])).collect();
    let p = model.constants(&values).unwrap();
    let x0 = nums(&t["x0"]);
    let initial = model.state(&[(theta, x0[0]), (phi, x0[1])]).unwrap();
    let run = Simulation::new(model, p, initial)
        .times(nums(&t["times"]))
        .method(Method::Radau)
        .tolerances(1e-11, 1e-11)
        .run()
        .unwrap();
    for (k, want) in t["states"].as_array().unwrap().iter().enumerate() {
        for (i, (got, want)) in run.states()[k].iter().zip(&nums(want)).enumerate() {
            assert!((got - want).abs() < 1e-7, "step {k}: state {i} = {got}, PyDy's odeint {want}");
        }
    }
}

/// The interpreter and the JIT (feature `jit`) give the same rhs and
/// Jacobian; the JIT demanded is machine code, or without the feature an
/// error saying so.
#[test]
fn backends_agree_and_a_demanded_jit_compiles_or_says_why_not() {
    use rudy::symbolic::model::Backend;
    let (auto, p, bike) = bicycle_model();
    let jit = std::hint::black_box(cfg!(feature = "jit"));
    assert_eq!(auto.is_compiled(), jit);
    let interpreted: RuntimeModel = RuntimeModel::with_backend(&bike.kane, Backend::Interpreter).unwrap();
    assert!(!interpreted.is_compiled());
    match RuntimeModel::<32>::with_backend(&bike.kane, Backend::Jit) {
        Ok(m) => assert!(jit && m.is_compiled()),
        Err(e) => {
            assert!(!jit, "{e}");
            assert!(matches!(e, rudy::symbolic::session::Error::NotCompiled { .. }));
            assert_eq!(e.to_string(), "the JIT could not compile the model: rudy was built without the `jit` feature");
        }
    }
    let mut x = [0.0; 32];
    for (k, v) in x.iter_mut().take(10).enumerate() {
        *v = 0.4 * (k as f64 + 2.0).cos();
    }
    let r = [0.0; 32];
    let (a, b) = (auto.rhs(0.0, &x, &r, &p).unwrap(), interpreted.rhs(0.0, &x, &r, &p).unwrap());
    let (mut ja, mut jb) = ([[0.0; 32]; 32], [[0.0; 32]; 32]);
    auto.jacobian(0.0, &x, &r, &p, &mut ja).unwrap();
    interpreted.jacobian(0.0, &x, &r, &p, &mut jb).unwrap();
    for i in 0..10 {
        assert!((a[i] - b[i]).abs() <= 1e-13 * b[i].abs().max(1.0), "x'[{i}]: {} vs {}", a[i], b[i]);
        for j in 0..10 {
            assert!((ja[i][j] - jb[i][j]).abs() <= 1e-12 * jb[i][j].abs().max(1.0), "J[{i}][{j}]");
        }
    }
}

/// PyDy's `generate_ode_function` route: the pendulums on a cart given as
/// `kane.mass_matrix_full` and `kane.forcing_full` (the full form) to an
/// `OdeSystem`, against PyDy's rhs; the exact Jacobian against central
/// differences of that rhs; the explicit form `x' = F` of a harmonic
/// oscillator against its closed-form solution.
#[test]
fn systems_given_as_expressions_have_pydys_rhs() {
    use rudy::symbolic::model::Backend;
    use rudy::symbolic::ode::{Arguments, Equations, Form, OdeSystem};
    for (n, file) in [(1, "pydy/pend1.json"), (3, "pydy/pend3.json"), (10, "pydy/pend10.json")] {
        let kane = pendulum_on_cart(n);
        let (mass, forcing) = (kane.mass_matrix_full().unwrap(), kane.forcing_full().unwrap());
        let constants = kane_constants(&kane);
        let force = forcing.iter().flat_map(|e| e.find_dynamicsymbols()).find(|s| s.to_string() == "F").unwrap();
        let system = OdeSystem::new(
            Equations { forcing: &forcing, mass_matrix: Some(&mass), coordinate_derivatives: None },
            Arguments {
                coordinates: kane.q(),
                speeds: kane.u(),
                constants: &constants,
                specifieds: &[force],
                time: None,
            },
            Backend::Auto,
        )
        .unwrap();
        assert_eq!(system.form(), Form::Full);
        let model: rudy::OdeModel = rudy::OdeModel::new(system).unwrap();
        assert!(model.system().has_jacobian());
        let pydy = reference(file);
        for point in pydy["points"].as_array().unwrap() {
            let mut x = [0.0; 32];
            let state = nums(&point["state"]);
            x[..state.len()].copy_from_slice(&state);
            let mut r = [0.0; 32];
            r[0] = nums(&point["specifieds"])[0];
            let p = model.constants(&nums(&point["constants"])).unwrap();
            let dx = model.rhs(0.0, &x, &r, &p).unwrap();
            let want = nums(&point["rhs"]);
            let scale = want.iter().fold(1.0f64, |s, v| s.max(v.abs()));
            for (i, w) in want.iter().enumerate() {
                assert!((dx[i] - w).abs() < 1e-11 * scale, "pend{n} x'[{i}] = {} vs PyDy's {w}", dx[i]);
            }
            let mut jac = [[0.0; 32]; 32];
            model.jacobian(0.0, &x, &r, &p, &mut jac).unwrap();
            for j in 0..state.len() {
                let h = 1e-6;
                let (mut xp, mut xm) = (x, x);
                xp[j] += h;
                xm[j] -= h;
                let (fp, fm) = (model.rhs(0.0, &xp, &r, &p).unwrap(), model.rhs(0.0, &xm, &r, &p).unwrap());
                for i in 0..state.len() {
                    let d = (fp[i] - fm[i]) / (2.0 * h);
                    assert!((jac[i][j] - d).abs() < 1e-5 * d.abs().max(1.0), "pend{n} J[{i}][{j}]");
                }
            }
        }
    }
    // x' = v, v' = -k x: x(t) = cos(sqrt(k) t) from x = 1, v = 0.
    let [x, v, k] = symbols(["x", "v", "k"]);
    let system = OdeSystem::new(
        Equations { forcing: &[v, -(k * x)], mass_matrix: None, coordinate_derivatives: None },
        Arguments { coordinates: &[x], speeds: &[v], constants: &[k], specifieds: &[], time: None },
        Backend::Auto,
    )
    .unwrap();
    assert_eq!(system.form(), Form::Explicit);
    let model: rudy::OdeModel<2> = rudy::OdeModel::new(system).unwrap();
    let p = model.constants(&[4.0]).unwrap();
    let run = Simulation::new(model, p, [1.0, 0.0])
        .times(rudy::linspace(0.0, 3.0, 31))
        .method(Method::Dop853)
        .tolerances(1e-12, 1e-12)
        .run()
        .unwrap();
    for (t, x) in run.times().iter().zip(run.states()) {
        assert!((x[0] - (2.0 * t).cos()).abs() < 1e-9, "x({t}) = {} vs cos(2t)", x[0]);
    }
}

/// How long building a run-time model takes (its programs compiled to
/// machine code with the `jit` feature): a measurement for BENCHMARKS.md,
/// not a check (`cargo test --release -p rudy --features jit --test all --
/// --ignored --nocapture build_times`).
#[test]
#[ignore = "a measurement for BENCHMARKS.md (build times with the jit feature), no check"]
fn build_times() {
    let ms = |t: std::time::Instant| t.elapsed().as_secs_f64() * 1e3;
    for _ in 0..2 {
        let t = std::time::Instant::now();
        let bike = bicycle::bicycle();
        let derived = ms(t);
        let t = std::time::Instant::now();
        let model: RuntimeModel = RuntimeModel::new(&bike.kane).unwrap();
        let built = ms(t);
        let t = std::time::Instant::now();
        model.prepare_jacobian();
        eprintln!(
            "bicycle: derivation {derived:.1} ms, RuntimeModel::new {built:.1} ms (compiled: {}), the Jacobian's \
             compilation {:.1} ms",
            model.is_compiled(),
            ms(t)
        );
        let t = std::time::Instant::now();
        let chaos = chaos::chaos();
        let derived = ms(t);
        let t = std::time::Instant::now();
        let model: RuntimeModel = RuntimeModel::new(&chaos.kane).unwrap();
        let built = ms(t);
        let t = std::time::Instant::now();
        model.prepare_jacobian();
        eprintln!(
            "chaos: derivation {derived:.1} ms, RuntimeModel::new {built:.1} ms (compiled: {}), the Jacobian's \
             compilation {:.1} ms",
            model.is_compiled(),
            ms(t)
        );
    }
    for n in [10, 20, 40] {
        let t = std::time::Instant::now();
        let kane = pendulum_on_cart(n);
        let derived = ms(t);
        let t = std::time::Instant::now();
        let model: RuntimeModel<96> = RuntimeModel::new(&kane).unwrap();
        let built = ms(t);
        let t = std::time::Instant::now();
        model.prepare_jacobian();
        eprintln!(
            "pendulum on a cart, {n} links: derivation {derived:.1} ms, RuntimeModel::new {built:.1} ms ({} \
             operations), the Jacobian's compilation {:.1} ms ({:?} operations)",
            model.operations(),
            ms(t),
            model.jacobian_operations()
        );
    }
}
