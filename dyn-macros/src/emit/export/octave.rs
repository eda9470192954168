//! Octave/MATLAB: `[M, F, qd] = name_eval(q, u, p, r)` (the mass matrix's
//! speeds, as PyDy's `OctaveMatrixGenerator` evaluates matrices) and `dx =
//! name_rhs(t, x, r, p)` for `ode45(@(t, x) name_rhs(t, x, r, p), ..)`,
//! solving with the backslash (and Kane's saddle system for velocity
//! constraints). One function per file, as Octave and MATLAB load them.

use super::{assignments, input_comment, Lang, Lines, Slot};
use crate::plan::{ModelPlan, RhsSolve};

/// The program's statements and the assignments of `qd`, `M`, `F` (and
/// `B`, `Bu`), 1-based.
fn body(plan: &ModelPlan) -> String {
    let l = &plan.layout;
    let (nq, nu, nm) = (l.nq(), l.n_speeds(), l.n_mass());
    let reduced = matches!(plan.solve, RhsSolve::Reduced { .. });
    let program = match &plan.solve {
        RhsSolve::Reduced { program } => program,
        _ => &plan.eval.program,
    };
    let lines = Lines::new(plan, program, Lang::Octave, "    ");
    let nc = plan.constraints.b.len();
    let mut s = format!("    qd = zeros({nq}, 1);\n    M = zeros({nm}, {nm});\n    F = zeros({nm}, 1);\n");
    if reduced {
        s.push_str(&format!("    B = zeros({nc}, {nu});\n    Bu = zeros({nc}, 1);\n"));
    }
    s.push_str(&lines.statements);
    for (slot, id) in assignments(plan, reduced) {
        let e = lines.root(id);
        s.push_str(&match slot {
            Slot::Qdot(i) => format!("    qd({}) = {e};\n", i + 1),
            Slot::Mass(r, c) if r == c => format!("    M({}, {}) = {e};\n", r + 1, c + 1),
            Slot::Mass(r, c) => {
                format!("    M({}, {}) = {e};\n    M({}, {}) = M({}, {});\n", r + 1, c + 1, c + 1, r + 1, r + 1, c + 1)
            }
            Slot::Forcing(i) => format!("    F({}) = {e};\n", i + 1),
            Slot::Constraint(i, j) => format!("    B({}, {}) = {e};\n", i + 1, j + 1),
            Slot::ConstraintRate(i) => format!("    Bu({}) = {e};\n", i + 1),
        });
    }
    s
}

pub fn files(plan: &ModelPlan, prefix: &str) -> (String, String) {
    let l = &plan.layout;
    let (nq, nu, nx) = (l.nq(), l.n_speeds(), l.nx());
    let name = l.name.to_string();
    let comment = input_comment(plan, "% ");
    let program = body(plan);
    let eval = format!(
        "function [M, F, qd] = {prefix}_eval(q, u, p, r)\n% function [M, F, qd] = {prefix}_eval(q, u, p, r)\n%\n% {name}: M u' = f for the mass matrix's speeds and q', exported by rudy's\n% model! (#[export]).\n%\n{comment}    if nargin < 4\n        r = [];\n    end\n    x = [q(:); u(:)];\n    t = 0.0;\n{program}end\n"
    );
    let reduced = matches!(plan.solve, RhsSolve::Reduced { .. });
    let nc = plan.constraints.b.len();
    let slots: Vec<String> = l.mass_speeds.iter().map(|&i| (nq + i + 1).to_string()).collect();
    let dependent = &plan.constraints.dependent_rates;
    let solve = if reduced {
        format!("    y = [M, B'; B, zeros({nc}, {nc})] \\ [F; -Bu];\n    dx = [qd; y(1:{nu})];\n")
    } else {
        let mut s = format!(
            "    ud = M \\ F;\n    dx = zeros({nx}, 1);\n    dx(1:{nq}) = qd;\n    dx([{}]) = ud;\n",
            slots.join(", ")
        );
        if !dependent.roots.is_empty() {
            let lines = Lines::new(plan, dependent, Lang::Octave, "    ");
            s.push_str(&lines.statements);
            for (k, (&d, &id)) in l.dependent_speeds.iter().zip(&dependent.roots).enumerate() {
                let _ = k;
                s.push_str(&format!("    dx({}) = {};\n", nq + d + 1, lines.root(id)));
            }
        }
        s
    };
    let rhs = format!(
        "function dx = {prefix}_rhs(t, x, r, p)\n% function dx = {prefix}_rhs(t, x, r, p)\n%\n% {name}: the state derivative at time t, state x (coordinates, then\n% speeds), specifieds r and constants p, exported by rudy's model!\n% (#[export]). With ode45: ode45(@(t, x) {prefix}_rhs(t, x, r, p), tspan, x0).\n%\n{comment}{program}{solve}end\n"
    );
    (eval, rhs)
}
