//! The derivation's last steps, on the equations of motion already formed:
//! `M u' = f` solved in closed form where `rhs` will solve it so (and the
//! mass matrix checked where it will not), the symbolic Jacobian when asked
//! for, the visuals' poses, the outputs with `q''` substituted and their
//! rates as symbols of their own, and the auxiliary equations split in the
//! unknown forces.

use super::error::{Culprit, DeriveError};
use super::{Equations, Form};
use crate::jacobian::{self, Jacobian};
use crate::mech::Mechanics;
use crate::solve::{self, SolveError};
use crate::sym::{Derivation, Id, MathError, Substitution, SymId};

/// Above this many independent speeds `rhs` solves the evaluated mass
/// matrix numerically (Cholesky) instead of a symbolic LDL^T: the symbolic
/// solve's operations grow as n^3 and, measured on the planar chain
/// (BENCHMARKS.md), it is faster at 11 speeds (268 vs 404 ns) and slower at
/// 21 (1.90 vs 1.43 us), while it dominates the macro's time there.
pub const SYMBOLIC_SOLVE_MAX: usize = 16;
/// The exact Jacobian is derived unless differentiating creates more than
/// this many nodes and more than `JACOBIAN_SWELL` times the equations' (the
/// 3D chain's swells 13x at n = 5; past the budget implicit integrators
/// difference numerically).
const MAX_JACOBIAN_NODES: usize = 20_000;
const JACOBIAN_SWELL: usize = 8;

/// How many nodes differentiating `eqs` may create ([`MAX_JACOBIAN_NODES`],
/// or [`JACOBIAN_SWELL`] times the equations').
pub(crate) fn jacobian_budget(m: &Mechanics, eqs: &Equations) -> usize {
    let roots: Vec<Id> = eqs.mass_matrix.iter().flatten().chain(&eqs.forcing).chain(&eqs.qdot).copied().collect();
    derivative_budget(m, &roots)
}

/// The same budget for differentiating the expressions `roots`.
pub(crate) fn derivative_budget(m: &Mechanics, roots: &[Id]) -> usize {
    MAX_JACOBIAN_NODES.max(JACOBIAN_SWELL * m.arena.reachable(roots).len())
}

/// The one product of a derivation: every expression is in `mechanics`'
/// arena.
pub struct Derived {
    /// The model as derived: `q'` replaced by the kinematic map, the
    /// dependent speeds eliminated where the form eliminates them, the
    /// auxiliary speeds zero; it holds the arena of every `Id` here.
    pub mechanics: Mechanics,
    /// The equations of motion.
    pub equations: Equations,
    /// `u'` in closed form, where `rhs` computes it so (the recursive form,
    /// or at most [`SYMBOLIC_SOLVE_MAX`] speeds unreduced).
    pub solution: Option<Solution>,
    /// The exact Jacobian's symbolic parts (`#[symbolic_jacobian]`, within
    /// its budget; one manifold row per dependent state).
    pub jacobian: Option<Jacobian>,
    /// Each visual's pose in the Newtonian frame from the scene's origin.
    pub poses: Vec<[Id; 12]>,
    /// The outputs' expressions, `q''` substituted and the rates `q'`, `u'`
    /// replaced by the symbols of `rate_reads`.
    pub outputs: Vec<Id>,
    /// Some output reads a rate (an acceleration).
    pub outputs_read_rates: bool,
    /// The auxiliary equations in the unknown forces, rates replaced as the
    /// outputs'.
    pub reactions: ReactionSplit,
    /// Symbols that read the state derivative: (symbol, state slot).
    pub rate_reads: Vec<(SymId, usize)>,
}

/// `u'` in closed form.
pub struct Solution {
    /// One per independent speed.
    pub accelerations: Vec<Id>,
    /// The LDL^T's (or the articulated inertias') pivots, checked nonzero
    /// by `rhs`.
    pub pivots: Vec<Id>,
    /// The dependent speeds' rates with the accelerations in place.
    pub dependent_rates: Vec<Id>,
}

/// The auxiliary equations `E = A R + c`, linear in the unknown forces `R`.
pub struct ReactionSplit {
    /// `A = dE/dR`, one row per equation.
    pub matrix: Vec<Vec<Id>>,
    /// `c = E` at `R = 0`.
    pub rest: Vec<Id>,
    /// `B_a` of the run-time reduction (the velocity constraints'
    /// auxiliary columns), as `Equations::auxiliary_constraints`.
    pub constraint: Vec<Vec<Id>>,
}

type Errors = Vec<(DeriveError, Culprit)>;

fn division(what: &'static str) -> impl Fn(MathError) -> Errors {
    move |_| vec![(DeriveError::DivisionByZero { what }, Culprit::Model)]
}

