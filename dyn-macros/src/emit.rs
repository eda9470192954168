//! The code emitter: the only module that writes tokens for the user's crate.
//!
//! Each generated function is one topologically ordered sequence of bindings:
//! a DAG node used more than once is bound once, a node used once is inlined
//! into its user, and closed subexpressions (`sqrt(2)`, `sin(1/3)`) are folded
//! to literals. Everything is generic over the scalar type `S: Real`, so f32
//! code is the same emission with another type argument. Functions with more
//! bindings than rustc's debug builds survive as nested `let`s write their
//! temporaries into one fixed-size array instead.

use crate::jacobian::Jacobian;
use crate::kane::Equations;
use crate::mech::SymbolKind;
use crate::parse::ModelAst;
use crate::solve::SymbolicSolve;
use crate::sym::FxMap as HashMap;
use crate::sym::{Arena, Id, Node, Number, SymId};
use crate::validate::{Field, Validated};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

/// Above this many temporaries a function uses a slot array, not `let`s
/// (rustc's debug build overflows its stack near 2,500 nested `let`s).
const MAX_LETS: usize = 1500;
/// Above this many independent speeds `rhs` solves the emitted mass matrix
/// numerically (Cholesky) instead of emitting a symbolic LDL^T solve: the
/// symbolic solve's operations grow as n^3 and, measured on the planar chain
/// (BENCHMARKS.md), it is faster at 11 speeds (268 vs 404 ns) and slower at
/// 21 (1.90 vs 1.43 us), while it dominates the macro's time there.
pub(crate) const SYMBOLIC_SOLVE_MAX: usize = 16;
/// Inlining deeper than this binds a temporary, to keep emitted expressions
/// (and the emitter's recursion) shallow.
const MAX_INLINE_DEPTH: u32 = 48;

/// Where a symbol's value comes from inside a generated function.
#[derive(Clone, Copy)]
enum Source {
    State(usize),
    Input(usize),
    Param(usize),
    /// A solved acceleration `u'_i` (an input of the Jacobian).
    Accel(usize),
    /// A constraint multiplier (an input of the constrained Jacobian).
    Multiplier(usize),
    Time,
}

/// A straight-line program computing some roots.
struct Program {
    body: TokenStream,
    ops: usize,
    /// Tokens for each root, valid after `body`.
    roots: HashMap<Id, TokenStream>,
}

struct Emitter {
    /// A working copy of the model's arena: [`crate::sym::optimize`] adds
    /// the rewritten nodes to it.
    arena: std::cell::RefCell<Arena>,
    /// Whether to optimize programs (`RUDY_NO_OPTIMIZE` in the environment
    /// turns it off, for measuring what it saves).
    optimize: bool,
    sources: HashMap<SymId, Source>,
    /// A closed subexpression that is not a finite number (`sqrt(-1.0)`).
    non_finite: std::cell::Cell<Option<f64>>,
    /// Values of closed subexpressions already folded.
    constants: std::cell::RefCell<HashMap<Id, f64>>,
}

impl Emitter {
    /// The value of a closed subexpression, folded once.
    fn constant(&self, id: Id) -> f64 {
        if let Some(&v) = self.constants.borrow().get(&id) {
            return v;
        }
        let v = crate::sym::evaluate(&self.arena.borrow(), &[id], &[])[0];
        self.constants.borrow_mut().insert(id, v);
        v
    }

