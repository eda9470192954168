// A model with an error in validation, used by `main` as a user would: the
// only error is the model's (the placeholder plan gives the whole API).
use rudy::prelude::*;

rudy::model! {
    pub struct Pendulum;
    constants { m, l, g }
    coordinates { q }
    speeds { u }
    specified { F }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q, N.z);
    let O = Point::new();
    let P = O.locatenew(l * A.x);
    P.v2pt_theory(O, N, A);
    Particle::new(P, m);
    gravity(-g * N.y);
    load(P, F * N.x);
    outputs { height = P.pos_from(O).dot(N.y); }
}

fn main() {
    let constants = PendulumConstants { m: 1.0, l: 1.0, g: 9.81 };
    let x = PendulumState { q: 0.1, u: 0.0 };
    let r = PendulumSpecifieds { F: 0.0 };
    let dx = Pendulum::rhs(0.0, &x.into(), &r, &constants).unwrap();
    let m = Pendulum::mass_matrix(&x.into(), &r, &constants);
    let (a, b) = Pendulum::linearize(&x.into(), &r, &constants).unwrap();
    let traj = Simulation::new(Pendulum, constants, x).times(linspace(0.0, 1.0, 10)).run().unwrap();
    println!("{dx:?} {m} {a} {b} {}", traj.len());
}
