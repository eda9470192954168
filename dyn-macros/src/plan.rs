//! The typed plan between derivation and emission: what every generated
//! item computes, decided once.
//!
//! [`plan`] takes the validated model and its equations (Kane's method or the
//! recursive algorithms) and
//! - chooses how `rhs` obtains the accelerations ([`RhsSolve`]),
//! - derives the exact Jacobian within its size budget,
//! - schedules every straight-line program ([`Program`]: optimized,
//!   temporaries chosen, closed subexpressions folded to numbers),
//! - and performs every check that comes after validation (a structurally
//!   zero pivot, a non-finite constant, visuals without an origin), each
//!   reported at the user's token.
//!
//! Emission (`emit/`) then only prints: it cannot fail. A model with errors
//! gets [`ModelPlan::placeholder`], built from its declarations alone, so
//! that the emitter writes the complete API with trivial bodies and the
//! user sees only the real errors.

use crate::ctxt::Ctxt;
use crate::derive::{Derived, Equations, Solution};
use crate::jacobian::Jacobian;
use crate::mech::{Mechanics, SymbolKind};
use crate::options::{JacobianKind, Options};
use crate::parse::{Header, ModelAst};
use crate::sym::{Arena, FxMap, Id, Node, Number, SymId};
use crate::validate::{Field, Meta, Validated};
use proc_macro2::TokenStream;

/// Past this many operations in one function differentiated (the rhs
/// program, or the evaluation it falls back on), the automatic Jacobian runs
/// on the runtime's interpreter (`dyn_runtime::tape`) instead of compiling
/// the program on dual numbers, whose release build grows superlinearly with
/// the function: the pendulum on a cart built in 4.8 s at 20 links (2,996
/// operations), 39.4 s at 30 (6,596) and 245.7 s at 40 (11,596); on the
/// interpreter 4.8 s at 30 links and 7.9 s at 40, at the same Jacobian cost
/// at run time from 20 links on (BENCHMARKS.md). The 5-body 3D chain (3,100
/// and 2,866 in its two functions) builds compiled in 4.6 s.
pub const TAPE_MIN_OPS: usize = 4_000;
/// Inlining deeper than this binds a temporary, to keep emitted expressions
/// (and the printers' recursion) shallow.
const MAX_INLINE_DEPTH: u32 = 48;

/// Where a symbol's value comes from inside a generated function.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    State(usize),
    Specified(usize),
    Constant(usize),
    /// A solved acceleration `u'_i` (an input of the Jacobian).
    Acceleration(usize),
    /// A constraint multiplier (an input of the constrained Jacobian).
    Multiplier(usize),
    /// Entry `k` of the state derivative `x'` (an input of the outputs:
    /// accelerations, `u.dt()`), from the same solve as `rhs`.
    Rate(usize),
    /// Unknown force `k` of `reactions { .. }` (an input of the outputs),
    /// solved at the state by `reactions`.
    Reaction(usize),
    Time,
}

/// A straight-line program computing some roots: the nodes that get a
/// temporary, in topological order, the rest inlined into their one user.
#[derive(Clone)]
pub struct Program {
    /// The roots asked for, in order.
    pub roots: Vec<Id>,
    /// The optimized equivalent of each root (what is printed).
    pub optimized: Vec<Id>,
    /// Nodes bound to temporaries, in topological order.
    pub bound: Vec<Id>,
    /// Arithmetic operations and function calls the program performs.
    pub ops: usize,
}

impl Program {
    pub fn empty() -> Program {
        Program { roots: Vec::new(), optimized: Vec::new(), bound: Vec::new(), ops: 0 }
    }

    /// What `roots` (some of this program's roots) need of it: the
    /// temporaries they reach and their operations. Several functions can
    /// then share one schedule (one optimization) and each print only its
    /// part.
    pub fn part(&self, arena: &Arena, roots: &[Id]) -> Program {
        let image: FxMap<Id, Id> = self.roots.iter().copied().zip(self.optimized.iter().copied()).collect();
        let optimized: Vec<Id> = roots.iter().map(|r| image.get(r).copied().unwrap_or(*r)).collect();
        let order = arena.reachable(&optimized);
        let reached: FxMap<Id, ()> = order.iter().map(|&id| (id, ())).collect();
        let bound = self.bound.iter().copied().filter(|b| reached.contains_key(b)).collect();
        let ops = order.iter().filter(|&&id| !arena.free(id).is_empty()).map(|&id| local_ops(arena, id)).sum();
        Program { roots: roots.to_vec(), optimized, bound, ops }
    }
}

