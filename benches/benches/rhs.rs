//! ns per `rhs` call for every example model, at the state PyDy's benchmark
//! (`tests/reference/pydy/RESULTS.md`) uses where there is one.
//!
//! `cargo bench --bench rhs`

#[path = "../../tests/support/models.rs"]
mod models;

use divan::black_box;
use models::*;

fn main() {
    divan::main();
}

const HANGING: f64 = -std::f64::consts::FRAC_PI_2 + 0.1;

#[divan::bench]
fn mass_spring_damper(b: divan::Bencher) {
    use msd::*;
    let p = MassSpringDamperConstants { m: 1.0, k: 10.0, c: 0.4, g: 9.8 };
    let x = [0.1, -1.0];
    let r = MassSpringDamperSpecifieds { F: 0.0 };
    b.bench(|| MassSpringDamper::rhs(0.0, black_box(&x), &r, black_box(&p)));
}

#[divan::bench]
fn mmsd1(b: divan::Bencher) {
    let p = Springs1Constants { m: [1.0], k: [10.0], c: [0.5] };
    let x = Springs1State { x: [0.1], v: [0.0] }.into();
    b.bench(|| Springs1::rhs(0.0, black_box(&x), &Springs1Specifieds {}, black_box(&p)));
}

#[divan::bench]
fn mmsd10(b: divan::Bencher) {
    let p = Springs10Constants { m: [1.0; 10], k: [10.0; 10], c: [0.5; 10] };
    let x = Springs10State { x: [0.1; 10], v: [0.0; 10] }.into();
    b.bench(|| Springs10::rhs(0.0, black_box(&x), &Springs10Specifieds {}, black_box(&p)));
}

#[divan::bench]
fn pend1(b: divan::Bencher) {
    let p = Cart1Constants { g: 9.81, m: [1.0; 2], l: [1.0] };
    let x = Cart1State { q: [0.0, HANGING], u: [0.0; 2] }.into();
    b.bench(|| Cart1::rhs(0.0, black_box(&x), &Cart1Specifieds { F: 0.0 }, black_box(&p)));
}

#[divan::bench]
fn pend3(b: divan::Bencher) {
    let p = Cart3Constants { g: 9.81, m: [1.0; 4], l: [1.0; 3] };
    let x = Cart3State { q: [0.0, HANGING, HANGING, HANGING], u: [0.0; 4] }.into();
    b.bench(|| Cart3::rhs(0.0, black_box(&x), &Cart3Specifieds { F: 0.0 }, black_box(&p)));
}

#[divan::bench]
fn pend10(b: divan::Bencher) {
    let p = Cart10Constants { g: 9.81, m: [1.0; 11], l: [1.0; 10] };
    let mut q = [HANGING; 11];
    q[0] = 0.0;
    let x = Cart10State { q, u: [0.0; 11] }.into();
    b.bench(|| Cart10::rhs(0.0, black_box(&x), &Cart10Specifieds { F: 0.0 }, black_box(&p)));
}

#[divan::bench]
fn chaos(b: divan::Bencher) {
    use chaos::*;
    let p = ChaosPendulumConstants { lB: 0.2, h: 0.1, w: 0.2, mA: 0.01, mB: 0.1, g: 9.81 };
    let x = ChaosPendulumState { theta: 45f64.to_radians(), phi: 0.5f64.to_radians(), omega: 0.0, alpha: 0.0 }.into();
    b.bench(|| ChaosPendulum::rhs(0.0, black_box(&x), &ChaosPendulumSpecifieds {}, black_box(&p)));
}

#[divan::bench]
fn multidof(b: divan::Bencher) {
    use multidof::*;
    let p =
        MultiDofConstants { m_a: 1.0, m_b: 2.0, m_c: 1.0, g: 9.81, l: 2.0, I_B_bo: 2.0, c: 10.0, k: 60.0, k_T: 10.0 };
    let x = MultiDofState { q1: 1.0, q2: 0.0, q3: 0.0, u1: 0.0, u2: 0.0, u3: 0.0 }.into();
    let r = MultiDofSpecifieds { F: 0.0, T: 1.0 };
    b.bench(|| MultiDof::rhs(0.0, black_box(&x), &r, black_box(&p)));
}

