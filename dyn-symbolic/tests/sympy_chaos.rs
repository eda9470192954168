//! The seed's chaos pendulum (1.13) built with the engine at run time, the
//! way the seed builds it with `sympy.physics.mechanics`, against SymPy's
//! own intermediate results at seeded random points
//! (`tests/reference/chaos_symbolic.json`, written by
//! `tests/reference/make_reference.py chaos_symbolic`): the mass centers'
//! velocities and the plate's angular velocity in N, their partial
//! velocities, the kinetic energy, and Kane's mass matrix and forcing.

use dyn_symbolic::derive;
use dyn_symbolic::lambdify::lambdify;
use dyn_symbolic::mech::{Body, BodyKind, Load, Mechanics, Orientation, Origin, Vector};
use dyn_symbolic::sym::{Id, SymId};
use serde_json::Value;

#[path = "support/chaos.rs"]
mod support;

const NAMES: [&str; 10] = ["theta", "phi", "omega", "alpha", "mA", "mB", "lB", "w", "h", "g"];

fn reference() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/reference/chaos_symbolic.json");
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).unwrap()
}

fn num(v: &Value) -> f64 {
    v.as_str().unwrap().parse().unwrap()
}

/// Each quantity of the reference by name, as expressions (a vector's
/// components in N, a matrix's entries row by row).
type Quantities = Vec<(String, Vec<Id>)>;

