//! McGeer's rimless wheel rolling down a slope: the simplest model of
//! walking (Tedrake, Underactuated Robotics, "Simple models of walking").
//! The hub, a point mass, rides on its stance spoke, a configuration
//! constraint about the stance foot; when the next spoke strikes the
//! ground the coordinates are relabelled to the new foot and the impact,
//! derived from the model's mass matrix and its constraint, keeps the hub's
//! velocity square to the new spoke: `w+ = cos(2 alpha) w-`. The steps
//! settle on the rolling speed `w* = cot(2 alpha) sqrt(4 (g/l) sin(alpha)
//! sin(gamma))`.

use rudy::prelude::*;

rudy::model! {
    /// The hub `H` of a rimless wheel on its stance spoke of length `l`, on
    /// a slope of `gamma`: `N.x` runs downhill along the slope, `N.y` is
    /// its normal, and the stance foot is the origin. (The other spokes,
    /// `2 alpha` apart, enter at the strikes.)
    pub struct RimlessWheel;
    constants { m, l, g, gamma }
    coordinates { x; dependent y }
    speeds { vx; dependent vy }
    kinematics { x.dt() == vx; y.dt() == vy }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let H = O.locatenew(x * N.x + y * N.y);
    H.set_vel(N, vx * N.x + vy * N.y);
    let hub = Particle::new("hub", H, m);
    gravity(g * (sin(gamma) * N.x - cos(gamma) * N.y));
    // The stance spoke; its time derivative is the velocity constraint.
    constraints { configuration: x.powi(2) + y.powi(2) == l.powi(2); }
    outputs {
        // The wheel's angular rate about the stance foot.
        rate = (y * vx - x * vy) / l.powi(2);
    }
}

/// The rate of the wheel about the stance foot.
pub fn rate(c: &RimlessWheelConstants, x: &RimlessWheelState) -> f64 {
    (x.y * x.vx - x.x * x.vy) / (c.l * c.l)
}

/// The wheel with spokes `2 alpha` apart, from its stance spoke upright at
/// rate `w0`, for `t_end`: each
/// strike (the next spoke reaches the ground, `x = l sin(alpha)`)
/// relabels the state to the new foot, `2 l sin(alpha)` downhill, and the
/// impact of the model's constraint follows; a wheel that rolls back stops.
pub fn walk(c: RimlessWheelConstants, alpha: f64, w0: f64, t_end: f64) -> Result<Trajectory<RimlessWheel>, SimError> {
    let step = 2.0 * c.l * alpha.sin();
    let strike = Event::new("strike", move |_, x: &RimlessWheelState| x.x - c.l * alpha.sin())
        .rising()
        .reset(move |_, x: &RimlessWheelState| RimlessWheelState { x: x.x - step, ..*x })
        // No contact rows: the new stance constraint is the impact's.
        .impact(Impact::new(|_, _: &RimlessWheelState, _| {}, &[]));
    let stall = Event::new("stall", move |_, x: &RimlessWheelState| rate(&c, x)).falling();
    Simulation::new(RimlessWheel, c, RimlessWheelState { x: 0.0, y: c.l, vx: w0 * c.l, vy: 0.0 })
        .times(linspace(0.0, t_end, 1001))
        .method(Method::Dop853)
        .tolerances(1e-12, 1e-12)
        .event(strike)
        .event(stall)
        .run()
}

fn main() -> Result<(), SimError> {
    let c = RimlessWheelConstants { m: 1.0, l: 1.0, g: 9.81, gamma: 0.08 };
    let alpha = std::f64::consts::PI / 10.0;
    let run = walk(c, alpha, 1.5, 30.0)?;
    let strikes: Vec<_> = run.events().iter().filter(|e| e.name == "strike").collect();
    for (k, e) in strikes.iter().enumerate().take(5) {
        let (before, after) = (rate(&c, &e.before.into()), rate(&c, &e.after.into()));
        println!("strike {k} at t = {:.6}: w- = {before:.9}, w+ = {after:.9}, ratio {:.12}", e.t, after / before);
    }
    let closed = (2.0 * alpha).cos();
    let steady = (4.0 * c.g / c.l * alpha.sin() * c.gamma.sin()).sqrt() / (2.0 * alpha).tan();
    let last = strikes.last().expect("the wheel rolls");
    println!("cos(2 alpha) = {closed:.12}");
    println!(
        "after {} strikes: w+ = {:.12}, the closed form's w* = {steady:.12}",
        strikes.len(),
        rate(&c, &last.after.into())
    );
    Ok(())
}