#[divan::bench]
fn astrobee(b: divan::Bencher) {
    use astrobee::*;
    let p = AstrobeeConstants { m: 7.0, I_x: 0.1083, I_y: 0.1083, I_z: 0.1083 };
    let mut x = [0.0; 12];
    x[6] = 0.2;
    x[11] = 0.5;
    let r = AstrobeeSpecifieds { Fmag_x: 0.0, Fmag_y: 0.0, Fmag_z: 0.0, Tmag_1: 0.0, Tmag_2: 0.0, Tmag_3: 0.0 };
    b.bench(|| Astrobee::rhs(0.0, black_box(&x), &r, black_box(&p)));
}

#[divan::bench]
fn conical3(b: divan::Bencher) {
    use conical::*;
    let p = conical_params();
    let ten = 10f64.to_radians();
    let x = ConicalPendulumState { alpha: [ten; 3], beta: [ten; 3], omega: [0.0; 3], delta: [0.0; 3] }.into();
    b.bench(|| ConicalPendulum::rhs(0.0, black_box(&x), &ConicalPendulumSpecifieds {}, black_box(&p)));
}

#[divan::bench]
fn bicycle(b: divan::Bencher) {
    use bicycle::*;
    let p = benchmark_params();
    let r = CarvalloWhippleSpecifieds::default();
    let x = seed_initial_state(&p).unwrap().into();
    b.bench(|| CarvalloWhipple::rhs(0.0, black_box(&x), &r, black_box(&p)));
}

#[divan::bench]
fn bicycle_symbolic(b: divan::Bencher) {
    use bicycle::*;
    let p = benchmark_params();
    let x = seed_initial_state(&p).unwrap().into();
    let pn = CarvalloWhippleSymbolicConstants::from_array(&p.to_array());
    let rn = CarvalloWhippleSymbolicSpecifieds::default();
    b.bench(|| CarvalloWhippleSymbolic::rhs(0.0, black_box(&x), &rn, black_box(&pn)));
}

/// The linear model about upright rolling at 5 m/s, in the independent
/// states (the full-state Jacobian, the constraint-manifold reduction).
#[divan::bench]
fn bicycle_linearize(b: divan::Bencher) {
    use bicycle::*;
    let p = benchmark_params();
    let r = CarvalloWhippleSpecifieds::default();
    let x = upright_state(&p, 5.0).unwrap();
    b.bench(|| CarvalloWhipple::linearize(black_box(&x), &r, black_box(&p)));
}

/// The same with the macro's symbolic Jacobian (`#[symbolic_jacobian]`).
#[divan::bench]
fn bicycle_linearize_symbolic_jacobian(b: divan::Bencher) {
    use bicycle::*;
    let p = benchmark_params();
    let pj = BicycleSymbolicJacobianConstants::from_array(&p.to_array());
    let r = BicycleSymbolicJacobianSpecifieds::default();
    let x = upright_state(&p, 5.0).unwrap();
    b.bench(|| BicycleSymbolicJacobian::linearize(black_box(&x), &r, black_box(&pj)));
}

#[divan::bench]
fn astrobee_linearize(b: divan::Bencher) {
    use astrobee::*;
    let p = AstrobeeConstants { m: 7.0, I_x: 0.1083, I_y: 0.1083, I_z: 0.1083 };
    let r = AstrobeeSpecifieds::default();
    b.bench(|| Astrobee::linearize(black_box(&[0.0; 12]), &r, black_box(&p)));
}

rudy::n_link_pendulum_on_cart!(pub struct Cart20, 20);

#[divan::bench]
fn pend20(b: divan::Bencher) {
    let p = Cart20Constants { g: 9.81, m: [1.0; 21], l: [1.0; 20] };
    let mut q = [HANGING; 21];
    q[0] = 0.0;
    let x = Cart20State { q, u: [0.0; 21] }.into();
    b.bench(|| Cart20::rhs(0.0, black_box(&x), &Cart20Specifieds { F: 0.0 }, black_box(&p)));
}

/// The same through the emitted mass matrix and a numeric Cholesky solve.
#[divan::bench]
fn pend20_numeric_solve(b: divan::Bencher) {
    let p = Cart20Constants { g: 9.81, m: [1.0; 21], l: [1.0; 20] };
    let mut q = [HANGING; 21];
    q[0] = 0.0;
    let x = Cart20State { q, u: [0.0; 21] }.into();
    b.bench(|| Cart20::rhs_pivoting(0.0, black_box(&x), &Cart20Specifieds { F: 0.0 }, black_box(&p)));
}

#[divan::bench]
fn pend10_numeric_solve(b: divan::Bencher) {
    let p = Cart10Constants { g: 9.81, m: [1.0; 11], l: [1.0; 10] };
    let mut q = [HANGING; 11];
    q[0] = 0.0;
    let x = Cart10State { q, u: [0.0; 11] }.into();
    b.bench(|| Cart10::rhs_pivoting(0.0, black_box(&x), &Cart10Specifieds { F: 0.0 }, black_box(&p)));
}