/// Names, sizes and slots: what the data structs and signatures need.
pub struct Layout {
    /// Path of the runtime crate in the user's crate (`$crate` of `model!`).
    pub krate: TokenStream,
    pub vis: syn::Visibility,
    pub name: syn::Ident,
    pub attrs: Vec<syn::Attribute>,
    pub constants: Vec<Field>,
    pub coordinates: Vec<Field>,
    pub speeds: Vec<Field>,
    pub specifieds: Vec<Field>,
    pub constant_names: Vec<String>,
    pub coordinate_names: Vec<String>,
    pub speed_names: Vec<String>,
    pub specified_names: Vec<String>,
    pub output_names: Vec<String>,
    /// Each constraint as written: the configuration constraints, then the
    /// velocity ones (a configuration constraint differentiated for the
    /// velocity level as `d/dt(..)`).
    pub constraint_names: Vec<String>,
    /// Positions among the speeds of the mass matrix's rows: the independent
    /// speeds, or every speed when the constraints are reduced at run time.
    pub mass_speeds: Vec<usize>,
    /// Positions among the speeds of the dependent speeds.
    pub dependent_speeds: Vec<usize>,
    /// Positions among the coordinates of the dependent coordinates.
    pub dependent_coordinates: Vec<usize>,
    /// The equations came from the recursive algorithms, or Lagrange's
    /// method (else Kane's).
    pub recursive: bool,
    pub lagrange: bool,
}

impl Layout {
    pub fn nq(&self) -> usize {
        self.coordinate_names.len()
    }
    /// Every speed, dependent ones included.
    pub fn n_speeds(&self) -> usize {
        self.speed_names.len()
    }
    /// The mass matrix's size.
    pub fn n_mass(&self) -> usize {
        self.mass_speeds.len()
    }
    pub fn nx(&self) -> usize {
        self.nq() + self.n_speeds()
    }
    pub fn np(&self) -> usize {
        self.constant_names.len()
    }
    pub fn nr(&self) -> usize {
        self.specified_names.len()
    }
    pub fn state_names(&self) -> Vec<String> {
        [self.coordinate_names.clone(), self.speed_names.clone()].concat()
    }
    /// Positions among the speeds of the speeds not fixed by constraints.
    pub fn independent_speeds(&self) -> Vec<usize> {
        (0..self.n_speeds()).filter(|i| !self.dependent_speeds.contains(i)).collect()
    }
    /// State slots of the dependent coordinates, then the dependent speeds.
    pub fn dependent_states(&self) -> Vec<usize> {
        self.dependent_coordinates.iter().copied().chain(self.dependent_speeds.iter().map(|d| self.nq() + d)).collect()
    }
    /// State slots of everything else: what a constrained `linearize` is in.
    pub fn independent_states(&self) -> Vec<usize> {
        let dependent = self.dependent_states();
        (0..self.nx()).filter(|i| !dependent.contains(i)).collect()
    }
}

/// How `rhs` obtains the accelerations `u'`.
pub enum RhsSolve {
    /// In closed form, in one program with `q'`: a symbolic LDL^T of the
    /// mass matrix, or the articulated-body algorithm (`#[recursive]`). Each
    /// pivot is checked at run time; a vanishing one falls back to the
    /// numeric solve. With `#[symbolic_constraints]` the dependent speeds'
    /// rates follow from the independent ones.
    Symbolic { program: Program, accelerations: Vec<Id>, pivots: Vec<Id>, dependent_rates: Vec<Id> },
    /// More than [`SYMBOLIC_SOLVE_MAX`](crate::derive::SYMBOLIC_SOLVE_MAX) speeds: the evaluated mass matrix
    /// solved numerically.
    Numeric,
    /// Kane's equations over all speeds, reduced to the independent ones at
    /// run time with the velocity constraints `B u' + B' u = 0`: one program
    /// for `q'`, `M`, `f`, `B` and `B' u`, which share their trigonometry.
    Reduced { program: Program },
    /// No bodies or no speeds: kinematics and outputs, no equations of
    /// motion (no `rhs`, no `Model` implementation).
    None,
}

/// The evaluation of `q'`, `M` (upper triangle) and `f`, one program: they
/// share most of their subexpressions.
pub struct Eval {
    pub program: Program,
    pub qdot: Vec<Id>,
    pub mass_matrix: Vec<Vec<Id>>,
    pub forcing: Vec<Id>,
    /// Every off-diagonal entry of `M` is structurally zero.
    pub diagonal: bool,
}

/// The constraint residuals and matrices (empty without constraints).
pub struct Constraints {
    /// The configuration residuals, then their Jacobian in the dependent
    /// coordinates (row-major), for Newton's method.
    pub configuration: Program,
    pub configuration_residuals: Vec<Id>,
    pub configuration_jacobian: Vec<Vec<Id>>,
    pub velocity: Program,
    pub velocity_residuals: Vec<Id>,
    /// `B` of `B u = 0` (columns: every speed) and, in the run-time
    /// reduction, `B' u`: one program, for the dependent speeds and for
    /// `rhs`.
    pub matrix: Program,
    pub b: Vec<Vec<Id>>,
    pub b_dot_u: Vec<Id>,
    /// With `#[symbolic_constraints]`: the dependent speeds' rates from the
    /// independent accelerations (the numeric fallback of `rhs_generic`).
    pub dependent_rates: Program,
}

