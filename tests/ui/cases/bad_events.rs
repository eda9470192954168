// Every independent mistake in an events block, reported at once.
rudy::model! {
    pub struct Pendulum;
    constants { m, l, g }
    coordinates { q }
    speeds { u }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q, N.z);
    let O = Point::fixed_in(N);
    let P = O.locatenew(l * A.x);
    P.v2pt_theory(O, N, A);
    Particle::new(P, m);
    gravity(-g * N.y);
    events {
        position = P.pos_from(O).stop();
        zero = q.impact(P, 0 * N.x, 0.5);
        sideways = q.impact(P, N.z, 0.5);
        bouncy = q.impact(P, N.x, 1.5);
        fixed = q.impact(O, N.x, 0.5);
        up = q.rising().impact(P, N.x, 0.5);
        twice = q.stop().record();
        counts = q.impact(P, [N.x, N.y], [0.5, 0.5, 0.5]);
    }
}

fn main() {}
