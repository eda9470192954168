//! The library never panics, whatever a program asks of it: random
//! sequences of its public entry points (expressions, frames of every
//! orientation kind, points, vectors, dyadics, matrices, `solve_linear`,
//! `KanesMethod` with and without constraints and auxiliary speeds,
//! `LagrangesMethod`, `lambdify`, a compiled
//! model's evaluation) run under `catch_unwind`. Errors are fine; a panic is
//! a failure that prints the seed.
//!
//! A short run is part of `cargo test`; a long one:
//!
//! ```text
//! RUDY_FUZZ_SECONDS=600 cargo test --release -p dyn-symbolic --test fuzz -- --nocapture
//! ```

use dyn_symbolic::model::CompiledModel;
use dyn_symbolic::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
use std::time::{Duration, Instant};

/// How far programs got: equations formed, compiled models evaluated,
/// systems solved (printed, so that a change that starves a path shows).
static FORMED: AtomicUsize = AtomicUsize::new(0);
static EVALUATED: AtomicUsize = AtomicUsize::new(0);
static SOLVED: AtomicUsize = AtomicUsize::new(0);
/// Programs compiled by the JIT and checked against the interpreter.
#[cfg(feature = "jit")]
static COMPILED: AtomicUsize = AtomicUsize::new(0);

/// xorshift64*: reproducible from the printed seed.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
    fn value(&mut self) -> f64 {
        *self.pick(&[0.0, 1.0, -1.0, 0.5, 2.0, 1e-300, 1e300, f64::NAN, f64::INFINITY, -3.7])
    }
}

/// What a random program has made so far.
struct Pool {
    exprs: Vec<Expr>,
    states: Vec<Expr>,
    frames: Vec<ReferenceFrame>,
    points: Vec<Point>,
    vectors: Vec<Vector>,
}

impl Pool {
    fn expr(&self, rng: &mut Rng) -> Expr {
        *rng.pick(&self.exprs)
    }
    fn vector(&self, rng: &mut Rng) -> Vector {
        rng.pick(&self.vectors).clone()
    }
    fn frame(&self, rng: &mut Rng) -> ReferenceFrame {
        *rng.pick(&self.frames)
    }
    fn point(&self, rng: &mut Rng) -> Point {
        *rng.pick(&self.points)
    }
}

