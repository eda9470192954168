//! `#[export]`'s C, Octave, NumPy and LaTeX against PyDy: each exported
//! program, compiled or run by its own tool (the system's `cc` with `-Wall
//! -Wextra -Werror -std=c99`, Octave, Python with NumPy and SciPy, KaTeX),
//! gives PyDy's rhs, full mass matrix and forcing at the reference points
//! (relative 1e-12), and SciPy's `odeint` on the NumPy module follows
//! PyDy's trajectory.
//!
//! A tool that is missing skips its part with a message, unless
//! `RUDY_EXPORT_TOOLS=1` (as `.ci/run` sets it, after installing them),
//! which makes it a failure. `RUDY_PYTHON` names the Python (with NumPy and
//! SciPy; default `python3`), `RUDY_KATEX` the folder of the `katex` npm
//! package.

use crate::models::*;
use crate::reference::{num, nums, reference, reorder};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// One exported model and what to check it against.
struct Case {
    prefix: &'static str,
    files: &'static [(&'static str, &'static str)],
    states: &'static [&'static str],
    constants: &'static [&'static str],
    specifieds: &'static [&'static str],
    reference: &'static str,
    /// PyDy's `mass_matrix_full`/`forcing_full` are in rudy's form (not for
    /// the bicycle, whose PyDy form holds the constraint rows).
    full: bool,
    /// Coordinates (the state's leading entries).
    nq: usize,
    /// The mass matrix's speeds (their state slots), for Octave's `M`, `F`.
    mass_slots: Vec<usize>,
}

fn cases() -> Vec<Case> {
    use bicycle::CarvalloWhipple as Bike;
    use chaos::ChaosPendulum as Chaos;
    use multidof::MultiDof as Dof;
    vec![
        Case {
            prefix: "chaos_pendulum",
            files: Chaos::EXPORTS,
            states: &Chaos::STATE_NAMES,
            constants: &Chaos::CONSTANT_NAMES,
            specifieds: &Chaos::SPECIFIED_NAMES,
            reference: "pydy/chaos.json",
            full: true,
            nq: <Chaos as rudy::Model>::N_COORDINATES,
            mass_slots: vec![2, 3],
        },
        Case {
            prefix: "multi_dof",
            files: Dof::EXPORTS,
            states: &Dof::STATE_NAMES,
            constants: &Dof::CONSTANT_NAMES,
            specifieds: &Dof::SPECIFIED_NAMES,
            reference: "pydy/multidof.json",
            full: true,
            nq: <Dof as rudy::Model>::N_COORDINATES,
            mass_slots: vec![3, 4, 5],
        },
        Case {
            prefix: "cart10",
            files: Cart10::EXPORTS,
            states: &Cart10::STATE_NAMES,
            constants: &Cart10::CONSTANT_NAMES,
            specifieds: &Cart10::SPECIFIED_NAMES,
            reference: "pydy/pend10.json",
            full: true,
            nq: <Cart10 as rudy::Model>::N_COORDINATES,
            mass_slots: (11..22).collect(),
        },
        Case {
            prefix: "carvallo_whipple",
            files: Bike::EXPORTS,
            states: &Bike::STATE_NAMES,
            constants: &Bike::CONSTANT_NAMES,
            specifieds: &Bike::SPECIFIED_NAMES,
            reference: "pydy/bicycle.json",
            full: false,
            nq: <Bike as rudy::Model>::N_COORDINATES,
            mass_slots: Vec::new(),
        },
    ]
}

/// Whether a missing tool fails the test.
fn required() -> bool {
    std::env::var_os("RUDY_EXPORT_TOOLS").is_some_and(|v| v == "1")
}

/// `false` (and a message) when `tool` cannot run; a failure when required.
fn available(tool: &str, probe: &mut Command) -> bool {
    let ok = probe.stdout(Stdio::null()).stderr(Stdio::null()).status().is_ok_and(|s| s.success());
    if !ok {
        assert!(!required(), "{tool} is required (RUDY_EXPORT_TOOLS=1) but does not run");
        eprintln!("skipped: {tool} is not available");
    }
    ok
}

/// Runs `command` with `input` on stdin; its stdout, or a failure with its
/// stderr.
fn run(command: &mut Command, input: &str) -> String {
    let mut child = command
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("{command:?}: {e}"));
    child.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "{command:?} failed:\n{}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

