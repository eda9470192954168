rudy::model! {
    pub struct DoublePendulum;
    constants { m, l, g }
    coordinates { q1, q2 }
    speeds { u1, u2 }
    kinematics { q1.dt() == u1 }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q1, N.z);
    let B = N.orientnew_axis(q2, N.z);
    A.set_ang_vel(N, u1 * N.z);
    B.set_ang_vel(N, u2 * N.z);
    let O = Point::fixed_in(N);
    let P = O.locatenew(l * A.x);
    P.v2pt_theory(O, N, A);
    let Q = P.locatenew(l * B.x);
    Q.v2pt_theory(P, N, B);
    Particle::new(P, m);
    Particle::new(Q, m);
    gravity(-g * N.y);
}

fn main() {}
