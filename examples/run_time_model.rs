//! A model built at run time and simulated without recompiling: PyDy's
//! `n_link_pendulum_on_cart(n)` written with `rudy::symbolic` in a loop over
//! the number of links (as `pydy.models` writes it), each derived, turned
//! into a `RuntimeModel` and integrated by the same `Simulation` a `model!`
//! uses, from the links hanging 0.1 rad off the vertical.
//!
//! `cargo run --example run_time_model -- 6` runs n = 1..=6 (default 4).

use rudy::symbolic::prelude::*;
use rudy::{linspace, Method, RuntimeModel, Simulation};
use std::time::Instant;

/// The n-link pendulum on a cart with its equations formed.
pub struct PendulumOnCart {
    pub kane: KanesMethod,
    /// The coordinates: the cart's position, then the links' angles.
    pub q: Vec<Expr>,
    /// `g = 9.81`, masses `1 / (n + 1)`, lengths `1 / n`.
    pub constants: Vec<(Expr, f64)>,
}

pub fn pendulum_on_cart(n: usize) -> Result<PendulumOnCart, Error> {
    let q = dynamicsymbols_range("q", 0..=n);
    let u = dynamicsymbols_range("u", 0..=n);
    let m = symbols_range("m", 0..=n);
    let l = symbols_range("l", 0..n);
    let [g] = symbols(["g"]);
    let [force] = dynamicsymbols(["F"]);
    let frame = ReferenceFrame::new("I");
    let o = Point::new("O");
    o.set_vel(&frame, Vector::zero())?;
    let cart = Point::new("P0");
    cart.set_pos(&o, q[0] * frame.x());
    cart.set_vel(&frame, u[0] * frame.x())?;
    let mut points = vec![cart];
    let mut bodies = vec![Body::Particle { name: "Pa0".into(), point: cart, mass: m[0] }];
    let mut loads = vec![Load::Force(cart, -m[0] * g * frame.y()), Load::Force(cart, force * frame.x())];
    let mut kinematics = vec![q[0].dt() - u[0]];
    for i in 0..n {
        let link = frame.orientnew_axis(&format!("B{i}"), q[i + 1], &frame.z())?;
        link.set_ang_vel(&frame, u[i + 1] * frame.z());
        let p = points[i].locatenew(&format!("P{}", i + 1), l[i] * link.x());
        p.v2pt_theory(&points[i], &frame, &link)?;
        points.push(p);
        bodies.push(Body::Particle { name: format!("Pa{}", i + 1), point: p, mass: m[i + 1] });
        loads.push(Load::Force(p, -m[i + 1] * g * frame.y()));
        kinematics.push(q[i + 1].dt() - u[i + 1]);
    }
    let mut kane = KanesMethod::new(&frame, &q, &u, &kinematics)?;
    kane.kanes_equations(&bodies, &loads)?;
    let mut constants: Vec<(Expr, f64)> = vec![(g, 9.81)];
    constants.extend(m.iter().map(|&mi| (mi, 1.0 / (n + 1) as f64)));
    constants.extend(l.iter().map(|&li| (li, 1.0 / n as f64)));
    Ok(PendulumOnCart { kane, q, constants })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let largest: usize = std::env::args().nth(1).map(|a| a.parse()).transpose()?.unwrap_or(4);
    if largest == 0 || 2 * (largest + 1) > 32 {
        return Err(format!("n must be 1 to 15 (a capacity of 32 states), not {largest}").into());
    }
    let dir = rudy::output_dir("run_time_model")?;
    println!(
        "{:>3} {:>12} {:>9} {:>10} {:>14} {:>12}",
        "n", "derivation", "program", "rhs calls", "integration", "q1(10 s)"
    );
    for n in 1..=largest {
        reset();
        let start = Instant::now();
        let PendulumOnCart { kane, q, constants } = pendulum_on_cart(n)?;
        let model: RuntimeModel = RuntimeModel::new(&kane)?;
        let derived = start.elapsed();
        let operations = model.operations();
        let p = model.constants(&constants)?;
        let hanging: Vec<(Expr, f64)> = q[1..].iter().map(|&qi| (qi, -std::f64::consts::FRAC_PI_2 + 0.1)).collect();
        let x0 = model.state(&hanging)?;
        let start = Instant::now();
        let run = Simulation::new(model, p, x0)
            .times(linspace(0.0, 10.0, 1001))
            .method(Method::Dop853)
            .tolerances(1e-10, 1e-10)
            .run()?;
        let integrated = start.elapsed();
        println!(
            "{n:>3} {:>9.2} ms {operations:>9} {:>10} {:>11.2} ms {:>12.6}",
            derived.as_secs_f64() * 1e3,
            run.rhs_evaluations(),
            integrated.as_secs_f64() * 1e3,
            run.last()[1]
        );
        if n == largest {
            let path = dir.join(format!("pendulum_on_cart_{n}.csv"));
            run.save_csv(&path)?;
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}
