//! The seed's chaos pendulum (1.13) in `rudy::symbolic`'s vocabulary, as
//! the seed writes it with `sympy.physics.mechanics`: shared by the SymPy
//! test and the run-time derivation bench.

use dyn_symbolic::prelude::*;

/// The model with its equations formed.
pub struct Chaos {
    pub n: ReferenceFrame,
    pub a: ReferenceFrame,
    pub no: Point,
    pub bo: Point,
    /// The velocities of `Ao` and `Bo` in N.
    pub v_ao: Vector,
    pub v_bo: Vector,
    pub rod: Body,
    pub plate: Body,
    pub kane: KanesMethod,
    pub loads: Vec<Load>,
    /// `[theta, phi, omega, alpha, mA, mB, lB, w, h, g]`.
    pub symbols: [Expr; 10],
}

pub fn chaos() -> Chaos {
    let [ma, mb, lb, w, h, g] = symbols(["mA", "mB", "lB", "w", "h", "g"]);
    let [theta, phi, omega, alpha] = dynamicsymbols(["theta", "phi", "omega", "alpha"]);
    let n = ReferenceFrame::new("N");
    let a = n.orientnew_axis("A", theta, &n.y()).unwrap();
    let b = a.orientnew_axis("B", phi, &a.z()).unwrap();
    let no = Point::new("No");
    let la = (lb - h / 2) / 2;
    let ao = no.locatenew("Ao", la * a.z());
    let bo = no.locatenew("Bo", lb * a.z());
    a.set_ang_vel(&n, omega * n.y());
    b.set_ang_vel(&a, alpha * a.z());
    no.set_vel(&n, Vector::zero()).unwrap();
    let v_ao = ao.v2pt_theory(&no, &n, &a).unwrap();
    let v_bo = bo.v2pt_theory(&no, &n, &a).unwrap();
    let zero = Expr::from(0);
    let iaxx = ma * ((2 * la).powi(2)) / 12;
    let rod = Body::RigidBody {
        name: "rod".into(),
        point: ao,
        frame: a,
        mass: ma,
        inertia: inertia(&a, [iaxx, iaxx, zero], [zero; 3]),
    };
    let (h2, w2) = (h.powi(2), w.powi(2));
    let plate = Body::RigidBody {
        name: "plate".into(),
        point: bo,
        frame: b,
        mass: mb,
        inertia: inertia(&b, [mb * h2 / 12, mb * (w2 + h2) / 12, mb * w2 / 12], [zero; 3]),
    };
    let loads = [Load::Force(ao, ma * g * n.z()), Load::Force(bo, mb * g * n.z())];
    let kd = [omega - theta.dt(), alpha - phi.dt()];
    let mut kane = KanesMethod::new(&n, &[theta, phi], &[omega, alpha], &kd).unwrap();
    kane.kanes_equations(&[rod.clone(), plate.clone()], &loads).unwrap();
    Chaos {
        n,
        a,
        no,
        bo,
        v_ao,
        v_bo,
        rod,
        plate,
        kane,
        loads: loads.to_vec(),
        symbols: [theta, phi, omega, alpha, ma, mb, lb, w, h, g],
    }
}