/// Compiles `driver.c` in `dir` with the exported `prefix.c` (C99, every
/// warning an error) and gives the executable.
fn compile_c(dir: &Path, prefix: &str) -> PathBuf {
    let exe = dir.join("driver");
    let out = Command::new("cc")
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-O2", "-o"])
        .arg(&exe)
        .arg(dir.join("driver.c"))
        .arg(dir.join(format!("{prefix}.c")))
        .arg("-lm")
        .output()
        .unwrap();
    assert!(out.status.success(), "cc on {prefix}.c:\n{}", String::from_utf8_lossy(&out.stderr));
    exe
}

fn folder(case: &Case, what: &str) -> PathBuf {
    let dir = rudy::output_dir("export-tests").unwrap().join(what).join(case.prefix);
    rudy::export::write(&dir, case.files).unwrap();
    dir
}

/// Each reference point as one line: the state, specifieds and constants in
/// the model's orders.
fn inputs(case: &Case) -> (String, Vec<serde_json::Value>) {
    let r = reference(case.reference);
    let points = r["points"].as_array().unwrap().clone();
    let mut text = String::new();
    for pt in &points {
        let x = reorder(&r["states"], &nums(&pt["state"]), case.states);
        let s = reorder(&r["specifieds"], &nums(&pt["specifieds"]), case.specifieds);
        let p = reorder(&r["constants"], &nums(&pt["constants"]), case.constants);
        let line: Vec<String> = x.iter().chain(&s).chain(&p).map(|v| format!("{v:e}")).collect();
        text.push_str(&line.join(" "));
        text.push('\n');
    }
    (text, points)
}

fn close(got: f64, want: f64, what: &str) {
    let tolerance = 1e-12 * want.abs().max(1.0);
    assert!((got - want).abs() <= tolerance, "{what}: exported {got:e}, PyDy {want:e}");
}

/// Compares lines of `rhs` then (when `full`) the full mass matrix and
/// forcing, one point per line, with PyDy's.
fn compare(case: &Case, output: &str, points: &[serde_json::Value], what: &str, full: bool) {
    let r = reference(case.reference);
    let nx = case.states.len();
    let lines: Vec<&str> = output.lines().collect();
    assert_eq!(lines.len(), points.len(), "{what} {}: one line per point", case.prefix);
    for (k, (line, pt)) in lines.iter().zip(points).enumerate() {
        let values: Vec<f64> = line.split_whitespace().map(|v| v.parse().unwrap()).collect();
        let rhs = reorder(&r["states"], &nums(&pt["rhs"]), case.states);
        for i in 0..nx {
            close(values[i], rhs[i], &format!("{what} {} point {k} rhs[{i}]", case.prefix));
        }
        if full {
            // PyDy's full forms are in its state order, which is ours (the
            // parity tests check it).
            for i in 0..nx {
                for j in 0..nx {
                    let want = num(&pt["mass_matrix_full"][i][j]);
                    close(values[nx + i * nx + j], want, &format!("{what} {} point {k} M[{i}][{j}]", case.prefix));
                }
                let want = num(&pt["forcing_full"][i]);
                close(values[nx + nx * nx + i], want, &format!("{what} {} point {k} F[{i}]", case.prefix));
            }
        }
    }
}

#[test]
fn exported_c_compiles_cleanly_and_gives_pydys_values() {
    if !available("cc", Command::new("cc").arg("--version")) {
        return;
    }
    for case in cases() {
        let dir = folder(&case, "c");
        let (nx, nr, np) = (case.states.len(), case.specifieds.len(), case.constants.len());
        let prefix = case.prefix;
        let driver = format!(
            "#include <stdio.h>\n#include \"{prefix}.h\"\n\nint main(void)\n{{\n    double x[{nx}], r[{}], p[{np}], dx[{nx}], m[{}], f[{nx}];\n    for (;;) {{\n        for (int i = 0; i < {nx}; ++i) if (scanf(\"%lf\", &x[i]) != 1) return 0;\n        for (int i = 0; i < {nr}; ++i) if (scanf(\"%lf\", &r[i]) != 1) return 1;\n        for (int i = 0; i < {np}; ++i) if (scanf(\"%lf\", &p[i]) != 1) return 1;\n        if ({prefix}_rhs(0.0, x, r, p, dx) != 0) return 2;\n        {prefix}_evaluate_full(x, x + {}, p, r, m, f);\n        for (int i = 0; i < {nx}; ++i) printf(\"%.17g \", dx[i]);\n        for (int i = 0; i < {}; ++i) printf(\"%.17g \", m[i]);\n        for (int i = 0; i < {nx}; ++i) printf(\"%.17g \", f[i]);\n        printf(\"\\n\");\n    }}\n}}\n",
            nr.max(1),
            nx * nx,
            case.nq,
            nx * nx,
        );
        std::fs::write(dir.join("driver.c"), driver).unwrap();
        let exe = compile_c(&dir, prefix);
        let (input, points) = inputs(&case);
        let output = run(&mut Command::new(&exe), &input);
        compare(&case, &output, &points, "C", case.full);
    }
}

