//! Seed 1.18 step by step with `rudy::symbolic`: the rocket car's frames and
//! coordinates, its rolling constraints solved for the coordinates' rates
//! (the seed's `linsolve`), the reformulated velocities and angular
//! velocities, the partial velocities, the accelerations, the generalized
//! inertia forces of the gyrostats G1, G2 and the variable-mass particle P,
//! the generalized thrust, and the extended Kane's equations
//! `F_r + F_r* + F_r' = 0`, each printed as the seed prints it.
//!
//! Two steps of the seed do not run as printed: its code for the rotors'
//! inertia forces (1.18.9-1.18.10) has unbalanced parentheses, and its G2
//! step dots with `w_2_A1` where `w_2_A2` is meant. They are written here
//! from Kane and Levinson's gyrostat formula, as the seed states it:
//! `(F_r*)_GI = -J {w_r . [q_k'' g1 + q_k' (w3 g2 - w2 g3)] + C_kr (w1' +
//! q_k'')}` for each rotor `k` of axis `g1`.

use rudy::symbolic::prelude::*;

/// What the derivation produced, for the tests.
pub struct Derivation {
    /// `q1'..q8'` in terms of `q` and `u` (the seed's `soldict` values).
    pub rates: Vec<Expr>,
    /// `kane_1`, `kane_2`: the extended Kane's equations, `= 0`.
    pub kane: [Expr; 2],
    /// `Fstar_2_P_R` and `Fprime_2`.
    pub fstar_2_p: Expr,
    pub fprime_2: Expr,
    /// q1..q8, u1, u2, then L, l, a, b, r1, r2, M1, M2, I1z, I2z, J1, J2,
    /// then m, C.
    pub symbols: Vec<Expr>,
}

