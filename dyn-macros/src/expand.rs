//! The pipeline: tokens -> [`parse`] -> [`validate`] (names, types, mechanics)
//! -> [`kane`] (equations) -> [`emit`] (tokens). Every error becomes a
//! `compile_error!` at the user's text; on failure the model's type is still
//! emitted so that code using it does not add a cascade of unrelated errors.

use crate::kane::{self, Culprit};
use crate::parse::ModelAst;
use crate::{emit, jacobian, solve, validate};
use proc_macro2::TokenStream;

pub fn expand(input: TokenStream) -> TokenStream {
    let ast: ModelAst = match syn::parse2(input) {
        Ok(ast) => ast,
        Err(e) => return e.to_compile_error(),
    };
    match derive(&ast) {
        Ok(tokens) => tokens,
        Err((errors, meta)) => {
            let mut out: TokenStream = errors.iter().map(syn::Error::to_compile_error).collect();
            out.extend(emit::stub(&ast, meta.as_ref()));
            out
        }
    }
}

type Failure = (Vec<syn::Error>, Option<validate::Meta>);

/// The exact Jacobian is emitted unless differentiating creates more than
/// this many nodes and more than `JACOBIAN_SWELL` times the equations'.
const MAX_JACOBIAN_NODES: usize = 20_000;
const JACOBIAN_SWELL: usize = 8;

/// With `RUDY_TIMING` set in the environment, the macro reports the time
/// of each phase on stderr.
struct Timer {
    on: bool,
    last: std::time::Instant,
    model: String,
}

impl Timer {
    fn lap(&mut self, phase: &str) {
        if self.on {
            let now = std::time::Instant::now();
            eprintln!("rudy: {} {phase}: {:.3} ms", self.model, (now - self.last).as_secs_f64() * 1e3);
            self.last = now;
        }
    }
}

