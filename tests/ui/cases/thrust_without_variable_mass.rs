rudy::model! {
    pub struct Cart;
    constants { m, c }
    coordinates { x }
    speeds { v }
    kinematics { x.dt() == v }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P = O.locatenew(x * N.x);
    P.set_vel(N, v * N.x);
    Particle::new(P, m);
    thrust(P, -c * N.x);
}

fn main() {}
