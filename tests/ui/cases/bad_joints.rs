// Every independent mistake in a model's joints, reported at once.
rudy::model! {
    pub struct Joints;
    constants { m, l, g }
    coordinates { q1, q2, q3 }
    speeds { u1, u2, u3 }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let ground = RigidBody::new("ground", O, N, 0, inertia(N, 0, 0, 0));
    let A = ReferenceFrame::new();
    let B = ReferenceFrame::new();
    let rod = RigidBody::new("rod", Point::new(), A, m, inertia(A, 0, 1, 1));
    let other = RigidBody::new("other", Point::new(), B, m, inertia(B, 1, 1, 1));
    PinJoint::new("J1", ground, rod, q1, u1).joint_axis(N.z);
    // The rod is attached already: a second joint on it closes no loop.
    PinJoint::new("J2", ground, rod, q2, u2);
    // A speed where the coordinate goes, a frame where a body goes.
    PrismaticJoint::new("J3", ground, other, u3, u3);
    PinJoint::new("J4", N, other, q3, u3);
    // A planar joint has no axis; rotation orders are three axes.
    PlanarJoint::new("J5", ground, other, q1, [q2, q3], u1, [u2, u3]).joint_axis(N.x);
    SphericalJoint::new("J6", ground, other, [q1, q2, q3], [u1, u2, u3]).rot_order("XXY");
    PinJoint::new("J7", ground, other, q3, u3).joint_axis(0 * N.z);
    gravity(-g * N.y);
}

fn main() {}