fn python() -> String {
    std::env::var("RUDY_PYTHON").unwrap_or_else(|_| "python3".into())
}

#[test]
fn exported_numpy_gives_pydys_values_and_odeint_follows_pydys_trajectory() {
    let py = python();
    if !available("Python with NumPy and SciPy", Command::new(&py).args(["-c", "import numpy, scipy"])) {
        return;
    }
    for case in cases() {
        let dir = folder(&case, "python");
        let (nx, nr) = (case.states.len(), case.specifieds.len());
        let script = format!(
            "import sys\nsys.path.insert(0, {dir:?})\nimport numpy as np\nimport {prefix} as m\nfor line in sys.stdin:\n    v = [float(s) for s in line.split()]\n    x, r, p = v[:{nx}], v[{nx}:{nx} + {nr}], v[{nx} + {nr}:]\n    out = list(m.rhs(np.array(x), 0.0, np.array(r), np.array(p)) if r else m.rhs(np.array(x), 0.0, np.array(p)))\n    out += list(m.mass_matrix_full(x, r, p).ravel()) + list(m.forcing_full(x, r, p))\n    print(' '.join(repr(float(o)) for o in out))\n",
            dir = dir.display().to_string(),
            prefix = case.prefix,
        );
        let (input, points) = inputs(&case);
        let output = run(Command::new(&py).args(["-c", &script]), &input);
        compare(&case, &output, &points, "NumPy", case.full);
    }
    // odeint on the exported rhs, as on PyDy's generated one.
    for case in cases().into_iter().filter(|c| c.prefix == "chaos_pendulum" || c.prefix == "multi_dof") {
        let dir = folder(&case, "python");
        let r = reference(case.reference);
        let t = &r["trajectory"];
        let x0 = reorder(&r["states"], &nums(&t["x0"]), case.states);
        let p = reorder(&r["constants"], &nums(&t["constants"]), case.constants);
        let s = reorder(&r["specifieds"], &nums(&t["specifieds"]), case.specifieds);
        let times = nums(&t["times"]);
        let script = format!(
            "import sys\nsys.path.insert(0, {dir:?})\nimport numpy as np\nfrom scipy.integrate import odeint\nimport {prefix} as m\nargs = (np.array({s:?}), np.array({p:?})) if {nr} else (np.array({p:?}),)\nx = odeint(m.rhs, np.array({x0:?}), np.array({times:?}), args=args, rtol=1e-12, atol=1e-12)\nfor row in x:\n    print(' '.join(repr(float(v)) for v in row))\n",
            dir = dir.display().to_string(),
            prefix = case.prefix,
            nr = case.specifieds.len(),
        );
        let output = run(Command::new(&py).args(["-c", &script]), "");
        for (k, (line, want)) in output.lines().zip(t["states"].as_array().unwrap()).enumerate() {
            let want = reorder(&r["states"], &nums(want), case.states);
            for (i, v) in line.split_whitespace().enumerate() {
                let got: f64 = v.parse().unwrap();
                assert!(
                    (got - want[i]).abs() < 1e-8,
                    "{} odeint t = {}: state {i} = {got}, PyDy {}",
                    case.prefix,
                    times[k],
                    want[i]
                );
            }
        }
    }
}

