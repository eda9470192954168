//! Whole-simulation wall time for every example, with the settings of PyDy's
//! `System.integrate()` runs in `tests/reference/pydy/RESULTS.md`
//! ("Simulations used"): the same model, initial state, output times and
//! tolerances (odeint's defaults, rtol = atol = 1.49e-8, for Dormand-Prince).
//!
//! `cargo bench --bench simulate`

#[path = "../../tests/support/models.rs"]
mod models;

use models::*;
use rudy::prelude::*;

fn main() {
    divan::main();
}

const TOL: f64 = 1.49012e-8;
const HANGING: f64 = -std::f64::consts::FRAC_PI_2 + 0.1;

#[divan::bench]
fn mmsd1() -> usize {
    let p = Springs1Constants { m: [1.0], k: [10.0], c: [0.5] };
    let x0 = Springs1State { x: [0.1], v: [0.0] };
    Simulation::new(Springs1, p, x0).times(linspace(0.0, 10.0, 1000)).tolerances(TOL, TOL).run().unwrap().len()
}

#[divan::bench]
fn mmsd10() -> usize {
    let p = Springs10Constants { m: [1.0; 10], k: [10.0; 10], c: [0.5; 10] };
    let x0 = Springs10State { x: [0.1; 10], v: [0.0; 10] };
    Simulation::new(Springs10, p, x0).times(linspace(0.0, 10.0, 1000)).tolerances(TOL, TOL).run().unwrap().len()
}

#[divan::bench]
fn pend1() -> usize {
    let p = Cart1Constants { g: 9.81, m: [1.0; 2], l: [1.0] };
    let x0 = Cart1State { q: [0.0, HANGING], u: [0.0; 2] };
    Simulation::new(Cart1, p, x0).times(linspace(0.0, 10.0, 1000)).tolerances(TOL, TOL).run().unwrap().len()
}

#[divan::bench]
fn pend3() -> usize {
    let p = Cart3Constants { g: 9.81, m: [1.0; 4], l: [1.0; 3] };
    let x0 = Cart3State { q: [0.0, HANGING, HANGING, HANGING], u: [0.0; 4] };
    Simulation::new(Cart3, p, x0).times(linspace(0.0, 10.0, 1000)).tolerances(TOL, TOL).run().unwrap().len()
}

#[divan::bench]
fn pend10() -> usize {
    let p = Cart10Constants { g: 9.81, m: [1.0; 11], l: [1.0; 10] };
    let mut q = [HANGING; 11];
    q[0] = 0.0;
    let x0 = Cart10State { q, u: [0.0; 11] };
    Simulation::new(Cart10, p, x0).times(linspace(0.0, 10.0, 1000)).tolerances(TOL, TOL).run().unwrap().len()
}

#[divan::bench]
fn chaos() -> usize {
    use chaos::*;
    let p = ChaosPendulumConstants { lB: 0.2, h: 0.1, w: 0.2, mA: 0.01, mB: 0.1, g: 9.81 };
    let x0 = ChaosPendulumState { theta: 45f64.to_radians(), phi: 0.5f64.to_radians(), omega: 0.0, alpha: 0.0 };
    Simulation::new(ChaosPendulum, p, x0).times(linspace(0.0, 10.0, 300)).tolerances(TOL, TOL).run().unwrap().len()
}

#[divan::bench]
fn multidof() -> usize {
    use multidof::*;
    let p =
        MultiDofConstants { m_a: 1.0, m_b: 2.0, m_c: 1.0, g: 9.81, l: 2.0, I_B_bo: 2.0, c: 10.0, k: 60.0, k_T: 10.0 };
    let x0 = MultiDofState { q1: 1.0, q2: 0.0, q3: 0.0, u1: 0.0, u2: 0.0, u3: 0.0 };
    Simulation::with_specifieds(MultiDof, p, x0, MultiDofSpecifieds { F: 0.0, T: 1.0 })
        .times(linspace(0.0, 20.0, 500))
        .tolerances(TOL, TOL)
        .run()
        .unwrap()
        .len()
}

