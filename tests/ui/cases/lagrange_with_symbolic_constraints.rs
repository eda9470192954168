rudy::model! {
    #[symbolic_constraints]
    pub struct Pendulum;
    constants { m, l, g }
    coordinates { x; dependent y }
    speeds { ux; dependent uy }
    kinematics { x.dt() == ux; y.dt() == uy }
    let N = ReferenceFrame::newtonian();
    let O = Point::fixed_in(N);
    let P = O.locatenew(x * N.x + y * N.y);
    P.set_vel(N, ux * N.x + uy * N.y);
    Particle::new(P, m);
    gravity(g * N.x);
    constraints { configuration: x.powi(2) + y.powi(2) == l.powi(2); }
    lagrangian(kinetic_energy(N) - potential_energy(O));
}

fn main() {}