    fn number(&self, x: f64) -> TokenStream {
        if !x.is_finite() {
            self.non_finite.set(Some(x));
            return quote!(S::ZERO);
        }
        let lit = Literal::f64_unsuffixed(x.abs());
        if x < 0.0 {
            quote!(-S::from_f64(#lit))
        } else {
            quote!(S::from_f64(#lit))
        }
    }

    fn symbol(&self, s: SymId) -> TokenStream {
        match self.sources.get(&s) {
            Some(Source::State(i)) => quote!(x[#i]),
            Some(Source::Input(i)) => quote!(r[#i]),
            Some(Source::Param(i)) => quote!(p[#i]),
            Some(Source::Accel(i)) => quote!(ud[#i]),
            Some(Source::Multiplier(i)) => quote!(lam[#i]),
            Some(Source::Time) | None => quote!(t),
        }
    }

    fn program(&self, original_roots: &[Id]) -> Program {
        let optimized = if self.optimize && !original_roots.is_empty() {
            crate::sym::optimize(&mut self.arena.borrow_mut(), original_roots)
        } else {
            original_roots.to_vec()
        };
        let roots = &optimized[..];
        let a = self.arena.borrow();
        let order = a.reachable(roots);
        let mut uses: HashMap<Id, u32> = HashMap::default();
        for &id in &order {
            match a.node(id) {
                // A small integer power is emitted as repeated products: its
                // base is used that many times.
                Node::Mul(fs) => {
                    for (b, e) in fs.iter() {
                        let n = match e.abs() {
                            Number::Rational(p, 1) if p <= 4 => p as u32,
                            _ => 1,
                        };
                        *uses.entry(*b).or_default() += n;
                    }
                }
                _ => a.for_each_child(id, |c| *uses.entry(c).or_default() += 1),
            }
        }
        for r in roots {
            *uses.entry(*r).or_default() += 1;
        }
        // Decide which nodes get a temporary, in topological order.
        let mut depth: HashMap<Id, u32> = HashMap::default();
        let mut bound: Vec<Id> = Vec::new();
        let mut is_bound: HashMap<Id, usize> = HashMap::default();
        for &id in &order {
            let closed = a.free(id).is_empty();
            let atomic = matches!(a.node(id), Node::Num(_) | Node::Pi | Node::Sym(_)) || closed;
            let mut d = 0;
            a.for_each_child(id, |c| {
                if !is_bound.contains_key(&c) {
                    d = d.max(depth.get(&c).copied().unwrap_or(0));
                }
            });
            let d = d + 1;
            if !atomic && (uses.get(&id).copied().unwrap_or(0) > 1 || d > MAX_INLINE_DEPTH) {
                is_bound.insert(id, bound.len());
                bound.push(id);
                depth.insert(id, 0);
            } else {
                depth.insert(id, d);
            }
        }
        let slots = bound.len() > MAX_LETS;
        // With slots, a debug build writes the temporaries into one array
        // and a release build still binds them with `let`s: an array of
        // thousands of slots took the 20-body 3D chain's release build from
        // 25 s to 62 s. Local macros pick the form per profile.
        let name = |k: usize| -> TokenStream {
            let id = format_ident!("t{}", k);
            if slots {
                quote!(__tv!(#id, #k))
            } else {
                quote!(#id)
            }
        };
        let mut ops = 0;
        let mut body = TokenStream::new();
        if slots {
            let n = bound.len();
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
        for &id in &bound {
            let e = self.expr(id, &is_bound, &name, &mut ops, true);
            let k = is_bound[&id];
            if slots {
                let id = format_ident!("t{}", k);
                body.extend(quote!(__tset!(#id, #k, #e);));
            } else {
                let target = name(k);
                body.extend(quote!(let #target = #e;));
            }
        }
        let mut root_tokens = HashMap::default();
        for (&original, &r) in original_roots.iter().zip(roots) {
            let e = self.expr(r, &is_bound, &name, &mut ops, false);
            root_tokens.insert(original, e);
        }
        Program { body, ops, roots: root_tokens }
    }

    /// Tokens of `id`: a temporary's name when bound (unless `defining` it),
    /// otherwise the expression with its single-use children inlined.
    fn expr(
        &self,
        id: Id,
        bound: &HashMap<Id, usize>,
        name: &impl Fn(usize) -> TokenStream,
        ops: &mut usize,
        defining: bool,
    ) -> TokenStream {
        if !defining {
            if let Some(&k) = bound.get(&id) {
                return name(k);
            }
        }
        let a = self.arena.borrow();
        if a.free(id).is_empty() {
            return self.number(self.constant(id));
        }
        let child = |c: Id, ops: &mut usize| self.expr(c, bound, name, ops, false);
        let t = match a.node(id).clone() {
            Node::Num(n) => self.number(n.to_f64()),
            Node::Pi => quote!(S::PI),
            Node::Sym(s) => self.symbol(s),
            Node::Add(c, terms) => {
                // Extended in place: `quote!(#out + #term)` would copy the
                // whole sum at every term (quadratic in its length).
                let mut out = TokenStream::new();
                let mut first = true;
                for (t, k) in terms.iter() {
                    let term = child(*t, ops);
                    let neg = k.is_negative();
                    let mag = k.abs();
                    if first {
                        first = false;
                        if neg {
                            out.extend(quote!(-));
                        }
                    } else {
                        *ops += 1;
                        out.extend(if neg { quote!(-) } else { quote!(+) });
                    }
                    if !mag.is_one() {
                        *ops += 1;
                        out.extend(self.number(mag.to_f64()));
                        out.extend(quote!(*));
                    }
                    out.extend(term);
                }
                if !c.is_zero() {
                    *ops += 1;
                    out.extend(if c.is_negative() { quote!(-) } else { quote!(+) });
                    out.extend(self.number(c.abs().to_f64()));
                }
                parenthesized(out)
            }
            Node::Mul(fs) => {
                let mut num: Vec<TokenStream> = Vec::new();
                let mut den: Vec<TokenStream> = Vec::new();
                for (b, e) in fs.iter() {
                    let base = child(*b, ops);
                    let (list, e) = if e.is_negative() { (&mut den, e.neg()) } else { (&mut num, *e) };
                    match e {
                        Number::Rational(p, 1) if p <= 4 => {
                            for _ in 0..p {
                                list.push(base.clone());
                            }
                        }
                        Number::Rational(p, 1) if i32::try_from(p).is_ok() => {
                            *ops += 1;
                            let p = p as i32;
                            list.push(quote!(S::powi(#base, #p)));
                        }
                        Number::Rational(1, 2) => {
                            *ops += 1;
                            list.push(quote!(S::sqrt(#base)));
                        }
                        _ => {
                            *ops += 1;
                            let lit = self.number(e.to_f64());
                            list.push(quote!(S::powf(#base, #lit)));
                        }
                    }
                }
                let product = |list: Vec<TokenStream>, ops: &mut usize| -> TokenStream {
                    let mut out = TokenStream::new();
                    if list.is_empty() {
                        out.extend(quote!(S::ONE));
                    }
                    for (i, x) in list.into_iter().enumerate() {
                        if i > 0 {
                            *ops += 1;
                            out.extend(quote!(*));
                        }
                        out.extend(x);
                    }
                    out
                };
                let n = product(num, ops);
                if den.is_empty() {
                    parenthesized(n)
                } else {
                    let d = product(den, ops);
                    *ops += 1;
                    let mut out = n;
                    out.extend(quote!(/));
                    out.extend(parenthesized(d));
                    parenthesized(out)
                }
            }
            Node::Pow(b, e) => {
                let (b, e) = (child(b, ops), child(e, ops));
                *ops += 1;
                quote!(S::powf(#b, #e))
            }
            Node::Call(f, x) => {
                let x = child(x, ops);
                *ops += 1;
                let f = format_ident!("{}", f.name());
                quote!(S::#f(#x))
            }
            Node::Atan2(y, x) => {
                let (y, x) = (child(y, ops), child(x, ops));
                *ops += 1;
                quote!(S::atan2(#y, #x))
            }
        };
        t
    }
}

struct Group<'a> {
    fields: &'a [Field],
}

impl Group<'_> {
    fn len(&self) -> usize {
        self.fields.iter().map(|f| f.syms.len()).sum()
    }

    fn names(&self, arena: &Arena) -> Vec<String> {
        self.fields.iter().flat_map(|f| f.syms.iter().map(|s| arena.symbol_name(*s).to_string())).collect()
    }

    /// `pub name: f64` / `pub name: [f64; n]` fields, documented by the
    /// declaration's doc comment and a line saying what they are.
    fn struct_fields(&self, what: &str) -> TokenStream {
        self.fields
            .iter()
            .map(|f| {
                let name = &f.name;
                let mut lines = f.doc.clone();
                if !lines.is_empty() {
                    lines.push(String::new());
                }
                lines.push(match f.len {
                    None => format!(" {what} `{name}`."),
                    Some(n) => format!(" {what} `{name}`: an array of {n}, named `{name}0` .. in `NAMES`."),
                });
                let docs = lines.iter().map(|l| quote!(#[doc = #l]));
                match f.len {
                    None => quote!(#(#docs)* pub #name: f64,),
                    Some(n) => quote!(#(#docs)* pub #name: [f64; #n],),
                }
            })
            .collect()
    }
}

/// `` `a`, `b`, `c` `` for a doc line, or "none".
fn name_list(names: &[String]) -> String {
    if names.is_empty() {
        return "none".into();
    }
    names.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(", ")
}

/// A data struct (`Params`, `State`, `Inputs`) with array conversions.
#[allow(clippy::too_many_arguments)]
fn data_struct(
    rt: &TokenStream,
    vis: &syn::Visibility,
    name: &syn::Ident,
    doc: &str,
    field_docs: &[&str],
    groups: &[Group],
    names: &[String],
    default: bool,
) -> TokenStream {
    let n: usize = groups.iter().map(|g| g.len()).sum();
    let fields: TokenStream = groups.iter().zip(field_docs).map(|(g, what)| g.struct_fields(what)).collect();
    let mut parts = Vec::new();
    for g in groups {
        for f in g.fields {
            let fname = &f.name;
            match f.len {
                None => parts.push(quote!(self.#fname)),
                Some(m) => parts.extend((0..m).map(|i| quote!(self.#fname[#i]))),
            }
        }
    }
    let mut offset = 0usize;
    let mut from_fields = Vec::new();
    for g in groups {
        for f in g.fields {
            let fname = &f.name;
            match f.len {
                None => {
                    from_fields.push(quote!(#fname: a[#offset]));
                    offset += 1;
                }
                Some(m) => {
                    let idx: Vec<usize> = (offset..offset + m).collect();
                    from_fields.push(quote!(#fname: [#(a[#idx]),*]));
                    offset += m;
                }
            }
        }
    }
    let names_lit = names.iter().map(|s| s.as_str());
    let len_doc = format!(" The number of values: {n}.");
    let names_doc = format!(" The values' names in array order (`to_array`, `from_array`): {}.", name_list(names));
    let derive_default = if default { quote!(, Default) } else { TokenStream::new() };
    quote! {
        #[doc = #doc]
        #[derive(Clone, Copy, Debug, PartialEq #derive_default)]
        #[allow(non_snake_case)]
        #vis struct #name {
            #fields
        }

        #[allow(non_snake_case, clippy::all)]
        impl #name {
            #[doc = #len_doc]
            pub const LEN: usize = #n;
            #[doc = #names_doc]
            pub const NAMES: [&'static str; #n] = [#(#names_lit),*];

            /// The values in the order of `NAMES`.
            pub fn to_array(&self) -> [f64; #n] {
                [#(#parts),*]
            }

            /// From values in the order of `NAMES`.
            pub fn from_array(a: &[f64; #n]) -> Self {
                Self { #(#from_fields),* }
            }

            /// The values as another scalar type (`f32` for a controller
            /// without a double-precision FPU), for the generic functions.
            pub fn to_scalars<S: #rt::__private::Real>(&self) -> [S; #n] {
                let a = self.to_array();
                let mut out = [S::ZERO; #n];
                let mut i = 0;
                while i < #n {
                    out[i] = S::from_f64(a[i]);
                    i += 1;
                }
                out
            }

            /// From values of another scalar type.
            pub fn from_scalars<S: #rt::__private::Real>(a: &[S; #n]) -> Self {
                let mut v = [0.0; #n];
                let mut i = 0;
                while i < #n {
                    v[i] = a[i].to_f64();
                    i += 1;
                }
                Self::from_array(&v)
            }
        }

        impl ::core::convert::From<#name> for [f64; #n] {
            fn from(v: #name) -> [f64; #n] {
                v.to_array()
            }
        }

        impl ::core::convert::From<[f64; #n]> for #name {
            fn from(a: [f64; #n]) -> #name {
                #name::from_array(&a)
            }
        }

    }
}

/// Warnings for a model that is legal but probably wrong: a declared
/// constant or specified input that appears in no equation and no output.
/// Stable proc macros cannot emit warnings, so each is the use of a
/// deprecated item at the declaration's span: rustc reports it as a warning
/// there, with the note as its text (`#[allow(deprecated)]` silences it).
fn unused_warnings(v: &Validated, roots: &[&[Id]]) -> TokenStream {
    let arena = &v.mech.arena;
    let all: Vec<Id> = roots.iter().flat_map(|r| r.iter().copied()).collect();
    let mut used = crate::sym::SymSet::default();
    for id in all {
        used.union_with(arena.free(id));
    }
    let mut out = TokenStream::new();
    let groups = [("constant", &v.meta.constants), ("specified input", &v.meta.specified)];
    for (what, fields) in groups {
        for f in fields.iter() {
            if f.syms.iter().any(|s| used.contains(*s)) {
                continue;
            }
            let note =
                format!("rudy: the {what} `{}` is declared but appears in no equation of motion and no output", f.name);
            let item = format_ident!("unused_{}", f.name);
            let at = quote::quote_spanned!(f.name.span()=> #item);
            out.extend(quote! {
                const _: () = {
                    #[deprecated(note = #note)]
                    #[allow(non_upper_case_globals)]
                    const #item: () = ();
                    #at
                };
            });
        }
    }
    out
}

/// What a failed expansion still defines: the model's type and its data
/// structs with the declared fields, so that the user's code that uses them
/// does not add errors of its own to the real ones.
pub fn stub(ast: &ModelAst, meta: Option<&crate::validate::Meta>) -> TokenStream {
    let (vis, name) = (&ast.vis, &ast.name);
    let mut out = quote!(#vis struct #name;);
    let Some(meta) = meta else { return out };
    let fields = |groups: &[(&[Field], &str)]| -> TokenStream {
        groups.iter().map(|(g, what)| Group { fields: g }.struct_fields(what)).collect()
    };
    let params = format_ident!("{}Constants", name);
    let state = format_ident!("{}State", name);
    let inputs = format_ident!("{}Specifieds", name);
    let (pf, sf, rf) = (
        fields(&[(&meta.constants, "Constant")]),
        fields(&[(&meta.coordinates, "Generalized coordinate"), (&meta.speeds, "Generalized speed")]),
        fields(&[(&meta.specified, "Specified input")]),
    );
    out.extend(quote! {
        #[allow(non_snake_case, dead_code)]
        #vis struct #params { #pf }
        #[allow(non_snake_case, dead_code)]
        #vis struct #state { #sf }
        #[allow(non_snake_case, dead_code)]
        #vis struct #inputs { #rf }
    });
    out
}

/// The model's items; an error when a constant part of the equations is
/// not a finite number.
/// `(tokens)`, moving the tokens into the group rather than copying them.
fn parenthesized(tokens: TokenStream) -> TokenStream {
    proc_macro2::TokenTree::Group(proc_macro2::Group::new(proc_macro2::Delimiter::Parenthesis, tokens)).into()
}

/// A program assigning each nonzero entry of `rows` to `target[i][k]`.
fn prog_of_matrix(em: &Emitter, rows: &[Vec<Id>], target: &str) -> (TokenStream, TokenStream) {
    let roots: Vec<Id> = rows.iter().flatten().copied().collect();
    let prog = em.program(&roots);
    let target = format_ident!("{}", target);
    let mut assigns = TokenStream::new();
    for (i, row) in rows.iter().enumerate() {
        for (k, e) in row.iter().enumerate() {
            if !em.arena.borrow().is_zero(*e) {
                let t = &prog.roots[e];
                assigns.extend(quote!(#target[#i][#k] = #t;));
            }
        }
    }
    (prog.body, assigns)
}

pub fn emit(
    ast: &ModelAst,
    v: &Validated,
    eqs: &Equations,
    solved: &SymbolicSolve,
    jac: Option<&Jacobian>,
    poses: &[[Id; 12]],
) -> Result<TokenStream, String> {
    let rt = &ast.krate;
    let m = &v.mech;
    let arena = &m.arena;
    let vis = &ast.vis;
    let name = &ast.name;
    let attrs = &ast.attrs;
    let params_name = format_ident!("{}Constants", name);
    let state_name = format_ident!("{}State", name);
    let inputs_name = format_ident!("{}Specifieds", name);

    let coords = Group { fields: &v.meta.coordinates };
    let speeds = Group { fields: &v.meta.speeds };
    let consts = Group { fields: &v.meta.constants };
    let inputs = Group { fields: &v.meta.specified };
    let (nq, nu_all, np, nr) = (coords.len(), speeds.len(), consts.len(), inputs.len());
    let nx = nq + nu_all;
    // The mass matrix's size: the independent speeds.
    let nu = eqs.forcing.len();
    // The state slot of each independent speed, and of each dependent one.
    let slots: Vec<usize> = eqs.independent.iter().map(|&i| nq + i).collect();
    let dep_slots: Vec<usize> = eqs.dependent_rates.iter().map(|&(d, _)| nq + d).collect();
    let nd = dep_slots.len();
    let state_names_all = [coords.names(arena), speeds.names(arena)].concat();

    let mut sources = HashMap::default();
    for (i, s) in m.coordinates.iter().enumerate() {
        sources.insert(*s, Source::State(i));
    }
    for (i, s) in m.speeds.iter().enumerate() {
        sources.insert(*s, Source::State(nq + i));
    }
    for (i, s) in m.constants.iter().enumerate() {
        sources.insert(*s, Source::Param(i));
    }
    for (i, s) in m.specified.iter().enumerate() {
        sources.insert(*s, Source::Input(i));
    }
    for (i, &k) in eqs.independent.iter().enumerate() {
        sources.insert(m.speed_rates[k], Source::Accel(i));
    }
    for (i, &s) in jac.iter().flat_map(|j| &j.multipliers).enumerate() {
        sources.insert(s, Source::Multiplier(i));
    }
    for (s, k) in m.symbols.iter().enumerate() {
        if let Some(SymbolKind::Time) = k {
            sources.insert(SymId(s as u32), Source::Time);
        }
    }
    let em = Emitter {
        arena: std::cell::RefCell::new(arena.clone()),
        optimize: std::env::var_os("RUDY_NO_OPTIMIZE").is_none(),
        sources,
        non_finite: std::cell::Cell::new(None),
        constants: Default::default(),
    };

    // One program for q', M (upper triangle) and f: they share most of their
    // subexpressions.
    let mut roots: Vec<Id> = eqs.qdot.clone();
    for r in 0..nu {
        for s in r..nu {
            roots.push(eqs.mass_matrix[r][s]);
        }
    }
    roots.extend(eqs.forcing.iter().copied());
    let prog = em.program(&roots);
    let mut assigns = TokenStream::new();
    for (i, q) in eqs.qdot.iter().enumerate() {
        let e = &prog.roots[q];
        assigns.extend(quote!(qd[#i] = #e;));
    }
    let diagonal = (0..nu).all(|r| (0..nu).all(|s| r == s || arena.is_zero(eqs.mass_matrix[r][s])));
    for r in 0..nu {
        for s in r..nu {
            let e = &prog.roots[&eqs.mass_matrix[r][s]];
            if arena.is_zero(eqs.mass_matrix[r][s]) {
                continue;
            }
            assigns.extend(quote!(mm[#r][#s] = #e;));
            if r != s {
                assigns.extend(quote!(mm[#s][#r] = mm[#r][#s];));
            }
        }
    }
    for (i, f) in eqs.forcing.iter().enumerate() {
        let e = &prog.roots[f];
        assigns.extend(quote!(f[#i] = #e;));
    }
    // rhs as one program: q', the solved u' and the LDL^T pivots.
    let symbolic_solve = nu <= SYMBOLIC_SOLVE_MAX || nd > 0 || eqs.accelerations.is_some();
    let rhs_roots: Vec<Id> = if !symbolic_solve {
        Vec::new()
    } else {
        eqs.qdot
            .iter()
            .chain(solved.solution.iter())
            .chain(solved.pivots.iter())
            .chain(solved.dependent_rates.iter())
            .copied()
            .collect()
    };
    let rhs_prog = em.program(&rhs_roots);
    let rhs_body = &rhs_prog.body;
    let rhs_ops = rhs_prog.ops;
    let rhs_ops_total = if symbolic_solve && eqs.numeric.is_none() { rhs_ops } else { prog.ops };
    let mut rhs_assigns = TokenStream::new();
    let all_slots: Vec<usize> = (0..nq).chain(slots.iter().copied()).chain(dep_slots.iter().copied()).collect();
    let rhs_values: Vec<Id> =
        eqs.qdot.iter().chain(solved.solution.iter()).chain(solved.dependent_rates.iter()).copied().collect();
    for (slot, e) in all_slots.iter().zip(&rhs_values).filter(|_| symbolic_solve) {
        let t = &rhs_prog.roots[e];
        rhs_assigns.extend(quote!(dx[#slot] = #t;));
    }
    for (j, e) in solved.pivots.iter().enumerate().filter(|_| symbolic_solve) {
        let t = &rhs_prog.roots[e];
        rhs_assigns.extend(quote!(piv[#j] = #t;));
    }

    // The Jacobian's own program.
    let (jac_body, jac_assigns, jac_ops) = match jac {
        Some(j) => {
            let parts = [
                ("jq", &j.kinematic),
                ("jd", &j.dynamic),
                ("ja", &j.acceleration),
                ("bq", &j.input_kinematic),
                ("bd", &j.input_dynamic),
                ("ba", &j.input_acceleration),
            ];
            let roots: Vec<Id> = parts.iter().flat_map(|(_, rows)| rows.iter().flatten()).copied().collect();
            let prog = em.program(&roots);
            let mut assigns = TokenStream::new();
            for (target, rows) in parts {
                let target = format_ident!("{}", target);
                for (i, row) in rows.iter().enumerate() {
                    for (k, e) in row.iter().enumerate() {
                        if !arena.is_zero(*e) {
                            let t = &prog.roots[e];
                            assigns.extend(quote!(#target[#i][#k] = #t;));
                        }
                    }
                }
            }
            (prog.body, assigns, prog.ops)
        }
        None => (TokenStream::new(), TokenStream::new(), 0),
    };
    // Constraints: the dependent rates from numeric independent rates, the
    // dependent speeds, the residuals and Newton's Jacobian.
    let prog_of = |roots: &[Id], target: &str| -> (TokenStream, TokenStream) {
        let prog = em.program(roots);
        let out = format_ident!("{}", target);
        let assigns: TokenStream = roots
            .iter()
            .enumerate()
            .map(|(i, e)| {
                let t = &prog.roots[e];
                quote!(#out[#i] = #t;)
            })
            .collect();
        (prog.body, assigns)
    };
    let dep_rate_roots: Vec<Id> = eqs.dependent_rates.iter().map(|&(_, e)| e).collect();
    let (dr_body, dr_assigns) = prog_of(&dep_rate_roots, "out");
    let nds = eqs.dependent_speeds.len();
    let ds_idx: Vec<usize> = (0..nds).collect();
    let ds_slots: Vec<usize> = eqs.dependent_speeds.iter().map(|&(d, _)| nq + d).collect();
    let (ncc, nvc) = (eqs.configuration_residuals.len(), eqs.velocity_residuals.len());
    let (vr_body, vr_assigns) = prog_of(&eqs.velocity_residuals, "out");
    let cj_roots: Vec<Id> =
        eqs.configuration_residuals.iter().chain(eqs.configuration_jacobian.iter().flatten()).copied().collect();
    let cj_prog = em.program(&cj_roots);
    let cj_body = &cj_prog.body;
    let mut cj_assigns = TokenStream::new();
    for (i, e) in eqs.configuration_residuals.iter().enumerate() {
        let t = &cj_prog.roots[e];
        cj_assigns.extend(quote!(g[#i] = #t;));
    }
    for (i, row) in eqs.configuration_jacobian.iter().enumerate() {
        for (k, e) in row.iter().enumerate() {
            let t = &cj_prog.roots[e];
            cj_assigns.extend(quote!(jg[#i][#k] = #t;));
        }
    }
    let qdep_slots: Vec<usize> = eqs.dependent_coordinates.clone();
    // The velocity constraints' matrix, for the dependent speeds.
    let bm_roots: Vec<Id> = eqs.constraint_matrix.iter().flatten().copied().collect();
    let bm_prog = em.program(&bm_roots);
    let bm_body = &bm_prog.body;
    let mut bm_assigns = TokenStream::new();
    for (i, row) in eqs.constraint_matrix.iter().enumerate() {
        for (j, e) in row.iter().enumerate() {
            if !arena.is_zero(*e) {
                let t = &bm_prog.roots[e];
                bm_assigns.extend(quote!(b[#i][#j] = #t;));
            }
        }
    }
    let nbm = eqs.constraint_matrix.len();
    let dep_speed_pos: Vec<usize> = eqs.dependent_speeds.iter().map(|(d, _)| *d).collect();
    let ind_speed_pos: Vec<usize> = (0..nu_all).filter(|i| !dep_speed_pos.contains(i)).collect();
    let dep_q_idx: Vec<usize> = (0..qdep_slots.len()).collect();
    let constraint_fns = quote! {
        #[doc(hidden)]
        #[inline]
        pub fn __dependent_rates<S: #rt::__private::Real>(t: S, x: &[S; #nx], r: &[S; #nr], p: &[S; #np], ud: &[S; #nu], out: &mut [S; #nd]) {
            #dr_body
            #dr_assigns
        }

        #[doc(hidden)]
        #[inline]
        pub fn __velocity_matrix<S: #rt::__private::Real>(t: S, x: &[S; #nx], r: &[S; #nr], p: &[S; #np], b: &mut [[S; #nu_all]; #nbm]) {
            #bm_body
            #bm_assigns
        }

        #[doc(hidden)]
        #[inline]
        pub fn __configuration<S: #rt::__private::Real>(t: S, x: &[S; #nx], r: &[S; #nr], p: &[S; #np], g: &mut [S; #ncc], jg: &mut [[S; #ncc]; #ncc]) {
            #cj_body
            #cj_assigns
        }

        /// Residuals of the configuration constraints at `x` (zero on the
        /// constraint manifold).
        pub fn configuration_residuals(x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> [f64; #ncc] {
            let (r, p) = (specifieds, constants);
            let mut g = [0.0; #ncc];
            let mut jg = [[0.0; #ncc]; #ncc];
            Self::__configuration(0.0, x, &r.to_array(), &p.to_array(), &mut g, &mut jg);
            g
        }

        /// Residuals of the velocity constraints at `x`, with the dependent
        /// speeds as they are in `x`.
        pub fn velocity_residuals(x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> [f64; #nvc] {
            let (r, p) = (specifieds, constants);
            let mut out = [0.0; #nvc];
            Self::__velocity_residuals(0.0, x, &r.to_array(), &p.to_array(), &mut out);
            out
        }

        #[doc(hidden)]
        #[inline]
        pub fn __velocity_residuals<S: #rt::__private::Real>(t: S, x: &[S; #nx], r: &[S; #nr], p: &[S; #np], out: &mut [S; #nvc]) {
            #vr_body
            #vr_assigns
        }

        /// Completes a state whose independent coordinates and speeds are
        /// set: the dependent coordinates by Newton's method on the
        /// configuration constraints (starting from the values in `x`, at
        /// most 50 iterations), then the dependent speeds from the velocity
        /// constraints. An error when Newton does not converge.
        pub fn complete_state(x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> ::core::result::Result<[f64; #nx], #rt::__private::NotConverged> {
            let (r, p) = (specifieds, constants);
            let mut x = *x;
            let (ra, pa) = (r.to_array(), p.to_array());
            let mut converged = #ncc == 0;
            let mut residual = 0.0;
            let mut iterations = 0;
            while !converged && iterations < 50 {
                let mut g = [0.0; #ncc];
                let mut jg = [[0.0; #ncc]; #ncc];
                Self::__configuration(0.0, &x, &ra, &pa, &mut g, &mut jg);
                residual = g.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
                if residual <= 1e-14 {
                    converged = true;
                    break;
                }
                let step = match #rt::__private::linalg::lu_solve(jg, g) {
                    Ok(s) => s,
                    Err(_) => break,
                };
                #( x[#qdep_slots] -= step[#dep_q_idx]; )*
                iterations += 1;
            }
            if !converged || !residual.is_finite() {
                return Err(#rt::__private::NotConverged { iterations, residual });
            }
            // The dependent speeds from B_d u_d = -B_i u_i, solved numerically.
            let mut b = [[0.0; #nu_all]; #nbm];
            Self::__velocity_matrix(0.0, &x, &ra, &pa, &mut b);
            let mut bd = [[0.0; #nds]; #nds];
            let mut rhs = [0.0; #nds];
            for i in 0..#nds {
                let dep: [usize; #nds] = [#(#dep_speed_pos),*];
                let ind: [usize; #nu_all - #nds] = [#(#ind_speed_pos),*];
                for j in 0..#nds {
                    bd[i][j] = b[i][dep[j]];
                }
                for &k in ind.iter() {
                    rhs[i] -= b[i][k] * x[#nq + k];
                }
            }
            let speeds = match #rt::__private::linalg::lu_solve(bd, rhs) {
                Ok(s) => s,
                // The velocity constraints do not fix the dependent speeds here.
                Err(_) => return Err(#rt::__private::NotConverged { iterations, residual: f64::NAN }),
            };
            #( x[#ds_slots] = speeds[#ds_idx]; )*
            Ok(x)
        }
    };

    let n_dep = nds + qdep_slots.len();
    let project_fn = if n_dep > 0 {
        quote! {
            const N_DEPENDENT: usize = #n_dep;

            fn complete_state(&self, x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> ::core::result::Result<[f64; #nx], #rt::__private::NotConverged> {
                #name::complete_state(x, specifieds, constants)
            }
        }
    } else {
        TokenStream::new()
    };

    // The outputs' program.
    let out_roots: Vec<Id> = m.outputs.iter().map(|(_, x)| *x).collect();
    let no = out_roots.len();
    let out_prog = em.program(&out_roots);
    let out_body = &out_prog.body;
    let out_assigns: TokenStream = out_roots
        .iter()
        .enumerate()
        .map(|(i, e)| {
            let t = &out_prog.roots[e];
            quote!(out[#i] = #t;)
        })
        .collect();
    let output_names: Vec<&str> = m.outputs.iter().map(|(n, _)| n.as_str()).collect();

    // Visuals: each shape's pose (column-major 3x4) and its dimensions.
    let nv = poses.len();
    let pose_rows: Vec<Vec<Id>> = poses.iter().map(|p| p.to_vec()).collect();
    let (pose_body, pose_assigns) = prog_of_matrix(&em, &pose_rows, "out");
    let dim_rows: Vec<Vec<Id>> = m.visuals.iter().map(|v| v.dimensions.clone()).collect();
    let (dim_body, dim_assigns) = prog_of_matrix(&em, &dim_rows, "out");
    let vis_info = m.visuals.iter().map(|v| {
        let (name, shape, color, material) = (&v.name, &v.shape, &v.color, &v.material);
        let path = v.path.iter().map(|p| {
            let [x, y, z] = p.map(proc_macro2::Literal::f64_suffixed);
            quote!([#x, #y, #z])
        });
        quote!(#rt::__private::VisualInfo { name: #name, shape: #shape, color: #color, material: #material, path: &[#(#path),*] })
    });
    let visual_fns = quote! {
        /// The shapes of `visuals { .. }`, in order.
        pub const VISUALS: [#rt::__private::VisualInfo; #nv] = [#(#vis_info),*];

        #[doc(hidden)]
        #[inline]
        pub fn __visual_poses<S: #rt::__private::Real>(t: S, x: &[S; #nx], r: &[S; #nr], p: &[S; #np], out: &mut [[S; 12]; #nv]) {
            #pose_body
            #pose_assigns
        }

        /// Every visual's 4x4 transform (column-major, as `glam::Mat4`
        /// takes it) at state `x`: its frame's axes in the Newtonian frame
        /// and its point's position from the scene's origin. Allocation-free.
        pub fn visual_transforms(x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> [[f32; 16]; #nv] {
            let (r, p) = (specifieds, constants);
            let mut poses = [[0.0; 12]; #nv];
            Self::__visual_poses(0.0, x, &r.to_array(), &p.to_array(), &mut poses);
            let mut out = [[0.0f32; 16]; #nv];
            let mut k = 0;
            while k < #nv {
                let mut c = 0;
                while c < 4 {
                    let mut i = 0;
                    while i < 3 {
                        out[k][4 * c + i] = poses[k][3 * c + i] as f32;
                        i += 1;
                    }
                    c += 1;
                }
                out[k][15] = 1.0;
                k += 1;
            }
            out
        }

        /// Every visual's dimensions in PyDy's order (`Box`: width,
        /// height, depth; `Cylinder`, `Cone`: length, radius; `Plane`:
        /// length, width; `Torus`, `TorusKnot`: radius, tube radius; the
        /// rest: the one size), zero past a shape's count.
        pub fn visual_dimensions(constants: &#params_name) -> [[f64; 3]; #nv] {
            let p = constants;
            let mut out = [[0.0; 3]; #nv];
            Self::__visual_dimensions(0.0, &[0.0; #nx], &[0.0; #nr], &p.to_array(), &mut out);
            out
        }

        #[doc(hidden)]
        #[inline]
        pub fn __visual_dimensions<S: #rt::__private::Real>(t: S, x: &[S; #nx], r: &[S; #nr], p: &[S; #np], out: &mut [[S; 3]; #nv]) {
            #dim_body
            #dim_assigns
        }
    };
    let lints = unused_warnings(v, &[&roots, &out_roots]);
    if let Some(x) = em.non_finite.get() {
        return Err(format!(
            "a constant part of the equations of motion evaluates to {x} (for example `sqrt(-1.0)`, `ln(0.0)` or `1.0 / 0.0`)"
        ));
    }
    let body = &prog.body;
    let ops = prog.ops;

    let idx_all: Vec<usize> = (0..nu).collect();
    let dep_idx: Vec<usize> = (0..nd).collect();

    let jacobian_fns = if let Some(j) = jac {
        let nlam = j.multipliers.len();
        let accel = if nlam > 0 {
            let dep = &dep_speed_pos;
            let ind = &ind_speed_pos;
            let ni = ind.len();
            quote! {
                let mut cb = [[0.0; #nu_all]; #nlam];
                let mut cbu = [0.0; #nlam];
                Self::__constraint_matrices(t, x, &ra, &pa, &mut cb, &mut cbu);
                const IND: [usize; #ni] = [#(#ind),*];
                const DEP: [usize; #nlam] = [#(#dep),*];
                let solver = #rt::__private::linalg::ConstrainedSolver::new(&mm, &cb, &IND, &DEP)?;
                let ud = solver.solve(&mm, &f, &cbu);
                let lam = solver.multipliers(&mm, &f, &ud);
            }
        } else if diagonal {
            let idx: Vec<usize> = (0..nu).collect();
            quote! {
                let mut ud = [0.0; #nu];
                #(
                    if mm[#idx][#idx] == 0.0 || !mm[#idx][#idx].is_finite() {
                        return Err(#rt::__private::SingularMatrix { column: #idx });
                    }
                    ud[#idx] = f[#idx] / mm[#idx][#idx];
                )*
                let lam = [0.0; 0];
            }
        } else {
            quote! {
                let ud = #rt::__private::linalg::solve_symmetric(mm, f)?;
                let lam = [0.0; 0];
            }
        };
        let solve_columns = if nlam > 0 {
            quote! {
                let jd = solver.solve_columns(&mm, &jd, &ja);
                let bd = solver.solve_columns(&mm, &bd, &ba);
            }
        } else {
            quote! {
                let jd = #rt::__private::linalg::solve_symmetric_columns(mm, jd)?;
                let bd = #rt::__private::linalg::solve_symmetric_columns(mm, bd)?;
            }
        };
        // The reduction to the independent states, where there are
        // dependent ones.
        let dep_states: Vec<usize> = qdep_slots.iter().chain(&ds_slots).copied().collect();
        let ind_states: Vec<usize> = (0..nx).filter(|i| !dep_states.contains(i)).collect();
        let nxi = ind_states.len();
        let nc = j.manifold.len();
        let ind_names: Vec<&str> = ind_states.iter().map(|&i| state_names_all[i].as_str()).collect();
        let reduced = if dep_states.is_empty() {
            quote! {
                /// The linear model `x' = A x + B r` about the operating
                /// point `(x, r)`, from the exact symbolic Jacobians (the
                /// same as [`Self::linearize_all_states`] for a model without
                /// constraints).
                pub fn linearize(x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> ::core::result::Result<(#rt::__private::nalgebra::SMatrix<f64, #nx, #nx>, #rt::__private::nalgebra::SMatrix<f64, #nx, #nr>), #rt::__private::SingularMatrix> {
                    let (r, p) = (specifieds, constants);
                    Self::linearize_all_states(x, r, p)
                }
            }
        } else if nc == dep_states.len() {
            let (mb, ma) = prog_of_matrix(&em, &j.manifold, "phi");
            quote! {
                #[doc(hidden)]
                #[inline]
                pub fn __manifold_jacobian<S: #rt::__private::Real>(t: S, x: &[S; #nx], r: &[S; #nr], p: &[S; #np], phi: &mut [[S; #nx]; #nc]) {
                    #mb
                    #ma
                }

                /// The linear model `x_i' = A x_i + B r` in the independent
                /// states ([`Self::INDEPENDENT_STATE_NAMES`]) about the
                /// operating point `(x, r)`, which should satisfy the
                /// constraints ([`Self::complete_state`]). The dependent
                /// coordinates and speeds are eliminated with the
                /// constraints' Jacobians (as SymPy's `Linearizer` does):
                /// `A = S A_full T`, with `T` a basis of the constraint
                /// manifold's tangent space and `S` the independent rows.
                pub fn linearize(x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> ::core::result::Result<(#rt::__private::nalgebra::SMatrix<f64, #nxi, #nxi>, #rt::__private::nalgebra::SMatrix<f64, #nxi, #nr>), #rt::__private::SingularMatrix> {
                    let (r, p) = (specifieds, constants);
                    const IND: [usize; #nxi] = [#(#ind_states),*];
                    const DEP: [usize; #nc] = [#(#dep_states),*];
                    let (a, b) = Self::__jacobians(0.0, x, r, p)?;
                    let mut phi = [[0.0; #nx]; #nc];
                    Self::__manifold_jacobian(0.0, x, &r.to_array(), &p.to_array(), &mut phi);
                    let basis = #rt::__private::linalg::tangent_basis(&phi, &IND, &DEP)?;
                    Ok((
                        #rt::__private::nalgebra::SMatrix::<f64, #nxi, #nxi>::from_fn(|i, k| {
                            (0..#nx).map(|j| a[IND[i]][j] * basis[j][k]).sum()
                        }),
                        #rt::__private::nalgebra::SMatrix::<f64, #nxi, #nr>::from_fn(|i, k| b[IND[i]][k]),
                    ))
                }
            }
        } else {
            TokenStream::new()
        };
        quote! {
            /// The parts of the Jacobian the macro derives symbolically:
            /// `dq'/dx`, `df/dx - (dM/dx) u'` (with the constraint forces'
            /// part `d(B^T lambda)/dx` when constrained) and the
            /// acceleration constraints' `dB/dx u' + d(B' u)/dx`, and the
            /// same with respect to the inputs (generic over the scalar
            /// type).
            #[doc(hidden)]
            #[inline]
            pub fn __jacobian<S: #rt::__private::Real>(
                t: S,
                x: &[S; #nx],
                r: &[S; #nr],
                p: &[S; #np],
                ud: &[S; #nu],
                lam: &[S; #nlam],
                jq: &mut [[S; #nx]; #nq],
                jd: &mut [[S; #nx]; #nu],
                ja: &mut [[S; #nx]; #nlam],
                bq: &mut [[S; #nr]; #nq],
                bd: &mut [[S; #nr]; #nu],
                ba: &mut [[S; #nr]; #nlam],
            ) {
                #jac_body
                #jac_assigns
            }

            /// Exact Jacobian of [`Self::rhs`] with respect to the state
            /// (row `i`: the derivatives of `x'_i`), from symbolic
            /// derivatives; an error where the mass matrix is singular.
            #[inline]
            pub fn jacobian(t: f64, x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> ::core::result::Result<[[f64; #nx]; #nx], #rt::__private::SingularMatrix> {
                let (r, p) = (specifieds, constants);
                Ok(Self::__jacobians(t, x, r, p)?.0)
            }

            /// The Jacobians of [`Self::rhs`] with respect to the state and
            /// to the specified inputs.
            #[inline]
            pub fn __jacobians(t: f64, x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> ::core::result::Result<([[f64; #nx]; #nx], [[f64; #nr]; #nx]), #rt::__private::SingularMatrix> {
                let (r, p) = (specifieds, constants);
                let (ra, pa) = (r.to_array(), p.to_array());
                let (_, mm, f) = Self::__eval_f64(t, x, r, p);
                #accel
                let mut jq = [[0.0; #nx]; #nq];
                let mut jd = [[0.0; #nx]; #nu];
                let mut ja = [[0.0; #nx]; #nlam];
                let mut bq = [[0.0; #nr]; #nq];
                let mut bd = [[0.0; #nr]; #nu];
                let mut ba = [[0.0; #nr]; #nlam];
                Self::__jacobian(t, x, &ra, &pa, &ud, &lam, &mut jq, &mut jd, &mut ja, &mut bq, &mut bd, &mut ba);
                #solve_columns
                let mut j = [[0.0; #nx]; #nx];
                let mut b = [[0.0; #nr]; #nx];
                let mut i = 0;
                while i < #nq {
                    j[i] = jq[i];
                    b[i] = bq[i];
                    i += 1;
                }
                let mut i = 0;
                while i < #nu {
                    j[#nq + i] = jd[i];
                    b[#nq + i] = bd[i];
                    i += 1;
                }
                Ok((j, b))
            }

            /// The linear model `x' = A x + B r` in the full state about the
            /// operating point `(x, r)`, from the exact symbolic Jacobians.
            pub fn linearize_all_states(x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> ::core::result::Result<(#rt::__private::nalgebra::SMatrix<f64, #nx, #nx>, #rt::__private::nalgebra::SMatrix<f64, #nx, #nr>), #rt::__private::SingularMatrix> {
                let (r, p) = (specifieds, constants);
                let (a, b) = Self::__jacobians(0.0, x, r, p)?;
                Ok((
                    #rt::__private::nalgebra::SMatrix::<f64, #nx, #nx>::from_fn(|i, j| a[i][j]),
                    #rt::__private::nalgebra::SMatrix::<f64, #nx, #nr>::from_fn(|i, j| b[i][j]),
                ))
            }

            /// The states [`Self::linearize`] is expressed in: all but the
            /// dependent coordinates and speeds.
            pub const INDEPENDENT_STATE_NAMES: [&'static str; #nxi] = [#(#ind_names),*];

            #reduced
        }
    } else {
        TokenStream::new()
    };
    let jacobian_trait_fn = if jac.is_some() {
        quote! {
            #[inline]
            fn jacobian(&self, t: f64, x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name, jac: &mut [[f64; #nx]; #nx]) -> ::core::result::Result<bool, #rt::__private::SingularMatrix> {
                *jac = #name::jacobian(t, x, specifieds, constants)?;
                Ok(true)
            }
        }
    } else {
        TokenStream::new()
    };
    let state_names = [coords.names(arena), speeds.names(arena)].concat();
    let coord_names = coords.names(arena);
    let speed_names = speeds.names(arena);
    let const_names = consts.names(arena);
    let input_names = inputs.names(arena);
    let params_struct = data_struct(
        rt,
        vis,
        &params_name,
        &format!(" Constants of [`{name}`]: every one must be given (no defaults)."),
        &["Constant"],
        &[Group { fields: &v.meta.constants }],
        &const_names,
        false,
    );
    let state_struct = data_struct(
        rt,
        vis,
        &state_name,
        &format!(" State of [`{name}`]: the coordinates, then the speeds."),
        &["Generalized coordinate", "Generalized speed"],
        &[Group { fields: &v.meta.coordinates }, Group { fields: &v.meta.speeds }],
        &state_names,
        false,
    );
    let inputs_struct = data_struct(
        rt,
        vis,
        &inputs_name,
        &format!(" Specified inputs of [`{name}`] at one instant (`Default`: all zero, as PyDy's)."),
        &["Specified input"],
        &[Group { fields: &v.meta.specified }],
        &input_names,
        true,
    );
    let state_list = state_names.join(", ");
    let summary = format!(
        " States: [{state_list}]. Generated by `model!`: {nq} coordinates, {nu_all} speeds, {np} constants, {nr} specified inputs; {ops} operations for the mass matrix, forcing and kinematics."
    );
    let c_names = coord_names.iter().map(|s| s.as_str());
    let s_names = speed_names.iter().map(|s| s.as_str());
    let dependent_coordinates: Vec<String> =
        eqs.dependent_coordinates.iter().map(|&k| coord_names[k].clone()).collect();
    let dependent_speeds: Vec<String> = eqs.dependent_speeds.iter().map(|&(d, _)| speed_names[d].clone()).collect();
    let independent_speeds: Vec<String> =
        speed_names.iter().filter(|n| !dependent_speeds.contains(n)).cloned().collect();
    let dependent_note = |names: &[String]| {
        if names.is_empty() {
            String::new()
        } else {
            format!(" (dependent: {})", name_list(names))
        }
    };
    let doc_nq = format!(" Generalized coordinates: {nq}{}.", dependent_note(&dependent_coordinates));
    let doc_nu_all = format!(" Generalized speeds: {nu_all}{}.", dependent_note(&dependent_speeds));
    let doc_nu = format!(
        " Speeds not fixed by velocity constraints (degrees of freedom of motion): {nu}, {}.",
        name_list(&independent_speeds)
    );
    let doc_nx = format!(" States, coordinates then speeds: {nx}.");
    let doc_np = format!(" Constants: {np}.");
    let doc_nr = format!(" Specified inputs: {nr}.");
    let doc_coordinate_names =
        format!(" The generalized coordinates, in declaration order: {}.", name_list(&coord_names));
    let doc_speed_names = format!(" The generalized speeds, in declaration order: {}.", name_list(&speed_names));
    let doc_state_names = format!(
        " The state vector's order, coordinates then speeds (PyDy's `System.states`): {}.",
        name_list(&state_names)
    );
    let doc_constant_names =
        format!(" The constants in declaration order ([`{params_name}::to_array`]): {}.", name_list(&const_names));
    let doc_specified_names = format!(
        " The specified inputs in declaration order ([`{inputs_name}::to_array`]): {}.",
        name_list(&input_names)
    );

    let rhs_symbolic = quote! {
            /// `x' = [q', u']` as one straight-line program (generic over the
            /// scalar type), with `u'` from a symbolic LDL^T solve of the mass
            /// matrix, and that solve's pivots.
            #[doc(hidden)]
            #[inline]
            pub fn __rhs<S: #rt::__private::Real>(
                t: S,
                x: &[S; #nx],
                r: &[S; #nr],
                p: &[S; #np],
                dx: &mut [S; #nx],
                piv: &mut [S; #nu],
            ) {
                #rhs_body
                #rhs_assigns
            }

            /// State derivative `x' = [q', M^-1 f]`. Allocation-free; an
            /// error if the mass matrix is singular at `x`.
            #[inline]
            pub fn rhs(t: f64, x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> ::core::result::Result<[f64; #nx], #rt::__private::SingularMatrix> {
                let (r, p) = (specifieds, constants);
                let mut dx = [0.0; #nx];
                let mut piv = [0.0; #nu];
                Self::__rhs(t, x, &r.to_array(), &p.to_array(), &mut dx, &mut piv);
                let mut j = 0;
                while j < #nu {
                    // A vanishing pivot: a pivoting solve decides whether the
                    // matrix is singular.
                    if piv[j] == 0.0 || !piv[j].is_finite() {
                        return Self::rhs_pivoting(t, x, r, p);
                    }
                    j += 1;
                }
                Ok(dx)
            }

            /// `rhs` through the numeric mass matrix and a pivoting solve.
            pub fn rhs_pivoting(t: f64, x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> ::core::result::Result<[f64; #nx], #rt::__private::SingularMatrix> {
                let (r, p) = (specifieds, constants);
                Self::__rhs_numeric(t, x, &r.to_array(), &p.to_array())
            }
    };
    let rhs_numeric_solve = quote! {
            /// State derivative `x' = [q', M^-1 f]`: the emitted mass matrix
            /// and forcing and a Cholesky solve (LU when not positive
            /// definite). Allocation-free; an error if the mass matrix is
            /// singular at `x`.
            #[inline]
            pub fn rhs(t: f64, x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> ::core::result::Result<[f64; #nx], #rt::__private::SingularMatrix> {
                let (r, p) = (specifieds, constants);
                Self::rhs_pivoting(t, x, r, p)
            }

            /// The same as `rhs` (its solve pivots already).
            pub fn rhs_pivoting(t: f64, x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> ::core::result::Result<[f64; #nx], #rt::__private::SingularMatrix> {
                let (r, p) = (specifieds, constants);
                Self::__rhs_numeric(t, x, &r.to_array(), &p.to_array())
            }
    };
    // `rhs` in any scalar type (f32 on a microcontroller): the straight-line
    // program, and the numeric solve when a pivot vanishes or the model is
    // solved numerically.
    let generic_dependent = if nd > 0 {
        quote! {
            let mut rates = [S::ZERO; #nd];
            Self::__dependent_rates(t, x, r, p, &ud, &mut rates);
            #( dx[#dep_slots] = rates[#dep_idx]; )*
        }
    } else {
        TokenStream::new()
    };
    let numeric_solve = if diagonal {
        let idx: Vec<usize> = (0..nu).collect();
        quote! {
            let mut ud = [S::ZERO; #nu];
            #(
                if mm[#idx][#idx] == S::ZERO || !mm[#idx][#idx].is_finite() {
                    return Err(#rt::__private::SingularMatrix { column: #idx });
                }
                ud[#idx] = f[#idx] / mm[#idx][#idx];
            )*
        }
    } else {
        quote!(let ud = #rt::__private::linalg::solve_symmetric(mm, f)?;)
    };
    let generic_numeric = quote! {
        let mut qd = [S::ZERO; #nq];
        let mut mm = [[S::ZERO; #nu]; #nu];
        let mut f = [S::ZERO; #nu];
        Self::__eval(t, x, r, p, &mut qd, &mut mm, &mut f);
        #numeric_solve
        let mut dx = [S::ZERO; #nx];
        let mut i = 0;
        while i < #nq {
            dx[i] = qd[i];
            i += 1;
        }
        #( dx[#slots] = ud[#idx_all]; )*
        #generic_dependent
        Ok(dx)
    };
    let generic_symbolic = if symbolic_solve {
        quote! {
            let mut dx = [S::ZERO; #nx];
            let mut piv = [S::ZERO; #nu];
            Self::__rhs(t, x, r, p, &mut dx, &mut piv);
            if piv.iter().all(|v| *v != S::ZERO && v.is_finite()) {
                return Ok(dx);
            }
        }
    } else {
        TokenStream::new()
    };
    let rhs_generic = quote! {
        /// `x' = [q', M^-1 f]` from the evaluated mass matrix and forcing
        /// and a numeric solve (a division per speed when `M` is
        /// structurally diagonal; Cholesky, else LU), in any scalar type:
        /// `rhs_pivoting` and the fallback of `rhs_generic`.
        #[doc(hidden)]
        pub fn __rhs_numeric<S: #rt::__private::Real>(t: S, x: &[S; #nx], r: &[S; #nr], p: &[S; #np]) -> ::core::result::Result<[S; #nx], #rt::__private::SingularMatrix> {
            #generic_numeric
        }

        /// [`Self::rhs`] in any scalar type `S` (`f32` or `f64`), on plain
        /// arrays (`Params::to_scalars`, `State::to_scalars`): the same
        /// straight-line program, allocation-free and `no_std`.
        #[inline]
        pub fn rhs_generic<S: #rt::__private::Real>(t: S, x: &[S; #nx], r: &[S; #nr], p: &[S; #np]) -> ::core::result::Result<[S; #nx], #rt::__private::SingularMatrix> {
            #generic_symbolic
            Self::__rhs_numeric(t, x, r, p)
        }
    };
    let rhs_fns = match &eqs.numeric {
        None if !symbolic_solve => quote!(#rhs_numeric_solve #rhs_generic),
        None => quote!(#rhs_symbolic #rhs_generic),
        Some((bmat, bdot)) => {
            let roots: Vec<Id> = bmat.iter().flatten().chain(bdot.iter()).copied().collect();
            let prog = em.program(&roots);
            let body = &prog.body;
            let mut assigns = TokenStream::new();
            for (i, row) in bmat.iter().enumerate() {
                for (j, e) in row.iter().enumerate() {
                    if !arena.is_zero(*e) {
                        let t = &prog.roots[e];
                        assigns.extend(quote!(b[#i][#j] = #t;));
                    }
                }
            }
            for (i, e) in bdot.iter().enumerate() {
                let t = &prog.roots[e];
                assigns.extend(quote!(bu[#i] = #t;));
            }
            let nvc = bmat.len();
            let ind: Vec<usize> = (0..nu_all).filter(|i| !eqs.dependent_speeds.iter().any(|(d, _)| d == i)).collect();
            let dep: Vec<usize> = eqs.dependent_speeds.iter().map(|(d, _)| *d).collect();
            let ni = ind.len();
            quote! {
                /// The velocity constraints' matrix `B` (all speeds) and `B' u`.
                #[doc(hidden)]
                #[inline]
                pub fn __constraint_matrices<S: #rt::__private::Real>(t: S, x: &[S; #nx], r: &[S; #nr], p: &[S; #np], b: &mut [[S; #nu_all]; #nvc], bu: &mut [S; #nvc]) {
                    #body
                    #assigns
                }

                /// State derivative `x' = [q', u']`: Kane's equations over all
                /// speeds reduced to the independent ones at run time with the
                /// velocity constraints. Allocation-free; an error if the
                /// reduced mass matrix or the dependent-speed block of the
                /// constraints is singular at `x`.
                #[inline]
                pub fn rhs(t: f64, x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> ::core::result::Result<[f64; #nx], #rt::__private::SingularMatrix> {
                    let (r, p) = (specifieds, constants);
                    let (qd, mm, f) = Self::__eval_f64(t, x, r, p);
                    let mut b = [[0.0; #nu_all]; #nvc];
                    let mut bu = [0.0; #nvc];
                    Self::__constraint_matrices(t, x, &r.to_array(), &p.to_array(), &mut b, &mut bu);
                    const IND: [usize; #ni] = [#(#ind),*];
                    const DEP: [usize; #nvc] = [#(#dep),*];
                    let ud = #rt::__private::linalg::constrained_accelerations(&mm, &f, &b, &bu, &IND, &DEP)?;
                    let mut dx = [0.0; #nx];
                    let mut i = 0;
                    while i < #nq {
                        dx[i] = qd[i];
                        i += 1;
                    }
                    while i < #nx {
                        dx[i] = ud[i - #nq];
                        i += 1;
                    }
                    Ok(dx)
                }

                /// The same as `rhs` (the numeric reduction pivots already).
                pub fn rhs_pivoting(t: f64, x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> ::core::result::Result<[f64; #nx], #rt::__private::SingularMatrix> {
                    let (r, p) = (specifieds, constants);
                    Self::rhs(t, x, r, p)
                }
            }
        }
    };
    Ok(quote! {
        #lints
        #(#attrs)*
        #[doc = ""]
        #[doc = #summary]
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        #vis struct #name;

        #params_struct
        #state_struct
        #inputs_struct

        #[allow(non_snake_case, clippy::all, unused_variables, unused_mut, unused_parens)]
        impl #name {
            #[doc = #doc_nq]
            pub const N_COORDINATES: usize = #nq;
            #[doc = #doc_nu_all]
            pub const N_SPEEDS: usize = #nu_all;
            #[doc = #doc_nu]
            pub const N_INDEPENDENT_SPEEDS: usize = #nu;
            #[doc = #doc_nx]
            pub const N_STATES: usize = #nx;
            #[doc = #doc_np]
            pub const N_CONSTANTS: usize = #np;
            #[doc = #doc_nr]
            pub const N_SPECIFIEDS: usize = #nr;
            #[doc = #doc_coordinate_names]
            pub const COORDINATE_NAMES: [&'static str; #nq] = [#(#c_names),*];
            #[doc = #doc_speed_names]
            pub const SPEED_NAMES: [&'static str; #nu_all] = [#(#s_names),*];
            #[doc = #doc_state_names]
            pub const STATE_NAMES: [&'static str; #nx] = #state_name::NAMES;
            #[doc = #doc_constant_names]
            pub const CONSTANT_NAMES: [&'static str; #np] = #params_name::NAMES;
            #[doc = #doc_specified_names]
            pub const SPECIFIED_NAMES: [&'static str; #nr] = #inputs_name::NAMES;
            /// Arithmetic operations and function calls in the generated
            /// evaluation of the mass matrix, forcing vector and kinematics.
            pub const OPS_EVAL: usize = #ops;
            /// Operations in `rhs`'s straight-line program: the evaluation
            /// and the symbolic solve; for a model solved numerically (more
            /// than 16 independent speeds, or constraints reduced at run
            /// time) `OPS_EVAL`, the numeric solve's flops not counted.
            pub const OPS_RHS: usize = #rhs_ops_total;
            /// Operations in the symbolic part of the Jacobian (0 without one).
            pub const OPS_JACOBIAN: usize = #jac_ops;

            /// Evaluates `q'`, `M` and `f` at state `x` (generic over the
            /// scalar type).
            #[doc(hidden)]
            #[inline]
            pub fn __eval<S: #rt::__private::Real>(
                t: S,
                x: &[S; #nx],
                r: &[S; #nr],
                p: &[S; #np],
                qd: &mut [S; #nq],
                mm: &mut [[S; #nu]; #nu],
                f: &mut [S; #nu],
            ) {
                #body
                #assigns
            }

            fn __eval_f64(t: f64, x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> ([f64; #nq], [[f64; #nu]; #nu], [f64; #nu]) {
                let (r, p) = (specifieds, constants);
                let mut qd = [0.0; #nq];
                let mut mm = [[0.0; #nu]; #nu];
                let mut f = [0.0; #nu];
                Self::__eval(t, x, &r.to_array(), &p.to_array(), &mut qd, &mut mm, &mut f);
                (qd, mm, f)
            }

            #jacobian_fns

            #constraint_fns

            /// Names of the outputs declared in `outputs { .. }`, in order.
            pub const OUTPUT_NAMES: [&'static str; #no] = [#(#output_names),*];

            #[doc(hidden)]
            #[inline]
            pub fn __outputs<S: #rt::__private::Real>(t: S, x: &[S; #nx], r: &[S; #nr], p: &[S; #np], out: &mut [S; #no]) {
                #out_body
                #out_assigns
            }

            /// The outputs declared in `outputs { .. }` (energies, positions, ...)
            /// at state `x`, in the order of `OUTPUT_NAMES`.
            #[inline]
            pub fn outputs(t: f64, x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> [f64; #no] {
                let (r, p) = (specifieds, constants);
                let mut out = [0.0; #no];
                Self::__outputs(t, x, &r.to_array(), &p.to_array(), &mut out);
                out
            }

            #visual_fns

            /// Mass matrix of the speeds, `M` in `M u' = f` (PyDy's `mass_matrix`).
            pub fn mass_matrix(x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> #rt::__private::nalgebra::SMatrix<f64, #nu, #nu> {
                let (r, p) = (specifieds, constants);
                let (_, mm, _) = Self::__eval_f64(0.0, x, r, p);
                #rt::__private::nalgebra::SMatrix::<f64, #nu, #nu>::from_fn(|i, j| mm[i][j])
            }

            /// Forcing vector of the speeds, `f` in `M u' = f` (PyDy's `forcing`).
            pub fn forcing(x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> #rt::__private::nalgebra::SVector<f64, #nu> {
                let (r, p) = (specifieds, constants);
                let (_, _, f) = Self::__eval_f64(0.0, x, r, p);
                #rt::__private::nalgebra::SVector::<f64, #nu>::from_fn(|i, _| f[i])
            }

            /// `q'` from the kinematic differential equations.
            pub fn coordinate_rates(x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> [f64; #nq] {
                let (r, p) = (specifieds, constants);
                Self::__eval_f64(0.0, x, r, p).0
            }

            /// Full mass matrix for `[q, u]` (PyDy's `mass_matrix_full`:
            /// identity for the explicit kinematics, then `M`).
            pub fn mass_matrix_full(x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> #rt::__private::nalgebra::SMatrix<f64, #nx, #nx> {
                let (r, p) = (specifieds, constants);
                let (_, mm, _) = Self::__eval_f64(0.0, x, r, p);
                const SLOTS: [usize; #nu] = [#(#slots),*];
                let row = |k: usize| SLOTS.iter().position(|&s| s == k);
                #rt::__private::nalgebra::SMatrix::<f64, #nx, #nx>::from_fn(|i, j| match (row(i), row(j)) {
                    (Some(a), Some(b)) => mm[a][b],
                    _ => if i == j { 1.0 } else { 0.0 },
                })
            }

            /// Full forcing vector for `[q, u]` (PyDy's `forcing_full`).
            pub fn forcing_full(x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> #rt::__private::nalgebra::SVector<f64, #nx> {
                let (r, p) = (specifieds, constants);
                let (qd, _, f) = Self::__eval_f64(0.0, x, r, p);
                const SLOTS: [usize; #nu] = [#(#slots),*];
                // Dependent speeds' rows: their rates (unit rows of the mass matrix).
                let dx = if #nd > 0 { Self::rhs(0.0, x, r, p).unwrap_or([f64::NAN; #nx]) } else { [0.0; #nx] };
                #rt::__private::nalgebra::SVector::<f64, #nx>::from_fn(|i, _| {
                    if i < #nq {
                        qd[i]
                    } else {
                        match SLOTS.iter().position(|&s| s == i) {
                            Some(a) => f[a],
                            None => dx[i],
                        }
                    }
                })
            }

            #rhs_fns
        }

        impl #rt::Model for #name {
            const N_COORDINATES: usize = #nq;
            const N_SPEEDS: usize = #nu_all;
            const N_INDEPENDENT_SPEEDS: usize = #nu;
            const N_STATES: usize = #nx;
            const N_CONSTANTS: usize = #np;
            const N_SPECIFIEDS: usize = #nr;
            const STATE_NAMES: &'static [&'static str] = &#state_name::NAMES;
            const CONSTANT_NAMES: &'static [&'static str] = &#params_name::NAMES;
            const SPECIFIED_NAMES: &'static [&'static str] = &#inputs_name::NAMES;
            const OUTPUT_NAMES: &'static [&'static str] = &#name::OUTPUT_NAMES;
            type Constants = #params_name;
            type Specifieds = #inputs_name;
            type State = #state_name;
            type StateVector = [f64; #nx];
            type SpecifiedVector = [f64; #nr];
            type OutputVector = [f64; #no];

            fn rhs(&self, t: f64, x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> ::core::result::Result<[f64; #nx], #rt::__private::SingularMatrix> {
                #name::rhs(t, x, specifieds, constants)
            }

            #jacobian_trait_fn

            #project_fn

            #[inline]
            const VISUALS: &'static [#rt::__private::VisualInfo] = &#name::VISUALS;

            fn visual_transforms(&self, x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name, out: &mut [[f32; 16]]) {
                let poses = #name::visual_transforms(x, specifieds, constants);
                for (o, p) in out.iter_mut().zip(poses.iter()) {
                    *o = *p;
                }
            }

            fn visual_dimensions(&self, constants: &#params_name, out: &mut [[f64; 3]]) {
                let dims = #name::visual_dimensions(constants);
                for (o, d) in out.iter_mut().zip(dims.iter()) {
                    *o = *d;
                }
            }

            fn outputs(&self, t: f64, x: &[f64; #nx], specifieds: &#inputs_name, constants: &#params_name) -> [f64; #no] {
                #name::outputs(t, x, specifieds, constants)
            }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Past `MAX_LETS` temporaries a program writes into one slot array
    /// instead of nesting `let`s (rustc's debug builds overflow their stack
    /// on thousands of nested `let`s).
    #[test]
    fn many_temporaries_go_to_a_slot_array() {
        let mut a = Arena::new();
        let s = a.new_symbol("x");
        let x = a.sym(s);
        let mut roots = Vec::new();
        for k in 0..(MAX_LETS as i64 + 10) {
            // sin(x + k) is used twice, so it gets a temporary.
            let c = a.int(k);
            let arg = a.add(x, c);
            let t = a.call(crate::sym::Func::Sin, arg).unwrap();
            let sq = a.mul(t, t);
            roots.push(a.add(sq, t));
        }
        let mut sources = HashMap::default();
        sources.insert(s, Source::State(0));
        let em = Emitter {
            arena: std::cell::RefCell::new(a.clone()),
            optimize: true,
            sources,
            non_finite: Default::default(),
            constants: Default::default(),
        };
        let prog = em.program(&roots);
        let body = prog.body.to_string();
        assert!(body.contains("let mut __t"), "{}", &body[..200]);
        assert!(!body.contains("let t0 "));
        // A small program keeps plain `let`s.
        let small = em.program(&roots[..3]).body.to_string();
        assert!(small.contains("let t0") && !small.contains("__t"));
    }
}