/// One random program of `steps` library calls; errors are ignored.
fn program(rng: &mut Rng, steps: usize) {
    reset();
    let q = dynamicsymbols_range("q", 0..3);
    let u = dynamicsymbols_range("u", 0..3);
    let c = symbols_range("c", 0..3);
    let n = ReferenceFrame::new("N");
    let o = Point::new("O");
    let mut pool = Pool {
        exprs: q.iter().chain(&u).chain(&c).copied().chain([Expr::from(0), Expr::from(1), pi()]).collect(),
        states: q.iter().chain(&u).copied().collect(),
        frames: vec![n],
        points: vec![o],
        vectors: vec![Vector::zero(), n.x(), n.y(), n.z()],
    };
    for step in 0..steps {
        match rng.below(24) {
            0 => {
                let (a, b) = (pool.expr(rng), pool.expr(rng));
                let e = match rng.below(6) {
                    0 => a + b,
                    1 => a - b,
                    2 => a * b,
                    3 => a.checked_div(b).unwrap_or(a),
                    4 => a.checked_powi(rng.below(7) as i64 - 3).unwrap_or(a),
                    _ => *rng.pick(&[a.sin(), a.cos(), a.tan(), a.dt(), a.diff(b), -a]),
                };
                pool.exprs.push(e);
            }
            1 => {
                let e = pool.expr(rng);
                pool.exprs.push(*rng.pick(&[expand(e), trigsimp(e), simplify(e)]));
                let _ = (e.to_string(), e.to_latex(), e.to_sympy(), e.free_symbols(), e.find_dynamicsymbols());
            }
            2 => {
                let (e, x, y) = (pool.expr(rng), pool.expr(rng), pool.expr(rng));
                if let Ok(s) = e.subs(&[(x, y)]) {
                    pool.exprs.push(s);
                }
                let values: Vec<(Expr, f64)> = pool.states.iter().map(|&s| (s, rng.value())).collect();
                let _ = e.evalf(&values);
            }
            3 => {
                let parent = pool.frame(rng);
                let name = format!("F{step}");
                let (a, b, c3, d) = (pool.expr(rng), pool.expr(rng), pool.expr(rng), pool.expr(rng));
                let axes = [rng.below(4), rng.below(4), rng.below(4)];
                let frame = match rng.below(5) {
                    0 => parent.orientnew_axis(&name, a, &pool.vector(rng)),
                    1 => parent.orientnew_body(&name, [a, b, c3], axes),
                    2 => parent.orientnew_space(&name, [a, b, c3], axes),
                    3 => parent.orientnew_quaternion(&name, [a, b, c3, d]),
                    _ => Ok(ReferenceFrame::new(&name)),
                };
                if let Ok(f) = frame {
                    pool.frames.push(f);
                    pool.vectors.extend(f.basis());
                }
            }
            4 => {
                // Orienting again, or in a loop: errors.
                let (f, g) = (pool.frame(rng), pool.frame(rng));
                let _ = f.orient_axis(&g, pool.expr(rng), &pool.vector(rng));
                let m = [[pool.expr(rng); 3]; 3];
                let _ = f.orient_explicit(&g, m);
            }
            5 => {
                let (f, g) = (pool.frame(rng), pool.frame(rng));
                if let Ok(w) = f.ang_vel_in(&g) {
                    pool.vectors.push(w);
                }
                let _ = (f.ang_acc_in(&g), f.dcm(&g), f.partial_velocity(&g, pool.expr(rng)));
            }
            6 => {
                let (f, g) = (pool.frame(rng), pool.frame(rng));
                f.set_ang_vel(&g, pool.vector(rng));
            }
            7 => {
                let p = pool.point(rng).locatenew(&format!("P{step}"), pool.vector(rng));
                pool.points.push(p);
            }
            8 => {
                let (p, r) = (pool.point(rng), pool.point(rng));
                p.set_pos(&r, pool.vector(rng));
            }
            9 => {
                let (p, f) = (pool.point(rng), pool.frame(rng));
                let _ = p.set_vel(&f, pool.vector(rng));
            }
            10 => {
                let (p, r, f, b) = (pool.point(rng), pool.point(rng), pool.frame(rng), pool.frame(rng));
                let v = match rng.below(4) {
                    0 => p.v2pt_theory(&r, &f, &b),
                    1 => p.v1pt_theory(&r, &f, &b),
                    2 => p.a2pt_theory(&r, &f, &b),
                    _ => p.a1pt_theory(&r, &f, &b),
                };
                if let Ok(v) = v {
                    pool.vectors.push(v);
                }
            }
            11 => {
                let (p, r, f) = (pool.point(rng), pool.point(rng), pool.frame(rng));
                for v in
                    [p.vel(&f), p.acc(&f), p.pos_from(&r), p.partial_velocity(&f, pool.expr(rng))].into_iter().flatten()
                {
                    pool.vectors.push(v);
                }
            }
            12 => {
                let (a, b) = (pool.vector(rng), pool.vector(rng));
                let f = pool.frame(rng);
                let v = match rng.below(6) {
                    0 => Ok(&a + &b),
                    1 => a.cross(&b),
                    2 => a.express(&f),
                    3 => a.dt(&f),
                    4 => a.normalize(),
                    _ => a.diff(pool.expr(rng), &f),
                };
                if let Ok(v) = v {
                    pool.vectors.push(v);
                }
                if let Ok(e) = a.dot(&b) {
                    pool.exprs.push(e);
                }
                let _ = (a.magnitude(), a.to_matrix(&f), a.subs(&[(pool.expr(rng), pool.expr(rng))]), a.to_string());
                if let Ok(v) = a.simplify() {
                    pool.vectors.push(v);
                }
            }
            13 => {
                let (a, b, v) = (pool.vector(rng), pool.vector(rng), pool.vector(rng));
                let f = pool.frame(rng);
                if let Ok(d) = a.outer(&b) {
                    let d = pool.expr(rng) * (&d + &inertia(&f, [pool.expr(rng); 3], [pool.expr(rng); 3]));
                    let _ = (d.dot(&v), v.dot_dyadic(&d), d.to_matrix(&f), d.express(&pool.frame(rng)));
                }
                let _ = inertia_of_point_mass(pool.expr(rng), &a, &f);
            }
            14 => {
                let k = 1 + rng.below(3);
                let eqs: Vec<Expr> = (0..k + rng.below(2)).map(|_| pool.expr(rng)).collect();
                let unknowns: Vec<Expr> = (0..k).map(|_| pool.expr(rng)).collect();
                if let Ok(x) = solve_linear(&eqs, &unknowns) {
                    SOLVED.fetch_add(1, Relaxed);
                    pool.exprs.extend(x);
                }
            }
            15 => {
                let k = rng.below(4);
                let rows: Vec<Vec<Expr>> =
                    (0..k).map(|_| (0..k + rng.below(2)).map(|_| pool.expr(rng)).collect()).collect();
                if let Ok(m) = Matrix::new(rows) {
                    let _ = (m.det(), m.transpose().mul(&m), m.to_string());
                }
                let xs: Vec<Expr> = (0..rng.below(3)).map(|_| pool.expr(rng)).collect();
                let _ = Matrix::jacobian(&xs, &pool.states).det();
            }
            16 | 17 => kane(rng, &pool, &q, &u, &c),
            20 => lagrange(rng, &pool, &q),
            18 => {
                let exprs: Vec<Expr> = (0..rng.below(4)).map(|_| pool.expr(rng)).collect();
                let arguments: Vec<Expr> = (0..rng.below(4)).map(|_| pool.expr(rng)).collect();
                if let Ok(mut f) = lambdify(&arguments, &exprs) {
                    let values: Vec<f64> = (0..arguments.len()).map(|_| rng.value()).collect();
                    let mut out = vec![0.0; exprs.len()];
                    let result = f.eval(&values, &mut out);
                    let _ = f.eval(&values[..values.len().saturating_sub(1)], &mut out);
                    #[cfg(feature = "jit")]
                    machine_code_agrees(&f, &values, &out, &result);
                    let _ = result;
                }
            }
            19 => {
                let b = random_body(rng, &pool, step);
                let (f, p) = (pool.frame(rng), pool.point(rng));
                let _ = (b.kinetic_energy(&f), b.linear_momentum(&f), b.angular_momentum(&p, &f));
                let _ = b.potential_energy(&pool.vector(rng), &p);
            }
            _ => {
                let e = pool.expr(rng);
                let _ = e.checked_powi(rng.below(5) as i64 - 2);
                pool.exprs.push(e * Expr::from(rng.value()));
            }
        }
    }
}

