//! C99: a header and a source in the layout of PyDy's `CMatrixGenerator`
//! (`evaluate(input_0, .., output_0, ..)` with inputs in the order
//! coordinates, speeds, constants, specifieds), plus `rhs`, which solves for
//! the state derivative as the Rust `rhs` does: the symbolic solve's program
//! with its pivots checked (Cholesky of the evaluated mass matrix, else LU,
//! where one vanishes), Cholesky for large models, and for velocity
//! constraints the reduction to the independent speeds (`T^T M T`, the
//! runtime's `ConstrainedSolver`). Fixed-size arrays on the stack; nothing
//! but `math.h`.

use super::{assignments, input_comment, Lang, Lines, Slot};
use crate::plan::{ModelPlan, RhsSolve};

/// The statements assigning `q'`, `M` (row-major, mirrored) and `f`, and in
/// the reduced form `B` and `B' u`, from `lines`.
fn assign_eval(plan: &ModelPlan, lines: &Lines, reduced: bool) -> String {
    let (nm, nu) = (plan.layout.n_mass(), plan.layout.n_speeds());
    let mut out = String::new();
    for (slot, id) in assignments(plan, reduced) {
        let e = lines.root(id);
        out.push_str(&match slot {
            Slot::Qdot(i) => format!("    qd[{i}] = {e};\n"),
            Slot::Mass(r, c) if r == c => format!("    mm[{}] = {e};\n", r * nm + c),
            Slot::Mass(r, c) => {
                format!("    mm[{}] = {e};\n    mm[{}] = mm[{}];\n", r * nm + c, c * nm + r, r * nm + c)
            }
            Slot::Forcing(i) => format!("    f[{i}] = {e};\n"),
            Slot::Constraint(i, j) => format!("    b[{}] = {e};\n", i * nu + j),
            Slot::ConstraintRate(i) => format!("    bu[{i}] = {e};\n"),
        });
    }
    out
}

/// `(void)x;` for every argument, so that `-Wextra` accepts a program that
/// does not read one.
const UNUSED: &str = "    (void)t; (void)x; (void)r; (void)p;\n";

