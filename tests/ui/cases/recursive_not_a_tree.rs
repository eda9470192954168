// `#[recursive]` asks for the tree algorithms; a bob held on a circle by a
// configuration constraint is a closed loop, not a tree of joints.
rudy::model! {
    #[recursive]
    pub struct CartesianPendulum;
    constants { m, l, g }
    coordinates { x; dependent y }
    speeds { u; dependent v }
    kinematics { x.dt() == u; y.dt() == v }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P = O.locatenew(x * N.x + y * N.y);
    P.set_vel(N, u * N.x + v * N.y);
    Particle::new(P, m);
    gravity(-g * N.y);
    constraints {
        configuration: x.powi(2) + y.powi(2) == l.powi(2);
        velocity: x * u + y * v == 0;
    }
}

fn main() {}
