//! Events and impacts: located crossings, stops, resets and Newton impacts
//! through the model's own mass matrix, against closed forms.

use rudy::{linspace, Event, Impact, Method, Simulation};

rudy::model! {
    /// A point mass falling along `N.y` (its height `y`, its speed `v`).
    pub struct Ball;
    constants { m, g }
    coordinates { y }
    speeds { v }
    kinematics { y.dt() == v }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P = O.locatenew(y * N.y);
    P.set_vel(N, v * N.y);
    let ball = Particle::new("ball", P, m);
    gravity(-g * N.y);
}

/// The bouncing ball from `h0` at rest, restitution `e`: the k-th impact
/// at `t1 (1 + 2 e + .. + 2 e^(k-1))` with `t1 = sqrt(2 h0 / g)`, rebound
/// speed `e^k sqrt(2 g h0)`, apex `e^(2k) h0`, at rest at
/// `t1 (1 + e) / (1 - e)`.
#[test]
fn a_bouncing_ball_meets_the_closed_forms() {
    let (h0, g, e) = (1.5, 9.81, 0.7);
    let c = BallConstants { m: 0.3, g };
    let floor = Event::new("floor", |_, x: &BallState| x.y)
        .falling()
        .impact(Impact::new(|_, x: &BallState, out| out[0] = x.v, &[e]).rest_speed(1e-11));
    let run = Simulation::new(Ball, c, BallState { y: h0, v: 0.0 })
        .times(linspace(0.0, 10.0, 101))
        .method(Method::Dop853)
        .tolerances(1e-13, 1e-13)
        .event(floor)
        .run()
        .unwrap();
    let t1 = (2.0 * h0 / g).sqrt();
    let v1 = (2.0 * g * h0).sqrt();
    let events = run.events();
    assert!(events.len() > 40, "{} impacts", events.len());
    let mut t_k = t1;
    for (k, ev) in events.iter().enumerate() {
        assert_eq!(ev.name, "floor");
        let rebound = e.powi(k as i32 + 1) * v1;
        assert!((ev.t - t_k).abs() < 1e-10, "impact {k}: t = {} vs {t_k}", ev.t);
        if !ev.at_rest {
            assert!((ev.after[1] - rebound).abs() < 1e-10, "impact {k}: v+ = {} vs {rebound}", ev.after[1]);
            // The apex of the next flight, v+^2 / 2g, is e^(2(k+1)) h0.
            let apex = ev.after[1] * ev.after[1] / (2.0 * g);
            assert!((apex - e.powi(2 * (k as i32 + 1)) * h0).abs() < 1e-10);
            // Newton's impact on one particle: the impulse is m (v+ - v-).
            assert!((ev.impulses[0] - 0.3 * (ev.after[1] - ev.before[1])).abs() < 1e-12);
        }
        t_k += 2.0 * rebound / g;
    }
    let rest = run.stopped_by().expect("the ball comes to rest");
    assert!(rest.at_rest && rest.after[1] == 0.0);
    let t_rest = t1 * (1.0 + e) / (1.0 - e);
    assert!((rest.t - t_rest).abs() < 1e-10, "at rest at {} vs {t_rest}", rest.t);
    // The samples end before the rest; each is on its parabola (none below
    // the floor).
    assert!(*run.times().last().unwrap() <= rest.t);
    assert!(run.states().iter().all(|x| x[0] >= -1e-12));
}

#[test]
fn a_stop_event_ends_the_run_where_the_function_crosses() {
    let c = BallConstants { m: 1.0, g: 9.81 };
    // Falling from 2 m: y = 1 at t = sqrt(2 / g).
    for method in [Method::DormandPrince, Method::Dop853, Method::Radau, Method::Rk4 { h: 0.01 }] {
        let run = Simulation::new(Ball, c, BallState { y: 2.0, v: 0.0 })
            .times(linspace(0.0, 2.0, 21))
            .method(method)
            .tolerances(1e-12, 1e-12)
            .event(Event::new("halfway", |_, x: &BallState| x.y - 1.0).falling())
            .run()
            .unwrap();
        let stop = run.stopped_by().unwrap();
        let want = (2.0 / 9.81f64).sqrt();
        // RK4's step error on a parabola is zero and its Hermite cubic is
        // exact: every method locates to the tolerance.
        assert!((stop.t - want).abs() < 1e-10, "{method:?}: {} vs {want}", stop.t);
        assert_eq!(run.times().len(), 5, "{method:?}: the samples up to 0.4 s");
    }
}