/// One RK4 step of the firmware loop's plant (the cart-pole, `Cart1`, the
/// same model as `examples/firmware`) and of the chaos pendulum, in f32 and
/// f64: `rhs_generic` four times and the step's arithmetic.
#[divan::bench(types = [f32, f64])]
fn cartpole_rk4_step<S: rudy::Real + Send + Sync>(b: divan::Bencher) {
    let p: [S; 4] = Cart1Constants { g: 9.81, m: [1.0, 0.1], l: [0.5] }.to_scalars();
    let x0: [S; 4] = Cart1State { q: [0.0, std::f64::consts::FRAC_PI_2 + 0.2], u: [0.0; 2] }.to_scalars();
    let h = S::from_f64(1e-3);
    b.bench(|| {
        let mut x = black_box(x0);
        rudy::integrate::rk4_step_generic(|t, x: &[S; 4]| Cart1::rhs_generic(t, x, &[S::ZERO], &p), S::ZERO, &mut x, h)
            .unwrap();
        x
    });
}

#[divan::bench(types = [f32, f64])]
fn chaos_rk4_step<S: rudy::Real + Send + Sync>(b: divan::Bencher) {
    use chaos::*;
    let p: [S; 6] = ChaosPendulumConstants { lB: 0.2, h: 0.1, w: 0.2, mA: 0.01, mB: 0.1, g: 9.81 }.to_scalars();
    let x0: [S; 4] =
        ChaosPendulumState { theta: 45f64.to_radians(), phi: 0.5f64.to_radians(), omega: 0.0, alpha: 0.0 }.to_scalars();
    let h = S::from_f64(1e-3);
    b.bench(|| {
        let mut x = black_box(x0);
        rudy::integrate::rk4_step_generic(
            |t, x: &[S; 4]| ChaosPendulum::rhs_generic(t, x, &[], &p),
            S::ZERO,
            &mut x,
            h,
        )
        .unwrap();
        x
    });
}

#[divan::bench]
fn pend10_jacobian(b: divan::Bencher) {
    let p = Cart10Constants { g: 9.81, m: [0.01; 11], l: [0.2; 10] };
    let x: [f64; 22] = core::array::from_fn(|i| if i < 11 { HANGING } else { 0.0 });
    let r = Cart10Specifieds { F: 0.0 };
    b.bench(|| Cart10::jacobian(0.0, black_box(&x), &r, black_box(&p)));
}

#[divan::bench]
fn chaos_jacobian(b: divan::Bencher) {
    use chaos::*;
    let p = ChaosPendulumConstants { lB: 0.2, h: 0.1, w: 0.2, mA: 0.01, mB: 0.1, g: 9.81 };
    let x = [0.78, 0.01, 0.1, -0.2];
    b.bench(|| ChaosPendulum::jacobian(0.0, black_box(&x), &ChaosPendulumSpecifieds {}, black_box(&p)));
}

/// The bicycle's generated program alone (q', M, f, B, B' u), without the
/// numeric reduction: what the solve costs is the difference to `bicycle`.
#[divan::bench]
fn bicycle_program_only(b: divan::Bencher) {
    use bicycle::*;
    let p = benchmark_params().to_array();
    let x = upright_state(&benchmark_params(), 5.0).unwrap();
    let r = [0.0; 3];
    b.bench(|| {
        let (mut qd, mut mm, mut f, mut bm, mut bu) = ([0.0; 4], [[0.0; 6]; 6], [0.0; 6], [[0.0; 6]; 3], [0.0; 3]);
        CarvalloWhipple::__reduced_parts(
            0.0,
            black_box(&x),
            &r,
            black_box(&p),
            &mut qd,
            &mut mm,
            &mut f,
            &mut bm,
            &mut bu,
        );
        (qd, mm, f, bm, bu)
    });
}

#[allow(dead_code)]
#[path = "../../dyn-symbolic/tests/support/bicycle.rs"]
mod bicycle_run_time;
#[allow(dead_code)]
#[path = "../../dyn-symbolic/tests/support/chaos.rs"]
mod chaos_run_time;

