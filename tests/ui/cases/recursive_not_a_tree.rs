// `#[recursive]` asks for the tree algorithms; a block sliding on a spring
// has no rotational joint.
rudy::model! {
    #[recursive]
    pub struct Block;
    constants { m, k }
    coordinates { x }
    speeds { v }
    kinematics { v == x.dt() }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P = O.locatenew(x * N.x);
    P.set_vel(N, v * N.x);
    Particle::new(P, m);
    load(P, -k * x * N.x);
}

fn main() {}