#[test]
fn exported_octave_gives_pydys_values() {
    if !available("octave-cli", Command::new("octave-cli").args(["--eval", "1;"])) {
        return;
    }
    for case in cases() {
        let dir = folder(&case, "octave");
        let (nx, nr, np) = (case.states.len(), case.specifieds.len(), case.constants.len());
        let (input, points) = inputs(&case);
        let data = dir.join("points.txt");
        std::fs::write(&data, &input).unwrap();
        let prefix = case.prefix;
        let nq = case.nq;
        let slots: Vec<String> = case.mass_slots.iter().map(|s| (s + 1).to_string()).collect();
        let script = format!(
            "addpath('{dir}');\nv = load('{data}');\nfor k = 1:rows(v)\n  x = v(k, 1:{nx})'; r = v(k, {nx}+1:{nx}+{nr})'; p = v(k, {nx}+{nr}+1:{nx}+{nr}+{np})';\n  dx = {prefix}_rhs(0, x, r, p);\n  out = dx';\n  if {full}\n    [M, F, qd] = {prefix}_eval(x(1:{nq}), x({nq}+1:end), p, r);\n    Mf = eye({nx}); Ff = zeros({nx}, 1); Ff(1:{nq}) = qd; s = [{slots}];\n    Mf(s, s) = M; Ff(s) = F;\n    out = [out, reshape(Mf', 1, []), Ff'];\n  end\n  printf('%.17g ', out); printf('\\n');\nend\n",
            dir = dir.display(),
            data = data.display(),
            full = if case.full { 1 } else { 0 },
            slots = slots.join(" "),
        );
        let output = run(Command::new("octave-cli").args(["--no-window-system", "--quiet", "--eval", &script]), "");
        compare(&case, &output, &points, "Octave", case.full);
    }
}

#[test]
fn exported_latex_renders_and_the_spring_reads_as_its_closed_form() {
    use msd::MassSpringDamper;
    // The closed form m v' = F + m g - k x - c v with x' = v, as text (the
    // forcing through its one intermediate).
    let text = MassSpringDamper::TEXT;
    for line in ["z0 = F + m*g - k*x - c*v", "x' = v", "M[0][0] = m", "f[0] = z0"] {
        assert!(text.lines().any(|l| l == line), "`{line}` is not a line of\n{text}");
    }
    let equations = text.lines().filter(|l| l.split_once(" = ").is_some_and(|(lhs, _)| !lhs.contains(' ')));
    assert_eq!(equations.count(), 4, "{text}");
    let Some(katex) = std::env::var_os("RUDY_KATEX").map(PathBuf::from) else {
        assert!(!required(), "RUDY_KATEX must name the katex package (RUDY_EXPORT_TOOLS=1)");
        eprintln!("skipped: RUDY_KATEX is not set");
        return;
    };
    for (name, tex) in
        [("mass_spring_damper", MassSpringDamper::LATEX), ("chaos_pendulum", chaos::ChaosPendulum::LATEX)]
    {
        render(&katex, name, tex);
    }
}

/// Every `align*` block of `tex` through KaTeX (errors thrown).
fn render(katex: &Path, name: &str, tex: &str) {
    let blocks: Vec<&str> =
        tex.split("\\begin{align*}").skip(1).map(|b| b.split("\\end{align*}").next().unwrap()).collect();
    assert!(!blocks.is_empty(), "{name}: no equations");
    let script = format!(
        "const katex = require({katex:?});\nconst blocks = JSON.parse(require('fs').readFileSync(0, 'utf8'));\nfor (const b of blocks) katex.renderToString('\\\\begin{{aligned}}' + b + '\\\\end{{aligned}}', {{ displayMode: true, throwOnError: true }});\nconsole.log(blocks.length);\n",
        katex = katex.display().to_string(),
    );
    let input = serde_json::to_string(&blocks).unwrap();
    let out = run(Command::new("node").args(["-e", &script]), &input);
    assert_eq!(out.trim(), blocks.len().to_string(), "{name}");
}

rudy::model! {
    /// A pendulum whose constants are named as other languages' keywords
    /// and built-ins: `int` (C), `lambda` (Python), `end` (Octave).
    #[export]
    pub struct Keywords;
    constants { int, lambda, end }
    coordinates { q }
    speeds { u }
    kinematics { q.dt() == u }
    let N = ReferenceFrame::newtonian();
    let A = N.orientnew_axis(q, N.z);
    let O = Point::fixed_in(N);
    let P = O.locatenew(lambda * A.x);
    P.v2pt_theory(O, N, A);
    Particle::new(P, int);
    gravity(-end * N.y);
}

