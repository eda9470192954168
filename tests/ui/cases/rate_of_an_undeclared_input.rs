rudy::model! {
    pub struct Rocket;
    constants { c }
    specified { m; rates mass }
    coordinates { x }
    speeds { v }
    kinematics { x.dt() == v }
    let N = ReferenceFrame::newtonian();
    let P = Point::fixed_in(N).locatenew(x * N.x);
    P.set_vel(N, v * N.x);
    Particle::new(P, m);
    load(P, -c * m.dt() * N.x);
}

fn main() {}
