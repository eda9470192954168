//! A straight-line program as data, run by a small interpreter in any
//! scalar type.
//!
//! The macro emits a large model's automatic Jacobian this way. Compiled on
//! dual numbers, a program of thousands of operations is one function of
//! thousands of calls on 72-byte values, and LLVM's optimizer is
//! superlinear in it: release builds of the pendulum on a cart took 4.8 s
//! at 20 links (2,996 operations), 39.4 s at 30 (6,596) and 245.7 s at 40
//! (11,596, 230 s of it in LLVM's passes); the 10-body 3D chain 123.5 s. On
//! the interpreter they build in 4.8, 7.9 and 7.9 s, and the Jacobian costs
//! the same at run time from 20 links on (the solve on dual numbers
//! dominates; 1.8x slower at 10 links, where it is not used: BENCHMARKS.md).
//! The interpreter is compiled once per scalar type, whatever the model; the
//! program is a `static` table.
//!
//! Each instruction writes one slot; the macro assigns slots by liveness, so
//! the slot array holds only what is live at once.

use crate::dual::Dual;
use crate::real::Real;

/// An operation on slots (`u32` indices into the slot array) and numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Op {
    Number(f64),
    State(u32),
    Specified(u32),
    Constant(u32),
    Time,
    Add(u32, u32),
    Sub(u32, u32),
    Mul(u32, u32),
    Div(u32, u32),
    Neg(u32),
    /// `c * a`.
    Scale(f64, u32),
    /// `a + c`.
    Shift(u32, f64),
    Powi(u32, i32),
    Powf(u32, u32),
    Sqrt(u32),
    Atan2(u32, u32),
    Sin(u32),
    Cos(u32),
    Tan(u32),
    Asin(u32),
    Acos(u32),
    Atan(u32),
    Exp(u32),
    Ln(u32),
    Abs(u32),
    Sign(u32),
    Heaviside(u32),
}

/// `slots[out] = op`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instr {
    pub out: u32,
    pub op: Op,
}

/// Runs `tape` at time `t`, state `x`, specified inputs `r` and constants
/// `p`, leaving each value in its slot of `slots`.
pub fn run<S: Real>(tape: &[Instr], t: S, x: &[S], r: &[S], p: &[S], slots: &mut [S]) {
    for instr in tape {
        slots[instr.out as usize] = eval(instr.op, slots, t, x, r, p);
    }
}

/// One instruction's value.
#[inline]
fn eval<S: Real>(op: Op, slots: &[S], t: S, x: &[S], r: &[S], p: &[S]) -> S {
    let v = |k: u32| slots[k as usize];
    match op {
        Op::Number(c) => S::from_f64(c),
        Op::State(i) => x[i as usize],
        Op::Specified(i) => r[i as usize],
        Op::Constant(i) => p[i as usize],
        Op::Time => t,
        Op::Add(a, b) => v(a) + v(b),
        Op::Sub(a, b) => v(a) - v(b),
        Op::Mul(a, b) => v(a) * v(b),
        Op::Div(a, b) => v(a) / v(b),
        Op::Neg(a) => -v(a),
        Op::Scale(c, a) => S::from_f64(c) * v(a),
        Op::Shift(a, c) => v(a) + S::from_f64(c),
        Op::Powi(a, n) => v(a).powi(n),
        Op::Powf(a, b) => v(a).powf(v(b)),
        Op::Sqrt(a) => v(a).sqrt(),
        Op::Atan2(y, x) => v(y).atan2(v(x)),
        Op::Sin(a) => v(a).sin(),
        Op::Cos(a) => v(a).cos(),
        Op::Tan(a) => v(a).tan(),
        Op::Asin(a) => v(a).asin(),
        Op::Acos(a) => v(a).acos(),
        Op::Atan(a) => v(a).atan(),
        Op::Exp(a) => v(a).exp(),
        Op::Ln(a) => v(a).ln(),
        Op::Abs(a) => v(a).abs(),
        Op::Sign(a) => v(a).sign(),
        Op::Heaviside(a) => v(a).heaviside(),
    }
}

