//! The automatic Jacobian run by the interpreter (`#[tape_jacobian]`, the
//! default past `TAPE_MIN_OPS` operations) against independent methods:
//! the macro's symbolic derivatives (the bicycle) and central differences
//! of `rhs` (the pendulum on a cart, the 3D chain), and against the compiled
//! dual numbers.

use crate::models::bicycle::*;
use crate::models::*;
use approx::relative_eq;

/// The Jacobian of `rhs` by central differences in each state and input.
fn central_differences<const NX: usize, const NR: usize>(
    rhs: impl Fn(&[f64; NX], &[f64; NR]) -> [f64; NX],
    x: &[f64; NX],
    r: &[f64; NR],
) -> ([[f64; NX]; NX], [[f64; NR]; NX]) {
    let h = 1e-6;
    let mut a = [[0.0; NX]; NX];
    let mut b = [[0.0; NR]; NX];
    for j in 0..NX + NR {
        let (mut xp, mut xm, mut rp, mut rm) = (*x, *x, *r, *r);
        if j < NX {
            xp[j] += h;
            xm[j] -= h;
        } else {
            rp[j - NX] += h;
            rm[j - NX] -= h;
        }
        let (fp, fm) = (rhs(&xp, &rp), rhs(&xm, &rm));
        for i in 0..NX {
            let d = (fp[i] - fm[i]) / (2.0 * h);
            if j < NX {
                a[i][j] = d;
            } else {
                b[i][j - NX] = d;
            }
        }
    }
    (a, b)
}

fn assert_close<const R: usize, const C: usize>(what: &str, got: &[[f64; C]; R], want: &[[f64; C]; R], tol: f64) {
    for i in 0..R {
        for j in 0..C {
            assert!(
                relative_eq!(got[i][j], want[i][j], epsilon = tol, max_relative = tol),
                "{what}[{i}][{j}] = {} vs {}",
                got[i][j],
                want[i][j]
            );
        }
    }
}

fn rows<const R: usize, const C: usize>(m: &rudy::nalgebra::SMatrix<f64, R, C>) -> [[f64; C]; R] {
    core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]))
}

#[test]
fn the_pendulum_on_a_cart_matches_central_differences_and_compiled_duals() {
    let p = Cart3TapeConstants::from_array(&[9.81, 1.0, 0.7, 0.4, 1.3, 1.0, 0.8, 0.6]);
    let x = [0.2, 0.5, -0.4, 1.1, 0.3, -0.8, 0.6, 1.4];
    let r = [0.3, -0.2, 0.5, 1.5];
    let rhs = |x: &[f64; 8], r: &[f64; 4]| Cart3Tape::rhs(0.0, x, &Cart3TapeSpecifieds::from_array(r), &p).unwrap();
    let (a, b) = Cart3Tape::linearize_all_states(&x, &Cart3TapeSpecifieds::from_array(&r), &p).unwrap();
    let (fa, fb) = central_differences(rhs, &x, &r);
    assert_close("A", &rows(&a), &fa, 1e-6);
    assert_close("B", &rows(&b), &fb, 1e-6);
    // The same model compiled on dual numbers (Cart3 has no joint torques:
    // its A only).
    let p3 = Cart3Constants::from_array(&p.to_array());
    let j = Cart3::jacobian(0.0, &x, &Cart3Specifieds { F: r[3] }, &p3).unwrap();
    let jt = Cart3Tape::jacobian(0.0, &x, &Cart3TapeSpecifieds { T: [0.0; 3], F: r[3] }, &p).unwrap();
    assert_close("A (tape vs compiled)", &jt, &j, 1e-12);
}