#[test]
fn a_recorded_event_and_a_reset_leave_the_run_going() {
    let c = BallConstants { m: 1.0, g: 0.0 };
    // Uniform motion at 1 m/s from 0: crossings of y = 0.25 k recorded;
    // a reset at y = 1 sends it back to 0 (a relabelling).
    let run = Simulation::new(Ball, c, BallState { y: 0.0, v: 1.0 })
        .times(linspace(0.0, 2.5, 6))
        .max_step(0.05)
        .event(Event::new("quarter", |_, x: &BallState| (x.y * 4.0 * std::f64::consts::PI).sin()).record())
        .event(
            Event::new("wrap", |_, x: &BallState| x.y - 1.0)
                .rising()
                .reset(|_, x: &BallState| BallState { y: 0.0, v: x.v }),
        )
        .run()
        .unwrap();
    let wraps: Vec<f64> = run.events().iter().filter(|e| e.name == "wrap").map(|e| e.t).collect();
    assert_eq!(wraps.len(), 2);
    assert!((wraps[0] - 1.0).abs() < 1e-10 && (wraps[1] - 2.0).abs() < 1e-10, "{wraps:?}");
    // The sample at 2.5 s is half a metre past the second wrap.
    assert!((run.last().y - 0.5).abs() < 1e-9);
    assert!(run.stopped_by().is_none());
    let quarters = run.events().iter().filter(|e| e.name == "quarter").count();
    // sin(4 pi y) is zero at every quarter metre: 0.25, 0.5, 0.75 and 1
    // (with the wrap, where y jumps to 0 and the function waits at zero),
    // twice, then 0.25 and 0.5 of the third lap (2.5 s, the end).
    assert_eq!(quarters, 10, "{:?}", run.events().iter().map(|e| (&e.name, e.t)).collect::<Vec<_>>());
}

#[test]
fn bad_events_are_errors_naming_the_event_and_the_time() {
    let c = BallConstants { m: 1.0, g: 9.81 };
    let bad_e = Event::new("floor", |_, x: &BallState| x.y)
        .falling()
        .impact(Impact::new(|_, x: &BallState, out| out[0] = x.v, &[1.5]));
    let err =
        Simulation::new(Ball, c, BallState { y: 1.0, v: 0.0 }).times([0.0, 1.0]).event(bad_e).run().err().unwrap();
    assert_eq!(
        err.to_string(),
        "the event `floor` at t = 0: the coefficient of restitution of contact row 0 is 1.5, outside [0, 1]"
    );
    // A contact velocity that no speed moves.
    let still = Event::new("floor", |_, x: &BallState| x.y)
        .falling()
        .impact(Impact::new(|_, _: &BallState, out| out[0] = 0.0, &[0.5]).rest_speed(-1.0));
    let err =
        Simulation::new(Ball, c, BallState { y: 1.0, v: 0.0 }).times([0.0, 1.0]).event(still).run().err().unwrap();
    match err {
        rudy::SimError::Event { event, t, error: rudy::EventError::SingularImpact { row: Some(0) } } => {
            assert_eq!(event, "floor");
            assert!((t - (2.0 / 9.81f64).sqrt()).abs() < 1e-6);
        }
        other => panic!("{other}"),
    }
    // A function that is NaN.
    let nan = Event::new("nan", |_, x: &BallState| if x.y < 0.5 { f64::NAN } else { x.y });
    let err = Simulation::new(Ball, c, BallState { y: 1.0, v: 0.0 }).times([0.0, 1.0]).event(nan).run().err().unwrap();
    assert!(err.to_string().starts_with("the event `nan` at t = "), "{err}");
    // Elastic chattering capped: e = 1 never rests; the cap is named.
    let elastic = Event::new("floor", |_, x: &BallState| x.y)
        .falling()
        .impact(Impact::new(|_, x: &BallState, out| out[0] = x.v, &[1.0]));
    let err = Simulation::new(Ball, c, BallState { y: 1e-3, v: 0.0 })
        .times([0.0, 10.0])
        .max_events(50)
        .event(elastic)
        .run()
        .err()
        .unwrap();
    assert!(err.to_string().contains("more than 50 events"), "{err}");
}