pub fn files(plan: &ModelPlan, prefix: &str) -> (String, String) {
    let l = &plan.layout;
    let (nq, nu, nm, nx, np, nr) = (l.nq(), l.n_speeds(), l.n_mass(), l.nx(), l.np(), l.nr());
    let upper = prefix.to_uppercase();
    let name = l.name.to_string();
    let comment = input_comment(plan, " * ");
    let quoted = |names: &[String]| {
        let list = names.iter().map(|n| format!("\"{n}\"")).collect::<Vec<_>>().join(", ");
        if list.is_empty() {
            "\"\"".to_string()
        } else {
            list
        }
    };
    let (speed_names, coordinate_names) = (quoted(&l.speed_names), quoted(&l.coordinate_names));
    let nq_names = nq.max(1);
    let header = format!(
        "/* {name}: its equations of motion, exported by rudy's model! (#[export]).\n * C99, no allocation, nothing but math.h.\n *\n{comment} *\n * Arrays are indexed by position (names appear only here), matrices\n * row-major.\n */\n#ifndef {upper}_H\n#define {upper}_H\n\n#define {upper}_NQ {nq}\n#define {upper}_NU {nu}\n#define {upper}_NM {nm}\n#define {upper}_NX {nx}\n#define {upper}_NP {np}\n#define {upper}_NR {nr}\n\n/* M u' = f for the mass matrix's speeds and q' (PyDy's mass_matrix,\n * forcing; output_0[NM * NM], output_1[NM], output_2[NQ]), from\n * input_0 = q[NQ], input_1 = u[NU], input_2 = p[NP], input_3 = r[NR]. */\nvoid {prefix}_evaluate(const double *input_0, const double *input_1, const double *input_2,\n    const double *input_3, double *output_0, double *output_1, double *output_2);\n\n/* PyDy's mass_matrix_full and forcing_full for x = [q, u]:\n * output_0[NX * NX], output_1[NX]. */\nvoid {prefix}_evaluate_full(const double *input_0, const double *input_1, const double *input_2,\n    const double *input_3, double *output_0, double *output_1);\n\n/* The state derivative dx[NX] at time t, state x[NX], specifieds r[NR] and\n * constants p[NP]. Returns 0, or a status naming what failed: its kind\n * {upper}_STATUS_KIND(s) and the index {upper}_STATUS_INDEX(s) of the quantity\n * ({prefix}_speed_names[k] or {prefix}_coordinate_names[k]). */\n#define {upper}_SINGULAR_MASS_MATRIX 0x10000 /* + k: no pivot for speed k */\n#define {upper}_SINGULAR_CONSTRAINTS 0x20000 /* + k: the velocity constraints do not determine speed k */\n#define {upper}_SINGULAR_KINEMATICS 0x30000 /* + k: the rate of coordinate k is not finite at a finite state */\n#define {upper}_STATUS_KIND(s) ((s) & ~0xFFFF)\n#define {upper}_STATUS_INDEX(s) ((s) & 0xFFFF)\nint {prefix}_rhs(double t, const double *x, const double *r, const double *p, double *dx);\n\nstatic const char *const {prefix}_speed_names[{nu}] = {{{speed_names}}};\nstatic const char *const {prefix}_coordinate_names[{nq_names}] = {{{coordinate_names}}};\n\n#endif\n"
    );

    let mut s = format!(
        "/* {name}: exported by rudy's model! (#[export]); see {prefix}.h. */\n#include <math.h>\n#include \"{prefix}.h\"\n\n"
    );
    s.push_str(
        "static inline double rudy_sign(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }\nstatic inline double rudy_heaviside(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? 0.0 : 0.5); }\n\n",
    );
    s.push_str(&format!(
        "#define SINGULAR_MASS_MATRIX {upper}_SINGULAR_MASS_MATRIX\n#define SINGULAR_CONSTRAINTS {upper}_SINGULAR_CONSTRAINTS\n#define SINGULAR_KINEMATICS {upper}_SINGULAR_KINEMATICS\n\n"
    ));
    s.push_str(SOLVERS);
    let reduced = matches!(plan.solve, RhsSolve::Reduced { .. });
    let eval_program = match &plan.solve {
        RhsSolve::Reduced { program } => program,
        _ => &plan.eval.program,
    };
    let lines = Lines::new(plan, eval_program, Lang::C, "    ");
    let (nc, nb) = (plan.constraints.b.len(), plan.constraints.b_dot_u.len());
    let extra = if reduced { ", double *b, double *bu" } else { "" };
    s.push_str(&format!(
        "/* q', M (mirrored from its upper triangle) and f{}: the program rhs runs. */\nstatic void eval_x(double t, const double *x, const double *r, const double *p, double *qd,\n    double *mm, double *f{extra})\n{{\n{UNUSED}",
        if reduced { ", B and B' u" } else { "" }
    ));
    s.push_str(&format!("    for (int i = 0; i < {}; ++i) mm[i] = 0.0;\n", nm * nm));
    if reduced {
        s.push_str(&format!("    for (int i = 0; i < {}; ++i) b[i] = 0.0;\n", nc * nu));
    }
    s.push_str(&lines.statements);
    s.push_str(&assign_eval(plan, &lines, reduced));
    s.push_str("}\n\n");

    // The dependent speeds' rates from the independent accelerations
    // (`#[symbolic_constraints]`).
    let dependent = &plan.constraints.dependent_rates;
    let nd = dependent.roots.len();
    let dependent_slots: Vec<usize> = l.dependent_speeds.iter().map(|&d| nq + d).collect();
    if nd > 0 {
        let lines = Lines::new(plan, dependent, Lang::C, "    ");
        s.push_str(&format!(
            "static void dependent_rates(double t, const double *x, const double *r, const double *p, const double *ud,\n    double *out)\n{{\n{UNUSED}    (void)ud;\n{}",
            lines.statements
        ));
        for (i, &id) in dependent.roots.iter().enumerate() {
            s.push_str(&format!("    out[{i}] = {};\n", lines.root(id)));
        }
        s.push_str("}\n\n");
    }
    let mass_slots: Vec<usize> = l.mass_speeds.iter().map(|&i| nq + i).collect();
    let store = |s: &mut String, from: &str| {
        for (k, slot) in mass_slots.iter().enumerate() {
            s.push_str(&format!("    dx[{slot}] = {from}[{k}];\n"));
        }
        if nd > 0 {
            s.push_str(&format!("    double rates[{nd}];\n    dependent_rates(t, x, r, p, {from}, rates);\n"));
            for (k, slot) in dependent_slots.iter().enumerate() {
                s.push_str(&format!("    dx[{slot}] = rates[{k}];\n"));
            }
        }
    };

    // The numeric solve: what `rhs` does for large models, and the symbolic
    // solve's fallback.
    let arrays = format!("    double qd[{}], mm[{}], f[{}];\n", nq.max(1), (nm * nm).max(1), nm.max(1));
    let mass_list = l.mass_speeds.iter().map(|k| k.to_string()).collect::<Vec<_>>().join(", ");
    if !reduced {
        s.push_str(&format!(
            "/* x' = [q', M^-1 f] from the evaluated M and f: Cholesky, LU when M is not\n * positive definite. */\nstatic int rhs_numeric(double t, const double *x, const double *r, const double *p, double *dx)\n{{\n{arrays}    eval_x(t, x, r, p, qd, mm, f);\n    double work[{}];\n    int status = solve_symmetric({nm}, mm, f, work);\n    static const int speed[{nm}] = {{{mass_list}}};\n    if (status) return SINGULAR_MASS_MATRIX + speed[status - 1];\n    for (int i = 0; i < {nq}; ++i) dx[i] = qd[i];\n",
            (nm * nm).max(1)
        ));
        store(&mut s, "f");
        s.push_str("    return 0;\n}\n\n");
    }

    match &plan.solve {
        RhsSolve::Symbolic { program, accelerations, pivots, dependent_rates } => {
            let lines = Lines::new(plan, program, Lang::C, "    ");
            s.push_str(&format!(
                "/* x' with u' from the symbolic LDL^T solve, and its pivots. */\nstatic void rhs_symbolic(double t, const double *x, const double *r, const double *p, double *dx,\n    double *piv)\n{{\n{UNUSED}{}",
                lines.statements
            ));
            let slots = (0..nq).chain(mass_slots.iter().copied()).chain(dependent_slots.iter().copied());
            let values = plan.eval.qdot.iter().chain(accelerations).chain(dependent_rates);
            for (slot, &id) in slots.zip(values) {
                s.push_str(&format!("    dx[{slot}] = {};\n", lines.root(id)));
            }
            for (k, &id) in pivots.iter().enumerate() {
                s.push_str(&format!("    piv[{k}] = {};\n", lines.root(id)));
            }
            s.push_str(&format!(
                "}}\n\nstatic int rhs_solve(double t, const double *x, const double *r, const double *p, double *dx)\n{{\n    double piv[{nm}];\n    rhs_symbolic(t, x, r, p, dx, piv);\n    for (int j = 0; j < {nm}; ++j) {{\n        /* A vanishing pivot: the pivoting solve decides. */\n        if (piv[j] == 0.0 || !isfinite(piv[j])) return rhs_numeric(t, x, r, p, dx);\n    }}\n    return 0;\n}}\n\n"
            ));
        }
        RhsSolve::Numeric => {
            s.push_str(
                "static int rhs_solve(double t, const double *x, const double *r, const double *p, double *dx)\n{\n    return rhs_numeric(t, x, r, p, dx);\n}\n\n",
            );
        }
        RhsSolve::Reduced { .. } => {
            let ind = l.independent_speeds();
            let dep = &l.dependent_speeds;
            let ni = ind.len();
            let list = |v: &[usize]| v.iter().map(|k| k.to_string()).collect::<Vec<_>>().join(", ");
            s.push_str(&format!(
                "/* x' = [q', u']: Kane's equations over every speed reduced to the\n * independent ones with the velocity constraints B u' = -B' u, as the Rust\n * rhs does: C = -B_d^-1 B_i, T = [I; C], T^T M T u_i' = T^T (f - M w) with\n * w = B_d^-1 (-B' u) in the dependent speeds. */\nstatic int rhs_solve(double t, const double *x, const double *r, const double *p, double *dx)\n{{\n{arrays}    double b[{}], bu[{}];\n    eval_x(t, x, r, p, qd, mm, f, b, bu);\n    static const int ind[{ni}] = {{{}}}, dep[{nc}] = {{{}}};\n    double bd[{}], c[{}], g[{nc}], col[{nc}], w[{}], red[{}], y[{ni}], rest[{nu}];\n    int bd_piv[{nc}], red_piv[{ni}];\n    for (int i = 0; i < {nc}; ++i) for (int j = 0; j < {nc}; ++j) bd[i * {nc} + j] = b[i * {nu} + dep[j]];\n    int status = lu_factor({nc}, bd, bd_piv);\n    if (status) return SINGULAR_CONSTRAINTS + dep[status - 1];\n    for (int k = 0; k < {ni}; ++k) {{\n        for (int i = 0; i < {nc}; ++i) col[i] = -b[i * {nu} + ind[k]];\n        lu_solve_factored({nc}, bd, bd_piv, col);\n        for (int i = 0; i < {nc}; ++i) c[i * {ni} + k] = col[i];\n    }}\n    for (int i = 0; i < {nc}; ++i) for (int k = 0; k < {ni}; ++k) {{\n        double v = mm[dep[i] * {nu} + ind[k]];\n        for (int j = 0; j < {nc}; ++j) v += mm[dep[i] * {nu} + dep[j]] * c[j * {ni} + k];\n        w[i * {ni} + k] = v;\n    }}\n    for (int a = 0; a < {ni}; ++a) for (int k = 0; k < {ni}; ++k) {{\n        double v = mm[ind[a] * {nu} + ind[k]];\n        for (int j = 0; j < {nc}; ++j) v += mm[ind[a] * {nu} + dep[j]] * c[j * {ni} + k] + c[j * {ni} + a] * w[j * {ni} + k];\n        red[a * {ni} + k] = v;\n    }}\n    int definite = !cholesky_factor({ni}, red);\n    if (!definite) {{\n        for (int a = 0; a < {ni}; ++a) for (int k = 0; k < {ni}; ++k) {{\n            double v = mm[ind[a] * {nu} + ind[k]];\n            for (int j = 0; j < {nc}; ++j) v += mm[ind[a] * {nu} + dep[j]] * c[j * {ni} + k] + c[j * {ni} + a] * w[j * {ni} + k];\n            red[a * {ni} + k] = v;\n        }}\n        status = lu_factor({ni}, red, red_piv);\n        if (status) return SINGULAR_MASS_MATRIX + ind[status - 1];\n    }}\n    for (int i = 0; i < {nc}; ++i) g[i] = -bu[i];\n    lu_solve_factored({nc}, bd, bd_piv, g);\n    for (int r2 = 0; r2 < {nu}; ++r2) {{\n        rest[r2] = f[r2];\n        for (int i = 0; i < {nc}; ++i) rest[r2] -= mm[r2 * {nu} + dep[i]] * g[i];\n    }}\n    for (int a = 0; a < {ni}; ++a) {{\n        y[a] = rest[ind[a]];\n        for (int i = 0; i < {nc}; ++i) y[a] += c[i * {ni} + a] * rest[dep[i]];\n    }}\n    if (definite) cholesky_solve_factored({ni}, red, y); else lu_solve_factored({ni}, red, red_piv, y);\n    for (int i = 0; i < {nq}; ++i) dx[i] = qd[i];\n    for (int k = 0; k < {ni}; ++k) dx[{nq} + ind[k]] = y[k];\n    for (int i = 0; i < {nc}; ++i) {{\n        double v = g[i];\n        for (int k = 0; k < {ni}; ++k) v += c[i * {ni} + k] * y[k];\n        dx[{nq} + dep[i]] = v;\n    }}\n    return 0;\n}}\n\n",
                (nc * nu).max(1),
                nb.max(1),
                list(&ind),
                list(dep),
                nc * nc,
                nc * ni,
                nc * ni,
                ni * ni,
            ));
        }
        RhsSolve::None => {}
    }
    if !matches!(plan.solve, RhsSolve::None) {
        // A coordinate's rate that is not finite at a finite state: the
        // kinematic equations are singular there (as the Rust rhs says).
        s.push_str(&format!(
            "int {prefix}_rhs(double t, const double *x, const double *r, const double *p, double *dx)\n{{\n    int status = rhs_solve(t, x, r, p, dx);\n    if (status) return status;\n    for (int i = 0; i < {nx}; ++i) if (!isfinite(x[i])) return 0;\n    for (int i = 0; i < {nq}; ++i) if (!isfinite(dx[i])) return SINGULAR_KINEMATICS + i;\n    return 0;\n}}\n\n"
        ));
    }

    // PyDy's layout: inputs by kind, outputs M, f, q'.
    let gather = "    double x[NX_];\n    for (int i = 0; i < NQ_; ++i) x[i] = input_0[i];\n    for (int i = 0; i < NU_; ++i) x[NQ_ + i] = input_1[i];\n";
    let gather = gather.replace("NX_", &nx.to_string()).replace("NQ_", &nq.to_string()).replace("NU_", &nu.to_string());
    let call_eval = if reduced {
        format!(
            "    double b[{}], bu[{}];\n    eval_x(0.0, x, input_3, input_2, qd, mm, f, b, bu);\n",
            (nc * nu).max(1),
            nb.max(1)
        )
    } else {
        "    eval_x(0.0, x, input_3, input_2, qd, mm, f);\n".to_string()
    };
    s.push_str(&format!(
        "void {prefix}_evaluate(const double *input_0, const double *input_1, const double *input_2,\n    const double *input_3, double *output_0, double *output_1, double *output_2)\n{{\n{gather}{arrays}{call_eval}    for (int i = 0; i < {}; ++i) output_0[i] = mm[i];\n    for (int i = 0; i < {nm}; ++i) output_1[i] = f[i];\n    for (int i = 0; i < {nq}; ++i) output_2[i] = qd[i];\n}}\n\n",
        nm * nm
    ));
    // The full forms: identity for the explicit kinematics, M in the mass
    // matrix's speeds, unit rows (and their rates) for eliminated speeds.
    let eliminated = nu - nm;
    let mut full = format!(
        "void {prefix}_evaluate_full(const double *input_0, const double *input_1, const double *input_2,\n    const double *input_3, double *output_0, double *output_1)\n{{\n{gather}{arrays}{call_eval}    for (int i = 0; i < {}; ++i) output_0[i] = 0.0;\n    for (int i = 0; i < {nx}; ++i) {{ output_0[i * {nx} + i] = 1.0; output_1[i] = 0.0; }}\n    for (int i = 0; i < {nq}; ++i) output_1[i] = qd[i];\n",
        nx * nx
    );
    let slots_list = mass_slots.iter().map(|s| s.to_string()).collect::<Vec<_>>().join(", ");
    full.push_str(&format!(
        "    static const int slot[{nm}] = {{{slots_list}}};\n    for (int a = 0; a < {nm}; ++a) {{\n        output_1[slot[a]] = f[a];\n        for (int c = 0; c < {nm}; ++c) output_0[slot[a] * {nx} + slot[c]] = mm[a * {nm} + c];\n    }}\n"
    ));
    if eliminated > 0 {
        full.push_str(&format!("    double dx[{nx}];\n    if ({prefix}_rhs(0.0, x, input_3, input_2, dx) == 0) {{\n"));
        for slot in &dependent_slots {
            full.push_str(&format!("        output_1[{slot}] = dx[{slot}];\n"));
        }
        full.push_str("    }\n");
    }
    full.push_str("}\n");
    s.push_str(&full);
    (header, s)
}

