rudy::model! {
    pub struct Slab;
    constants { m, a, g }
    coordinates { q }
    speeds { u }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    let B = N.orientnew_axis(q, N.z);
    let O = Point::fixed_in(N);
    // A solid whose position ignores its third coordinate has no volume.
    RigidBody::from_solid(B, m, O, |x, y, z| (x * B.x + y * B.y, [(x, 0, a), (y, 0, a), (z, 0, a)]));
    gravity(-g * N.y);
}

fn main() {}