rudy::model! {
    /// The ball with its floor declared: an impact at the point `P` along
    /// `N.y`, restitution `e` (a constant), and a stop at a height.
    pub struct FloorBall;
    constants { m, g, e }
    coordinates { y }
    speeds { v }
    kinematics { y.dt() == v }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P = O.locatenew(y * N.y);
    P.set_vel(N, v * N.y);
    let ball = Particle::new("ball", P, m);
    gravity(-g * N.y);
    events {
        floor = P.pos_from(O).dot(N.y).impact(P, N.y, e);
        high = (y - 10.0).rising().stop();
        apex = v.falling().record();
    }
}

#[test]
fn a_model_declares_its_events_and_impacts() {
    let (h0, g, e) = (1.5, 9.81, 0.7);
    assert_eq!(FloorBall::EVENT_NAMES, ["floor", "high", "apex"]);
    let c = FloorBallConstants { m: 0.3, g, e };
    let run = Simulation::new(FloorBall, c, FloorBallState { y: h0, v: 0.0 })
        .times(linspace(0.0, 5.0, 51))
        .method(Method::Dop853)
        .tolerances(1e-13, 1e-13)
        .rest_speed_on("floor", 1e-11)
        .run()
        .unwrap();
    let t1 = (2.0 * h0 / g).sqrt();
    let v1 = (2.0 * g * h0).sqrt();
    let floors: Vec<_> = run.events().iter().filter(|ev| ev.name == "floor").collect();
    let apexes: Vec<_> = run.events().iter().filter(|ev| ev.name == "apex").collect();
    let mut t_k = t1;
    for (k, ev) in floors.iter().enumerate() {
        assert!((ev.t - t_k).abs() < 1e-10, "impact {k}: {} vs {t_k}", ev.t);
        let rebound = e.powi(k as i32 + 1) * v1;
        if !ev.at_rest {
            assert!((ev.after[1] - rebound).abs() < 1e-10);
            // The next apex: half a flight later, at e^(2(k+1)) h0.
            let apex = apexes.iter().find(|a| a.t > ev.t).unwrap();
            assert!((apex.t - (ev.t + rebound / g)).abs() < 1e-10);
            assert!((apex.before[0] - e.powi(2 * (k as i32 + 1)) * h0).abs() < 1e-10);
        }
        t_k += 2.0 * rebound / g;
    }
    let rest = run.stopped_by().unwrap();
    assert!(rest.at_rest && (rest.t - t1 * (1.0 + e) / (1.0 - e)).abs() < 1e-10);
    // The declared stop: thrown up past 10 m.
    let run =
        Simulation::new(FloorBall, c, FloorBallState { y: 0.5, v: 20.0 }).times(linspace(0.0, 5.0, 51)).run().unwrap();
    let stop = run.stopped_by().unwrap();
    // y = 0.5 + 20 t - g t^2 / 2 = 10 at its first root.
    let want = (20.0 - (400.0 - 2.0 * g * 9.5f64).sqrt()) / g;
    assert_eq!(stop.name, "high");
    assert!((stop.t - want).abs() < 1e-9, "{} vs {want}", stop.t);
    // An unknown event's reset is named.
    let err = Simulation::new(FloorBall, c, FloorBallState { y: 0.5, v: 0.0 })
        .times([0.0, 1.0])
        .reset_on("flor", |_, x: &FloorBallState| *x)
        .run()
        .err()
        .unwrap();
    assert_eq!(err.to_string(), "no event `flor`: the model's events are floor, high, apex");
}

rudy::model! {
    /// A simple pendulum (q from the downward vertical) and a wall at
    /// `q = qw` that its bob strikes, moving along `N.x`, with restitution `e`.
    pub struct WallPendulum;
    constants { m, l, g, e, qw }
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
    events {
        wall = (q - qw).impact(P, N.x, e);
    }
}

