//! PyDy's `n_link_pendulum_on_cart` in `rudy::symbolic`'s vocabulary:
//! shared by the run-time model tests and benchmarks.

use dyn_symbolic::prelude::*;

/// PyDy's `n_link_pendulum_on_cart(n, cart_force=True)`, built in a loop as
/// `pydy.models` builds it.
pub fn pendulum_on_cart(n: usize) -> KanesMethod {
    let q = dynamicsymbols_range("q", 0..=n);
    let u = dynamicsymbols_range("u", 0..=n);
    let m = symbols_range("m", 0..=n);
    let l = symbols_range("l", 0..n);
    let [g] = symbols(["g"]);
    let [force] = dynamicsymbols(["F"]);
    let frame = ReferenceFrame::new("I");
    let o = Point::new("O");
    o.set_vel(&frame, Vector::zero()).unwrap();
    let p0 = Point::new("P0");
    p0.set_pos(&o, q[0] * frame.x());
    p0.set_vel(&frame, u[0] * frame.x()).unwrap();
    let mut points = vec![p0];
    let mut particles = vec![Body::Particle { name: "Pa0".into(), point: p0, mass: m[0] }];
    let mut forces = vec![Load::Force(p0, -m[0] * g * frame.y())];
    let mut kindiffs = vec![q[0].dt() - u[0]];
    for i in 0..n {
        let b = frame.orientnew_axis(&format!("B{i}"), q[i + 1], &frame.z()).unwrap();
        b.set_ang_vel(&frame, u[i + 1] * frame.z());
        let p = points[i].locatenew(&format!("P{}", i + 1), l[i] * b.x());
        p.v2pt_theory(&points[i], &frame, &b).unwrap();
        points.push(p);
        particles.push(Body::Particle { name: format!("Pa{}", i + 1), point: p, mass: m[i + 1] });
        forces.push(Load::Force(p, -m[i + 1] * g * frame.y()));
        kindiffs.push(q[i + 1].dt() - u[i + 1]);
    }
    forces.push(Load::Force(p0, force * frame.x()));
    let mut kane = KanesMethod::new(&frame, &q, &u, &kindiffs).unwrap();
    kane.kanes_equations(&particles, &forces).unwrap();
    kane
}
