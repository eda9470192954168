//! A mass under a spring, a damper, gravity and an external force (PyDy
//! documentation, sections 1.2 and 1.16).

rudy::model! {
    /// A mass under a spring, a damper, gravity and an external force.
    pub struct MassSpringDamper;
    constants { m, k, c, g }
    coordinates { x }
    speeds { v }
    specified { F }
    kinematics { x.dt() == v }

    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P = O.locatenew(x * N.x);
    P.set_vel(N, v * N.x);
    let block = Particle::new(P, m);
    load(P, (m * g - k * x - c * v + F) * N.x);
}

fn main() {
    let p = MassSpringDamperParams { m: 10.0, k: 10.0, c: 5.0, g: 9.8 };
    let x = MassSpringDamperState { x: 0.1, v: -1.0 };
    let r = MassSpringDamperInputs { F: 0.0 };
    let dx = MassSpringDamper::rhs(0.0, &x.into(), &r, &p).unwrap();
    println!("rhs = {dx:?}");
}