/// [`run`] on dual numbers with the common operations' derivative rules
/// inlined (the same formulas as [`Dual`]'s, whose operations are not
/// inlined so that the compiled dual programs of smaller models build
/// fast): through calls, the 20-body 3D chain's Jacobian cost 33 ns per
/// instruction (BENCHMARKS.md).
pub fn run_dual<const N: usize>(
    tape: &[Instr],
    t: Dual<N>,
    x: &[Dual<N>],
    r: &[Dual<N>],
    p: &[Dual<N>],
    slots: &mut [Dual<N>],
) {
    for instr in tape {
        let v = |k: u32| slots[k as usize];
        let zip = |a: &Dual<N>, b: &Dual<N>, f: &dyn Fn(f64, f64) -> f64| -> [f64; N] {
            core::array::from_fn(|k| f(a.tangent[k], b.tangent[k]))
        };
        let chain = |a: &Dual<N>, value: f64, slope: f64| Dual { value, tangent: a.tangent.map(|d| d * slope) };
        let value = match instr.op {
            Op::Add(a, b) => {
                let (a, b) = (v(a), v(b));
                Dual { value: a.value + b.value, tangent: zip(&a, &b, &|x, y| x + y) }
            }
            Op::Sub(a, b) => {
                let (a, b) = (v(a), v(b));
                Dual { value: a.value - b.value, tangent: zip(&a, &b, &|x, y| x - y) }
            }
            Op::Mul(a, b) => {
                let (a, b) = (v(a), v(b));
                let (av, bv) = (a.value, b.value);
                Dual { value: av * bv, tangent: zip(&a, &b, &|x, y| x * bv + av * y) }
            }
            Op::Div(a, b) => {
                let (a, b) = (v(a), v(b));
                let value = a.value / b.value;
                let inv = 1.0 / b.value;
                Dual { value, tangent: zip(&a, &b, &|x, y| (x - value * y) * inv) }
            }
            Op::Neg(a) => {
                let a = v(a);
                chain(&a, -a.value, -1.0)
            }
            Op::Scale(c, a) => {
                let a = v(a);
                chain(&a, c * a.value, c)
            }
            Op::Shift(a, c) => {
                let a = v(a);
                Dual { value: a.value + c, tangent: a.tangent }
            }
            Op::Sin(a) => {
                let a = v(a);
                chain(&a, Real::sin(a.value), Real::cos(a.value))
            }
            Op::Cos(a) => {
                let a = v(a);
                chain(&a, Real::cos(a.value), -Real::sin(a.value))
            }
            Op::Sqrt(a) => {
                let a = v(a);
                let s = Real::sqrt(a.value);
                chain(&a, s, 0.5 / s)
            }
            Op::Powi(a, n) => {
                let a = v(a);
                chain(&a, Real::powi(a.value, n), n as f64 * Real::powi(a.value, n - 1))
            }
            op => eval(op, slots, t, x, r, p),
        };
        slots[instr.out as usize] = value;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Dual;

    /// `y = sin(x0) * p0 + x1 / t`, reusing slot 0: the value and, on dual
    /// numbers, the derivatives by hand.
    #[test]
    fn a_program_runs_in_floats_and_duals() {
        let tape = [
            Instr { out: 0, op: Op::State(0) },
            Instr { out: 0, op: Op::Sin(0) },
            Instr { out: 1, op: Op::Constant(0) },
            Instr { out: 0, op: Op::Mul(0, 1) },
            Instr { out: 1, op: Op::State(1) },
            Instr { out: 2, op: Op::Time },
            Instr { out: 1, op: Op::Div(1, 2) },
            Instr { out: 0, op: Op::Add(0, 1) },
        ];
        let (x0, x1, p0, t) = (0.3f64, 1.5, 2.0, 4.0);
        let mut slots = [0.0; 3];
        run(&tape, t, &[x0, x1], &[], &[p0], &mut slots);
        assert!((slots[0] - (x0.sin() * p0 + x1 / t)).abs() < 1e-15);
        type D = Dual<2>;
        let mut slots = [D::constant(0.0); 3];
        let x = [D::variable(x0, 0), D::variable(x1, 1)];
        run(&tape, D::constant(t), &x, &[], &[D::constant(p0)], &mut slots);
        assert!((slots[0].tangent[0] - x0.cos() * p0).abs() < 1e-15);
        assert!((slots[0].tangent[1] - 1.0 / t).abs() < 1e-15);
        // The inlined rules give the same numbers as the dual type's own.
        let mut inlined = [D::constant(0.0); 3];
        run_dual(&tape, D::constant(t), &x, &[], &[D::constant(p0)], &mut inlined);
        assert_eq!((inlined[0].value, inlined[0].tangent), (slots[0].value, slots[0].tangent));
    }

    /// Every operation the inlined runner handles itself, against `Dual`'s.
    #[test]
    fn the_inlined_dual_rules_are_the_dual_types() {
        let ops = [
            Op::Add(0, 1),
            Op::Sub(0, 1),
            Op::Mul(0, 1),
            Op::Div(0, 1),
            Op::Neg(0),
            Op::Scale(2.5, 0),
            Op::Shift(0, -1.5),
            Op::Sin(0),
            Op::Cos(1),
            Op::Sqrt(1),
            Op::Powi(0, 3),
            Op::Powi(1, -2),
        ];
        type D = Dual<2>;
        let start = [D { value: 0.7, tangent: [1.0, 0.3] }, D { value: 2.2, tangent: [-0.4, 1.0] }];
        for op in ops {
            let tape = [Instr { out: 2, op }];
            let (mut a, mut b) = ([start[0], start[1], D::ZERO], [start[0], start[1], D::ZERO]);
            run(&tape, D::ZERO, &[], &[], &[], &mut a);
            run_dual(&tape, D::ZERO, &[], &[], &[], &mut b);
            assert_eq!((a[2].value, a[2].tangent), (b[2].value, b[2].tangent), "{op:?}");
        }
    }
}
