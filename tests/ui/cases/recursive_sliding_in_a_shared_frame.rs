// A slider on a link that shares the link's frame: the recursive form keys a
// joint by its body's frame, so the error points at the sliding body.
rudy::model! {
    #[method(recursive)]
    pub struct Slider;
    constants { m, l, i1 }
    coordinates { q, s }
    speeds { u, v }
    kinematics { u == q.dt(); v == s.dt() }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let A = N.orientnew_axis(q, N.z);
    A.set_ang_vel(N, u * N.z);
    let G = O.locatenew(l / 2 * A.x);
    G.v2pt_theory(O, N, A);
    RigidBody::new(G, A, m, inertia(A, i1, i1, i1));
    let P = O.locatenew(s * A.x);
    P.set_vel(A, v * A.x);
    P.v1pt_theory(O, N, A);
    RigidBody::new(P, A, m, inertia(A, i1, i1, i1));
}

fn main() {}
