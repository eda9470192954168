//! The Rust printer: expressions as tokens generic over the scalar type
//! `S: Real` (so f32 code is the same emission with another type argument),
//! and a program as one sequence of `let`s, or, past [`MAX_LETS`]
//! temporaries, writes into one slot array in debug builds (rustc's debug
//! build overflows its stack near 2,500 nested `let`s).

use super::print::{print, Printer, Term};
use crate::plan::{ModelPlan, Program, Source};
use crate::sym::{Func, FxMap, Id};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

/// Above this many temporaries a function uses a slot array in debug builds.
pub const MAX_LETS: usize = 1500;

pub struct Rust {
    /// The temporaries go to a slot array (with local macros picking the
    /// form per profile).
    slots: bool,
}

impl Printer for Rust {
    type Expr = TokenStream;

    fn number(&self, x: f64) -> TokenStream {
        let lit = Literal::f64_unsuffixed(x.abs());
        if x < 0.0 {
            quote!(-S::from_f64(#lit))
        } else {
            quote!(S::from_f64(#lit))
        }
    }

    fn pi(&self) -> TokenStream {
        quote!(S::PI)
    }

    fn source(&self, source: Source) -> TokenStream {
        match source {
            Source::State(i) => quote!(x[#i]),
            Source::Specified(i) => quote!(r[#i]),
            Source::Constant(i) => quote!(p[#i]),
            Source::Acceleration(i) => quote!(ud[#i]),
            Source::Multiplier(i) => quote!(lam[#i]),
            Source::Time => quote!(t),
        }
    }

    fn temporary(&self, k: usize) -> TokenStream {
        let id = format_ident!("t{}", k);
        if self.slots {
            quote!(__tv!(#id, #k))
        } else {
            quote!(#id)
        }
    }

    fn sum(&self, terms: Vec<Term<TokenStream>>, constant: f64) -> TokenStream {
        // Extended in place: `quote!(#out + #term)` would copy the whole sum
        // at every term (quadratic in its length).
        let mut out = TokenStream::new();
        for (i, term) in terms.into_iter().enumerate() {
            if i > 0 || term.negative {
                out.extend(if term.negative { quote!(-) } else { quote!(+) });
            }
            if let Some(c) = term.coefficient {
                out.extend(self.number(c));
                out.extend(quote!(*));
            }
            out.extend(term.value);
        }
        if constant != 0.0 {
            out.extend(if constant < 0.0 { quote!(-) } else { quote!(+) });
            out.extend(self.number(constant.abs()));
        }
        parenthesized(out)
    }

    fn product(&self, numerator: Vec<TokenStream>, denominator: Vec<TokenStream>) -> TokenStream {
        let join = |list: Vec<TokenStream>| {
            let mut out = TokenStream::new();
            if list.is_empty() {
                out.extend(quote!(S::ONE));
            }
            for (i, x) in list.into_iter().enumerate() {
                if i > 0 {
                    out.extend(quote!(*));
                }
                out.extend(x);
            }
            out
        };
        let n = join(numerator);
        if denominator.is_empty() {
            return parenthesized(n);
        }
        let mut out = n;
        out.extend(quote!(/));
        out.extend(parenthesized(join(denominator)));
        parenthesized(out)
    }

    fn powi(&self, base: TokenStream, exponent: i32) -> TokenStream {
        quote!(S::powi(#base, #exponent))
    }

    fn sqrt(&self, base: TokenStream) -> TokenStream {
        quote!(S::sqrt(#base))
    }

    fn powf(&self, base: TokenStream, exponent: TokenStream) -> TokenStream {
        quote!(S::powf(#base, #exponent))
    }

    fn call(&self, f: Func, x: TokenStream) -> TokenStream {
        let f = format_ident!("{}", f.name());
        quote!(S::#f(#x))
    }

    fn atan2(&self, y: TokenStream, x: TokenStream) -> TokenStream {
        quote!(S::atan2(#y, #x))
    }
}

/// `(tokens)`, moving the tokens into the group rather than copying them.
fn parenthesized(tokens: TokenStream) -> TokenStream {
    proc_macro2::TokenTree::Group(proc_macro2::Group::new(proc_macro2::Delimiter::Parenthesis, tokens)).into()
}

/// A program as Rust: the bindings, then each root's tokens.
pub struct Code {
    pub body: TokenStream,
    pub roots: FxMap<Id, TokenStream>,
}

impl Code {
    /// `target[i] = root_i;` for each root.
    pub fn assign(&self, target: &str, roots: &[Id]) -> TokenStream {
        let target = format_ident!("{}", target);
        roots
            .iter()
            .enumerate()
            .map(|(i, e)| {
                let t = &self.roots[e];
                quote!(#target[#i] = #t;)
            })
            .collect()
    }

    /// `target[i][j] = root_ij;` for each structurally non-zero entry (the
    /// target starts zeroed).
    pub fn assign_matrix<R: AsRef<[Id]>>(&self, plan: &ModelPlan, target: &str, rows: &[R]) -> TokenStream {
        let target = format_ident!("{}", target);
        let mut out = TokenStream::new();
        for (i, row) in rows.iter().enumerate() {
            for (j, e) in row.as_ref().iter().enumerate() {
                if !plan.arena.is_zero(*e) {
                    let t = &self.roots[e];
                    out.extend(quote!(#target[#i][#j] = #t;));
                }
            }
        }
        out
    }
}

/// `program` printed as Rust.
pub fn code(plan: &ModelPlan, program: &Program) -> Code {
    let slots = program.bound.len() > MAX_LETS;
    let printer = Rust { slots };
    let printed = print(plan, program, &printer);
    let mut body = TokenStream::new();
    if slots {
        // A debug build writes the temporaries into one array and a release
        // build still binds them with `let`s: an array of thousands of slots
        // took the 20-body 3D chain's release build from 25 s to 62 s.
        let n = program.bound.len();
        body.extend(quote! {
            #[cfg(debug_assertions)]
            let mut __t = [S::ZERO; #n];
            #[cfg(debug_assertions)]
            macro_rules! __tv { ($i:ident, $k:literal) => { __t[$k] }; }
            #[cfg(not(debug_assertions))]
            macro_rules! __tv { ($i:ident, $k:literal) => { $i }; }
            #[cfg(debug_assertions)]
            macro_rules! __tset { ($i:ident, $k:literal, $e:expr) => { __t[$k] = $e; }; }
            #[cfg(not(debug_assertions))]
            macro_rules! __tset { ($i:ident, $k:literal, $e:expr) => { let $i = $e; }; }
        });
    }
    for (k, e) in printed.temporaries.into_iter().enumerate() {
        let id = format_ident!("t{}", k);
        if slots {
            body.extend(quote!(__tset!(#id, #k, #e);));
        } else {
            body.extend(quote!(let #id = #e;));
        }
    }
    Code { body, roots: printed.roots }
}
