//! The macro never panics, whatever it is given: mutated example models and
//! random token streams run through the whole expansion (parse, validate,
//! Kane's method, solve, Jacobian, emit) under `catch_unwind`.
//!
//! A short run is part of `cargo test`; a long one:
//!
//! ```text
//! RUDY_FUZZ_SECONDS=600 cargo test --release -p dyn-macros --test fuzz -- --nocapture
//! ```
//!
//! A failure prints the input; add it to `regressions` below.

#![allow(dead_code, unused_imports, clippy::needless_range_loop, clippy::duplicate_mod)]

#[path = "../src/ctxt.rs"]
mod ctxt;
#[path = "../src/emit/mod.rs"]
mod emit;
#[path = "../src/expand.rs"]
mod expand;
#[path = "../src/options.rs"]
mod options;
#[path = "../src/parse.rs"]
mod parse;
#[path = "../src/plan.rs"]
mod plan;
#[path = "../src/validate/mod.rs"]
mod validate;

use dyn_symbolic::{derive, jacobian, mech, solve, sym};

#[path = "support/sources.rs"]
mod sources;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::{Duration, Instant};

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
}

/// Splits source text into tokens: identifiers and numbers, string literals,
/// and single punctuation characters.
fn lex(text: &str) -> Vec<String> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
        } else if c == '/' && chars.get(i + 1) == Some(&'/') {
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
        } else if c.is_alphanumeric() || c == '_' || c == '.' && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit()) {
            let start = i;
            while i < chars.len()
                && (chars[i].is_alphanumeric()
                    || chars[i] == '_'
                    || chars[i] == '.' && chars.get(i + 1).is_some_and(|d| d.is_ascii_digit()))
            {
                i += 1;
            }
            out.push(chars[start..i].iter().collect());
        } else if c == '"' {
            let start = i;
            i += 1;
            while i < chars.len() && chars[i] != '"' {
                i += 1;
            }
            i += 1;
            out.push(chars[start..i.min(chars.len())].iter().collect());
        } else {
            out.push(c.to_string());
            i += 1;
        }
    }
    out
}

const EXTRA: &[&str] = &[
    "0",
    "1",
    "2",
    "-",
    "0.0",
    "1e-300",
    "1e300",
    "3",
    "(",
    ")",
    "{",
    "}",
    "[",
    "]",
    ",",
    ";",
    ".",
    "*",
    "/",
    "+",
    "==",
    "=",
    "let",
    "mut",
    "for",
    "in",
    "..",
    "..=",
    "x",
    "y",
    "z",
    "dt",
    "N",
    "pi",
    "t",
    "sqrt",
    "ln",
    "powi",
    "normalize",
    "cross",
    "dot",
    "set_vel",
    "v2pt_theory",
    "orientnew_axis",
    "load",
    "gravity",
    "Particle",
    "::",
    "new",
    "\"xyz\"",
    "\"xxy\"",
    "outputs",
    "kinematics",
    "const",
    "n",
    "inertia",
    "RigidBody",
    "ReferenceFrame",
    "newtonian",
    "Point",
    "#",
    "no_jacobian",
    "symbolic_constraints",
    "constraints",
    "configuration",
    "velocity",
    "dependent",
    ":",
];

fn mutate(rng: &mut Rng, tokens: &[String], vocabulary: &[String]) -> String {
    let mut t = tokens.to_vec();
    for _ in 0..1 + rng.below(4) {
        if t.is_empty() {
            break;
        }
        let i = rng.below(t.len());
        match rng.below(5) {
            0 => {
                t.remove(i);
            }
            1 => {
                let x = t[i].clone();
                t.insert(i, x);
            }
            2 => {
                let j = rng.below(t.len());
                t.swap(i, j);
            }
            3 => t[i] = vocabulary[rng.below(vocabulary.len())].clone(),
            _ => t.insert(i, vocabulary[rng.below(vocabulary.len())].clone()),
        }
    }
    t.join(" ")
}

/// Runs one input; `Err` with the panic message if the macro panicked.
fn run(input: &str) -> Result<(), String> {
    let Ok(tokens) = input.parse::<proc_macro2::TokenStream>() else {
        return Ok(()); // Not tokens at all: rustc's lexer would reject it first.
    };
    catch_unwind(AssertUnwindSafe(|| {
        let _ = expand::expand(tokens);
    }))
    .map_err(|e| {
        e.downcast_ref::<String>().cloned().or(e.downcast_ref::<&str>().map(|s| s.to_string())).unwrap_or_default()
    })
}

