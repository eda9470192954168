rudy::model! {
    pub struct Disc;
    constants { m, r }
    coordinates { q }
    speeds { u }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q, N.z);
    A.set_ang_vel(N, u * N.z);
    let O = Point::fixed_in(N);
    RigidBody::new(O, A, m, inertia(A, 0, 0, m * r**2 / 2));
}

fn main() {}
