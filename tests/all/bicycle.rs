//! The Carvallo-Whipple bicycle (`examples/carvallo_whipple.rs`) against the
//! nonlinear benchmark of Basu-Mandal, Chatterjee and Papadopoulos (2007,
//! Table 1, mapped to the seed's coordinates in
//! `tests/reference/bicycle/basu_mandal_2007.json`) and against PyDy's rhs
//! at the sample points of `tests/reference/pydy/bicycle.json`.

use crate::models::bicycle;
use crate::reference;
use approx::{abs_diff_eq, relative_eq};

use bicycle::*;
use reference::{nums, reference, reorder};
use serde_json::Value;

fn bench() -> Value {
    reference::reference("bicycle/basu_mandal_2007.json")
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

#[test]
fn basu_mandal_benchmark_accelerations() {
    let b = bench();
    let input = &b["moore_input_from_basu"];
    let expected = &b["moore_expected_derivatives"]["values"];
    let p = benchmark_params();
    // The benchmark's independent state; complete_state solves the pitch and
    // the dependent speeds, which must match the table's.
    let guess = CarvalloWhippleState {
        q3: f(&input["q3"]),
        q4: f(&input["q4"]),
        q7: f(&input["q7"]),
        q5: 0.3,
        u4: f(&input["u4"]),
        u6: f(&input["u6"]),
        u7: f(&input["u7"]),
        u3: 0.0,
        u5: 0.0,
        u8: 0.0,
    };
    let r = CarvalloWhippleSpecifieds::default();
    let x = CarvalloWhippleState::from(CarvalloWhipple::complete_state(&guess.into(), &r, &p).unwrap());
    let close = |got: f64, want: f64, what: &str, tol: f64| {
        assert!(
            relative_eq!(got, want, epsilon = tol * 1e-3, max_relative = tol),
            "{what}: rudy {got} benchmark {want}"
        );
    };
    close(x.q5, f(&input["q5"]), "pitch q5", 1e-10);
    close(x.u3, f(&expected["u3"]), "u3", 1e-9);
    close(x.u5, f(&expected["u5"]), "u5", 1e-9);
    close(x.u8, f(&expected["u8"]), "u8", 1e-9);
    let dx = CarvalloWhippleState::from(CarvalloWhipple::rhs(0.0, &x.into(), &r, &p).unwrap());
    // The table gives 13 significant digits; PyDy checks to 1e-7.
    for (got, key) in [(dx.u4, "u4p"), (dx.u6, "u6p"), (dx.u7, "u7p"), (dx.u3, "u3p"), (dx.u5, "u5p"), (dx.u8, "u8p")] {
        close(got, f(&expected[key]), key, 1e-11);
    }
}

macro_rules! rhs_against_pydy {
    ($model:ident) => {{
        let r = reference("pydy/bicycle.json");
        for pt in r["points"].as_array().unwrap() {
            let x: [f64; 10] =
                reorder(&r["states"], &nums(&pt["state"]), &CarvalloWhippleState::NAMES).try_into().unwrap();
            let p = <$model as rudy::Model>::Constants::from_array(
                &reorder(&r["constants"], &nums(&pt["constants"]), &CarvalloWhippleConstants::NAMES)
                    .try_into()
                    .unwrap(),
            );
            let inputs = <$model as rudy::Model>::Specifieds::from_array(
                &reorder(&r["specifieds"], &nums(&pt["specifieds"]), &CarvalloWhippleSpecifieds::NAMES)
                    .try_into()
                    .unwrap(),
            );
            let want = reorder(&r["states"], &nums(&pt["rhs"]), &CarvalloWhippleState::NAMES);
            let got = $model::rhs(0.0, &x, &inputs, &p).unwrap();
            for i in 0..10 {
                // Rounding: the dependent rates are formed differently from PyDy's
                // (the derivative of the solved dependent speeds, not the
                // constraint rows); the largest difference seen is 3.4e-12.
                assert!(
                    relative_eq!(got[i], want[i], epsilon = 1e-11, max_relative = 1e-11),
                    "{}': rudy {} PyDy {}",
                    CarvalloWhippleState::NAMES[i],
                    got[i],
                    want[i]
                );
            }
            // The points satisfy the constraints.
            assert!($model::configuration_residuals(&x, &inputs, &p)[0].abs() < 1e-14);
            for v in $model::velocity_residuals(&x, &inputs, &p) {
                assert!(v.abs() < 1e-12, "velocity residual {v}");
            }
        }
    }};
}

#[test]
fn rhs_matches_pydy_at_its_sample_points() {
    rhs_against_pydy!(CarvalloWhipple);
}

/// The same model with the dependent speeds eliminated symbolically in the
/// macro (`#[symbolic_constraints]`).
#[test]
fn the_symbolic_elimination_matches_pydy_too() {
    rhs_against_pydy!(CarvalloWhippleSymbolic);
    // And the benchmark state.
    let p = benchmark_params();
    let r = CarvalloWhippleSpecifieds::default();
    let x = [0.1, -0.05, 0.2, 0.3, 0.4, -12.0, 0.3, 0.0, 0.0, 0.0];
    let x = CarvalloWhipple::complete_state(&x, &r, &p).unwrap();
    let a = CarvalloWhipple::rhs(0.0, &x, &r, &p).unwrap();
    let b = CarvalloWhippleSymbolic::rhs(
        0.0,
        &x,
        &CarvalloWhippleSymbolicSpecifieds::default(),
        &CarvalloWhippleSymbolicConstants::from_array(&p.to_array()),
    )
    .unwrap();
    for i in 0..10 {
        assert!((a[i] - b[i]).abs() < 1e-11 * a[i].abs().max(1.0), "x'[{i}]: {} vs {}", a[i], b[i]);
    }
}

/// The upright operating point, steer exactly zero: the symbolic
/// elimination's pivots must not vanish there (it used to return
/// `SingularMatrix` although the mass matrix is regular), and it agrees with
/// the run-time reduction.
#[test]
fn the_symbolic_elimination_works_upright() {
    let p = benchmark_params();
    let r = CarvalloWhippleSpecifieds::default();
    let constants = CarvalloWhippleSymbolicConstants::from_array(&p.to_array());
    for speeds in [[0.0, -12.0, 0.0], [0.4, -12.0, 0.3], [0.0, 0.0, 0.0]] {
        let x = [0.0, 0.0, 0.0, 0.3, speeds[0], speeds[1], speeds[2], 0.0, 0.0, 0.0];
        let x = CarvalloWhipple::complete_state(&x, &r, &p).unwrap();
        let a = CarvalloWhipple::rhs(0.0, &x, &r, &p).unwrap();
        let b = CarvalloWhippleSymbolic::rhs(0.0, &x, &CarvalloWhippleSymbolicSpecifieds::default(), &constants)
            .unwrap_or_else(|e| panic!("upright, speeds {speeds:?}: {e}"));
        for i in 0..10 {
            assert!((a[i] - b[i]).abs() < 1e-11 * a[i].abs().max(1.0), "x'[{i}]: {} vs {}", a[i], b[i]);
        }
    }
}

/// The seed's run: 18 degrees of pitch from the constraint, and a holonomic
/// residual that stays at rounding level over 6 s at tight tolerances.
#[test]
fn the_seed_run_keeps_the_wheels_on_the_ground() {
    let p = benchmark_params();
    let x0 = seed_initial_state(&p).unwrap();
    // The seed's fsolve gives 18.000000000000007 degrees.
    assert!(abs_diff_eq!(x0.q5.to_degrees(), 18.0, epsilon = 1e-9), "pitch {}", x0.q5.to_degrees());
    let run_at = |project: bool, tol: f64| {
        rudy::Simulation::new(CarvalloWhipple, p, x0)
            .times(rudy::linspace(0.0, 6.0, 61))
            .tolerances(tol, tol)
            .complete_state_each_step(project)
            .run()
            .unwrap()
    };
    let worst = |t: &rudy::Trajectory<CarvalloWhipple>| {
        t.column("holonomic").unwrap().iter().fold(0.0f64, |m, v| m.max(v.abs()))
    };
    // Projection (the default for constrained models) holds the contact on
    // the ground to rounding; without it the residual drifts, as PyDy's does.
    let (projected, free) = (run_at(true, 1.49012e-8), run_at(false, 1.49012e-8));
    assert!(worst(&projected) < 1e-14, "projected residual {:e}", worst(&projected));
    assert!(worst(&free) > 100.0 * worst(&projected).max(1e-16), "free residual {:e}", worst(&free));
    // Both are the same motion.
    let (a, b) = (projected.last(), free.last());
    assert!((a.q4 - b.q4).abs() < 1e-6 && (a.q7 - b.q7).abs() < 1e-6, "{} {} vs {} {}", a.q4, a.q7, b.q4, b.q7);
}

/// Upright and straight ahead at a constant speed, the ground carries the
/// weight as statics says: the front wheel's share is `g sum(m x) / w`
/// with the benchmark's wheelbase `w = 1.02 m` and masses at their
/// distances ahead of the rear contact (Meijaard et al. 2007, Table 1: rear
/// wheel 2 kg at 0, rear frame 85 kg at 0.3 m, front frame 4 kg at 0.9 m,
/// front wheel 3 kg at w), 309.30 N at any speed, and no friction force
/// along or across the wheel. By `constraint_forces` and by an output.
#[test]
fn the_front_wheel_carries_its_static_share_of_the_weight() {
    let p = benchmark_params();
    let r = CarvalloWhippleSpecifieds::default();
    let expected = 9.81 * (2.0 * 0.0 + 85.0 * 0.3 + 4.0 * 0.9 + 3.0 * 1.02) / 1.02;
    let q = crate::models::BicycleNormalForceConstants::from_array(&p.to_array());
    let at = crate::models::BicycleNormalForce::OUTPUT_NAMES.iter().position(|n| *n == "front_normal").unwrap();
    for v in [1.0, 4.6, 8.0] {
        let x = upright_state(&p, v).unwrap();
        let lam = CarvalloWhipple::constraint_forces(0.0, &x, &r, &p).unwrap();
        assert!((lam[1] - expected).abs() < 1e-9 * expected, "{lam:?} vs {expected}");
        assert!(lam[0].abs() < 1e-9 && lam[2].abs() < 1e-9, "{lam:?}");
        let out = crate::models::BicycleNormalForce::outputs(0.0, &x, &Default::default(), &q);
        assert!((out[at] - expected).abs() < 1e-9 * expected, "{out:?}");
    }
}

/// Below its weave speed (4.3 m/s for the benchmark bicycle) the bicycle
/// falls over: a stop event at 45 degrees of roll ends the run there, at
/// the time bisection finds on a dense run (samples every 10 ms up to the
/// first past 45 degrees, then plain runs to the bracket's midpoints).
#[test]
fn a_stop_event_ends_a_falling_bicycle_at_45_degrees_of_roll() {
    let p = benchmark_params();
    let mut x0 = CarvalloWhippleState::from(upright_state(&p, 3.0).unwrap());
    x0.u4 = 0.02;
    let quarter = std::f64::consts::FRAC_PI_4;
    let simulation =
        || rudy::Simulation::new(CarvalloWhipple, p, x0).method(rudy::Method::Dop853).tolerances(1e-11, 1e-11);
    let fallen = rudy::Event::new("fallen", move |_, x: &CarvalloWhippleState| x.q4.abs() - quarter).rising();
    let run = simulation().times(rudy::linspace(0.0, 4.0, 41)).event(fallen).run().unwrap();
    let stop = run.stopped_by().expect("the bicycle falls");
    assert_eq!(stop.name, "fallen");
    assert!((CarvalloWhippleState::from(stop.before).q4.abs() - quarter).abs() < 1e-9);
    assert!(run.times().iter().all(|&t| t <= stop.t));
    // The dense run's bracket, then bisection on plain runs' end times.
    let dense = simulation()
        .times(rudy::linspace(0.0, 4.0, 401))
        .observe(|_, x| if x.q4.abs() > quarter { rudy::Control::Stop } else { rudy::Control::Continue })
        .run()
        .unwrap();
    let hi = dense.stopped_at().expect("the dense run passes 45 degrees");
    let (mut lo, mut hi) = (hi - 0.01, hi);
    let roll_at = |t: f64| simulation().times([0.0, t]).run().unwrap().last().q4.abs() - quarter;
    while hi - lo > 1e-10 {
        let mid = 0.5 * (lo + hi);
        if roll_at(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    assert!((stop.t - hi).abs() < 1e-8, "event at {} s, bisection {hi} s", stop.t);
}