/// The bicycle built at run time (`rudy::RuntimeModel`, an interpreted
/// program and the saddle-system LU over a 32-entry capacity) at the same
/// state as `bicycle`.
#[divan::bench]
fn bicycle_run_time(b: divan::Bencher) {
    use rudy::{Dynamics, RuntimeModel};
    let bike = bicycle_run_time::bicycle();
    let model: RuntimeModel = RuntimeModel::new(&bike.kane).unwrap();
    let params = bicycle::benchmark_params();
    let values: Vec<_> = bike
        .constants
        .iter()
        .map(|&(name, s)| {
            let v = bicycle_constant(&params, name);
            (s, v)
        })
        .collect();
    let p = model.constants(&values).unwrap();
    let x: [f64; 10] = bicycle::seed_initial_state(&params).unwrap().into();
    let mut xr = [0.0; 32];
    xr[..10].copy_from_slice(&x);
    let r = [0.0; 32];
    eprintln!("run-time bicycle: {} instructions", model.operations());
    b.bench_local(|| model.rhs(0.0, black_box(&xr), &r, black_box(&p)));
}

/// The bicycle's constants by name.
fn bicycle_constant(p: &bicycle::CarvalloWhippleConstants, name: &str) -> f64 {
    let names = bicycle::CarvalloWhipple::CONSTANT_NAMES;
    let k = names.iter().position(|n| *n == name).unwrap();
    p.to_array()[k]
}

/// The chaos pendulum built at run time, at the state of `chaos`.
#[divan::bench]
fn chaos_run_time(b: divan::Bencher) {
    use rudy::{Dynamics, RuntimeModel};
    let c = chaos_run_time::chaos();
    let model: RuntimeModel<8> = RuntimeModel::new(&c.kane).unwrap();
    let [theta, phi, _, _, ma, mb, lb, w, h, g] = c.symbols;
    let p = model.constants(&[(lb, 0.2), (h, 0.1), (w, 0.2), (ma, 0.01), (mb, 0.1), (g, 9.81)]).unwrap();
    let x = model.state(&[(theta, 45f64.to_radians()), (phi, 0.5f64.to_radians())]).unwrap();
    let r = [0.0; 8];
    b.bench_local(|| model.rhs(0.0, black_box(&x), &r, black_box(&p)));
}

#[allow(dead_code)]
#[path = "../../dyn-symbolic/tests/support/pendulum_on_cart.rs"]
mod pendulum_on_cart_run_time;

/// The run-time bicycle at the state of `bicycle` (the one PyDy's rhs is
/// checked at) and its constants.
fn bicycle_run_time_model() -> (rudy::RuntimeModel, rudy::symbolic::model::Constants, [f64; 32]) {
    let bike = bicycle_run_time::bicycle();
    let model: rudy::RuntimeModel = rudy::RuntimeModel::new(&bike.kane).unwrap();
    let params = bicycle::benchmark_params();
    let values: Vec<_> = bike.constants.iter().map(|&(name, s)| (s, bicycle_constant(&params, name))).collect();
    let p = model.constants(&values).unwrap();
    let x: [f64; 10] = bicycle::seed_initial_state(&params).unwrap().into();
    let mut xr = [0.0; 32];
    xr[..10].copy_from_slice(&x);
    (model, p, xr)
}

/// The run-time bicycle's exact Jacobian (its derivatives' program, one
/// factorization, a back-substitution per state), against `bicycle`'s rhs
/// and the macro's `linearize`.
#[divan::bench]
fn bicycle_run_time_jacobian(b: divan::Bencher) {
    use rudy::Dynamics;
    let (model, p, x) = bicycle_run_time_model();
    model.prepare_jacobian();
    let r = [0.0; 32];
    let mut jac = [[0.0; 32]; 32];
    b.bench_local(|| model.jacobian(0.0, black_box(&x), &r, black_box(&p), &mut jac));
}

/// PyDy's 10-link pendulum on a cart built in a loop at run time, at the
/// state of `pend10`.
fn pend10_run_time_model() -> (rudy::RuntimeModel, rudy::symbolic::model::Constants, [f64; 32]) {
    use rudy::symbolic::prelude::Expr;
    let kane = pendulum_on_cart_run_time::pendulum_on_cart(10);
    let model: rudy::RuntimeModel = rudy::RuntimeModel::new(&kane).unwrap();
    let mut symbols: Vec<Expr> = kane.forcing_full().unwrap().into_iter().flat_map(|e| e.free_symbols()).collect();
    symbols.extend(kane.mass_matrix_full().unwrap().into_iter().flatten().flat_map(|e| e.free_symbols()));
    symbols.sort_by_key(|s| s.to_string());
    symbols.dedup();
    // g, l0..l9, m0..m10: every length and mass 1.
    let values: Vec<(Expr, f64)> =
        symbols.into_iter().map(|s| (s, if s.to_string() == "g" { 9.81 } else { 1.0 })).collect();
    let p = model.constants(&values).unwrap();
    let mut x = [0.0; 32];
    x[1..11].fill(HANGING);
    (model, p, x)
}

