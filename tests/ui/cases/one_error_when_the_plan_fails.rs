// A model that fails in the plan (a speed that moves no mass: a singular
// mass matrix), used by `main`: the one error is at the speed.
rudy::model! {
    pub struct Cart;
    constants { m }
    coordinates { x, y }
    speeds { u, w }
    kinematics { x.dt() == u; y.dt() == w }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P = O.locatenew(x * N.x);
    P.set_vel(N, u * N.x);
    Particle::new(P, m);
}

fn main() {
    let constants = CartConstants { m: 1.0 };
    let x = CartState { x: 0.0, y: 0.0, u: 1.0, w: 0.0 };
    let dx = Cart::rhs(0.0, &x.into(), &CartSpecifieds {}, &constants).unwrap();
    let j = Cart::jacobian(0.0, &x.into(), &CartSpecifieds {}, &constants).unwrap();
    println!("{dx:?} {j:?} {}", Cart::N_SPEEDS);
}