fn derive(ast: &ModelAst) -> Result<TokenStream, Failure> {
    let mut timer = Timer {
        on: std::env::var_os("RUDY_TIMING").is_some(),
        last: std::time::Instant::now(),
        model: ast.name.to_string(),
    };
    let mut v = validate::validate(ast).map_err(|(e, meta)| (e, Some(meta)))?;
    timer.lap("validate (mechanics)");
    let eqs = kane::derive(&mut v.mech, ast.numeric_constraints, ast.recursive).map_err(|errors| {
        errors
            .into_iter()
            .map(|(e, culprit)| {
                let tokens = match culprit {
                    Culprit::Kinematic(i) => v.kinematic_spans.get(i),
                    Culprit::Body(i) => v.body_spans.get(i),
                    Culprit::Load(i) => v.load_spans.get(i),
                    _ => None,
                };
                match (tokens, culprit) {
                    (Some(t), _) => syn::Error::new_spanned(t, e),
                    (None, Culprit::KinematicBlock) => syn::Error::new(v.kinematics_span, e),
                    (None, Culprit::SpeedBlock) => syn::Error::new(v.speeds_span, e),
                    (None, Culprit::ConstraintBlock) => syn::Error::new(v.constraints_span, e),
                    (None, Culprit::VelocityConstraint(i)) => match v.velocity_spans.get(i) {
                        Some(t) => syn::Error::new_spanned(t, e),
                        None => syn::Error::new(v.constraints_span, e),
                    },
                    _ => syn::Error::new(v.model_span, e),
                }
            })
            .collect::<Vec<_>>()
    });
    let eqs = eqs.map_err(|e| (e, Some(std::mem::take(&mut v.meta))))?;
    timer.lap("Kane's method");
    let solve_result = if let Some((accelerations, pivots)) = &eqs.accelerations {
        Ok(solve::SymbolicSolve {
            solution: accelerations.clone(),
            dependent_rates: Vec::new(),
            pivots: pivots.clone(),
        })
    } else if eqs.numeric.is_some() {
        // Reduced and solved at run time.
        Ok(solve::SymbolicSolve { solution: Vec::new(), dependent_rates: Vec::new(), pivots: Vec::new() })
    } else if eqs.forcing.len() > emit::SYMBOLIC_SOLVE_MAX {
        // Solved numerically at run time (the symbolic solve would not be
        // emitted); a speed that moves nothing still fails here, on the
        // mass matrix's diagonal.
        match (0..eqs.forcing.len()).find(|&j| v.mech.arena.is_zero(eqs.mass_matrix[j][j])) {
            Some(j) => Err(Ok(j)),
            None => Ok(solve::SymbolicSolve { solution: Vec::new(), dependent_rates: Vec::new(), pivots: Vec::new() }),
        }
    } else {
        solve::ldlt_solve(&mut v.mech.arena, &eqs.mass_matrix, &eqs.forcing)
    };
    let mut solved = solve_result.map_err(|e| {
        let message = match e {
            Ok(j) => {
                let sym = v.mech.speeds[j];
                let speed = v.mech.arena.symbol_name(sym).to_string();
                let at = v.meta.speeds.iter().find(|f| f.syms.contains(&sym)).map(|f| f.name.span());
                let message = format!(
                    "the mass matrix is singular: the speed `{speed}` moves no mass or inertia that the other speeds do not"
                );
                return (vec![syn::Error::new(at.unwrap_or(v.model_span), message)], None);
            }
            Err(_) => "division by zero while solving the mass matrix".to_string(),
        };
        (vec![syn::Error::new(v.model_span, message)], None)
    })?;
    let rates: Vec<_> =
        eqs.independent.iter().zip(&solved.solution).map(|(&k, &sol)| (v.mech.speed_rates[k], sol)).collect();
    let mut with_solution = crate::sym::Substitution::new(rates);
    for &(_, e) in &eqs.dependent_rates {
        let r = with_solution.apply(&mut v.mech.arena, e).map_err(|_| {
            (vec![syn::Error::new(v.model_span, "division by zero in the dependent speeds' rates")], None)
        })?;
        solved.dependent_rates.push(r);
    }
    timer.lap("symbolic solve");
    // Constrained models in the symbolic form (`#[symbolic_constraints]`)
    // have no exact Jacobian: implicit integrators difference numerically.
    // A Jacobian that swells far past the equations (the 3D chain's, 13x
    // its equations' nodes at n = 5) would dominate the build: past the
    // budget, implicit integrators difference numerically instead.
    let eval_roots: Vec<_> = eqs.mass_matrix.iter().flatten().chain(&eqs.forcing).chain(&eqs.qdot).copied().collect();
    let budget = MAX_JACOBIAN_NODES.max(JACOBIAN_SWELL * v.mech.arena.reachable(&eval_roots).len());
    let jac = if ast.exact_jacobian && (eqs.dependent_speeds.is_empty() || eqs.numeric.is_some()) {
        jacobian::jacobian(&mut v.mech, &eqs, budget).map_err(|_| {
            (vec![syn::Error::new(v.model_span, "division by zero while differentiating the equations")], None)
        })?
    } else {
        None
    };
    timer.lap("Jacobian");
    // Each visual's pose, in the Newtonian frame from the scene's origin.
    let mut poses = Vec::new();
    if !v.mech.visuals.is_empty() {
        let (Some(n), Some(origin)) = (v.mech.newtonian, v.mech.scene_origin()) else {
            let message =
                "visuals need a point to place them from: `origin(O);` in `visuals { .. }` or a `Point::fixed_in(N)`";
            return Err((vec![syn::Error::new(v.model_span, message)], None));
        };
        for vis in v.mech.visuals.clone() {
            let pose = v
                .mech
                .visual_pose(&vis, n, origin)
                .map_err(|e| (vec![syn::Error::new(v.model_span, format!("visual `{}`: {e}", vis.name))], None))?;
            poses.push(pose);
        }
    }
    let out = emit::emit(ast, &v, &eqs, &solved, jac.as_ref(), &poses)
        .map_err(|e| (vec![syn::Error::new(v.model_span, e)], None));
    timer.lap("emit");
    out
}

