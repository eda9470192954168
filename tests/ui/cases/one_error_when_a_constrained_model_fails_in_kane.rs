// A constrained model that fails in Kane's method (one dependent speed,
// two velocity constraints), used by `main`: the one error is the model's.
rudy::model! {
    pub struct Slider;
    constants { m, l }
    coordinates { x; dependent y }
    speeds { u; dependent v }
    kinematics { x.dt() == u; y.dt() == v }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P = O.locatenew(x * N.x + y * N.y);
    P.set_vel(N, u * N.x + v * N.y);
    Particle::new(P, m);
    constraints {
        configuration: x.powi(2) + y.powi(2) == l.powi(2);
        velocity: x * u + y * v == 0;
        velocity: u == v;
    }
}

fn main() {
    let constants = SliderConstants { m: 1.0, l: 1.0 };
    let x = SliderState { x: 0.6, y: 0.8, u: 0.0, v: 0.0 };
    let r = SliderSpecifieds {};
    let full = Slider::complete_state(&x.into(), &r, &constants).unwrap();
    let (a, _) = Slider::linearize(&full, &r, &constants).unwrap();
    let dx = Slider::rhs(0.0, &full, &r, &constants).unwrap();
    let lam = Slider::constraint_forces(0.0, &full, &r, &constants).unwrap();
    println!("{a} {dx:?} {lam:?} {:?}", Slider::INDEPENDENT_STATE_NAMES);
}
