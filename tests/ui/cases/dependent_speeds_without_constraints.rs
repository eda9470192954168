rudy::model! {
    pub struct Rolling;
    constants { m, r }
    coordinates { x, th }
    speeds { w; dependent v }
    kinematics { x.dt() == v; th.dt() == w }
    let N = ReferenceFrame::newtonian();
    let B = N.orientnew_axis(th, N.z);
    B.set_ang_vel(N, w * N.z);
    let O = Point::fixed_in(N);
    let C = O.locatenew(x * N.x);
    C.set_vel(N, v * N.x);
    RigidBody::new(C, B, m, inertia(B, 0, 0, m * r.powi(2) / 2));
}

fn main() {}