#[cfg(test)]
mod tests {
    use super::expand;

    /// The compile errors the macro reports for a model body.
    fn errors(body: &str) -> Vec<String> {
        let tokens: proc_macro2::TokenStream = format!("crate = rudy; pub struct M; {body}").parse().unwrap();
        let out = expand(tokens).to_string();
        out.match_indices("compile_error !")
            .map(|(i, _)| {
                let rest = &out[i..];
                let start = rest.find('"').unwrap() + 1;
                let end = start + rest[start..].find("\" }").unwrap();
                rest[start..end].replace("\\\"", "\"")
            })
            .collect()
    }

    const PENDULUM: &str = "
        constants { m, l, g }
        coordinates { q }
        speeds { u }
        kinematics { q.dt() == u }
        let N = ReferenceFrame::newtonian();
        let A = N.orientnew_axis(q, N.z);
        let O = Point::fixed_in(N);
        let P = O.locatenew(l * A.x);
        P.v2pt_theory(O, N, A);
        Particle::new(P, m);
        gravity(-g * N.y);
    ";

    #[test]
    fn a_valid_model_expands_without_errors() {
        assert!(errors(PENDULUM).is_empty(), "{:?}", errors(PENDULUM));
    }

    fn with(from: &str, to: &str) -> Vec<String> {
        assert!(PENDULUM.contains(from));
        errors(&PENDULUM.replacen(from, to, 1))
    }

    fn expect(errs: Vec<String>, needle: &str) {
        assert!(errs.iter().any(|e| e.contains(needle)), "expected an error containing {needle:?}, got {errs:?}");
    }

    #[test]
    fn unknown_symbol() {
        expect(with("l * A.x", "l2 * A.x"), "`l2` is not a coordinate, speed, constant, specified input");
    }

    #[test]
    fn point_without_velocity() {
        expect(with("let O = Point::fixed_in(N);", "let O = Point::new();"), "point `O` has no velocity in `N`");
    }

    #[test]
    fn kinematic_equation_count() {
        expect(
            with("kinematics { q.dt() == u }", "kinematics { }"),
            "1 coordinate but 0 kinematic differential equations",
        );
    }

    #[test]
    fn frame_not_connected() {
        let errs = with("let A = N.orientnew_axis(q, N.z);", "let A = ReferenceFrame::new();");
        expect(errs, "frame `A` is not connected to the Newtonian frame `N`");
    }

    #[test]
    fn body_without_mass() {
        expect(with("Particle::new(P, m);", "Particle::new(P, 0);"), "has no mass");
    }

    #[test]
    fn vector_where_a_scalar_is_needed_and_the_reverse() {
        expect(with("l * A.x", "A.x * A.x"), "cannot multiply two vectors: use `a.dot(b)`");
        expect(
            with("P.v2pt_theory(O, N, A);", "P.v2pt_theory(O, N, A); let s = sin(A.x);"),
            "expected a scalar, found a vector",
        );
        expect(with("gravity(-g * N.y);", "gravity(-g);"), "expected a vector, found a scalar");
    }

    #[test]
    fn unknown_method_suggests_the_closest_name() {
        expect(with("P.v2pt_theory(O, N, A);", "P.v2pt_theroy(O, N, A);"), "did you mean `v2pt_theory`?");
        expect(with("N.orientnew_axis(q, N.z)", "N.orientnew_axes(q, N.z)"), "did you mean `orientnew_axis`?");
    }

    #[test]
    fn wrong_argument_count() {
        expect(with("Particle::new(P, m);", "Particle::new(P);"), "`Particle::new` takes (point, mass)");
    }

    #[test]
    fn missing_newtonian_frame() {
        let errs = errors("coordinates { q } speeds { u } kinematics { q.dt() == u } let N = ReferenceFrame::new();");
        expect(errs, "no Newtonian frame");
    }

