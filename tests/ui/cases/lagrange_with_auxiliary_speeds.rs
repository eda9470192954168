rudy::model! {
    pub struct Pendulum;
    constants { m, l, g }
    coordinates { q }
    speeds { u; auxiliary ua }
    reactions { R }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q, N.z);
    let O = Point::new();
    O.set_vel(N, ua * A.x);
    let P = O.locatenew(l * A.x);
    P.v2pt_theory(O, N, A);
    Particle::new(P, m);
    gravity(-g * N.y);
    load(O, R * A.x);
    lagrangian(kinetic_energy(N) - potential_energy(O));
}

fn main() {}
