// Every independent mistake in a model's actuators, reported at once.
rudy::model! {
    pub struct Actuators;
    constants { m, k, c }
    coordinates { q }
    speeds { u }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let ground = RigidBody::new("ground", O, N, 0, inertia(N, 0, 0, 0));
    let K = ReferenceFrame::new();
    let Ko = Point::new();
    let block = RigidBody::new("block", Ko, K, m, inertia(K, 1, 1, 1));
    PrismaticJoint::new("slider", ground, block, q, u).joint_axis(N.x);
    let path = LinearPathway::new(O, Ko);
    // A negative stiffness, a point that is nowhere, a force with no pathway.
    LinearSpring::new(-2, path);
    let stray = Point::new();
    let loose = LinearPathway::new(O, stray);
    LinearDamper::new(c, K);
    // A torque on a particle; a pathway method that does not exist.
    let bead = Particle::new("bead", Ko, m);
    TorqueActuator::new(k, N.z, bead);
    outputs { wrong = path.lengthening(); }
}

fn main() {}