/// Every quantity the reference has, and the arguments in `NAMES` order.
fn chaos() -> (Mechanics, Vec<SymId>, Quantities) {
    let mut m = Mechanics::new();
    let (theta, phi) = (m.add_coordinate("theta"), m.add_coordinate("phi"));
    let (omega, alpha) = (m.add_speed("omega"), m.add_speed("alpha"));
    let constants: Vec<SymId> = NAMES[4..].iter().map(|n| m.add_constant(n)).collect();
    let [ma, mb, lb, w, h, g] = [0, 1, 2, 3, 4, 5].map(|k| m.arena.sym(constants[k]));
    let arguments: Vec<SymId> = [theta, phi, omega, alpha].into_iter().chain(constants).collect();
    let (th, ph, om, al) = (m.arena.sym(theta), m.arena.sym(phi), m.arena.sym(omega), m.arena.sym(alpha));
    for (k, u) in [om, al].into_iter().enumerate() {
        let rate = m.arena.sym(m.coordinate_rates[k]);
        let residual = m.arena.sub(u, rate);
        m.kinematics.push((residual, Origin(k as u32)));
    }

    let n = m.new_frame("N");
    m.newtonian = Some(n);
    let (a, b) = (m.new_frame("A"), m.new_frame("B"));
    let (zero, one) = (m.arena.zero, m.arena.one);
    m.orient(a, n, Orientation::Axis { angle: th, axis: [zero, one, zero] }).unwrap();
    m.orient(b, a, Orientation::Axis { angle: ph, axis: [zero, zero, one] }).unwrap();
    // lA = (lB - h / 2) / 2
    let half = m.arena.rational(1, 2).unwrap();
    let half_h = m.arena.mul(half, h);
    let d = m.arena.sub(lb, half_h);
    let la = m.arena.mul(half, d);
    let no = m.new_point("No");
    let az = m.basis(a, 2);
    let (ra, rb) = (m.vscale(&az, la), m.vscale(&az, lb));
    let ao = m.locatenew("Ao", no, ra);
    let bo = m.locatenew("Bo", no, rb);
    let ny = m.basis(n, 1);
    let wa = m.vscale(&ny, om);
    m.set_ang_vel_edge(a, n, wa, true);
    let wb = m.vscale(&az, al);
    m.set_ang_vel_edge(b, a, wb, true);
    m.set_vel(no, n, Vector::zero()).unwrap();
    m.v2pt_theory(ao, no, n, a).unwrap();
    m.v2pt_theory(bo, no, n, a).unwrap();

    let twelfth = m.arena.rational(1, 12).unwrap();
    let two_la = m.arena.int(2);
    let two_la = m.arena.mul(two_la, la);
    let la2 = m.arena.mul(two_la, two_la);
    let iaxx = m.arena.mul_all([twelfth, ma, la2]);
    let inertia_a = m.inertia(a, iaxx, iaxx, zero, zero, zero, zero);
    let (h2, w2) = (m.arena.mul(h, h), m.arena.mul(w, w));
    let hw = m.arena.add(h2, w2);
    let ibxx = m.arena.mul_all([twelfth, mb, h2]);
    let ibyy = m.arena.mul_all([twelfth, mb, hw]);
    let ibzz = m.arena.mul_all([twelfth, mb, w2]);
    let inertia_b = m.inertia(b, ibxx, ibyy, ibzz, zero, zero, zero);
    m.add_body(Body {
        name: "rod".into(),
        point: ao,
        mass: ma,
        kind: BodyKind::Rigid { frame: a, inertia: inertia_a },
        origin: Origin(2),
    });
    m.add_body(Body {
        name: "plate".into(),
        point: bo,
        mass: mb,
        kind: BodyKind::Rigid { frame: b, inertia: inertia_b },
        origin: Origin(3),
    });
    let nz = m.basis(n, 2);
    for (p, mass) in [(ao, ma), (bo, mb)] {
        let mg = m.arena.mul(mass, g);
        let force = m.vscale(&nz, mg);
        m.loads.push((Load::Force { point: p, force }, Origin(4)));
    }

    let mut quantities = Vec::new();
    let mut vector = |m: &mut Mechanics, name: &str, v: Vector| {
        let c = m.components_in(&v, n).unwrap();
        quantities.push((name.to_string(), c.to_vec()));
    };
    for (name, p) in [("Ao", ao), ("Bo", bo)] {
        let v = m.vel(p, n).unwrap();
        vector(&mut m, &format!("v_{name}_N"), v);
        for (speed, u) in [("omega", omega), ("alpha", alpha)] {
            let pv = m.partial_velocity(p, n, u).unwrap();
            vector(&mut m, &format!("v_{name}_N_{speed}"), pv);
        }
    }
    let wbn = m.ang_vel_in(b, n).unwrap();
    vector(&mut m, "w_B_N", wbn);
    for (speed, u) in [("omega", omega), ("alpha", alpha)] {
        let pw = m.partial_angular_velocity(b, n, u).unwrap();
        vector(&mut m, &format!("w_B_N_{speed}"), pw);
    }
    let ke = m.kinetic_energy(n).unwrap();
    quantities.push(("kinetic_energy".into(), vec![ke]));
    let derived = derive::derive(&m, derive::Request::default()).unwrap();
    let eqs = &derived.equations;
    quantities.push(("mass_matrix".into(), eqs.mass_matrix.iter().flatten().copied().collect()));
    quantities.push(("forcing".into(), eqs.forcing.clone()));
    (derived.mechanics, arguments, quantities)
}

