rudy::model! {
    pub struct Slider;
    constants { m, l }
    coordinates { x, y; dependent z }
    speeds { u, v; dependent w }
    kinematics { x.dt() == u; y.dt() == v; z.dt() == w }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P = O.locatenew(x * N.x + y * N.y + z * N.z);
    P.set_vel(N, u * N.x + v * N.y + w * N.z);
    constraints {
        configuration: x.powi(2) + y.powi(2) == l.powi(2);
        velocity: w == 0;
    }
    Particle::new(P, m);
}

fn main() {}