/// How `jacobian` and `linearize` are computed.
pub enum Jacobians {
    /// `#[no_jacobian]`: none (implicit integrators difference).
    None,
    /// The generated programs evaluated on dual numbers (`Dual`): forward
    /// automatic differentiation through `rhs_generic` (and the constraint
    /// residuals for the reduction to the independent states). With `tape`,
    /// the program evaluated is a table run by the runtime's interpreter
    /// (past [`TAPE_MIN_OPS`], or `#[tape_jacobian]`).
    Automatic { tape: bool },
    /// `#[symbolic_jacobian]`: the macro's symbolic derivatives.
    Symbolic(Box<JacobianPlan>),
}

/// The parts of the exact Jacobian the macro derives ([`crate::jacobian`]).
pub struct JacobianPlan {
    pub program: Program,
    pub parts: Jacobian,
    /// The constraint manifold's Jacobian, when the model has dependent
    /// states (the reduction of `linearize` to the independent ones).
    pub manifold: Option<Program>,
}

pub struct Outputs {
    pub program: Program,
    /// Whether an output reads the state derivative (an acceleration).
    pub rates: bool,
    /// Whether an output reads the constraints' multipliers, or the unknown
    /// forces.
    pub multipliers: bool,
    pub reactions: bool,
}

/// The unknown forces of the auxiliary speeds (`reactions { .. }`): their
/// equations `A R + c = 0`, linear in the forces `R`, with `u'` read from
/// the state derivative.
pub struct Reactions {
    pub names: Vec<String>,
    pub program: Program,
    /// `A` (row-major, one row per auxiliary speed) and `c`.
    pub matrix: Vec<Vec<Id>>,
    pub rest: Vec<Id>,
    /// `B_a` of velocity constraints that involve the auxiliary speeds (one
    /// row per constraint; empty when none do): `c` gains `-B_a^T lambda`.
    pub constraint: Vec<Vec<Id>>,
}

/// One visual, as `VISUALS` lists it.
pub struct VisualInfo {
    pub name: String,
    /// PyDy's class name, a variant of the runtime's `Shape`.
    pub shape: String,
    pub color: String,
    pub material: String,
    pub path: Vec<[f64; 3]>,
}

pub struct Visuals {
    pub infos: Vec<VisualInfo>,
    /// Each visual's column-major 3x4 pose, then its dimensions.
    pub poses: Program,
    pub pose_rows: Vec<[Id; 12]>,
    pub dimensions: Program,
    pub dimension_rows: Vec<Vec<Id>>,
}

/// A declared name the equations never use (a warning at its declaration).
pub struct Unused {
    pub what: &'static str,
    pub name: syn::Ident,
}

/// The events of `events { .. }`: one program of their functions, then
/// the impacts' contact velocities, then their restitutions.
pub struct Events {
    pub infos: Vec<EventInfo>,
    pub program: Program,
}

pub struct EventInfo {
    pub name: String,
    pub crossing: crate::mech::Crossing,
    /// An impact's contact velocities: where they start among the
    /// program's velocity roots, and how many (`None`: a stop or a record).
    pub rows: Option<(usize, usize)>,
    pub stop: bool,
}

impl Events {
    /// The contact velocities' count over every impact.
    pub fn row_count(&self) -> usize {
        self.infos.iter().filter_map(|e| e.rows).map(|(_, k)| k).sum()
    }
}

pub struct ModelPlan {
    pub layout: Layout,
    /// The model's arena, with every program's optimized nodes.
    pub arena: Arena,
    pub sources: FxMap<SymId, Source>,
    /// Values of the closed subexpressions the programs use.
    pub folded: FxMap<Id, f64>,
    pub eval: Eval,
    pub solve: RhsSolve,
    pub constraints: Constraints,
    pub jacobian: Jacobians,
    pub outputs: Outputs,
    pub events: Events,
    pub reactions: Reactions,
    pub visuals: Visuals,
    pub unused: Vec<Unused>,
    /// `#[export]`.
    pub export: bool,
    /// The specified inputs that are masses (positions in `r`): `rhs` is an
    /// error where one is not positive.
    pub variable_masses: Vec<usize>,
    /// The placeholder of a failed model: its API from the declarations
    /// alone, never run.
    pub failed: bool,
}

/// Schedules programs against one arena, folding closed subexpressions and
/// remembering the first that is not a finite number.
struct Scheduler {
    arena: Arena,
    optimize: bool,
    folded: FxMap<Id, f64>,
    non_finite: Option<f64>,
}