/// The linear solves, as the Rust runtime writes them (`linalg.rs`).
const SOLVERS: &str = r#"/* LU with partial pivoting of a[n * n] (row-major), solving a y = b in
 * place: 0, or 1 + the column with no pivot. */
static inline int lu_solve(int n, double *a, double *b)
{
    for (int col = 0; col < n; ++col) {
        int p = col;
        double best = fabs(a[col * n + col]);
        for (int r = col + 1; r < n; ++r) {
            double v = fabs(a[r * n + col]);
            if (v > best) { best = v; p = r; }
        }
        if (!(best > 0.0) || !isfinite(best)) return col + 1;
        if (p != col) {
            for (int c = 0; c < n; ++c) { double s = a[p * n + c]; a[p * n + c] = a[col * n + c]; a[col * n + c] = s; }
            double s = b[p]; b[p] = b[col]; b[col] = s;
        }
        double inv = 1.0 / a[col * n + col];
        for (int r = col + 1; r < n; ++r) {
            double factor = a[r * n + col] * inv;
            if (factor != 0.0) {
                for (int c = col + 1; c < n; ++c) a[r * n + c] -= factor * a[col * n + c];
                b[r] -= factor * b[col];
            }
        }
    }
    for (int i = n - 1; i >= 0; --i) {
        double s = b[i];
        for (int k = i + 1; k < n; ++k) s -= a[i * n + k] * b[k];
        b[i] = s / a[i * n + i];
    }
    return 0;
}