#[divan::bench]
fn pend10_run_time(b: divan::Bencher) {
    use rudy::Dynamics;
    let (model, p, x) = pend10_run_time_model();
    let r = [0.0; 32];
    b.bench_local(|| model.rhs(0.0, black_box(&x), &r, black_box(&p)));
}

#[divan::bench]
fn pend10_run_time_jacobian(b: divan::Bencher) {
    use rudy::Dynamics;
    let (model, p, x) = pend10_run_time_model();
    model.prepare_jacobian();
    let r = [0.0; 32];
    let mut jac = [[0.0; 32]; 32];
    b.bench_local(|| model.jacobian(0.0, black_box(&x), &r, black_box(&p), &mut jac));
}

/// The run-time chaos pendulum's exact Jacobian, against `chaos_jacobian`.
#[divan::bench]
fn chaos_run_time_jacobian(b: divan::Bencher) {
    use rudy::{Dynamics, RuntimeModel};
    let c = chaos_run_time::chaos();
    let model: RuntimeModel<8> = RuntimeModel::new(&c.kane).unwrap();
    model.prepare_jacobian();
    let [theta, phi, _, _, ma, mb, lb, w, h, g] = c.symbols;
    let p = model.constants(&[(lb, 0.2), (h, 0.1), (w, 0.2), (ma, 0.01), (mb, 0.1), (g, 9.81)]).unwrap();
    let x = model.state(&[(theta, 0.78), (phi, 0.01)]).unwrap();
    let r = [0.0; 8];
    let mut jac = [[0.0; 8]; 8];
    b.bench_local(|| model.jacobian(0.0, black_box(&x), &r, black_box(&p), &mut jac));
}

/// The seed's 1.20 model at n = 3 (the family's form, Kane's method, which
/// the macro keeps) and its recursive form, at the seed's initial state.
#[divan::bench]
fn nbody_seed3(b: divan::Bencher) {
    let p = nbody_seed::seed_constants();
    let p = Seed3Constants::from_array(&p.to_array());
    let x: [f64; 18] = nbody_seed::seed_initial_state().into();
    b.bench(|| Seed3::rhs(0.0, black_box(&x), &Seed3Specifieds {}, black_box(&p)));
}

#[divan::bench]
fn nbody_seed3_recursive(b: divan::Bencher) {
    let p = nbody_seed::seed_constants();
    let p = Seed3RecursiveConstants::from_array(&p.to_array());
    let x: [f64; 18] = nbody_seed::seed_initial_state().into();
    b.bench(|| Seed3Recursive::rhs(0.0, black_box(&x), &Seed3RecursiveSpecifieds {}, black_box(&p)));
}

/// The bicycle's constraint multipliers (the same solve as `rhs`, and the
/// multipliers from its dependent rows) against its `rhs`.
#[divan::bench]
fn bicycle_constraint_forces(b: divan::Bencher) {
    use bicycle::*;
    let p = benchmark_params();
    let x = upright_state(&p, 4.6).unwrap();
    b.bench(|| {
        CarvalloWhipple::constraint_forces(0.0, black_box(&x), &CarvalloWhippleSpecifieds::default(), black_box(&p))
    });
}

#[divan::bench]
fn rolling_disc(b: divan::Bencher) {
    use rolling_disc::*;
    let p = RollingDiscConstants { r: 0.3, m: 2.0, g: 9.81 };
    let x = [0.1, 0.2, 0.3, 0.5, 8.0, 0.5];
    b.bench(|| RollingDisc::rhs(0.0, black_box(&x), &RollingDiscSpecifieds {}, black_box(&p)));
}

/// The rolling disc's contact force: `rhs`, then the auxiliary equations'
/// 3x3 solve.
#[divan::bench]
fn rolling_disc_reactions(b: divan::Bencher) {
    use rolling_disc::*;
    let p = RollingDiscConstants { r: 0.3, m: 2.0, g: 9.81 };
    let x = [0.1, 0.2, 0.3, 0.5, 8.0, 0.5];
    b.bench(|| RollingDisc::reactions(0.0, black_box(&x), &RollingDiscSpecifieds {}, black_box(&p)));
}
