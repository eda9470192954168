//! The rocket car (seed 1.18, `examples/rocket_car.rs`): the macro's
//! extended Kane's equations against SymPy's (the seed's steps and
//! KanesMethod, which agree; `tests/reference/rocket_car.json`), ordinary
//! Kane's equations without thrust, the kinetic energy conserved when no
//! force works, and the straight run against the rocket equation's closed
//! form.

use crate::models::rocket::*;
use crate::reference::{num, nums, reference};
use rudy::{Method, Simulation};

fn constants_of(sample: &serde_json::Value) -> RocketCarConstants {
    let c = |k: &str| num(&sample["constants"][k]);
    RocketCarConstants {
        L: c("L"),
        l: c("l"),
        a: c("a"),
        b: c("b"),
        r1: c("r1"),
        r2: c("r2"),
        M1: c("M1"),
        M2: c("M2"),
        I1z: c("I1z"),
        I2z: c("I2z"),
        J1: c("J1"),
        J2: c("J2"),
    }
}

/// The sample's state with its dependent speeds completed from the rolling
/// constraints.
fn state_of(sample: &serde_json::Value, p: &RocketCarConstants, r: &RocketCarSpecifieds) -> RocketCarState {
    let s = |k: &str| num(&sample["state"][k]);
    let mut x = RocketCarState::from([0.0; 16]);
    (x.q1, x.q2, x.q3, x.q4, x.q5, x.q6, x.q7, x.q8) =
        (s("q1"), s("q2"), s("q3"), s("q4"), s("q5"), s("q6"), s("q7"), s("q8"));
    (x.u1, x.u2) = (s("u1"), s("u2"));
    RocketCar::complete_state(&x.into(), r, p).unwrap().into()
}

#[test]
fn the_extended_kane_equations_are_sympys() {
    let reference = reference("rocket_car.json");
    for (k, sample) in reference["samples"].as_array().unwrap().iter().enumerate() {
        let p = constants_of(sample);
        let mut r = RocketCarSpecifieds { m: num(&sample["m"]), C: num(&sample["C"]), m_dt: num(&sample["m_dt"]) };
        let x = state_of(sample, &p, &r);
        let dx = RocketCarState::from(RocketCar::rhs(0.0, &x.into(), &r, &p).unwrap());
        let qdot = nums(&sample["qdot"]);
        let ours = [dx.q1, dx.q2, dx.q3, dx.q4, dx.q5, dx.q6, dx.q7, dx.q8];
        let close = |a: f64, b: f64, what: &str| {
            assert!((a - b).abs() < 1e-11 * b.abs().max(1.0), "sample {k} {what}: rudy {a}, SymPy {b}")
        };
        for i in 0..8 {
            close(ours[i], qdot[i], &format!("q{}'", i + 1));
        }
        let udot = nums(&sample["udot"]);
        close(dx.u1, udot[0], "u1'");
        close(dx.u2, udot[1], "u2'");
        // m' = 0: ordinary Kane's equations of a particle of mass m.
        r.m_dt = 0.0;
        let dx = RocketCarState::from(RocketCar::rhs(0.0, &x.into(), &r, &p).unwrap());
        let plain = nums(&sample["udot_without_thrust"]);
        close(dx.u1, plain[0], "u1' without thrust");
        close(dx.u2, plain[1], "u2' without thrust");
    }
}

#[test]
fn without_thrust_the_kinetic_energy_is_conserved() {
    // No force works on the rolling, frictionless car: a steered run at
    // constant mass keeps its kinetic energy.
    let p = car();
    let still = Burn { initial: 5.0, burn_out: 5.0, burn: 1.0, exhaust: 0.0 };
    let mut x = RocketCarState::from([0.0; 16]);
    (x.q4, x.u1, x.u2) = (0.3, 0.4, 3.0);
    let x = RocketCar::complete_state(&x.into(), &still.at(0.0), &p).unwrap();
    let run = Simulation::new(RocketCar, p, x.into())
        .specifieds_fn(move |t, _| still.at(t))
        .times(rudy::linspace(0.0, 5.0, 51))
        .method(Method::Dop853)
        .tolerances(1e-11, 1e-11)
        .run()
        .unwrap();
    let energy = run.column("kinetic_energy").unwrap();
    let steer = run.column("q4").unwrap();
    assert!((steer[50] - steer[0]).abs() > 0.1, "the car steers: {} -> {}", steer[0], steer[50]);
    for e in &energy {
        assert!((e - energy[0]).abs() < 1e-8 * energy[0], "energy {e} vs {}", energy[0]);
    }
}

#[test]
fn in_a_straight_run_the_speed_follows_the_rocket_equation() {
    // Steer 0: (K + m) u2' = -C m' with the effective inertia K = M1 + M2 +
    // 2 J1 / r1^2 + 2 J2 / r2^2 (the wheels spin at u2 / r), so with m = m0
    // - k t and constant C, u2(t) = u2(0) + C ln((K + m0) / (K + m0 - k t)).
    let p = car();
    let burn = Burn { initial: 12.0, burn_out: 2.0, burn: 5.0, exhaust: 250.0 };
    let mut x = RocketCarState::from([0.0; 16]);
    x.u2 = 1.0;
    let x = RocketCar::complete_state(&x.into(), &burn.at(0.0), &p).unwrap();
    let run = Simulation::new(RocketCar, p, x.into())
        .specifieds_fn(move |t, _| burn.at(t))
        .times(rudy::linspace(0.0, 4.5, 10))
        .method(Method::Dop853)
        .tolerances(1e-12, 1e-12)
        .run()
        .unwrap();
    let k_eff = p.M1 + p.M2 + 2.0 * p.J1 / (p.r1 * p.r1) + 2.0 * p.J2 / (p.r2 * p.r2);
    let k = (burn.initial - burn.burn_out) / burn.burn;
    for (t, u2) in run.times().iter().zip(run.column("u2").unwrap()) {
        let want = 1.0 + burn.exhaust * ((k_eff + burn.initial) / (k_eff + burn.initial - k * t)).ln();
        assert!((u2 - want).abs() < 1e-9 * want, "t = {t}: u2 = {u2}, rocket equation {want}");
    }
    let last = run.last();
    assert!(last.q2.abs() < 1e-12 && last.q3.abs() < 1e-12, "a straight run stays straight");
}

#[test]
fn a_mass_that_burns_to_zero_stops_the_run_naming_it() {
    let p = car();
    // The propellant would be gone at t = 1.
    let overburn = Burn { initial: 1.0, burn_out: -1.0, burn: 2.0, exhaust: 100.0 };
    let mut x = RocketCarState::from([0.0; 16]);
    x.u2 = 1.0;
    let err = Simulation::new(RocketCar, p, x)
        .specifieds_fn(move |t, _| overburn.at(t))
        .complete_initial_state()
        .times(rudy::linspace(0.0, 2.0, 21))
        .run()
        .err()
        .unwrap();
    match &err {
        rudy::SimError::Rhs { t, error: rudy::RhsError::NonPositiveMass { specified, value } } => {
            // The first evaluation past the zero crossing: m(t) = 1 - t <= 0.
            assert!(*t >= 1.0 && *t < 2.0, "t = {t}");
            assert_eq!(specified.name, "m");
            assert!((value - (1.0 - t)).abs() < 1e-12, "{value} at {t}");
        }
        other => panic!("{other}"),
    }
    assert!(err.to_string().starts_with("at t = "), "{err}");
    assert!(err.to_string().contains(": the mass `m` is -"), "{err}");
}