/// The same program compiled (feature `jit`) gives the interpreter's
/// results to 1e-13 relative, and the same error.
#[cfg(feature = "jit")]
fn machine_code_agrees(
    f: &dyn_symbolic::lambdify::Lambdified,
    values: &[f64],
    want: &[f64],
    result: &Result<(), dyn_symbolic::lambdify::LambdifyError>,
) {
    let mut compiled = f.clone();
    if compiled.compile().is_err() {
        return;
    }
    let mut got = vec![0.0; want.len()];
    let jit_result = compiled.eval(values, &mut got);
    assert_eq!(jit_result.is_ok(), result.is_ok(), "the JIT's {jit_result:?}, the interpreter's {result:?}");
    if result.is_ok() {
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() <= 1e-13 * w.abs().max(1.0), "the JIT's {g}, the interpreter's {w}");
        }
    }
    COMPILED.fetch_add(1, Relaxed);
}

fn random_body(rng: &mut Rng, pool: &Pool, step: usize) -> Body {
    let (point, mass) = (pool.point(rng), pool.expr(rng));
    if rng.below(2) == 0 {
        Body::Particle { name: format!("B{step}"), point, mass }
    } else {
        let frame = pool.frame(rng);
        let inertia = inertia(&frame, [pool.expr(rng); 3], [pool.expr(rng), Expr::from(0), pool.expr(rng)]);
        Body::RigidBody { name: format!("B{step}"), point, frame, mass, inertia }
    }
}