#[test]
fn the_3d_chain_matches_central_differences_and_compiled_duals() {
    let p = NBody2KaneTapeConstants::from_array(&[9.81, 1.2, 0.8, 0.05, 0.04, 0.03]);
    let x = [0.3, -0.2, 0.5, 0.1, 0.7, -0.4, 0.6, -1.1, 0.2, 0.9, 0.4, -0.3];
    let rhs = |x: &[f64; 12], _: &[f64; 0]| NBody2KaneTape::rhs(0.0, x, &NBody2KaneTapeSpecifieds {}, &p).unwrap();
    let j = NBody2KaneTape::jacobian(0.0, &x, &NBody2KaneTapeSpecifieds {}, &p).unwrap();
    let (fa, _) = central_differences(rhs, &x, &[]);
    assert_close("A", &j, &fa, 1e-6);
    let pk = NBody2KaneConstants::from_array(&p.to_array());
    let jk = NBody2Kane::jacobian(0.0, &x, &NBody2KaneSpecifieds {}, &pk).unwrap();
    assert_close("A (tape vs compiled)", &j, &jk, 1e-12);
}

/// The recursive form's closed-form accelerations on the interpreter (no
/// mass matrix, no solve on dual numbers): central differences, and the
/// compiled duals of the same model.
#[test]
fn the_recursive_chain_on_the_interpreter_matches_compiled_duals() {
    let p = NBody2TapeConstants::from_array(&[9.81, 1.2, 0.8, 0.05, 0.04, 0.03]);
    let x = [0.3, -0.2, 0.5, 0.1, 0.7, -0.4, 0.6, -1.1, 0.2, 0.9, 0.4, -0.3];
    let rhs = |x: &[f64; 12], _: &[f64; 0]| NBody2Tape::rhs(0.0, x, &NBody2TapeSpecifieds {}, &p).unwrap();
    let j = NBody2Tape::jacobian(0.0, &x, &NBody2TapeSpecifieds {}, &p).unwrap();
    let (fa, _) = central_differences(rhs, &x, &[]);
    assert_close("A", &j, &fa, 1e-6);
    let pc = NBody2Constants::from_array(&p.to_array());
    let jc = NBody2::jacobian(0.0, &x, &NBody2Specifieds {}, &pc).unwrap();
    assert_close("A (tape vs compiled)", &j, &jc, 1e-12);
}

/// The bicycle (its constraints reduced at run time, and eliminated in the
/// macro) against the macro's symbolic derivatives, away from upright.
#[test]
fn the_bicycle_matches_the_symbolic_jacobian() {
    use crate::models::{BicycleSymbolicJacobian as Symbolic, BicycleSymbolicTapeJacobian, BicycleTapeJacobian};
    let p = benchmark_params();
    let (x, r) = crate::bicycle_linear::leaning();
    let (pa, ra) = (p.to_array(), r.to_array());
    let (sa, sb) = Symbolic::linearize_all_states(
        &x,
        &crate::models::BicycleSymbolicJacobianSpecifieds::from_array(&ra),
        &crate::models::BicycleSymbolicJacobianConstants::from_array(&pa),
    )
    .unwrap();
    let (a, b) = BicycleTapeJacobian::linearize_all_states(
        &x,
        &crate::models::BicycleTapeJacobianSpecifieds::from_array(&ra),
        &crate::models::BicycleTapeJacobianConstants::from_array(&pa),
    )
    .unwrap();
    assert!(a.relative_eq(&sa, 1e-10, 1e-10), "A: {a} vs {sa}");
    assert!(b.relative_eq(&sb, 1e-10, 1e-10), "B: {b} vs {sb}");
    // The symbolic elimination's states are the same, its Jacobian through
    // the dependent speeds' rates.
    let (ea, eb) = BicycleSymbolicTapeJacobian::linearize(
        &x,
        &crate::models::BicycleSymbolicTapeJacobianSpecifieds::from_array(&ra),
        &crate::models::BicycleSymbolicTapeJacobianConstants::from_array(&pa),
    )
    .unwrap();
    let (ia, ib) = CarvalloWhipple::linearize(&x, &r, &p).unwrap();
    assert!(ea.relative_eq(&ia, 1e-8, 1e-8), "A: {ea} vs {ia}");
    assert!(eb.relative_eq(&ib, 1e-8, 1e-8), "B: {eb} vs {ib}");
}