#[divan::bench]
fn astrobee() -> usize {
    use astrobee::*;
    let p = AstrobeeConstants { m: 7.0, I_x: 0.1083, I_y: 0.1083, I_z: 0.1083 };
    let mut x0 = AstrobeeState::from_array(&[0.0; 12]);
    x0.u_x = 0.2;
    x0.u_3 = 0.5;
    Simulation::new(Astrobee, p, x0).times(linspace(0.0, 50.0, 1000)).tolerances(TOL, TOL).run().unwrap().len()
}

#[divan::bench]
fn conical3() -> usize {
    use conical::*;
    let ten = 10f64.to_radians();
    let x0 = ConicalPendulumState { alpha: [ten; 3], beta: [ten; 3], omega: [0.0; 3], delta: [0.0; 3] };
    Simulation::new(ConicalPendulum, conical_params(), x0)
        .times(linspace(0.0, 10.0, 600))
        .tolerances(TOL, TOL)
        .run()
        .unwrap()
        .len()
}

/// The seed's 6 s run (180 samples) with projection onto the constraints
/// (the default), and without it.
#[divan::bench(args = [true, false])]
fn bicycle(project: bool) -> usize {
    use bicycle::*;
    let p = benchmark_params();
    let x0 = seed_initial_state(&p).unwrap();
    Simulation::new(CarvalloWhipple, p, x0)
        .times(linspace(0.0, 6.0, 180))
        .tolerances(TOL, TOL)
        .complete_state_each_step(project)
        .run()
        .unwrap()
        .len()
}

/// The seed's 1.20 run: Radau over 2 s from its initial state with
/// `solve_ivp`'s default tolerances (rtol 1e-3, atol 1e-6), as the seed
/// calls it, 200 output times.
#[divan::bench]
fn nbody_seed3_radau() -> usize {
    let p = nbody_seed::seed_constants();
    Simulation::new(nbody_seed::NBodyPendulum, p, nbody_seed::seed_initial_state())
        .times(linspace(0.0, 2.0, 200))
        .method(Method::Radau)
        .tolerances(1e-3, 1e-6)
        .run()
        .unwrap()
        .rhs_evaluations() as usize
}

rudy::model! {
    /// A simple pendulum (q from the downward vertical), for the cost of
    /// events: the same run with no event, with one armed that never
    /// fires, and with one fired at every swing through the bottom.
    pub struct EventPendulum;
    constants { m, l, g }
    coordinates { q }
    speeds { u }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q, N.z);
    let O = Point::fixed_in(N);
    let P = O.locatenew(-l * A.y);
    P.v2pt_theory(O, N, A);
    let bob = Particle::new("bob", P, m);
    gravity(-g * N.y);
}

fn event_pendulum<'a>() -> Simulation<'a, EventPendulum> {
    let p = EventPendulumConstants { m: 1.0, l: 0.8, g: 9.81 };
    Simulation::new(EventPendulum, p, EventPendulumState { q: 0.9, u: 0.0 })
        .times(linspace(0.0, 20.0, 1000))
        .tolerances(TOL, TOL)
}

/// 20 s of a swinging pendulum, no events.
#[divan::bench]
fn pendulum_no_events() -> usize {
    event_pendulum().run().unwrap().len()
}

/// The same run with a wall armed that it never reaches: the cost of
/// evaluating an event at every step.
#[divan::bench]
fn pendulum_event_armed() -> usize {
    let wall = Event::new("wall", |_, x: &EventPendulumState| x.q + 3.0).falling();
    event_pendulum().event(wall).run().unwrap().len()
}

/// The same run recording every swing through the bottom (22 crossings):
/// the cost of locating them.
#[divan::bench]
fn pendulum_event_located() -> usize {
    let bottom = Event::new("bottom", |_, x: &EventPendulumState| x.q).record();
    let run = event_pendulum().event(bottom).run().unwrap();
    run.events().len()
}
