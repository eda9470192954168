//! Seed 1.14.4 and 1.14.5 (Kane & Levinson, Exercises 4.1 and 4.18) with
//! `rudy::symbolic` at run time.
//!
//! 4.1: a point P = x0 A.x + x1 A.y + x2 A.z lies on the line through O
//! along B.x (B from A by space-fixed 'xyz' angles theta) when x is q times
//! B.x's components in A: then P's B.y and B.z components vanish.
//! 4.18: the velocity of the mass center C* of a disk rolling on a plane,
//! fixed in B, expressed in B.

use rudy::symbolic::prelude::*;

/// Exercise 4.1: `r_P/O . B.y` and `r_P/O . B.z` with the line's
/// parametrization substituted, simplified (the seed asserts both are 0),
/// and the symbols `[theta0, theta1, theta2, q]`.
pub fn exercise_4_1() -> Result<([Expr; 2], [Expr; 4]), Error> {
    let theta = symbols(["theta0", "theta1", "theta2"]);
    let x = symbols(["x0", "x1", "x2"]);
    let [q] = symbols(["q"]);
    let a = ReferenceFrame::new("A");
    let b = a.orientnew_space("B", theta, [0, 1, 2])?;
    let o = Point::new("O");
    let p = o.locatenew("P", x[0] * a.x() + x[1] * a.y() + x[2] * a.z());
    let r = p.pos_from(&o)?;
    let on_line = [
        (x[0], q * theta[1].cos() * theta[2].cos()),
        (x[1], q * theta[1].cos() * theta[2].sin()),
        (x[2], -(q * theta[1].sin())),
    ];
    let mut off = [Expr::from(0); 2];
    for (k, e) in [b.y(), b.z()].iter().enumerate() {
        off[k] = trigsimp(expand(r.dot(e)?.subs(&on_line)?));
    }
    Ok((off, [theta[0], theta[1], theta[2], q]))
}

/// Exercise 4.18: the velocity of C* in A, expressed in B, and the symbols
/// `[q1, q2, q4, q5, q1', q2', R]`.
pub fn exercise_4_18() -> Result<(Vector, ReferenceFrame, [Expr; 7]), Error> {
    let qi = dynamicsymbols(["q0", "q1", "q2", "q3", "q4", "q5"]);
    let [r] = symbols(["R"]);
    let a = ReferenceFrame::new("A");
    let a1 = a.orientnew_axis("A_1", qi[1], &a.z())?;
    let b = a1.orientnew_axis("B", pi() / 2 - qi[2], &a1.x())?;
    let _c = b.orientnew_axis("C", qi[3], &b.z())?;
    let p0 = Point::new("O");
    let p_cs = p0.locatenew("C*", qi[4] * a.x() + qi[5] * a.y() + r * b.y());
    p0.set_vel(&a, Vector::zero())?;
    p_cs.v2pt_theory(&p0, &a, &b)?;
    let v = p_cs.vel(&a)?.express(&b)?;
    Ok((v, b, [qi[1], qi[2], qi[4], qi[5], qi[1].dt(), qi[2].dt(), r]))
}

fn main() -> Result<(), Error> {
    let ([by, bz], _) = exercise_4_1()?;
    println!("Exercise 4.1: r_P/O . B.y = {by}, r_P/O . B.z = {bz}");
    let (v, _, _) = exercise_4_18()?;
    println!("Exercise 4.18: velocity of C* wrt A = {v}");
    Ok(())
}