impl Scheduler {
    fn program(&mut self, roots: &[Id]) -> Program {
        let t0 = std::time::Instant::now();
        let optimized = if self.optimize && !roots.is_empty() {
            crate::sym::optimize(&mut self.arena, roots)
        } else {
            roots.to_vec()
        };
        let t1 = std::time::Instant::now();
        let a = &self.arena;
        let order = a.reachable(&optimized);
        let mut uses: FxMap<Id, u32> = FxMap::default();
        for &id in &order {
            match a.node(id) {
                // A small integer power is printed as repeated products: its
                // base is used that many times.
                Node::Mul(fs) => {
                    for (b, e) in fs.iter() {
                        *uses.entry(*b).or_default() += small_power(*e).unwrap_or(1);
                    }
                }
                _ => a.for_each_child(id, |c| *uses.entry(c).or_default() += 1),
            }
        }
        for r in &optimized {
            *uses.entry(*r).or_default() += 1;
        }
        let mut depth: FxMap<Id, u32> = FxMap::default();
        let mut bound = Vec::new();
        let mut is_bound: FxMap<Id, ()> = FxMap::default();
        let mut ops = 0;
        let mut closed_leaves = Vec::new();
        for &id in &order {
            let closed = a.free(id).is_empty();
            if !closed {
                ops += local_ops(a, id);
                if let Some(x) = non_finite_number(a, id) {
                    self.non_finite.get_or_insert(x);
                }
                a.for_each_child(id, |c| {
                    if a.free(c).is_empty() {
                        closed_leaves.push(c);
                    }
                });
            }
            // Closed subexpressions print as one number.
            let atomic = closed || matches!(a.node(id), Node::Num(_) | Node::Pi | Node::Sym(_));
            let mut d = 0;
            a.for_each_child(id, |c| {
                if !is_bound.contains_key(&c) {
                    d = d.max(depth.get(&c).copied().unwrap_or(0));
                }
            });
            let d = d + 1;
            if !atomic && (uses.get(&id).copied().unwrap_or(0) > 1 || d > MAX_INLINE_DEPTH) {
                is_bound.insert(id, ());
                bound.push(id);
                depth.insert(id, 0);
            } else {
                depth.insert(id, d);
            }
        }
        closed_leaves.extend(optimized.iter().copied().filter(|&r| a.free(r).is_empty()));
        for c in closed_leaves {
            if self.folded.contains_key(&c) {
                continue;
            }
            let v = crate::sym::evaluate(&self.arena, &[c], &[])[0];
            if !v.is_finite() && self.non_finite.is_none() {
                self.non_finite = Some(v);
            }
            self.folded.insert(c, v);
        }
        // `RUDY_TIMING_PROGRAMS=1`: each program's optimize and schedule time.
        if std::env::var_os("RUDY_TIMING_PROGRAMS").is_some() {
            eprintln!(
                "program: {} roots, optimize {:.1} ms, schedule {:.1} ms, {} ops",
                roots.len(),
                (t1 - t0).as_secs_f64() * 1e3,
                t1.elapsed().as_secs_f64() * 1e3,
                ops
            );
        }
        Program { roots: roots.to_vec(), optimized, bound, ops }
    }
}

/// A coefficient, constant term or exponent of node `id` that is not a
/// finite number (a float that overflowed).
fn non_finite_number(a: &Arena, id: Id) -> Option<f64> {
    let numbers: Vec<Number> = match a.node(id) {
        Node::Add(c, terms) => std::iter::once(*c).chain(terms.iter().map(|(_, k)| *k)).collect(),
        Node::Mul(fs) => fs.iter().map(|(_, e)| *e).collect(),
        _ => Vec::new(),
    };
    numbers.into_iter().map(Number::to_f64).find(|x| !x.is_finite())
}

/// `p` when `e` is a positive or negative integer of magnitude at most 4
/// (printed as `p` factors).
pub fn small_power(e: Number) -> Option<u32> {
    match e.abs() {
        Number::Rational(p, 1) if p <= 4 => Some(p as u32),
        _ => None,
    }
}

/// The operations a printer spends on node `id` itself (its children
/// counted at their own nodes): `n - 1` operators of a sum or a product, a
/// multiplication per coefficient, a call per function, power or root.
fn local_ops(a: &Arena, id: Id) -> usize {
    match a.node(id) {
        Node::Num(_) | Node::Pi | Node::Sym(_) => 0,
        Node::Add(c, terms) => {
            let coefficients = terms.iter().filter(|(_, k)| !k.abs().is_one()).count();
            terms.len().saturating_sub(1) + coefficients + usize::from(!c.is_zero())
        }
        Node::Mul(fs) => {
            let (mut num, mut den, mut calls) = (0usize, 0usize, 0usize);
            for (_, e) in fs.iter() {
                let list = if e.is_negative() { &mut den } else { &mut num };
                match small_power(*e) {
                    Some(p) => *list += p as usize,
                    None => {
                        calls += 1;
                        *list += 1;
                    }
                }
            }
            calls + num.saturating_sub(1) + if den > 0 { den - 1 + 1 } else { 0 }
        }
        Node::Pow(..) | Node::Call(..) | Node::Atan2(..) => 1,
    }
}

