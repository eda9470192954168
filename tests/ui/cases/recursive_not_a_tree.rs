// `#[recursive]` asks for the tree algorithms; a particle sliding on a
// spring on its own is no joint of a tree of rigid bodies.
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
