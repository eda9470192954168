// A model with no bodies gets its kinematics and outputs, and a note that it
// has no equations of motion (an error here, so that the test sees it).
#![deny(deprecated)]

rudy::model! {
    pub struct Exercise;
    constants { l }
    coordinates { q }
    speeds { u }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q, N.z);
    let O = Point::fixed_in(N);
    let P = O.locatenew(l * A.x);
    P.v2pt_theory(O, N, A);
    outputs { speed = P.vel(N).magnitude(); }
}

fn main() {}