    #[test]
    fn several_errors_are_reported_together() {
        let errs = with("l * A.x", "l2 * A.x")
            .into_iter()
            .chain(with("Particle::new(P, m);", "Particle::new(P, m2);"))
            .count();
        assert!(errs >= 2);
        let both = errors(&PENDULUM.replacen("l * A.x", "l2 * A.x", 1).replacen(
            "gravity(-g * N.y);",
            "gravity(-h * N.y);",
            1,
        ));
        assert_eq!(both.len(), 2, "{both:?}");
    }

    #[test]
    fn a_speed_that_moves_nothing_is_a_singular_mass_matrix() {
        let body = PENDULUM.replacen("speeds { u }", "speeds { u, w }", 1).replacen(
            "kinematics { q.dt() == u }",
            "coordinates { r } kinematics { q.dt() == u; r.dt() == w }",
            1,
        );
        expect(errors(&body), "the mass matrix is singular: the speed `w` moves no mass");
    }

    #[test]
    fn a_constant_that_is_not_a_number_is_an_error() {
        expect(with("Particle::new(P, m);", "Particle::new(P, m * (-1.0).sqrt());"), "evaluates to NaN");
    }

    #[test]
    fn huge_arrays_loops_and_powers_are_refused_not_hung() {
        expect(errors("constants { m[1000000000000] }"), "too large");
        expect(
            errors("const n = 0; let N = ReferenceFrame::newtonian(); for i in 0..100000000000 { }"),
            "loops run at most",
        );
        expect(errors("const n = 9223372036854775807; const k = n + 1;"), "integer overflow");
        // An enormous exact power folds to a float instead of looping.
        let _ = errors(&PENDULUM.replacen("Particle::new(P, m);", "Particle::new(P, m * 3.powi(1000000000000));", 1));
    }

    #[test]
    fn syntax_errors_do_not_panic() {
        for body in
            ["let = 3;", "constants { m[ }", "coordinates { q } kinematics { q.dt() = }", "struct", "let x = 1 +;"]
        {
            let tokens: Result<proc_macro2::TokenStream, _> = format!("crate = rudy; pub struct M; {body}").parse();
            if let Ok(t) = tokens {
                let out = expand(t).to_string();
                assert!(out.contains("compile_error"), "{body}: {out}");
            }
        }
    }
}
#[cfg(test)]
#[allow(dead_code)]
#[path = "../tests/support/sources.rs"]
mod sources;

/// A developer's view of what the emitter writes for one model:
/// `MODEL=chaos_pendulum cargo test -p dyn-macros dump_generated_eval -- --nocapture`
/// (names as in `tests/support/sources.rs`). Does nothing without `MODEL`.
#[cfg(test)]
#[test]
fn dump_generated_eval() {
    let Ok(name) = std::env::var("MODEL") else { return };
    let out = expand(sources::model_source(&name).parse().unwrap()).to_string();
    for key in ["OPS_EVAL", "OPS_RHS", "OPS_JACOBIAN"] {
        let at = out.find(&format!("const {key}")).unwrap();
        println!("{}", &out[at..at + out[at..].find(';').unwrap()]);
    }
    if std::env::var_os("OPS_ONLY").is_some() {
        return;
    }
    let (from, to) = if std::env::var_os("DUMP_RHS").is_some() {
        ("fn __rhs", "pub fn rhs")
    } else {
        ("fn __eval", "fn __eval_f64")
    };
    let start = out.find(from).unwrap();
    let len = out[start..].find(to).unwrap();
    println!("{}", out[start..start + len].replace("; ", ";\n"));
}

#[cfg(test)]
#[test]
fn large_programs_switch_to_slots() {
    let out = expand(sources::model_source("n_link_pendulum_on_cart:20").parse().unwrap()).to_string();
    assert!(out.contains("let mut __t"), "the 20-link chain's Jacobian has more than MAX_LETS temporaries");
}