/// A random `LagrangesMethod`: a Lagrangian from the pool, random
/// coordinates, loads and constraints; then every query.
fn lagrange(rng: &mut Rng, pool: &Pool, q: &[Expr]) {
    let qs: Vec<Expr> = (0..rng.below(3) + 1).map(|_| *rng.pick(q)).collect();
    let bodies: Vec<Body> = (0..rng.below(3)).map(|i| random_body(rng, pool, 2000 + i)).collect();
    let frame = pool.frame(rng);
    let l = match Lagrangian(&frame, &bodies, pool.expr(rng)) {
        Ok(l) if rng.below(3) > 0 => l,
        _ => pool.expr(rng),
    };
    let mut lm = LagrangesMethod::new(l, &qs);
    if rng.below(2) == 0 {
        lm = lm.forcelist(&[Load::Force(pool.point(rng), pool.vector(rng))], &frame);
    }
    if rng.below(3) == 0 {
        lm = lm.hol_coneqs(&[pool.expr(rng)]);
    }
    if rng.below(3) == 0 {
        lm = lm.nonhol_coneqs(&[pool.expr(rng)]);
    }
    let _ = (lm.mass_matrix(), lm.rhs());
    if lm.form_lagranges_equations().is_err() {
        return;
    }
    let _ = (lm.mass_matrix(), lm.forcing(), lm.mass_matrix_full(), lm.forcing_full(), lm.lam_vec(), lm.eom());
    let _ = (lm.rhs(), lm.solve_multipliers(&[]));
}

/// A random `KanesMethod`: random coordinates among the states, kinematic
/// equations, constraints, bodies and loads; then every query, and the
/// compiled model's evaluation at random values.
fn kane(rng: &mut Rng, pool: &Pool, q: &[Expr], u: &[Expr], c: &[Expr]) {
    let nq = rng.below(3) + 1;
    // Now and then a constant as a coordinate.
    let qs: Vec<Expr> = (0..nq).map(|_| if rng.below(20) == 0 { pool.expr(rng) } else { *rng.pick(q) }).collect();
    let us: Vec<Expr> = (0..rng.below(3) + 1).map(|_| *rng.pick(u)).collect();
    let kd: Vec<Expr> =
        (0..nq + rng.below(2)).map(|i| qs.get(i).map_or(pool.expr(rng), |q| q.dt()) - pool.expr(rng)).collect();
    let Ok(mut km) = KanesMethod::new(&pool.frame(rng), &qs, &us, &kd) else { return };
    if rng.below(3) == 0 {
        let dep = [*rng.pick(u)];
        match km.dependent_speeds(&dep, &[pool.expr(rng)]) {
            Ok(k) => km = k,
            Err(_) => return,
        }
    }
    if rng.below(4) == 0 {
        let dep = [*rng.pick(q)];
        match km.dependent_coordinates(&dep, &[pool.expr(rng)]) {
            Ok(k) => km = k,
            Err(_) => return,
        }
    }
    if rng.below(4) == 0 {
        let aux = [*rng.pick(u)];
        match km.auxiliary_speeds(&aux) {
            Ok(k) => km = k,
            Err(_) => return,
        }
    }
    let bodies: Vec<Body> = (0..rng.below(3)).map(|i| random_body(rng, pool, 1000 + i)).collect();
    let loads: Vec<Load> = (0..rng.below(3))
        .map(|_| {
            if rng.below(2) == 0 {
                Load::Force(pool.point(rng), pool.vector(rng))
            } else {
                Load::Torque(pool.frame(rng), pool.vector(rng))
            }
        })
        .collect();
    let _ = (km.mass_matrix(), km.forcing_full());
    if km.kanes_equations(&bodies, &loads).is_err() {
        return;
    }
    FORMED.fetch_add(1, Relaxed);
    let _ = (km.mass_matrix(), km.forcing(), km.mass_matrix_full(), km.forcing_full(), km.kindiffdict());
    let _ = km.auxiliary_eqs();
    if let Ok(model) = CompiledModel::new(&km) {
        let mut workspace = model.workspace();
        // The model's own constants (sometimes one short), and a stranger.
        let names = model.constant_names().to_vec();
        let mut values: Vec<(Expr, f64)> =
            c.iter().filter(|s| names.contains(&s.to_string())).map(|&s| (s, rng.value())).collect();
        if rng.below(4) == 0 {
            values.pop();
        }
        let constants = model.constants(&values);
        let _ = model.constants(&[(pool.expr(rng), 1.0)]);
        let mut x = vec![0.0; model.state_names().len() + rng.below(2)];
        let states: Vec<(Expr, f64)> = q.iter().chain(u).map(|&s| (s, rng.value())).collect();
        let _ = model.state(&states, &mut x);
        let r: Vec<f64> = (0..rng.below(3)).map(|_| rng.value()).collect();
        if let Ok(p) = constants {
            let _ = model.motion(&mut workspace, rng.value(), &x, &r, &p).forcing.len();
            EVALUATED.fetch_add(1, Relaxed);
            let _ = model.constraints(&mut workspace, &x, &r, &p).residuals.len();
        }
    }
}