/// The impacts' times and speeds against SciPy's `solve_ivp` (DOP853,
/// rtol 1e-12) with a terminal event restarted after each impact
/// (`tests/reference/make_events.py`).
#[test]
fn a_pendulum_striking_a_wall_has_scipys_event_times() {
    let r = crate::reference::reference("events.json");
    let w = &r["pendulum_wall"];
    let number = |v: &serde_json::Value| v.as_str().map_or_else(|| v.as_f64().unwrap(), |s| s.parse().unwrap());
    let c = WallPendulumConstants {
        m: 1.3,
        l: number(&w["constants"]["l"]),
        g: number(&w["constants"]["g"]),
        e: number(&w["constants"]["e"]),
        qw: number(&w["q_wall"]),
    };
    let t_end = number(&w["t_end"]);
    let run = Simulation::new(WallPendulum, c, WallPendulumState { q: number(&w["q0"]), u: 0.0 })
        .times(linspace(0.0, t_end, 61))
        .method(Method::Dop853)
        .tolerances(1e-12, 1e-12)
        .run()
        .unwrap();
    let impacts = w["impacts"].as_array().unwrap();
    assert_eq!(run.events().len(), impacts.len());
    for (ev, want) in run.events().iter().zip(impacts) {
        let (t, before, after) = (number(&want["t"]), number(&want["u_before"]), number(&want["u_after"]));
        assert!((ev.t - t).abs() < 1e-9, "t = {} vs SciPy's {t}", ev.t);
        assert!((ev.before[1] - before).abs() < 1e-9, "u- = {} vs {before}", ev.before[1]);
        // The rebound, -e u-, from the model's mass matrix and the bob's
        // partial velocity along the wall's normal.
        assert!((ev.after[1] + c.e * ev.before[1]).abs() < 1e-12);
        assert!((ev.after[1] - after).abs() < 1e-9);
    }
    let last = run.last();
    let final_state: Vec<f64> = w["final"].as_array().unwrap().iter().map(number).collect();
    assert!((last.q - final_state[0]).abs() < 1e-8 && (last.u - final_state[1]).abs() < 1e-8, "{last:?}");
}

/// McGeer's rimless wheel (`examples/rimless_wheel.rs`): the impact the
/// library derives from the model's mass matrix and its stance constraint
/// is the closed form `w+ = cos(2 alpha) w-` at every strike, and the
/// steps settle on `w* = cot(2 alpha) sqrt(4 (g/l) sin(alpha) sin(gamma))`
/// (Tedrake, Underactuated Robotics, "Simple models of walking").
#[test]
fn the_rimless_wheel_has_mcgeers_impact_map_and_rolling_speed() {
    use crate::models::rimless::{rate, walk, RimlessWheelConstants};
    for (alpha, gamma, l) in [(std::f64::consts::PI / 10.0, 0.08, 1.0), (std::f64::consts::PI / 8.0, 0.12, 0.7)] {
        let c = RimlessWheelConstants { m: 2.0, l, g: 9.81, gamma };
        let run = walk(c, alpha, 1.6 / l.sqrt(), 40.0).unwrap();
        let strikes: Vec<_> = run.events().iter().filter(|e| e.name == "strike").collect();
        assert!(strikes.len() > 40, "{} strikes", strikes.len());
        for e in &strikes {
            let (before, after) = (rate(&c, &e.before.into()), rate(&c, &e.after.into()));
            // (The located state is on its constraints to about 1e-12.)
            assert!((after / before - (2.0 * alpha).cos()).abs() < 1e-11, "{} vs cos 2 alpha", after / before);
            // On the new stance constraint, at rest along the new spoke.
            assert!((e.after[0] * e.after[2] + e.after[1] * e.after[3]).abs() < 1e-12);
        }
        let steady = (4.0 * c.g / l * alpha.sin() * gamma.sin()).sqrt() / (2.0 * alpha).tan();
        let last = rate(&c, &strikes.last().unwrap().after.into());
        assert!((last - steady).abs() < 1e-9, "w+ = {last} vs w* = {steady}");
    }
}