/// The plan of a validated model, or `None` with the errors in `cx`.
pub fn plan(cx: &Ctxt, header: &Header, options: Options, v: Validated, d: Derived) -> Option<ModelPlan> {
    let Validated { meta, model_span, origins, .. } = v;
    let Derived {
        mut mechanics,
        equations: eqs,
        solution,
        jacobian,
        poses: pose_rows,
        outputs,
        outputs_read_rates,
        reactions,
        rate_reads,
    } = d;
    let m = &mut mechanics;
    let reduced = eqs.constraint_rates().is_some();
    let layout = Layout {
        krate: header.krate.clone(),
        vis: header.vis.clone(),
        name: header.name.clone(),
        attrs: header.attrs.clone(),
        constant_names: names(&meta.constants),
        coordinate_names: names(&meta.coordinates),
        speed_names: names(&meta.speeds),
        specified_names: names(&meta.specified),
        output_names: m.outputs.iter().map(|(n, _)| n.clone()).collect(),
        constraint_names: constraint_names(m, &origins),
        mass_speeds: eqs.independent.clone(),
        dependent_speeds: eqs.dependent_speeds.iter().map(|&(d, _)| d).collect(),
        dependent_coordinates: eqs.dependent_coordinates.clone(),
        recursive: eqs.recursive().is_some(),
        lagrange: m.lagrangian.is_some(),
        constants: meta.constants,
        coordinates: meta.coordinates,
        speeds: meta.speeds,
        specifieds: meta.specified,
    };
    let dependent_count = layout.dependent_states().len();
    let mut sources = sources(m, &eqs, jacobian.as_ref(), &layout.specifieds);
    // Masses that are specified inputs (a rocket's propellant): `rhs`
    // checks them positive.
    let mut variable_masses: Vec<usize> = m
        .bodies
        .iter()
        .filter_map(|b| match m.arena.node(b.mass) {
            crate::sym::Node::Sym(s) => match sources.get(s) {
                Some(Source::Specified(k)) => Some(*k),
                _ => None,
            },
            _ => None,
        })
        .collect();
    variable_masses.dedup();
    let unused = unused(m, &layout, &eqs);
    let dimension_rows: Vec<Vec<Id>> = m.visuals.iter().map(|v| v.dimensions.clone()).collect();
    let infos = m
        .visuals
        .iter()
        .map(|v| VisualInfo {
            name: v.name.clone(),
            shape: v.shape.clone(),
            color: v.color.clone(),
            material: v.material.clone(),
            path: v.path.clone(),
        })
        .collect();
    for &(s, k) in &rate_reads {
        sources.insert(s, Source::Rate(k));
    }
    let output_multipliers = outputs.iter().any(|&x| m.multipliers.iter().any(|&l| m.arena.depends_on(x, l)));
    let output_reactions = outputs.iter().any(|&x| m.reactions.iter().any(|&f| m.arena.depends_on(x, f)));
    let reaction_roots: Vec<Id> = reactions
        .matrix
        .iter()
        .flatten()
        .chain(&reactions.rest)
        .chain(reactions.constraint.iter().flatten())
        .copied()
        .collect();
    // The events: their functions, the impacts' contact velocities, then
    // their restitutions, one program.
    let mut event_infos = Vec::new();
    let (mut event_functions, mut velocities, mut restitutions) = (Vec::new(), Vec::new(), Vec::new());
    for e in &m.events {
        let rows = match &e.action {
            crate::mech::EventAction::Impact { velocities: v, restitution } => {
                let start = velocities.len();
                velocities.extend_from_slice(v);
                restitutions.extend_from_slice(restitution);
                Some((start, v.len()))
            }
            _ => None,
        };
        event_functions.push(e.function);
        let stop = matches!(e.action, crate::mech::EventAction::Stop);
        event_infos.push(EventInfo { name: e.name.clone(), crossing: e.crossing, rows, stop });
    }
    let event_roots: Vec<Id> = event_functions.iter().chain(&velocities).chain(&restitutions).copied().collect();
    for (e, &root) in m.events.iter().zip(&event_functions) {
        if m.arena.free(root).iter().any(|s| matches!(sources.get(&s), Some(Source::Rate(_)))) {
            cx.error(
                model_span,
                format!("the event `{}` reads an acceleration: an event is a function of the state", e.name),
            );
            return None;
        }
    }
    // Every symbol the outputs, the events and the reactions read has a
    // value at run time (the printer would read an unknown one as the time).
    let named = outputs.iter().zip(&m.outputs).map(|(&r, (n, _))| (r, format!("the output `{n}`")));
    let events_named = m.events.iter().flat_map(|e| {
        let rows: Vec<Id> = match &e.action {
            crate::mech::EventAction::Impact { velocities, restitution } => {
                velocities.iter().chain(restitution).copied().collect()
            }
            _ => Vec::new(),
        };
        std::iter::once(e.function).chain(rows).map(move |r| (r, format!("the event `{}`", e.name)))
    });
    let named: Vec<(Id, String)> = named.chain(events_named).collect();
    for (root, what) in named.into_iter().chain(reaction_roots.iter().map(|&r| (r, "the reactions".to_string()))) {
        if let Some(s) = m.arena.free(root).iter().find(|s| !sources.contains_key(s)) {
            let name = m.arena.symbol_name(s).to_string();
            cx.error(model_span, format!("`{name}` has no value at a state, so {what} cannot be evaluated"));
            return None;
        }
    }

    let mut s = Scheduler {
        arena: std::mem::take(&mut m.arena),
        optimize: std::env::var_os("RUDY_NO_OPTIMIZE").is_none(),
        folded: FxMap::default(),
        non_finite: None,
    };
    // One schedule for the evaluation and rhs (or the run-time reduction's
    // matrices), which share their subexpressions: optimized once, each
    // function printing its part.
    let eval_roots = Scheduler::eval_roots(&eqs);
    let (eval, solve) = if eqs.kinematics_only() {
        let program = s.program(&eval_roots);
        (s.eval(&eqs, program), RhsSolve::None)
    } else if reduced {
        let roots: Vec<Id> = eval_roots
            .iter()
            .chain(eqs.constraint_matrix.iter().flatten())
            .chain(eqs.constraint_rates().into_iter().flatten())
            .copied()
            .collect();
        let combined = s.program(&roots);
        (s.eval(&eqs, combined.part(&s.arena, &eval_roots)), RhsSolve::Reduced { program: combined })
    } else if let Some(Solution { accelerations, pivots, dependent_rates }) = solution {
        let rhs_roots: Vec<Id> =
            eqs.qdot.iter().chain(&accelerations).chain(&pivots).chain(&dependent_rates).copied().collect();
        let combined = s.program(&[eval_roots.clone(), rhs_roots.clone()].concat());
        let program = combined.part(&s.arena, &rhs_roots);
        (
            s.eval(&eqs, combined.part(&s.arena, &eval_roots)),
            RhsSolve::Symbolic { program, accelerations, pivots, dependent_rates },
        )
    } else {
        let program = s.program(&eval_roots);
        (s.eval(&eqs, program), RhsSolve::Numeric)
    };
    let jacobian = match jacobian {
        Some(parts) => Jacobians::Symbolic(Box::new(s.jacobian(parts, dependent_count))),
        None if options.exact_jacobian() && !eqs.kinematics_only() => {
            // The largest function a compiled Jacobian instantiates on dual
            // numbers: the rhs program, or the evaluation it falls back on.
            let differentiated = match &solve {
                RhsSolve::Symbolic { program, .. } => program.ops.max(eval.program.ops),
                RhsSolve::Reduced { program } => program.ops,
                _ => eval.program.ops,
            };
            Jacobians::Automatic { tape: options.jacobian == JacobianKind::Tape || differentiated > TAPE_MIN_OPS }
        }
        None => Jacobians::None,
    };
    // The run-time reduction's B and B' u are already in rhs's schedule.
    let reduction = match &solve {
        RhsSolve::Reduced { program } => Some(program),
        _ => None,
    };
    let constraints = s.constraints(&eqs, reduction);
    let outputs = Outputs {
        program: s.program(&outputs),
        rates: outputs_read_rates,
        multipliers: output_multipliers,
        reactions: output_reactions,
    };
    let events = Events { infos: event_infos, program: s.program(&event_roots) };
    let nr = reactions.rest.len();
    let reactions = Reactions {
        names: names(&meta.reactions),
        program: s.program(&reaction_roots),
        matrix: reaction_roots.chunks(nr.max(1)).take(nr).map(|r| r.to_vec()).collect(),
        rest: reaction_roots[nr * nr..nr * nr + nr].to_vec(),
        constraint: reaction_roots[nr * nr + nr..].chunks(nr.max(1)).map(|r| r.to_vec()).collect(),
    };
    let visuals = Visuals {
        infos,
        poses: s.program(&pose_rows.iter().flatten().copied().collect::<Vec<_>>()),
        pose_rows,
        dimensions: s.program(&dimension_rows.iter().flatten().copied().collect::<Vec<_>>()),
        dimension_rows,
    };
    if let Some(x) = s.non_finite {
        cx.error(
            model_span,
            format!(
                "a constant part of the equations of motion evaluates to {x} (for example `sqrt(-1.0)`, `ln(0.0)` or `1.0 / 0.0`)"
            ),
        );
        return None;
    }
    Some(ModelPlan {
        layout,
        arena: s.arena,
        sources,
        folded: s.folded,
        eval,
        solve,
        constraints,
        jacobian,
        outputs,
        events,
        reactions,
        visuals,
        unused,
        export: options.export,
        variable_masses,
        failed: false,
    })
}