#[test]
fn the_library_never_panics() {
    let seconds: u64 = std::env::var("RUDY_FUZZ_SECONDS").ok().and_then(|s| s.parse().ok()).unwrap_or(3);
    let deadline = Instant::now() + Duration::from_secs(seconds);
    let mut seed = 0x9E37_79B9_7F4A_7C15u64;
    let mut programs = 0u64;
    // Panics are the failure; keep their messages off the test output.
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let mut failure = None;
    while Instant::now() < deadline && failure.is_none() {
        let this = seed;
        let mut rng = Rng(this);
        if catch_unwind(AssertUnwindSafe(|| program(&mut rng, 60))).is_err() {
            failure = Some(this);
        }
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        programs += 1;
    }
    std::panic::set_hook(hook);
    if let Some(seed) = failure {
        // Run it again with the hook back, so that the panic is printed.
        eprintln!("the program with seed {seed:#x} panicked (add it to `regressions`); again:");
        program(&mut Rng(seed), 60);
        panic!("program with seed {seed:#x} panicked");
    }
    eprintln!(
        "{programs} random programs, no panic: {} systems solved, {} equations of motion formed, {} compiled models evaluated",
        SOLVED.load(Relaxed),
        FORMED.load(Relaxed),
        EVALUATED.load(Relaxed)
    );
    #[cfg(feature = "jit")]
    eprintln!("{} programs compiled by the JIT, each the interpreter's", COMPILED.load(Relaxed));
}

/// What the fuzzer once found panicking, as plain calls.
#[test]
fn regressions() {
    let [q0, q1] = dynamicsymbols(["q0", "q1"]);
    let [u0] = dynamicsymbols(["u0"]);
    let [c] = symbols(["c"]);
    let n = ReferenceFrame::new("N");
    // A rotation axis beyond z.
    assert!(n.orientnew_space("A", [q0, q1, c], [3, 0, 1]).is_err());
    // Kane's method without bodies: Fr = 0 and nothing to integrate.
    let mut km = KanesMethod::new(&n, &[q0], &[u0], &[q0.dt() - u0]).unwrap();
    let (fr, frstar) = km.kanes_equations(&[], &[]).unwrap();
    assert_eq!((fr.len(), frstar.len()), (1, 1));
    assert!(CompiledModel::new(&km).is_err());
    // A coordinate declared, then not: its second derivative still prints.
    let second = q1.dt().dt();
    KanesMethod::new(&n, &[q1], &[u0], &[q1.dt() - u0]).unwrap();
    KanesMethod::new(&n, &[q0], &[u0], &[q0.dt() - u0]).unwrap();
    let _ = (second.to_string(), second.to_latex());
    // A constant as a coordinate, a symbol twice.
    assert!(matches!(KanesMethod::new(&n, &[c], &[u0], &[]), Err(Error::NotDynamic { .. })));
    assert!(matches!(KanesMethod::new(&n, &[q0, q0], &[u0], &[]), Err(Error::Repeated { .. })));
}