/// The compass-gait walker (`examples/compass_gait.rs`) against an
/// independent SciPy implementation (`tests/reference/make_events.py`: the
/// stance phase by SymPy's LagrangesMethod on the two angles, the heel
/// strike by conservation of angular momentum). The library's heel strike,
/// a relabelling and the impact of the new stance constraint through the
/// four-speed mass matrix, is the angular-momentum map; its period-one gait
/// by Newton on the step-to-step map is SciPy's `fsolve`'s.
#[test]
fn the_compass_gait_has_the_angular_momentum_heel_strike_and_scipys_gait() {
    use crate::models::compass_gait::{
        after_strike, period_one, step, swap, CompassGait, CompassGaitConstants, CompassGaitSpecifieds,
        CompassGaitState,
    };
    use crate::reference::{num, nums};
    let r = crate::reference::reference("events.json");
    let w = &r["compass_gait"];
    let k = &w["constants"];
    let f = |v: &serde_json::Value| v.as_f64().unwrap();
    let c = CompassGaitConstants {
        mH: f(&k["mH"]),
        m: f(&k["m"]),
        a: f(&k["a"]),
        b: f(&k["b"]),
        g: f(&k["g"]),
        gamma: num(&k["gamma"]),
    };
    // The heel strike at a state of the reference's choosing.
    let before = nums(&w["heel_strike"]["before"]);
    let after = nums(&w["heel_strike"]["after"]);
    let x = CompassGaitState {
        phi1: before[0],
        phi2: before[1],
        xf: 0.0,
        yf: 0.0,
        w1: before[2],
        w2: before[3],
        vxf: 0.0,
        vyf: 0.0,
    };
    let mut strike = Event::new("heel strike", |_, x: &CompassGaitState| x.phi1 + x.phi2)
        .reset(move |_, x: &CompassGaitState| swap(&c, x))
        .impact(Impact::new(|_, _: &CompassGaitState, _| {}, &[]));
    let y = strike.fire(&CompassGait, &c, CompassGaitSpecifieds {}, 0.0, &x).unwrap();
    let got = [y.phi1, y.phi2, y.w1, y.w2];
    for (g, want) in got.iter().zip(&after) {
        assert!((g - want).abs() < 1e-12, "{got:?} vs {after:?}");
    }
    // The new stance foot stands still; the old one (now swinging) lifts.
    assert!(y.vxf.abs() < 1e-14 && y.vyf.abs() < 1e-14 && y.xf == 0.0 && y.yf == 0.0);
    // The period-one gait.
    let p = &w["period_one"];
    let gait = period_one(c, [0.25, 1.0, 0.5]).unwrap();
    let want = [num(&p["alpha"]), num(&p["w1"]), num(&p["w2"])];
    for (g, want) in gait.iter().zip(&want) {
        assert!((g - want).abs() < 1e-8, "{gait:?} vs SciPy's {want:?}");
    }
    let (_, record) = step(c, after_strike(gait[0], gait[1], gait[2])).unwrap();
    assert!((record.t - num(&p["step_time"])).abs() < 1e-9, "step time {} vs {}", record.t, num(&p["step_time"]));
}

/// The start and the end of contact, as documented: a ball released on the
/// floor is at rest there at once; one thrown up from it leaves it and
/// strikes it a flight later; a plastic impact leaves it at rest.
#[test]
fn contact_at_the_start_and_a_plastic_impact_end_at_rest() {
    let g = 9.81;
    let c = BallConstants { m: 1.0, g };
    let floor = |e: f64| {
        Event::new("floor", |_, x: &BallState| x.y)
            .falling()
            .impact(Impact::new(|_, x: &BallState, out| out[0] = x.v, &[e]))
    };
    let run = |x0: BallState, e: f64| {
        Simulation::new(Ball, c, x0)
            .times(linspace(0.0, 2.0, 21))
            .method(Method::Dop853)
            .tolerances(1e-12, 1e-12)
            .event(floor(e))
            .run()
            .unwrap()
    };
    let released = run(BallState { y: 0.0, v: 0.0 }, 0.5);
    let rest = released.stopped_by().unwrap();
    assert!(rest.at_rest && rest.t == 0.0 && released.events().len() == 1);
    let thrown = run(BallState { y: 0.0, v: 3.0 }, 0.5);
    let first = &thrown.events()[0];
    assert!((first.t - 2.0 * 3.0 / g).abs() < 1e-10 && (first.after[1] - 1.5).abs() < 1e-10, "{}", first.t);
    let plastic = run(BallState { y: 1.0, v: 0.0 }, 0.0);
    let rest = plastic.stopped_by().unwrap();
    assert!(rest.at_rest && (rest.t - (2.0 / g).sqrt()).abs() < 1e-10 && rest.after[1] == 0.0);
    assert_eq!(plastic.events().len(), 1);
}

