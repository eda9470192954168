rudy::model! {
    pub struct Plate;
    constants { m, b, c, g }
    coordinates { q }
    speeds { u }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    let B = N.orientnew_axis(q, N.z);
    let O = Point::fixed_in(N);
    // The triangle's limits in the wrong order: y's bound uses x, integrated inside it.
    RigidBody::from_surface(B, m, O, |x, y| (x * B.x + y * B.y, [(x, 0, b), (y, 0, c * (1 - x / b))]));
    gravity(-g * N.y);
}

fn main() {}