#[test]
fn the_chaos_pendulum_at_run_time_is_sympys() {
    let reference = reference();
    let (mut m, arguments, quantities) = chaos();
    let exprs: Vec<Id> = quantities.iter().flat_map(|(_, e)| e.iter().copied()).collect();
    let mut f = lambdify(&mut m.arena, &arguments, &exprs).unwrap();
    let mut out = vec![0.0; exprs.len()];
    let samples = reference["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 5);
    for (k, sample) in samples.iter().enumerate() {
        let x: Vec<f64> = NAMES.iter().map(|n| num(&sample["values"][*n])).collect();
        f.eval(&x, &mut out).unwrap();
        let mut at = 0;
        for (name, e) in &quantities {
            let want: Vec<f64> = match &sample[name.as_str()] {
                Value::Array(rows) if rows.iter().all(|r| r.is_array()) => {
                    rows.iter().flat_map(|r| r.as_array().unwrap().iter().map(num)).collect()
                }
                Value::Array(items) => items.iter().map(num).collect(),
                v => vec![num(v)],
            };
            assert_eq!(want.len(), e.len(), "{name}");
            for (i, want) in want.iter().enumerate() {
                let got = out[at + i];
                assert!((got - want).abs() <= 1e-12 * want.abs().max(1.0), "sample {k}, {name}[{i}]: {got} vs {want}");
            }
            at += e.len();
        }
    }
}

/// The mass matrix and forcing as SymPy source. `RUDY_WRITE_PRINTED=1`
/// writes them to `tests/reference/chaos_printed.json`;
/// `make_reference.py chaos_printed` has SymPy read each one back
/// (`sympify`) and simplify its difference from KanesMethod's own entry,
/// into `chaos_printed_checked.json`. Here the text printed now must be the
/// text SymPy checked, and SymPy must have found every entry equal.
#[test]
fn the_printed_equations_are_sympys() {
    let (m, _, quantities) = chaos();
    let printed: Vec<(String, Vec<String>)> = quantities
        .iter()
        .filter(|(name, _)| name == "mass_matrix" || name == "forcing")
        .map(|(name, e)| (name.clone(), e.iter().map(|&x| m.to_sympy(x)).collect()))
        .collect();
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/reference");
    if std::env::var_os("RUDY_WRITE_PRINTED").is_some() {
        let json: serde_json::Map<String, Value> =
            printed.iter().map(|(k, v)| (k.clone(), Value::from(v.clone()))).collect();
        std::fs::write(format!("{dir}/chaos_printed.json"), serde_json::to_string_pretty(&json).unwrap()).unwrap();
    }
    let path = format!("{dir}/chaos_printed_checked.json");
    let checked: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    for (name, entries) in &printed {
        let theirs = checked[name.as_str()].as_array().unwrap_or_else(|| panic!("{path}: no {name}"));
        assert_eq!(theirs.len(), entries.len(), "{name}");
        for (i, (ours, theirs)) in entries.iter().zip(theirs).enumerate() {
            assert_eq!(theirs["text"].as_str(), Some(ours.as_str()), "{name}[{i}] changed since SymPy checked it");
            assert_eq!(theirs["equal"], Value::Bool(true), "{name}[{i}]: SymPy finds {ours} different");
        }
    }
    // The LaTeX form of one entry, by hand: `m_A`-style names stay as
    // written, the angle is `\phi`.
    let latex = m.to_latex(quantities.iter().find(|(n, _)| n == "mass_matrix").unwrap().1[3]);
    assert!(latex.contains("w^{2}") && latex.contains("mB") && latex.contains("\\frac{1}{12}"), "{latex}");
}

/// The same model written as the seed writes it, in `rudy::symbolic`'s
/// vocabulary (`dyn_symbolic::prelude`), against the same SymPy values, and
/// the bodies' momenta and energy and `a2pt_theory`.
#[test]
fn the_chaos_pendulum_in_sympys_words_is_sympys() {
    use dyn_symbolic::prelude::*;
    let c = support::chaos();
    let n = &c.n;
    let mut exprs: Vec<Expr> = c.v_ao.to_matrix(n).unwrap().into_iter().chain(c.v_bo.to_matrix(n).unwrap()).collect();
    exprs.extend(c.kane.mass_matrix().unwrap().iter().flatten());
    exprs.extend(c.kane.forcing().unwrap());
    exprs.extend(c.rod.linear_momentum(n).unwrap().to_matrix(n).unwrap());
    exprs.extend(c.plate.angular_momentum(&c.no, n).unwrap().to_matrix(n).unwrap());
    exprs.push(c.plate.kinetic_energy(n).unwrap());
    exprs.extend(c.bo.a2pt_theory(&c.no, n, &c.a).unwrap().to_matrix(n).unwrap());
    let (omega, alpha) = (c.symbols[2], c.symbols[3]);
    let args: Vec<Expr> = c.symbols.iter().copied().chain([omega.dt(), alpha.dt()]).collect();
    let mut f = lambdify(&args, &exprs).unwrap();
    let mut out = vec![0.0; exprs.len()];
    for (k, sample) in reference()["samples"].as_array().unwrap().iter().enumerate() {
        let mut x: Vec<f64> = NAMES.iter().map(|name| num(&sample["values"][*name])).collect();
        x.extend([num(&sample["omega_dot"]), num(&sample["alpha_dot"])]);
        f.eval(&x, &mut out).unwrap();
        let list = |key: &str| sample[key].as_array().unwrap().iter().map(num).collect::<Vec<_>>();
        let mut want = [list("v_Ao_N"), list("v_Bo_N")].concat();
        want.extend(
            sample["mass_matrix"].as_array().unwrap().iter().flat_map(|r| r.as_array().unwrap().iter().map(num)),
        );
        want.extend(list("forcing"));
        want.extend(list("L_rod_N"));
        want.extend(list("H_plate_No_N"));
        want.push(num(&sample["kinetic_energy_plate"]));
        want.extend(list("a_Bo_N"));
        assert_eq!(want.len(), out.len());
        for (i, (got, want)) in out.iter().zip(&want).enumerate() {
            assert!((got - want).abs() <= 1e-12 * want.abs().max(1.0), "sample {k}, value {i}: {got} vs {want}");
        }
    }
}

/// `trigsimp(fr)` and `trigsimp(frstar)` as the seed prints them (1.13.8):
/// `fr = [g (-lB mA / 2 - lB mB + h mA / 4) sin(theta), 0]` and
/// `frstar_0 = mB w^2 alpha omega sin(2 phi) / 12 - (lB^2 mA / 3 + lB^2 mB -
/// lB h mA / 3 + h^2 mA / 12 + h^2 mB / 12 + mB w^2 cos^2(phi) / 12)
/// omega'`, `frstar_1 = -mB w^2 (omega^2 sin(2 phi) + 2 alpha') / 24`:
/// the library's equal them at seeded points to 1e-12, and `fr_1` is exactly
/// zero.
#[test]
fn fr_and_frstar_are_the_seeds_printed_ones() {
    use dyn_symbolic::prelude::*;
    let mut c = support::chaos();
    let (fr, frstar) = c.kane.kanes_equations(&[c.rod.clone(), c.plate.clone()], &c.loads).unwrap();
    let [theta, phi, omega, alpha, ma, mb, lb, w, h, g] = c.symbols;
    assert_eq!(trigsimp(fr[1]).to_string(), "0");
    let two_phi = (2 * phi).sin();
    let seed_fr = g * (-lb * ma / 2 - lb * mb + h * ma / 4) * theta.sin();
    let (w2, h2, lb2) = (w * w, h * h, lb * lb);
    let inertia =
        lb2 * ma / 3 + lb2 * mb - lb * h * ma / 3 + h2 * ma / 12 + h2 * mb / 12 + mb * w2 * phi.cos() * phi.cos() / 12;
    let seed_frstar0 = mb * w2 * alpha * omega * two_phi / 12 - inertia * omega.dt();
    let seed_frstar1 = -(mb * w2 * (omega * omega * two_phi + 2 * alpha.dt())) / 24;
    let mut state = 0.37f64;
    for _ in 0..5 {
        let mut next = || {
            state = (state * 7.31 + 0.19).fract();
            0.2 + 1.6 * state
        };
        let values: Vec<(Expr, f64)> = [theta, phi, omega, alpha, ma, mb, lb, w, h, g, omega.dt(), alpha.dt()]
            .into_iter()
            .map(|s| (s, next()))
            .collect();
        for (ours, seeds) in [(fr[0], seed_fr), (frstar[0], seed_frstar0), (frstar[1], seed_frstar1)] {
            let (a, b) = (trigsimp(ours).evalf(&values).unwrap(), seeds.evalf(&values).unwrap());
            assert!((a - b).abs() < 1e-12 * b.abs().max(1.0), "{ours} = {a} vs the seed's {b}");
        }
    }
}
