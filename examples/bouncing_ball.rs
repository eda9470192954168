//! A ball bouncing on the floor with restitution `e`, its floor declared in
//! the model: each impact is Newton's, from the model's mass matrix and the
//! ball's velocity along the floor's normal, and the impacts accumulate to
//! rest at `t1 (1 + e) / (1 - e)`, where the run ends.

use rudy::prelude::*;

rudy::model! {
    /// A ball of mass `m` at height `y` above the floor.
    pub struct BouncingBall;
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
        // The gap to the floor; the impact acts on P's velocity along N.y.
        floor = P.pos_from(O).dot(N.y).impact(P, N.y, e);
        // Each apex, recorded.
        apex = v.falling().record();
    }
    outputs { energy = kinetic_energy(N) + potential_energy(O); }
}

fn main() -> Result<(), SimError> {
    let c = BouncingBallConstants { m: 0.2, g: 9.81, e: 0.8 };
    let h0 = 1.0;
    let run = Simulation::new(BouncingBall, c, BouncingBallState { y: h0, v: 0.0 })
        .times(linspace(0.0, 10.0, 1001))
        .method(Method::Dop853)
        .tolerances(1e-12, 1e-12)
        .rest_speed_on("floor", 1e-10)
        .run()?;
    let impacts = run.events().iter().filter(|e| e.name == "floor").count();
    for apex in run.events().iter().filter(|e| e.name == "apex").take(4) {
        println!("apex at t = {:.6} s, height {:.6} m", apex.t, apex.before[0]);
    }
    let rest = run.stopped_by().expect("the ball comes to rest");
    let t1 = (2.0 * h0 / c.g).sqrt();
    println!(
        "{impacts} impacts; at rest at t = {:.10} s (closed form {:.10} s)",
        rest.t,
        t1 * (1.0 + c.e) / (1.0 - c.e)
    );
    let dir = rudy::output_dir("bouncing_ball")?;
    let csv = dir.join("bouncing_ball.csv");
    run.save_csv(&csv)?;
    println!("wrote {}", csv.display());
    Ok(())
}