/* LU with partial pivoting in place (L below the diagonal, unit; U on and
 * above), the row swaps in piv: 0, or 1 + the column with no pivot. */
static inline int lu_factor(int n, double *a, int *piv)
{
    for (int col = 0; col < n; ++col) {
        int p = col;
        double best = fabs(a[col * n + col]);
        for (int r = col + 1; r < n; ++r) {
            if (fabs(a[r * n + col]) > best) { best = fabs(a[r * n + col]); p = r; }
        }
        piv[col] = p;
        if (!(best > 0.0) || !isfinite(best)) return col + 1;
        for (int c = 0; c < n; ++c) { double s = a[p * n + c]; a[p * n + c] = a[col * n + c]; a[col * n + c] = s; }
        double inv = 1.0 / a[col * n + col];
        for (int r = col + 1; r < n; ++r) {
            double factor = a[r * n + col] * inv;
            a[r * n + col] = factor;
            if (factor != 0.0) {
                for (int c = col + 1; c < n; ++c) a[r * n + c] -= factor * a[col * n + c];
            }
        }
    }
    return 0;
}

/* Solves with lu_factor's factors, in place. */
static inline void lu_solve_factored(int n, const double *lu, const int *piv, double *b)
{
    for (int i = 0; i < n; ++i) {
        double s = b[i]; b[i] = b[piv[i]]; b[piv[i]] = s;
        for (int k = 0; k < i; ++k) b[i] -= lu[i * n + k] * b[k];
    }
    for (int i = n - 1; i >= 0; --i) {
        for (int k = i + 1; k < n; ++k) b[i] -= lu[i * n + k] * b[k];
        b[i] /= lu[i * n + i];
    }
}

