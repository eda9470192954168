rudy::model! {
    pub struct Bell;
    constants { m, a, g }
    coordinates { q }
    speeds { u }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    let B = N.orientnew_axis(q, N.z);
    let O = Point::fixed_in(N);
    // A wire along a Gaussian: its length has no closed form.
    RigidBody::from_curve(B, m, O, |s| (s * B.x + exp(-s * s) * B.y, [(s, 0, a)]));
    gravity(-g * N.y);
}

fn main() {}
