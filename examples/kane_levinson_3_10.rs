//! Seed 1.14.2 (Kane & Levinson, Exercise 3.10) with `rudy::symbolic` at
//! run time: a sphere S rolling in a race R and on a cone C; the rolling
//! conditions give the speeds, and pure rolling between S and C the
//! distance b of S* from the axis. (The seed's `r, theta, b =
//! symbols('r b')` cannot run as printed: theta is a third symbol here. Its
//! `u7` appears in no equation, so the speeds solved for are u1..u6.)

use rudy::symbolic::prelude::*;

/// The rolling condition between S and C with the speeds eliminated (zero
/// at the right `b`), and the symbols `[r, theta, b, q7', q7]`.
pub fn rolling_condition() -> Result<(Expr, [Expr; 5]), Error> {
    let q = dynamicsymbols(["q1", "q2", "q3", "q4", "q5", "q6", "q7"]);
    let u = dynamicsymbols(["u1", "u2", "u3", "u4", "u5", "u6"]);
    let [r, theta, b] = symbols(["r", "theta", "b"]);
    let race = ReferenceFrame::new("R");
    let a = race.orientnew_axis("A", q[6], &race.z())?;
    let bf = a.orientnew_axis("B", -theta, &a.x())?;
    let s = ReferenceFrame::new("S");
    s.set_ang_vel(&a, u[0] * a.x() + u[1] * a.y() + u[2] * a.z());
    let c = ReferenceFrame::new("C");
    c.set_ang_vel(&a, u[3] * bf.x() + u[4] * bf.y() + u[5] * bf.z());
    let p0 = Point::new("O");
    let s_star = p0.locatenew("S*", b * a.y());
    let s_hat = s_star.locatenew("S^", -r * bf.y());
    let s1 = s_star.locatenew("S1", -r * a.z());
    let s2 = s_star.locatenew("S2", r * a.y());
    p0.set_vel(&race, Vector::zero())?;
    s_star.v2pt_theory(&p0, &race, &a)?;
    s1.v2pt_theory(&s_star, &race, &s)?;
    s2.v2pt_theory(&s_star, &race, &s)?;
    // Rolling on the race: S1 and S2 have no velocity in R.
    let mut vc = Vec::new();
    for p in [s1, s2] {
        for e in race.basis() {
            vc.push(p.vel(&race)?.dot(&e)?);
        }
    }
    p0.set_vel(&c, Vector::zero())?;
    s_star.v2pt_theory(&p0, &c, &a)?;
    s_hat.v2pt_theory(&s_star, &c, &s)?;
    // Rolling on the cone, which turns about R.z only.
    for e in a.basis() {
        vc.push(s_hat.vel(&c)?.dot(&e)?);
    }
    for e in [race.x(), race.y()] {
        vc.push(c.ang_vel_in(&race)?.dot(&e)?);
    }
    let speeds = solve_linear(&vc, &u)?;
    let subs: Vec<(Expr, Expr)> = u.iter().copied().zip(speeds).collect();
    // Pure rolling between S and C: no relative spin about B.y.
    let spin = c.ang_vel_in(&s)?.dot(&bf.y())?.subs(&subs)?;
    Ok((spin, [r, theta, b, q[6].dt(), q[6]]))
}

/// The root in `b` of the rolling condition at `(r, theta, q7', q7)`, by the
/// secant method from `b = r` (the condition is rational in `b`; the
/// library does not yet cancel rational expressions to solve it
/// symbolically).
pub fn b_root(spin: Expr, [r, theta, b, q7d, q7]: [Expr; 5], at: [f64; 4]) -> Result<f64, Error> {
    let f = |bv: f64| spin.evalf(&[(r, at[0]), (theta, at[1]), (b, bv), (q7d, at[2]), (q7, at[3])]);
    let (mut x0, mut x1) = (at[0], 1.1 * at[0]);
    let (mut f0, mut f1) = (f(x0)?, f(x1)?);
    for _ in 0..100 {
        if f1 == f0 || f1.abs() < 1e-15 {
            break;
        }
        let x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
        (x0, f0, x1) = (x1, f1, x2);
        f1 = f(x1)?;
    }
    Ok(x1)
}

fn main() -> Result<(), Error> {
    let (spin, symbols) = rolling_condition()?;
    println!("rolling between S and C: {} = 0", trigsimp(expand(spin)));
    let (r, theta, q7d) = (0.1, 0.3, 2.0);
    let b = b_root(spin, symbols, [r, theta, q7d, 0.4])?;
    let expected = r * (1.0 + theta.sin()) / (theta.cos() - theta.sin());
    println!("at r = {r}, theta = {theta}: b = {b}; the seed's b = r (1 + sin(theta)) / (cos(theta) - sin(theta)) = {expected}");
    Ok(())
}
