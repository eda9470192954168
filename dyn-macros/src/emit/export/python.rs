//! A NumPy module: `mass_matrix`, `forcing`, their full forms, and
//! `rhs(x, t, r, p)` in the signature of PyDy's `generate_ode_function`
//! (`r` an array, a function `r(x, t)` or nothing; `p` an array), usable
//! with `scipy.integrate.odeint` as PyDy's generated function is.

use super::{assignments, input_comment, Lang, Lines, Slot};
use crate::plan::{ModelPlan, RhsSolve};

fn list(names: &[String]) -> String {
    names.iter().map(|n| format!("{n:?}")).collect::<Vec<_>>().join(", ")
}

pub fn module(plan: &ModelPlan, prefix: &str) -> String {
    let l = &plan.layout;
    let (nq, nu, nm, nx, np, nr) = (l.nq(), l.n_speeds(), l.n_mass(), l.nx(), l.np(), l.nr());
    let name = l.name.to_string();
    let reduced = matches!(plan.solve, RhsSolve::Reduced { .. });
    let program = match &plan.solve {
        RhsSolve::Reduced { program } => program,
        _ => &plan.eval.program,
    };
    let nc = plan.constraints.b.len();
    let mut s = format!(
        "\"\"\"{name}: its equations of motion, exported by rudy's model! (#[export]).\n\n{}\nArrays are indexed by position; rhs(x, t, r, p) is PyDy's generate_ode_function\nsignature, for scipy.integrate.odeint(rhs, x0, times, args=(r, p)).\n\"\"\"\n\nimport math\n\nimport numpy as np\n\nSTATES = [{}]\nCONSTANTS = [{}]\nSPECIFIEDS = [{}]\nNQ, NU, NM, NX, NP, NR = {nq}, {nu}, {nm}, {nx}, {np}, {nr}\n\n\ndef _sign(x):\n    return (x > 0) - (x < 0)\n\n\ndef _heaviside(x):\n    return 1.0 if x > 0 else (0.0 if x < 0 else 0.5)\n\n\n",
        input_comment(plan, ""),
        list(&l.state_names()),
        list(&l.constant_names),
        list(&l.specified_names),
    );
    let lines = Lines::new(plan, program, Lang::Python, "    ");
    s.push_str(&format!(
        "def _eval(t, x, r, p):\n    \"\"\"q', M, f{}.\"\"\"\n    qd = np.zeros({nq})\n    mm = np.zeros(({nm}, {nm}))\n    f = np.zeros({nm})\n",
        if reduced { ", B and B' u" } else { "" }
    ));
    if reduced {
        s.push_str(&format!("    b = np.zeros(({nc}, {nu}))\n    bu = np.zeros({nc})\n"));
    }
    s.push_str(&lines.statements);
    for (slot, id) in assignments(plan, reduced) {
        let e = lines.root(id);
        s.push_str(&match slot {
            Slot::Qdot(i) => format!("    qd[{i}] = {e}\n"),
            Slot::Mass(r, c) if r == c => format!("    mm[{r}, {c}] = {e}\n"),
            Slot::Mass(r, c) => format!("    mm[{r}, {c}] = {e}\n    mm[{c}, {r}] = mm[{r}, {c}]\n"),
            Slot::Forcing(i) => format!("    f[{i}] = {e}\n"),
            Slot::Constraint(i, j) => format!("    b[{i}, {j}] = {e}\n"),
            Slot::ConstraintRate(i) => format!("    bu[{i}] = {e}\n"),
        });
    }
    if reduced {
        s.push_str("    return qd, mm, f, b, bu\n\n\n");
    } else {
        s.push_str("    return qd, mm, f\n\n\n");
    }
    let dependent = &plan.constraints.dependent_rates;
    let nd = dependent.roots.len();
    if nd > 0 {
        let lines = Lines::new(plan, dependent, Lang::Python, "    ");
        s.push_str(&format!(
            "def _dependent_rates(t, x, r, p, ud):\n    \"\"\"The dependent speeds' rates from the independent accelerations.\"\"\"\n{}    return np.array([{}])\n\n\n",
            lines.statements,
            dependent.roots.iter().map(|&id| lines.root(id).to_string()).collect::<Vec<_>>().join(", ")
        ));
    }
    let slots: Vec<String> = l.mass_speeds.iter().map(|&i| (nq + i).to_string()).collect();
    let dependent_slots: Vec<String> = l.dependent_speeds.iter().map(|&d| (nq + d).to_string()).collect();
    s.push_str(&format!(
        "_MASS_SLOTS = [{}]\n_DEPENDENT_SLOTS = [{}]\n\n\ndef _inputs(x, t, r, p):\n    x = np.asarray(x, dtype=float)\n    if callable(r):\n        r = r(x, t)\n    r = np.zeros(NR) if r is None else np.asarray(r, dtype=float).reshape(NR)\n    return x, r, np.asarray(p, dtype=float).reshape(NP)\n\n\n",
        slots.join(", "),
        dependent_slots.join(", ")
    ));
    let parts = if reduced { "qd, mm, f, _, _" } else { "qd, mm, f" };
    s.push_str(&format!(
        "def mass_matrix(x, r, p):\n    \"\"\"M of M u' = f for the mass matrix's speeds (PyDy's mass_matrix).\"\"\"\n    x, r, p = _inputs(x, 0.0, r, p)\n    {parts} = _eval(0.0, x, r, p)\n    return mm\n\n\ndef forcing(x, r, p):\n    \"\"\"f of M u' = f (PyDy's forcing).\"\"\"\n    x, r, p = _inputs(x, 0.0, r, p)\n    {parts} = _eval(0.0, x, r, p)\n    return f\n\n\n"
    ));
    // The state derivative.
    let solve = if reduced {
        format!(
            "    qd, mm, f, b, bu = _eval(t, x, r, p)\n    a = np.block([[mm, b.T], [b, np.zeros(({nc}, {nc}))]])\n    ud = np.linalg.solve(a, np.concatenate([f, -bu]))[:{nu}]\n    return np.concatenate([qd, ud])\n"
        )
    } else {
        let mut body = "    qd, mm, f = _eval(t, x, r, p)\n    ud = np.linalg.solve(mm, f)\n    dx = np.zeros(NX)\n    dx[:NQ] = qd\n    dx[_MASS_SLOTS] = ud\n".to_string();
        if nd > 0 {
            body.push_str("    dx[_DEPENDENT_SLOTS] = _dependent_rates(t, x, r, p, ud)\n");
        }
        body.push_str("    return dx\n");
        body
    };
    s.push_str(&format!(
        "def rhs(x, t, *args):\n    \"\"\"dx/dt at state x and time t: PyDy's generated rhs(x, t, r, p), or\n    rhs(x, t, p) for a model without specifieds. r is an array, a function\n    r(x, t) or None (zeros); p the constants.\"\"\"\n    if len(args) == 1 and NR == 0:\n        r, p = None, args[0]\n    else:\n        r, p = args\n    x, r, p = _inputs(x, t, r, p)\n{solve}\n\n"
    ));
    s.push_str(&format!(
        "def mass_matrix_full(x, r, p):\n    \"\"\"PyDy's mass_matrix_full for x = [q, u].\"\"\"\n    out = np.eye(NX)\n    m = mass_matrix(x, r, p)\n    for a, sa in enumerate(_MASS_SLOTS):\n        for c, sc in enumerate(_MASS_SLOTS):\n            out[sa, sc] = m[a, c]\n    return out\n\n\ndef forcing_full(x, r, p):\n    \"\"\"PyDy's forcing_full for x = [q, u].\"\"\"\n    x, r, p = _inputs(x, 0.0, r, p)\n    {parts} = _eval(0.0, x, r, p)\n    out = np.zeros(NX)\n    out[:NQ] = qd\n    out[_MASS_SLOTS] = f\n{}    return out\n",
        if nu > nm { "    out[_DEPENDENT_SLOTS] = rhs(x, 0.0, r, p)[_DEPENDENT_SLOTS]\n" } else { "" }
    ));
    let _ = prefix;
    s
}