/// Names that are keywords elsewhere stay names: the C compiles, the
/// module imports, Octave runs, and each gives the closed form
/// `u' = -(g / l) cos q` (mass `int`, length `lambda`, gravity `end`).
#[test]
fn names_that_are_keywords_elsewhere_need_no_renaming() {
    let case = Case {
        prefix: "keywords",
        files: Keywords::EXPORTS,
        states: &Keywords::STATE_NAMES,
        constants: &Keywords::CONSTANT_NAMES,
        specifieds: &Keywords::SPECIFIED_NAMES,
        reference: "",
        full: false,
        nq: 1,
        mass_slots: vec![1],
    };
    let (q, u, m, l, g) = (0.4, -1.3, 2.0, 0.7, 9.81);
    let want = [u, -(g / l) * f64::cos(q)];
    let check = |what: &str, output: &str| {
        let got: Vec<f64> = output.split_whitespace().map(|v| v.parse().unwrap()).collect();
        for (i, (a, b)) in got.iter().zip(want).enumerate() {
            assert!((a - b).abs() < 1e-14, "{what}: dx[{i}] = {a}, closed form {b}");
        }
        assert_eq!(got.len(), 2, "{what}: {output}");
    };
    if available("cc", Command::new("cc").arg("--version")) {
        let dir = folder(&case, "c");
        std::fs::write(
            dir.join("driver.c"),
            format!("#include <stdio.h>\n#include \"keywords.h\"\nint main(void) {{ double x[2] = {{{q:e}, {u:e}}}, p[3] = {{{m:e}, {l:e}, {g:e}}}, r[1] = {{0}}, dx[2]; if (keywords_rhs(0.0, x, r, p, dx)) return 1; printf(\"%.17g %.17g\\n\", dx[0], dx[1]); return 0; }}\n"),
        )
        .unwrap();
        let exe = compile_c(&dir, "keywords");
        check("C", &run(&mut Command::new(&exe), ""));
    }
    let py = python();
    if available("Python with NumPy", Command::new(&py).args(["-c", "import numpy"])) {
        let dir = folder(&case, "python");
        let script = format!(
            "import sys\nsys.path.insert(0, {:?})\nimport keywords as k\nprint(' '.join(repr(float(v)) for v in k.rhs([{q:e}, {u:e}], 0.0, [{m:e}, {l:e}, {g:e}])))\n",
            dir.display().to_string()
        );
        check("NumPy", &run(Command::new(&py).args(["-c", &script]), ""));
    }
    if available("octave-cli", Command::new("octave-cli").args(["--eval", "1;"])) {
        let dir = folder(&case, "octave");
        let script = format!(
            "addpath('{}'); printf('%.17g ', keywords_rhs(0, [{q:e}; {u:e}], [], [{m:e}; {l:e}; {g:e}])); printf('\\n');",
            dir.display()
        );
        check(
            "Octave",
            &run(Command::new("octave-cli").args(["--no-window-system", "--quiet", "--eval", &script]), ""),
        );
    }
}

/// The exported C's `rhs` names what failed as the Rust one does: the
/// chaos pendulum without mass has a zero mass matrix, so the first pivot
/// (the first speed) fails, as `SINGULAR_MASS_MATRIX + k` with
/// `speed_names[k]`.
#[test]
fn exported_c_returns_a_status_naming_the_speed() {
    if !available("cc", Command::new("cc").arg("--version")) {
        return;
    }
    use chaos::ChaosPendulum as Chaos;
    let case = cases().into_iter().find(|c| c.prefix == "chaos_pendulum").unwrap();
    let dir = folder(&case, "c-status");
    let p: Vec<String> =
        Chaos::CONSTANT_NAMES.iter().map(|c| if c.starts_with('m') { "0.0".into() } else { "0.2".into() }).collect();
    let driver = format!(
        "#include <stdio.h>\n#include \"chaos_pendulum.h\"\n\nint main(void)\n{{\n    double x[4] = {{0.1, 0.2, 0.3, 0.4}}, r[1] = {{0.0}}, p[{np}] = {{{p}}}, dx[4];\n    int s = chaos_pendulum_rhs(0.0, x, r, p, dx);\n    if (CHAOS_PENDULUM_STATUS_KIND(s) != CHAOS_PENDULUM_SINGULAR_MASS_MATRIX) return 3;\n    printf(\"%s\\n\", chaos_pendulum_speed_names[CHAOS_PENDULUM_STATUS_INDEX(s)]);\n    return 0;\n}}\n",
        np = p.len(),
        p = p.join(", "),
    );
    std::fs::write(dir.join("driver.c"), driver).unwrap();
    let exe = compile_c(&dir, "chaos_pendulum");
    let named = run(&mut Command::new(&exe), "");
    let first_speed = Chaos::STATE_NAMES[case.mass_slots[0]];
    assert_eq!(named.trim(), first_speed);
}