rudy::model! {
    /// A rod of length `L` in the plane, its centre `C` at `(x, y)`, at
    /// angle `th`; its ends `E1`, `E2` strike the floor with restitutions
    /// `e1`, `e2`.
    pub struct FallingRod;
    constants { m, L, g, e1, e2 }
    coordinates { x, y, th }
    speeds { vx, vy, w }
    kinematics { x.dt() == vx; y.dt() == vy; th.dt() == w }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(th, N.z);
    A.set_ang_vel(N, w * N.z);
    let O = Point::fixed_in(N);
    let C = O.locatenew(x * N.x + y * N.y);
    C.set_vel(N, vx * N.x + vy * N.y);
    let E1 = C.locatenew(-L / 2 * A.x);
    E1.v2pt_theory(C, N, A);
    let E2 = C.locatenew(L / 2 * A.x);
    E2.v2pt_theory(C, N, A);
    let rod = RigidBody::new(C, A, m, inertia(A, 0, m * L.powi(2) / 12, m * L.powi(2) / 12));
    gravity(-g * N.y);
    events {
        end1 = E1.pos_from(O).dot(N.y).impact(E1, N.y, e1);
        end2 = E2.pos_from(O).dot(N.y).impact(E2, N.y, e2);
    }
}

/// A rod falling flat strikes the floor with both ends at once: the two
/// contacts are one impact, Newton's restitution at each end (`v1+ = e1 v`,
/// `v2+ = e2 v` for an approach at `v`), so the centre rebounds at
/// `(e1 + e2) v / 2` and the rod turns at `(e2 - e1) v / L`, the impulses
/// `P1 + P2 = m v (1 + (e1 + e2) / 2)` and `P2 - P1 = m v (e2 - e1) / 6`.
#[test]
fn simultaneous_contacts_are_one_impact() {
    let (m, l, g, e1, e2, h) = (2.0, 1.2, 9.81, 0.3, 0.7, 0.8);
    let c = FallingRodConstants { m, L: l, g, e1, e2 };
    let run = Simulation::new(FallingRod, c, FallingRodState { x: 0.0, y: h, th: 0.0, vx: 0.0, vy: 0.0, w: 0.0 })
        .times([0.0, 0.45])
        .method(Method::Dop853)
        .tolerances(1e-12, 1e-12)
        .run()
        .unwrap();
    let (first, second) = (&run.events()[0], &run.events()[1]);
    assert_eq!((first.name.as_str(), second.name.as_str()), ("end1", "end2"));
    let t1 = (2.0 * h / g).sqrt();
    assert!(first.t == second.t && (first.t - t1).abs() < 1e-10);
    let v = (2.0 * g * h).sqrt();
    let after = FallingRodState::from(first.after);
    assert!((after.vy - (e1 + e2) * v / 2.0).abs() < 1e-10, "vy+ = {}", after.vy);
    assert!((after.w - (e2 - e1) * v / l).abs() < 1e-10, "w+ = {}", after.w);
    let (p1, p2) = (first.impulses[0], second.impulses[0]);
    assert!((p1 + p2 - m * v * (1.0 + (e1 + e2) / 2.0)).abs() < 1e-10);
    assert!((p2 - p1 - m * v * (e2 - e1) / 6.0).abs() < 1e-10, "{p1} {p2}");
}

/// A reset that leaves a constraint is an error naming the event, the time
/// and the constraint, never a silently corrected state.
#[test]
fn a_reset_off_the_constraints_is_an_error() {
    use crate::models::rimless::{RimlessWheel, RimlessWheelConstants, RimlessWheelState};
    let c = RimlessWheelConstants { m: 1.0, l: 1.0, g: 9.81, gamma: 0.08 };
    let bad = Event::new("strike", |_, x: &RimlessWheelState| x.x - 0.3)
        .rising()
        .reset(|_, x: &RimlessWheelState| RimlessWheelState { x: x.x - 0.1, ..*x });
    let err = Simulation::new(RimlessWheel, c, RimlessWheelState { x: 0.0, y: 1.0, vx: 1.5, vy: 0.0 })
        .times([0.0, 2.0])
        .event(bad)
        .run()
        .err()
        .unwrap();
    match &err {
        rudy::SimError::Event { event, t, error: rudy::EventError::Constraint { constraint, residual } } => {
            assert_eq!(event, "strike");
            assert!(*t > 0.0 && residual.abs() > 1e-3, "{t} {residual}");
            assert_eq!(constraint, "x.powi(2) + y.powi(2) == l.powi(2)");
        }
        other => panic!("{other}"),
    }
    assert!(err.to_string().starts_with("the event `strike` at t = "), "{err}");
}