/// The steps after the equations, in the order that keeps the arena's
/// numbering (and so the emitted code) what it was when the plan did them.
pub(super) fn finish(
    mut mechanics: Mechanics,
    equations: Equations,
    symbolic_jacobian: bool,
) -> Result<Derived, Errors> {
    let (m, eqs) = (&mut mechanics, &equations);
    let reduced = matches!(eqs.form, Form::Reduced { .. });
    let closed = !reduced
        && (matches!(eqs.form, Form::Recursive { .. })
            || eqs.forcing.len() <= SYMBOLIC_SOLVE_MAX
            || !eqs.dependent_speeds.is_empty());
    let solution = solution(m, eqs, closed)?;
    // The symbolic Jacobian exists for the unconstrained and the
    // run-time-reduced forms.
    let jacobian = if symbolic_jacobian && (eqs.dependent_speeds.is_empty() || reduced) {
        let budget = jacobian_budget(m, eqs);
        // A reduction to the independent states needs one constraint row
        // per dependent state (Kane's method checked the counts).
        let dependent = eqs.dependent_coordinates.len() + eqs.dependent_speeds.len();
        jacobian::jacobian(m, eqs, budget)
            .map_err(division("while differentiating the equations"))?
            .filter(|parts| dependent == 0 || parts.manifold.len() == dependent)
    } else {
        None
    };
    let poses = poses(m)?;
    let mut rate_reads = Vec::new();
    let outputs: Vec<Id> = m.outputs.iter().map(|(_, x)| *x).collect();
    let (outputs, outputs_read_rates) = with_rates(m, &eqs.qdot, outputs, &mut rate_reads)
        .map_err(division("while differentiating the outputs' velocities"))?;
    events_in_state(m, &eqs.qdot).map_err(division("while writing the events in the state"))?;
    let (matrix, rest) = split(m, &eqs.auxiliary)
        .map_err(division("while differentiating the auxiliary equations in the unknown forces"))?;
    let nr = rest.len();
    let roots: Vec<Id> =
        matrix.iter().flatten().chain(&rest).chain(eqs.auxiliary_constraints.iter().flatten()).copied().collect();
    let (roots, _) = with_rates(m, &eqs.qdot, roots, &mut rate_reads)
        .map_err(division("while differentiating the auxiliary equations' velocities"))?;
    let reactions = ReactionSplit {
        matrix: roots.chunks(nr.max(1)).take(nr).map(<[Id]>::to_vec).collect(),
        rest: roots[nr * nr..nr * nr + nr].to_vec(),
        constraint: roots[nr * nr + nr..].chunks(nr.max(1)).map(<[Id]>::to_vec).collect(),
    };
    Ok(Derived { mechanics, equations, solution, jacobian, poses, outputs, outputs_read_rates, reactions, rate_reads })
}

/// Solves `M u' = f` symbolically where `rhs` will (`closed`), and checks
/// the mass matrix where it will not: a structurally zero pivot is an error
/// at the speed that moves nothing.
fn solution(m: &mut Mechanics, eqs: &Equations, closed: bool) -> Result<Option<Solution>, Errors> {
    let singular = |m: &Mechanics, j: usize| {
        let sym = m.speeds[eqs.independent[j]];
        let speed = m.arena.symbol_name(sym).to_string();
        let massless = m.bodies.iter().filter(|b| m.arena.is_zero(b.mass)).map(|b| b.name.clone()).collect();
        vec![(DeriveError::SingularMassMatrix { speed, massless }, Culprit::Declaration(sym))]
    };
    let (accelerations, pivots) = if let Form::Recursive { accelerations, pivots, .. } = &eqs.form {
        (accelerations.clone(), pivots.clone())
    } else if closed {
        match solve::ldlt_solve(&mut m.arena, &eqs.mass_matrix, &eqs.forcing) {
            Ok(s) => (s.solution, s.pivots),
            Err(SolveError::NoPivot(j)) => return Err(singular(m, j)),
            Err(SolveError::Math(e)) => return Err(division("while solving the mass matrix")(e)),
        }
    } else {
        // Solved at run time. What is solved is the constrained system
        // (`T^T M T`, with the velocity constraints' `B`): a speed that
        // moves nothing fails here only when no constraint ties it to the
        // others (a dependent contact point's speeds move no mass of their
        // own, SymPy's test_kane5 disc, and are fixed by the constraints).
        // Any other singularity is the run time's typed error.
        let constrained = |j: usize| eqs.constraint_matrix.iter().any(|row| !m.arena.is_zero(row[eqs.independent[j]]));
        if let Some(j) = (0..eqs.forcing.len()).find(|&j| m.arena.is_zero(eqs.mass_matrix[j][j]) && !constrained(j)) {
            return Err(singular(m, j));
        }
        return Ok(None);
    };
    // The dependent speeds' rates with the solved accelerations in place.
    let rates: Vec<_> = eqs.independent.iter().zip(&accelerations).map(|(&k, &a)| (m.speed_rates[k], a)).collect();
    let mut with_solution = Substitution::new(rates);
    let dependent_rates = eqs
        .dependent_rates
        .iter()
        .map(|&(_, e)| with_solution.apply(&mut m.arena, e))
        .collect::<Result<_, _>>()
        .map_err(division("in the dependent speeds' rates"))?;
    Ok(Some(Solution { accelerations, pivots, dependent_rates }))
}