/// Where each symbol's value comes from in the generated functions.
fn sources(
    m: &Mechanics,
    eqs: &Equations,
    jacobian: Option<&Jacobian>,
    layout_specifieds: &[Field],
) -> FxMap<SymId, Source> {
    let nq = m.coordinates.len();
    let mut sources = FxMap::default();
    for (i, s) in m.coordinates.iter().enumerate() {
        sources.insert(*s, Source::State(i));
    }
    for (i, s) in m.speeds.iter().enumerate() {
        sources.insert(*s, Source::State(nq + i));
    }
    for (i, s) in m.constants.iter().enumerate() {
        sources.insert(*s, Source::Constant(i));
    }
    // The specified inputs in the order of their struct's fields (given
    // rates come after their inputs' block).
    for (i, s) in layout_specifieds.iter().flat_map(|f| f.syms.iter()).enumerate() {
        sources.insert(*s, Source::Specified(i));
    }
    for (i, &k) in eqs.independent.iter().enumerate() {
        sources.insert(m.speed_rates[k], Source::Acceleration(i));
    }
    for (i, &s) in jacobian.iter().flat_map(|j| &j.multipliers).enumerate() {
        sources.insert(s, Source::Multiplier(i));
    }
    // The outputs' multipliers (`multipliers()`): other symbols, the same
    // input in the outputs' function.
    for (i, &s) in m.multipliers.iter().enumerate() {
        sources.insert(s, Source::Multiplier(i));
    }
    // The unknown forces, in outputs (in the auxiliary equations they are
    // the unknowns, never read).
    for (i, &s) in m.reactions.iter().enumerate() {
        sources.insert(s, Source::Reaction(i));
    }
    for (s, k) in m.symbols.iter().enumerate() {
        if let Some(SymbolKind::Time) = k {
            sources.insert(SymId(s as u32), Source::Time);
        }
    }
    sources
}

