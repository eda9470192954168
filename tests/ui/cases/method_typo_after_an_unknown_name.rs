rudy::model! {
    pub struct Pendulum;
    constants { m, l, g }
    coordinates { q }
    speeds { u }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q, N.z);
    let O = Point::fixed_in(N);
    // `l2` is undeclared, so `P` is invalid: its misspelt method is still
    // reported.
    let P = O.locatenew(l2 * A.x);
    P.v2pt_thoery(O, N, A);
    Particle::new(P, m);
    gravity(-g * N.y);
}

fn main() {}