/// Each visual's pose, in the Newtonian frame from the scene's origin.
fn poses(m: &mut Mechanics) -> Result<Vec<[Id; 12]>, Errors> {
    let mut rows = Vec::new();
    if m.visuals.is_empty() {
        return Ok(rows);
    }
    let (Some(n), Some(origin)) = (m.newtonian, m.scene_origin()) else {
        return Err(vec![(DeriveError::VisualsWithoutOrigin, Culprit::VisualBlock)]);
    };
    for vis in m.visuals.clone() {
        match m.visual_pose(&vis, n, origin) {
            Ok(p) => rows.push(p),
            Err(error) => {
                return Err(vec![(DeriveError::Visual { name: vis.name.clone(), error }, Culprit::VisualBlock)])
            }
        }
    }
    Ok(rows)
}

/// The events' functions and contact velocities with each coordinate rate
/// `q'` (a velocity written with an orientation's rate) replaced by its
/// kinematics in the state: an event is evaluated at a state.
fn events_in_state(m: &mut Mechanics, qdot: &[Id]) -> Result<(), MathError> {
    if qdot.len() != m.coordinates.len() || m.events.is_empty() {
        return Ok(());
    }
    let mut subs = Substitution::new(m.coordinate_rates.iter().copied().zip(qdot.iter().copied()));
    let mut events = std::mem::take(&mut m.events);
    for event in events.iter_mut() {
        event.function = subs.apply(&mut m.arena, event.function)?;
        if let crate::mech::EventAction::Impact { velocities, .. } = &mut event.action {
            for x in velocities.iter_mut() {
                *x = subs.apply(&mut m.arena, *x)?;
            }
        }
    }
    m.events = events;
    Ok(())
}

/// `exprs` with every coordinate and speed rate (`q'`, `u'`:
/// accelerations) replaced by a symbol of its own that reads the state
/// derivative (recorded in `reads`): the speed rates' own symbols are the
/// Jacobian's solved accelerations, a different input. Also whether any
/// expression read a rate.
fn with_rates(
    m: &mut Mechanics,
    qdot: &[Id],
    mut exprs: Vec<Id>,
    reads: &mut Vec<(SymId, usize)>,
) -> Result<(Vec<Id>, bool), MathError> {
    // A velocity written with q' (an orientation's rate) differentiates to
    // q'': the derivative of the kinematics, q'' = d(qdot(q, u))/dt, in u'.
    if qdot.len() == m.coordinates.len() {
        let one = m.arena.one;
        let along: Vec<(SymId, Id)> = m
            .coordinates
            .iter()
            .zip(qdot)
            .map(|(&q, &qd)| (q, qd))
            .chain(m.speeds.iter().zip(&m.speed_rates).map(|(&u, &ud)| (u, m.arena.sym(ud))))
            .chain(std::iter::once((m.time, one)))
            .collect();
        let mut d = Derivation::along(&m.arena, along);
        let accels: Vec<(SymId, Id)> = m
            .coordinate_accels
            .iter()
            .zip(qdot)
            .map(|(&a, &qd)| Ok((a, d.apply(&mut m.arena, qd)?)))
            .collect::<Result<_, _>>()?;
        let mut subs = Substitution::new(accels);
        exprs = exprs.into_iter().map(|x| subs.apply(&mut m.arena, x)).collect::<Result<_, _>>()?;
    }
    let rates: Vec<SymId> = m.coordinate_rates.iter().chain(&m.speed_rates).copied().collect();
    let mut map = Vec::with_capacity(rates.len());
    for (k, &rate) in rates.iter().enumerate() {
        let name = format!("{}_rate", m.arena.symbol_name(rate));
        let s = m.arena.new_symbol(&name);
        reads.push((s, k));
        map.push((rate, m.arena.sym(s)));
    }
    let uses = exprs.iter().any(|&x| rates.iter().any(|&r| m.arena.depends_on(x, r)));
    let mut subs = Substitution::new(map);
    Ok((exprs.into_iter().map(|x| subs.apply(&mut m.arena, x)).collect::<Result<_, _>>()?, uses))
}

/// The auxiliary equations `E = A R + c` split into `A = dE/dR` and
/// `c = E` at `R = 0` (exact: `E` is linear in the forces).
fn split(m: &mut Mechanics, auxiliary: &[Id]) -> Result<(Vec<Vec<Id>>, Vec<Id>), MathError> {
    let reactions = m.reactions.clone();
    let zero = m.arena.zero;
    let mut at_zero = Substitution::new(reactions.iter().map(|&r| (r, zero)));
    let mut matrix = Vec::new();
    let mut rest = Vec::new();
    for &e in auxiliary {
        let row =
            reactions.iter().map(|&r| Derivation::wrt(&m.arena, r).apply(&mut m.arena, e)).collect::<Result<_, _>>()?;
        matrix.push(row);
        rest.push(at_zero.apply(&mut m.arena, e)?);
    }
    Ok((matrix, rest))
}