/// The declared constants and specified inputs that no equation,
/// constraint, auxiliary equation or output uses.
fn unused(m: &Mechanics, layout: &Layout, eqs: &Equations) -> Vec<Unused> {
    let mut used = crate::sym::SymSet::default();
    let roots = eqs
        .mass_matrix
        .iter()
        .flatten()
        .chain(&eqs.forcing)
        .chain(&eqs.qdot)
        .chain(&eqs.configuration_residuals)
        .chain(&eqs.velocity_residuals)
        .chain(&eqs.auxiliary)
        .copied()
        .chain(m.outputs.iter().map(|(_, x)| *x))
        .chain(m.events.iter().flat_map(|e| {
            let rows: Vec<Id> = match &e.action {
                crate::mech::EventAction::Impact { velocities, restitution } => {
                    velocities.iter().chain(restitution).copied().collect()
                }
                _ => Vec::new(),
            };
            std::iter::once(e.function).chain(rows)
        }));
    for id in roots {
        used.union_with(m.arena.free(id));
    }
    let mut unused = Vec::new();
    for (what, fields) in [("constant", &layout.constants), ("specified input", &layout.specifieds)] {
        for f in fields {
            if !f.syms.iter().any(|s| used.contains(*s)) {
                unused.push(Unused { what, name: f.name.clone() });
            }
        }
    }
    unused
}

impl Scheduler {
    /// `q'`, `M`'s upper triangle and `f`, one program.
    /// `q'`, `M`'s upper triangle and `f`, in the order the emitter assigns.
    fn eval_roots(eqs: &Equations) -> Vec<Id> {
        let nu = eqs.forcing.len();
        let mut roots: Vec<Id> = eqs.qdot.clone();
        for r in 0..nu {
            for c in r..nu {
                roots.push(eqs.mass_matrix[r][c]);
            }
        }
        roots.extend(eqs.forcing.iter().copied());
        roots
    }

    /// The evaluation of `q'`, `M` and `f` with its scheduled `program`.
    fn eval(&self, eqs: &Equations, program: Program) -> Eval {
        let nu = eqs.forcing.len();
        Eval {
            program,
            diagonal: (0..nu).all(|r| (0..nu).all(|c| r == c || self.arena.is_zero(eqs.mass_matrix[r][c]))),
            qdot: eqs.qdot.clone(),
            mass_matrix: eqs.mass_matrix.clone(),
            forcing: eqs.forcing.clone(),
        }
    }

    fn jacobian(&mut self, parts: Jacobian, dependent_count: usize) -> JacobianPlan {
        let roots: Vec<Id> = [
            &parts.kinematic,
            &parts.dynamic,
            &parts.acceleration,
            &parts.input_kinematic,
            &parts.input_dynamic,
            &parts.input_acceleration,
        ]
        .into_iter()
        .flatten()
        .flatten()
        .copied()
        .collect();
        let program = self.program(&roots);
        let manifold =
            (dependent_count > 0).then(|| self.program(&parts.manifold.iter().flatten().copied().collect::<Vec<_>>()));
        JacobianPlan { program, parts, manifold }
    }

    /// The constraints' programs; `B` and `B' u` from `scheduled` when given.
    fn constraints(&mut self, eqs: &Equations, scheduled: Option<&Program>) -> Constraints {
        let configuration_roots: Vec<Id> =
            eqs.configuration_residuals.iter().chain(eqs.configuration_jacobian.iter().flatten()).copied().collect();
        let b_dot_u = eqs.constraint_rates().map(<[Id]>::to_vec).unwrap_or_default();
        let matrix_roots: Vec<Id> = eqs.constraint_matrix.iter().flatten().chain(&b_dot_u).copied().collect();
        let dependent_rate_roots: Vec<Id> = eqs.dependent_rates.iter().map(|&(_, e)| e).collect();
        Constraints {
            configuration: self.program(&configuration_roots),
            velocity: self.program(&eqs.velocity_residuals),
            matrix: match scheduled {
                Some(p) => p.part(&self.arena, &matrix_roots),
                None => self.program(&matrix_roots),
            },
            dependent_rates: self.program(&dependent_rate_roots),
            configuration_residuals: eqs.configuration_residuals.clone(),
            configuration_jacobian: eqs.configuration_jacobian.clone(),
            velocity_residuals: eqs.velocity_residuals.clone(),
            b: eqs.constraint_matrix.clone(),
            b_dot_u,
        }
    }
}