/// Runs the seed's steps, printing them when `print` is set.
pub fn derive(print: bool) -> Result<Derivation, Error> {
    let say = |label: &str, value: &dyn std::fmt::Display| {
        if print {
            println!("{label} = {value}");
        }
    };
    // 1.18.1 Reference frames, generalized coordinates and speeds.
    let q = dynamicsymbols_range("q", 1..9);
    let n = ReferenceFrame::new("N");
    let a2 = n.orientnew_axis("A_2", q[2], &n.z())?;
    let a1 = a2.orientnew_axis("A_1", q[3], &a2.z())?;
    let b1 = a1.orientnew_axis("B_1", q[4], &a1.y())?;
    let b2 = a1.orientnew_axis("B_2", q[5], &a1.y())?;
    let b3 = a2.orientnew_axis("B_3", q[6], &a2.y())?;
    let b4 = a2.orientnew_axis("B_4", q[7], &a2.y())?;
    let o = Point::new("O");
    o.set_vel(&n, Vector::zero())?;
    let [l_, l, a, b, r1, r2] = symbols(["L", "l", "a", "b", "r_1", "r_2"]);
    let q_point = o.locatenew("Q", q[0] * n.x() + q[1] * n.y());
    let p = q_point.locatenew("P", -l_ * a2.x());
    let c = p.locatenew("C", l * a2.x());
    q_point.set_vel(&n, q_point.pos_from(&o)?.dt(&n)?)?;
    say("Q.vel(N)", &q_point.vel(&n)?);
    say("P.vel(N)", &p.v2pt_theory(&q_point, &n, &a2)?);
    c.v2pt_theory(&p, &n, &a2)?;
    say("A1.ang_vel_in(A2).express(A1)", &a1.ang_vel_in(&a2)?.express(&a1)?);
    let [u1, u2] = dynamicsymbols(["u_1", "u_2"]);

    // 1.18.2 The constraint equations: each wheel's ground point has no
    // velocity in N.
    let mut constraints = Vec::new();
    for (name, center_of, frame, wheel, offset, radius) in [
        ("B_1", &q_point, &a1, &b1, a * a1.y(), r1),
        ("B_2", &q_point, &a1, &b2, -a * a1.y(), r1),
        ("B_3", &p, &a2, &b3, b * a2.y(), r2),
        ("B_4", &p, &a2, &b4, -b * a2.y(), r2),
    ] {
        let center = center_of.locatenew(&format!("{name}_center"), offset);
        center.v2pt_theory(center_of, &n, frame)?;
        let ground = center.locatenew(&format!("{name}_ground"), -radius * frame.z());
        let v = ground.v2pt_theory(&center, &n, wheel)?;
        say(&format!("{name}_ground.vel(N)"), &v);
        let cons: Vec<Expr> = frame.basis().iter().map(|e| v.dot(e)).collect::<Result<_, _>>()?;
        for (k, e) in cons.iter().enumerate() {
            say(&format!("{name}_cons[{k}]"), &trigsimp(*e));
        }
        constraints.push(cons);
    }
    // eq4 and eq8 repeat eq2 and eq6; eq9, eq10 define u1, u2.
    let eq9 = a1.ang_vel_in(&a2)?.dot(&a1.z())? - u1;
    let eq10 = q_point.vel(&n)?.dot(&a1.x())? - u2;
    let eqs = [
        constraints[0][0],
        constraints[0][1],
        constraints[1][0],
        constraints[2][0],
        constraints[2][1],
        constraints[3][0],
        eq9,
        eq10,
    ];

    // 1.18.3 The system is linear in q1', .., q8'.
    let qd: Vec<Expr> = q.iter().map(|qi| qi.dt()).collect();
    let rates: Vec<Expr> = solve_linear(&eqs, &qd)?.into_iter().map(|r| trigsimp(expand(r))).collect();
    for (qdi, r) in qd.iter().zip(&rates) {
        say(&qdi.to_string(), r);
    }
    let soldict: Vec<(Expr, Expr)> = qd.iter().copied().zip(rates.iter().copied()).collect();

    // 1.18.4 Reformulated velocities and angular velocities.
    let n_v_q = q_point.vel(&n)?.subs(&soldict)?.express(&a1)?.simplify()?;
    let n_v_p = p.vel(&n)?.subs(&soldict)?.express(&a2)?.simplify()?;
    let n_v_c = c.vel(&n)?.subs(&soldict)?.express(&a2)?.simplify()?;
    let n_w_a1 = a1.ang_vel_in(&n)?.subs(&soldict)?.express(&a1)?.simplify()?;
    let n_w_a2 = a2.ang_vel_in(&n)?.subs(&soldict)?.express(&a2)?.simplify()?;
    for (label, v) in
        [("N_v_Q", &n_v_q), ("N_v_P", &n_v_p), ("N_v_C", &n_v_c), ("N_w_A1", &n_w_a1), ("N_w_A2", &n_w_a2)]
    {
        say(label, v);
    }

    // 1.18.5 Partial velocities and partial angular velocities.
    let partial = |v: &Vector, frame: &ReferenceFrame| -> Result<[Vector; 2], Error> {
        Ok([v.diff(u1, frame)?.simplify()?, v.diff(u2, frame)?.simplify()?])
    };
    let (v_q, v_c, v_p) = (partial(&n_v_q, &n)?, partial(&n_v_c, &n)?, partial(&n_v_p, &n)?);
    let (w_a1, w_a2) = (partial(&n_w_a1, &n)?, partial(&n_w_a2, &n)?);
    for (label, v) in [("V_1_Q", &v_q), ("V_1_C", &v_c), ("V_1_P", &v_p), ("w_1_A1", &w_a1), ("w_1_A2", &w_a2)] {
        say(label, &v[0]);
        say(&label.replace("_1_", "_2_"), &v[1]);
    }

    // 1.18.6 Accelerations and angular accelerations.
    let n_a_p = n_v_p.dt(&n)?.subs(&soldict)?.simplify()?;
    let n_a_c = n_v_c.dt(&n)?.subs(&soldict)?.simplify()?;
    let n_a_q = n_v_q.dt(&n)?.subs(&soldict)?.simplify()?;
    let n_aa_a1 = n_w_a1.dt(&n)?.subs(&soldict)?.simplify()?;
    let n_aa_a2 = n_w_a2.dt(&n)?.subs(&soldict)?.simplify()?;
    for (label, v) in
        [("N_a_P", &n_a_p), ("N_a_C", &n_a_c), ("N_a_Q", &n_a_q), ("N_aa_A1", &n_aa_a1), ("N_aa_A2", &n_aa_a2)]
    {
        say(label, v);
    }

    // 1.18.8 Masses and moments of inertia.
    let [m1, m2, i1z, i2z, j1, j2] = symbols(["M_1", "M_2", "I_1z", "I_2z", "J_1", "J_2"]);
    let [m] = dynamicsymbols(["m"]);
    let zero = Expr::from(0);
    let i1 = inertia(&a1, [zero, zero, i1z], [zero; 3]);
    let i2 = inertia(&a2, [zero, zero, i2z], [zero; 3]);

    // The gyrostats' rotor terms (reconstructed; see the module's docs).
    let rotors = |j: Expr, w: &Vector, frame: &ReferenceFrame, rotor_rates: [usize; 2], w_r: &[Vector; 2], r: usize| {
        let (g1, g2, g3) = (frame.y(), frame.z(), frame.x());
        let (w1, w2, w3) = (w.dot(&g1)?, w.dot(&g2)?, w.dot(&g3)?);
        let mut total = Expr::from(0);
        for k in rotor_rates {
            let qkd = rates[k];
            let qkdd = qkd.dt().subs(&soldict)?;
            let ckr = qkd.diff([u1, u2][r]);
            let spin = &(qkdd * g1.clone()) + &(qkd * (&(w3 * g2.clone()) - &(w2 * g3.clone())));
            total = total - j * (w_r[r].dot(&spin)? + ckr * (w1.dt().subs(&soldict)? + qkdd));
        }
        Ok::<Expr, Error>(total)
    };

    // 1.18.9-1.18.11 The generalized inertia forces of G1, G2 and P.
    let fstar_g1 = -m1 * n_a_q.clone();
    let tstar_g1 = -(&n_aa_a1.dot_dyadic(&i1)? + &n_w_a1.cross(&i1.dot(&n_w_a1)?)?);
    let fstar_g2 = -m2 * n_a_c.clone();
    let tstar_g2 = -(&n_aa_a2.dot_dyadic(&i2)? + &n_w_a2.cross(&i2.dot(&n_w_a2)?)?);
    let fstar_p = -m * n_a_p.clone();
    say("Fstar_G1", &fstar_g1);
    say("Tstar_G1", &tstar_g1);
    say("Fstar_G2", &fstar_g2);
    say("Tstar_G2", &tstar_g2);
    say("Fstar_P", &fstar_p);
    let mut fstar = Vec::new();
    let mut fstar_p_r = Vec::new();
    for r in 0..2 {
        let g1_rigid = v_q[r].dot(&fstar_g1)? + w_a1[r].dot(&tstar_g1)?;
        let g1_rotors = rotors(j1, &n_w_a1, &a1, [4, 5], &w_a1, r)?;
        let g2_rigid = v_c[r].dot(&fstar_g2)? + w_a2[r].dot(&tstar_g2)?;
        let g2_rotors = rotors(j2, &n_w_a2, &a2, [6, 7], &w_a2, r)?;
        let p_r = v_p[r].dot(&fstar_p)?;
        say(&format!("Fstar_{}_G1", r + 1), &simplify(g1_rigid + g1_rotors));
        say(&format!("Fstar_{}_G2", r + 1), &simplify(g2_rigid + g2_rotors));
        let p_r = simplify(p_r);
        say(&format!("Fstar_{}_P_R", r + 1), &p_r);
        fstar_p_r.push(p_r);
        fstar.push(simplify(g1_rigid + g1_rotors + g2_rigid + g2_rotors + p_r));
    }

    // 1.18.12-1.18.13 The material leaves P at -C(t) A2.x relative to A2;
    // the generalized thrust.
    let [c_t] = dynamicsymbols(["C"]);
    let ejection = -c_t * a2.x();
    let fprime: Vec<Expr> =
        (0..2).map(|r| Ok(simplify(v_p[r].dot(&ejection)? * m.dt()))).collect::<Result<_, Error>>()?;
    say("Fprime_1", &fprime[0]);
    say("Fprime_2", &fprime[1]);

    // 1.18.14 The extended Kane's equations, F_r = 0 (no force works).
    let kane = [simplify(fstar[0] + fprime[0]), simplify(fstar[1] + fprime[1])];
    say("kane_1", &kane[0]);
    say("kane_2", &kane[1]);
    let mut symbols: Vec<Expr> = q.clone();
    symbols.extend([u1, u2, l_, l, a, b, r1, r2, m1, m2, i1z, i2z, j1, j2, m, c_t]);
    Ok(Derivation { rates, kane, fstar_2_p: fstar_p_r[1], fprime_2: fprime[1], symbols })
}

fn main() -> Result<(), Error> {
    let d = derive(true)?;
    println!("\nkane_1 in LaTeX: {} = 0", d.kane[0].to_latex());
    Ok(())
}
