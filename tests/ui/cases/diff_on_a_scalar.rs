rudy::model! {
    pub struct Pendulum;
    constants { m, l, g }
    coordinates { q }
    speeds { u }
    kinematics { q.diff() == u }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q, N.z);
    let O = Point::fixed_in(N);
    let P = O.locatenew(l * A.x);
    P.v2pt_theory(O, N, A);
    Particle::new(P, m);
    gravity(-g * N.y);
}

fn main() {}