#[test]
fn mutated_models_and_random_tokens_never_panic() {
    let seconds: u64 = std::env::var("RUDY_FUZZ_SECONDS").ok().and_then(|s| s.parse().ok()).unwrap_or(3);
    let seed: u64 = std::env::var("RUDY_FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(0x9E37_79B9_7F4A_7C15);
    let corpus: Vec<Vec<String>> = sources::MODELS.iter().map(|m| lex(&sources::model_source(m))).collect();
    let mut vocabulary: Vec<String> = EXTRA.iter().map(|s| s.to_string()).collect();
    for c in &corpus {
        vocabulary.extend(c.iter().filter(|t| t.len() < 24).cloned());
    }
    vocabulary.sort();
    vocabulary.dedup();
    std::panic::set_hook(Box::new(|_| {}));
    let mut rng = Rng(seed | 1);
    let start = Instant::now();
    let (mut cases, mut slowest) = (0u64, Duration::ZERO);
    let mut failures = Vec::new();
    while start.elapsed() < Duration::from_secs(seconds) {
        let input = if rng.below(10) == 0 {
            // Random tokens after the header the wrapper always adds.
            let n = 1 + rng.below(40);
            let body: Vec<String> = (0..n).map(|_| vocabulary[rng.below(vocabulary.len())].clone()).collect();
            format!("crate = rudy; pub struct M; {}", body.join(" "))
        } else {
            let base = &corpus[rng.below(corpus.len())];
            mutate(&mut rng, base, &vocabulary)
        };
        let t0 = Instant::now();
        if let Err(message) = run(&input) {
            failures.push(format!("panic `{message}` on:\n{input}"));
            if failures.len() >= 5 {
                break;
            }
        }
        slowest = slowest.max(t0.elapsed());
        cases += 1;
    }
    let _ = std::panic::take_hook();
    println!("fuzz: {cases} inputs in {:.0?}, slowest {slowest:.1?}, seed {seed}", start.elapsed());
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// Inputs that once panicked the macro or could hang it, kept as
/// regressions.
#[test]
fn regressions() {
    let cases = [
        // Huge loop bounds and arrays are refused, not run.
        "crate = rudy; pub struct M; const n = 100000000000; constants { m[n] }",
        "crate = rudy; pub struct M; let N = ReferenceFrame::newtonian(); for i in 0..1000000000 { }",
        // Integer overflow in compile-time arithmetic.
        "crate = rudy; pub struct M; const n = 9223372036854775807; const k = n + 1; const j = -(-9223372036854775807 - 1);",
        // Non-finite constants and huge powers.
        "crate = rudy; pub struct M; coordinates { q } speeds { u } kinematics { q.dt() == u } let N = ReferenceFrame::newtonian(); let O = Point::fixed_in(N); let P = O.locatenew(q * N.x); P.set_vel(N, u * N.x); Particle::new(P, 1e300 * 1e300); Particle::new(P, 3.powi(99999999999));",
    ];
    for c in cases {
        run(c).unwrap_or_else(|m| panic!("panic `{m}` on {c}"));
    }
}

/// Every corpus model's expansion written to `$RUDY_EXPANSIONS/<model>.rs`,
/// for checking that a refactor leaves the emitted code byte-identical:
///
/// ```text
/// RUDY_EXPANSIONS=target/expansions-before cargo test -p dyn-macros --test fuzz -- --ignored expansions
/// ```
///
/// (then again into another folder, and `diff -r`). Besides the corpus, the
/// examples' other models and their variants under each formulation.
#[test]
#[ignore = "a dev tool: writes files when RUDY_EXPANSIONS is set"]
fn expansions() {
    let Ok(dir) = std::env::var("RUDY_EXPANSIONS") else {
        panic!("set RUDY_EXPANSIONS to a folder");
    };
    std::fs::create_dir_all(&dir).unwrap();
    let extra = [
        "kane_levinson_2_7",
        "kane_levinson_3_10",
        "kane_levinson_3_15",
        "kane_levinson_4",
        "kane_levinson_5",
        "kane_levinson_6",
        "rocket_car",
        "bicycle_stability",
        "n_link_pendulum_on_cart:5",
    ];
    let variants = [
        ("", ""),
        ("-kane", "#[method(kane)] "),
        ("-recursive", "#[method(recursive)] "),
        ("-symbolic-jacobian", "#[symbolic_jacobian] "),
        ("-symbolic-constraints", "#[symbolic_constraints] "),
        ("-export", "#[export] "),
    ];
    for name in sources::MODELS.iter().chain(&extra) {
        let Ok(src) = std::panic::catch_unwind(|| sources::model_source(name)) else { continue };
        for (suffix, attr) in variants {
            let text = src.replacen("pub struct", &format!("{attr}pub struct"), 1);
            let tokens: proc_macro2::TokenStream = text.parse().unwrap();
            let out = expand::expand(tokens).to_string();
            let file = format!("{}{suffix}.rs", name.replace([':', '#'], "_"));
            std::fs::write(std::path::Path::new(&dir).join(file), out).unwrap();
        }
    }
}
