//! The pipeline: tokens -> [`parse`](crate::parse) (syntax with spans) ->
//! [`validate`](crate::validate) (names, types, the statements run on the
//! mechanics layer) -> [`kane`](crate::kane) (equations) ->
//! [`plan`](crate::plan) (how each item is computed, every remaining check)
//! -> [`emit`](crate::emit) (tokens). Errors are collected in one
//! [`Ctxt`] and become `compile_error!`s at the user's text; a model with
//! errors still gets its complete API from a placeholder plan, so that code
//! using it does not add a cascade of unrelated errors.

use crate::ctxt::Ctxt;
use crate::derive::{self, Culprit};
use crate::parse::ModelAst;
use crate::plan::{self, ModelPlan};
use crate::{emit, validate};
use proc_macro2::TokenStream;

pub fn expand(input: TokenStream) -> TokenStream {
    let ast: ModelAst = match syn::parse2(input) {
        Ok(ast) => ast,
        Err(e) => return e.to_compile_error(),
    };
    let cx = Ctxt::new();
    let mut timer = Timer {
        on: std::env::var_os("RUDY_TIMING").is_some(),
        last: std::time::Instant::now(),
        model: ast.name.to_string(),
    };
    let plan = derive(&cx, &ast, &mut timer);
    let mut out: TokenStream = cx.take().iter().map(syn::Error::to_compile_error).collect();
    match plan {
        Ok(plan) => out.extend(emit::emit(&plan)),
        Err(meta) => out.extend(emit::emit(&ModelPlan::placeholder(&ast, *meta))),
    }
    timer.lap("emit");
    out
}

/// With `RUDY_TIMING` set in the environment, the macro reports the time
/// of each phase on stderr.
pub struct Timer {
    on: bool,
    last: std::time::Instant,
    model: String,
}

impl Timer {
    pub fn lap(&mut self, phase: &str) {
        if self.on {
            let now = std::time::Instant::now();
            eprintln!("rudy: {} {phase}: {:.3} ms", self.model, (now - self.last).as_secs_f64() * 1e3);
            self.last = now;
        }
    }
}

/// The model's plan, or its declarations (for the placeholder) with the
/// errors in `cx`.
/// (The declarations are boxed: they are the rare, failed path.)
fn derive(cx: &Ctxt, ast: &ModelAst, timer: &mut Timer) -> Result<ModelPlan, Box<validate::Meta>> {
    let mut v = validate::validate(cx, ast)?;
    timer.lap("validate (mechanics)");
    let derived = derive::derive(&v.mech, ast.options.request());
    let derived = match derived {
        Ok(derived) => derived,
        Err(errors) => {
            for (e, culprit) in errors {
                match culprit {
                    Culprit::At(o) => match v.origins.get(o.0 as usize) {
                        Some(t) => cx.error_spanned_by(t, e),
                        None => cx.error(v.model_span, e),
                    },
                    Culprit::KinematicBlock => cx.error(v.kinematics_span, e),
                    Culprit::ConstraintBlock => cx.error(v.constraints_span, e),
                    Culprit::VisualBlock => cx.error(v.visuals_span, e),
                    Culprit::Model => cx.error(v.model_span, e),
                    Culprit::Declaration(s) => match v.meta.field_of(s) {
                        Some(f) => cx.error(f.name.span(), e),
                        None => cx.error(v.model_span, e),
                    },
                    Culprit::Declarations(syms) => {
                        // From the first name to the last.
                        let fields: Vec<_> = syms.iter().filter_map(|&s| v.meta.field_of(s)).collect();
                        match (fields.first(), fields.last()) {
                            (Some(first), Some(last)) => {
                                let (a, b) = (&first.name, &last.name);
                                cx.error_spanned_by(quote::quote!(#a #b), e)
                            }
                            _ => cx.error(v.model_span, e),
                        }
                    }
                }
            }
            return Err(Box::new(std::mem::take(&mut v.meta)));
        }
    };
    timer.lap(if v.mech.lagrangian.is_some() { "Lagrange's method" } else { "Kane's method" });
    let meta = v.meta.clone();
    let plan = plan::plan(cx, &ast.header(), ast.options, v, derived).ok_or_else(|| Box::new(meta))?;
    timer.lap("plan");
    Ok(plan)
}

/// What the compile-fail cases of `tests/ui` cannot check: that a valid
/// model expands without errors, that refused sizes do not hang, and that
/// syntax errors do not panic. Each kind of model error is a ui case, with
/// its exact text and span.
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

    fn expect(errs: Vec<String>, needle: &str) {
        assert!(errs.iter().any(|e| e.contains(needle)), "expected an error containing {needle:?}, got {errs:?}");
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
/// `MODEL=chaos_pendulum cargo test -p dyn-macros dump_generated_eval -- --ignored --nocapture`
/// (names as in `tests/support/sources.rs`).
#[cfg(test)]
#[test]
#[ignore = "a dev tool: prints a model's emitted functions (MODEL=..)"]
fn dump_generated_eval() {
    let name = std::env::var("MODEL").expect("set MODEL to a model of tests/support/sources.rs");
    let out = expand(sources::model_source(&name).parse().unwrap()).to_string();
    for key in ["OPS_EVAL", "OPS_RHS", "OPS_JACOBIAN"] {
        let at = out.find(&format!("const {key}")).unwrap();
        println!("{}", &out[at..at + out[at..].find(';').unwrap()]);
    }
    if std::env::var_os("OPS_ONLY").is_some() {
        return;
    }
    if std::env::var_os("DUMP_ALL").is_some() {
        println!("{}", out.replace("; ", ";\n").replace("{ ", "{\n"));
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
fn large_programs_are_emitted_in_parts() {
    let out = expand(sources::model_source("n_body_pendulum_relative:10").parse().unwrap()).to_string();
    assert!(out.contains("let mut __carry"), "the 10-body 3D chain has more than PART_LETS temporaries");
}

/// A developer's profile target: `PROFILE_MODEL=carvallo_whipple REPEAT=20 cargo
/// test -p dyn-macros --lib profile_expansion -- --ignored --nocapture` under
/// `valgrind --tool=callgrind` (names as in `tests/support/sources.rs`).
#[cfg(test)]
#[test]
#[ignore = "a dev tool: times a model's expansion (PROFILE_MODEL=..)"]
fn profile_expansion() {
    let name = std::env::var("PROFILE_MODEL").expect("set PROFILE_MODEL to a model of tests/support/sources.rs");
    let n: usize = std::env::var("REPEAT").ok().and_then(|r| r.parse().ok()).unwrap_or(1);
    let source = sources::model_source(&name);
    let t = std::time::Instant::now();
    for _ in 0..n {
        std::hint::black_box(expand(source.parse().unwrap()));
    }
    println!("{name}: {:.1} ms per expansion", t.elapsed().as_secs_f64() * 1e3 / n as f64);
}

/// Every model the benchmarks and the fuzzer start from expands without an
/// error (else their figures would time the error path).
#[cfg(test)]
#[test]
fn every_source_model_expands() {
    for name in sources::MODELS {
        let out = expand(sources::model_source(name).parse().unwrap()).to_string();
        assert!(!out.contains("compile_error"), "{name} does not expand: {out:.600}");
    }
}