/// Each constraint's text as the user wrote it (`x.powi(2) + y.powi(2) ==
/// l.powi(2)`), configuration constraints first; a velocity constraint that
/// is a configuration constraint differentiated is `d/dt(..)` of it, and a
/// text that repeats (a constraint written in a loop) gets its position.
fn constraint_names(m: &Mechanics, origins: &[TokenStream]) -> Vec<String> {
    let text = |o: crate::mech::Origin| crate::parse::source_text(&origins[o.0 as usize]);
    let configuration: Vec<_> = m.configuration_constraints.iter().map(|&(_, o)| o).collect();
    let mut names: Vec<String> = configuration.iter().map(|&o| text(o)).collect();
    for &(_, o) in &m.velocity_constraints {
        names.push(if configuration.contains(&o) { format!("d/dt({})", text(o)) } else { text(o) });
    }
    let counts: Vec<usize> = names.iter().map(|n| names.iter().filter(|m| *m == n).count()).collect();
    names
        .iter()
        .zip(counts)
        .enumerate()
        .map(|(k, (n, c))| if c > 1 { format!("{n} (#{})", k + 1) } else { n.clone() })
        .collect()
}

/// Every symbol's name in declaration order (`l0`, `l1`, .. for an array),
/// as validation names them.
fn names(fields: &[Field]) -> Vec<String> {
    fields
        .iter()
        .flat_map(|f| match f.len {
            None => vec![f.name.to_string()],
            Some(n) => (0..n).map(|i| format!("{}{i}", f.name)).collect(),
        })
        .collect()
}

impl ModelPlan {
    /// The plan of a model that failed: its declarations, every program
    /// empty, so that the emitter writes the complete API (data structs,
    /// functions, the `Model` impl) and user code that names them adds no
    /// errors of its own to the real ones.
    pub fn placeholder(ast: &ModelAst, meta: Meta) -> ModelPlan {
        let position = |fields: &[Field]| -> Vec<usize> {
            let mut out = Vec::new();
            let mut k = 0;
            for f in fields {
                for _ in 0..f.len.unwrap_or(1) {
                    if f.dependent {
                        out.push(k);
                    }
                    k += 1;
                }
            }
            out
        };
        let dependent_speeds = position(&meta.speeds);
        let n_speeds = names(&meta.speeds).len();
        let layout = Layout {
            krate: ast.krate.clone(),
            vis: ast.vis.clone(),
            name: ast.name.clone(),
            attrs: ast.attrs.clone(),
            constant_names: names(&meta.constants),
            coordinate_names: names(&meta.coordinates),
            speed_names: names(&meta.speeds),
            specified_names: names(&meta.specified),
            output_names: Vec::new(),
            constraint_names: Vec::new(),
            mass_speeds: (0..n_speeds).filter(|i| !dependent_speeds.contains(i)).collect(),
            dependent_coordinates: position(&meta.coordinates),
            dependent_speeds,
            recursive: ast.options.recursive(),
            lagrange: ast.options.formulation == crate::options::Formulation::Lagrange,
            constants: meta.constants,
            coordinates: meta.coordinates,
            speeds: meta.speeds,
            specifieds: meta.specified,
        };
        let jacobian =
            if ast.options.exact_jacobian() { Jacobians::Automatic { tape: false } } else { Jacobians::None };
        ModelPlan {
            arena: Arena::new(),
            sources: FxMap::default(),
            folded: FxMap::default(),
            eval: Eval {
                program: Program::empty(),
                qdot: Vec::new(),
                mass_matrix: Vec::new(),
                forcing: Vec::new(),
                diagonal: false,
            },
            solve: RhsSolve::Numeric,
            constraints: Constraints {
                configuration: Program::empty(),
                configuration_residuals: Vec::new(),
                configuration_jacobian: Vec::new(),
                velocity: Program::empty(),
                velocity_residuals: Vec::new(),
                matrix: Program::empty(),
                b: Vec::new(),
                b_dot_u: Vec::new(),
                dependent_rates: Program::empty(),
            },
            jacobian,
            outputs: Outputs { program: Program::empty(), rates: false, multipliers: false, reactions: false },
            events: Events { infos: Vec::new(), program: Program::empty() },
            reactions: Reactions {
                names: names(&meta.reactions),
                program: Program::empty(),
                matrix: Vec::new(),
                rest: Vec::new(),
                constraint: Vec::new(),
            },
            visuals: Visuals {
                infos: Vec::new(),
                poses: Program::empty(),
                pose_rows: Vec::new(),
                dimensions: Program::empty(),
                dimension_rows: Vec::new(),
            },
            unused: Vec::new(),
            layout,
            export: false,
            variable_masses: Vec::new(),
            failed: true,
        }
    }

    /// `OPS_RHS`: the operations of `rhs`'s straight-line program (for a
    /// model solved numerically, the evaluation's, the solve's flops not
    /// counted).
    pub fn rhs_ops(&self) -> usize {
        match &self.solve {
            RhsSolve::Symbolic { program, .. } => program.ops,
            RhsSolve::Reduced { program } => program.ops,
            RhsSolve::Numeric => self.eval.program.ops,
            RhsSolve::None => 0,
        }
    }
}