/* The lower Cholesky factor of a (in place): 0, or 1 when a is not
 * positive definite. */
static inline int cholesky_factor(int n, double *a)
{
    for (int j = 0; j < n; ++j) {
        double d = a[j * n + j];
        for (int k = 0; k < j; ++k) d -= a[j * n + k] * a[j * n + k];
        if (!(d > 0.0) || !isfinite(d)) return 1;
        double l = sqrt(d);
        a[j * n + j] = l;
        double inv = 1.0 / l;
        for (int i = j + 1; i < n; ++i) {
            double s = a[i * n + j];
            for (int k = 0; k < j; ++k) s -= a[i * n + k] * a[j * n + k];
            a[i * n + j] = s * inv;
        }
    }
    return 0;
}

/* Solves L L^T y = b in place. */
static inline void cholesky_solve_factored(int n, const double *l, double *b)
{
    for (int i = 0; i < n; ++i) {
        double s = b[i];
        for (int k = 0; k < i; ++k) s -= l[i * n + k] * b[k];
        b[i] = s / l[i * n + i];
    }
    for (int i = n - 1; i >= 0; --i) {
        double s = b[i];
        for (int k = i + 1; k < n; ++k) s -= l[k * n + i] * b[k];
        b[i] = s / l[i * n + i];
    }
}

/* Solves a y = b for a symmetric a: Cholesky (a physical mass matrix is
 * positive definite) into work[n * n], else LU. */
static inline int solve_symmetric(int n, double *a, double *b, double *work)
{
    for (int i = 0; i < n * n; ++i) work[i] = a[i];
    if (cholesky_factor(n, work)) return lu_solve(n, a, b);
    cholesky_solve_factored(n, work, b);
    return 0;
}

"#;
