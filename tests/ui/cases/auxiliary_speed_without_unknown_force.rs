rudy::model! {
    pub struct Pendulum;
    constants { m, l, g }
    coordinates { q }
    speeds { u; auxiliary ua1, ua2 }
    reactions { R1 }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q, N.z);
    let O = Point::new();
    O.set_vel(N, ua1 * A.x + ua2 * A.y);
    let P = O.locatenew(l * A.x);
    P.v2pt_theory(O, N, A);
    Particle::new(P, m);
    gravity(-g * N.y);
    load(O, R1 * A.x);
}

fn main() {}
