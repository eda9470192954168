//! The DSL's syntax. The model is a header (`pub struct Name;`), declaration
//! blocks (`constants { .. }`, `coordinates { .. }`, `speeds { .. }`,
//! `specified { .. }`), compile-time integers (`const n = 3;`), a
//! `kinematics { .. }` block of equations, and Rust statements.
//!
//! Statements and expressions are Rust's own grammar, parsed by syn: the DSL
//! is Rust syntax with a mechanics vocabulary, so syn's `Stmt`/`Expr` (which
//! keep every span) serve as the expression AST; this module gives names no
//! physical meaning.

use proc_macro2::{Span, TokenStream};
use syn::parse::{Parse, ParseStream};
use syn::{braced, Attribute, Expr, Ident, Stmt, Token, Visibility};

pub mod kw {
    syn::custom_keyword!(constants);
    syn::custom_keyword!(coordinates);
    syn::custom_keyword!(speeds);
    syn::custom_keyword!(specified);
    syn::custom_keyword!(kinematics);
    syn::custom_keyword!(outputs);
    syn::custom_keyword!(events);
    syn::custom_keyword!(visuals);
    syn::custom_keyword!(constraints);
    syn::custom_keyword!(dependent);
    syn::custom_keyword!(rates);
    syn::custom_keyword!(configuration);
    syn::custom_keyword!(velocity);
    syn::custom_keyword!(auxiliary);
    syn::custom_keyword!(reactions);
}

pub struct ModelAst {
    /// Path of the runtime crate as seen from the user's crate (`$crate` of
    /// the `model!` wrapper).
    pub krate: TokenStream,
    pub attrs: Vec<Attribute>,
    pub vis: Visibility,
    pub name: Ident,
    pub items: Vec<Item>,
    /// The model's attributes, typed ([`crate::options`]).
    pub options: crate::options::Options,
}

/// The model's name and how its items are written into the user's crate:
/// all the plan takes of the syntax.
#[derive(Clone)]
pub struct Header {
    pub krate: TokenStream,
    pub attrs: Vec<Attribute>,
    pub vis: Visibility,
    pub name: Ident,
}

impl ModelAst {
    /// The header of the model's items.
    pub fn header(&self) -> Header {
        Header { krate: self.krate.clone(), attrs: self.attrs.clone(), vis: self.vis.clone(), name: self.name.clone() }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeclKind {
    Constants,
    Coordinates,
    Speeds,
    Specified,
    /// `reactions { R1, R2 }`: unknown force and torque measures, solved
    /// from the auxiliary speeds' equations.
    Reactions,
}

/// `m` or `m[n + 1]` in a declaration block, after its doc comment
/// (`/// rear wheel radius [m]`).
pub struct DeclEntry {
    /// The doc comment's lines, which document the generated field.
    pub doc: Vec<String>,
    pub name: Ident,
    pub len: Option<Expr>,
    /// Listed after `; dependent` (coordinates and speeds only).
    pub dependent: bool,
    /// Listed after `; rates` (specified inputs only): the input's time
    /// derivative is given with it, as `name_dt`.
    pub rate: bool,
    /// Listed after `; auxiliary` (speeds only): zero in the motion, they
    /// open a constraint for its force (SymPy's `u_auxiliary`).
    pub auxiliary: bool,
}

/// Which kind of constraint an equation in `constraints { .. }` is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConstraintKind {
    Configuration,
    Velocity,
}

pub enum Item {
    Const {
        name: Ident,
        value: Expr,
    },
    Decl {
        kind: DeclKind,
        keyword: Span,
        entries: Vec<DeclEntry>,
    },
    Kinematics {
        keyword: Span,
        body: Vec<Stmt>,
    },
    /// `constraints { configuration: lhs == rhs; velocity: lhs == rhs; .. }`;
    /// an equation without a label has the previous one's.
    Constraints {
        keyword: Span,
        equations: Vec<(ConstraintKind, Expr)>,
    },
    /// `outputs { name = expr; .. }`, evaluated after every statement.
    Outputs {
        keyword: Span,
        body: Vec<Stmt>,
    },
    /// `events { name = function.falling().impact(P, N.y, e); .. }`,
    /// evaluated after every statement.
    Events {
        keyword: Span,
        body: Vec<Stmt>,
    },
    /// `visuals { Shape::new(..).color(..).at(frame, point); .. }`: shapes
    /// to draw, evaluated after every statement.
    Visuals {
        keyword: Span,
        body: Vec<Stmt>,
    },
    /// `for i in 0..n { .. }` over the model's items, declaration blocks
    /// (`kinematics`, `constraints`, `visuals`) included, as the seed's
    /// Python builds its lists in loops.
    For {
        var: Option<Ident>,
        range: Expr,
        body: Vec<Item>,
    },
    /// `if condition { .. } else { .. }` over items, the condition known at
    /// compile time (`i > 0`).
    If {
        cond: Expr,
        then: Vec<Item>,
        otherwise: Vec<Item>,
    },
    Stmt(Stmt),
}

/// Items until the end of `input` (a braced body), stray semicolons
/// skipped.
fn items(input: ParseStream) -> syn::Result<Vec<Item>> {
    let mut items = Vec::new();
    while !input.is_empty() {
        if input.peek(Token![;]) {
            input.parse::<Token![;]>()?;
            continue;
        }
        items.push(input.parse()?);
    }
    Ok(items)
}

fn for_item(input: ParseStream) -> syn::Result<Item> {
    input.parse::<Token![for]>()?;
    let var = match syn::Pat::parse_single(input)? {
        syn::Pat::Ident(p) => Some(p.ident),
        syn::Pat::Wild(_) => None,
        other => return Err(syn::Error::new_spanned(other, "expected a loop variable")),
    };
    input.parse::<Token![in]>()?;
    let range = Expr::parse_without_eager_brace(input)?;
    let content;
    braced!(content in input);
    let body = items(&content)?;
    Ok(Item::For { var, range, body })
}

fn if_item(input: ParseStream) -> syn::Result<Item> {
    input.parse::<Token![if]>()?;
    let cond = Expr::parse_without_eager_brace(input)?;
    let content;
    braced!(content in input);
    let then = items(&content)?;
    let mut otherwise = Vec::new();
    if input.peek(Token![else]) {
        input.parse::<Token![else]>()?;
        if input.peek(Token![if]) {
            otherwise.push(if_item(input)?);
        } else {
            let content;
            braced!(content in input);
            otherwise = items(&content)?;
        }
    }
    Ok(Item::If { cond, then, otherwise })
}

impl Parse for DeclEntry {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let doc = doc_lines(&input.call(Attribute::parse_outer)?)?;
        let name: Ident = input.parse()?;
        let len = if input.peek(syn::token::Bracket) {
            let content;
            syn::bracketed!(content in input);
            Some(content.parse()?)
        } else {
            None
        };
        Ok(DeclEntry { doc, name, len, dependent: false, rate: false, auxiliary: false })
    }
}

/// The text of doc comments (`/// text` is `#[doc = " text"]`); any other
/// attribute is an error at it.
fn doc_lines(attrs: &[Attribute]) -> syn::Result<Vec<String>> {
    attrs
        .iter()
        .map(|a| match &a.meta {
            syn::Meta::NameValue(nv) if nv.path.is_ident("doc") => match &nv.value {
                Expr::Lit(syn::ExprLit { lit: syn::Lit::Str(s), .. }) => Ok(s.value()),
                other => Err(syn::Error::new_spanned(other, "a doc comment is text")),
            },
            _ => Err(syn::Error::new_spanned(a, "only a doc comment (`/// ..`) can annotate a declared name")),
        })
        .collect()
}

fn decl_block(input: ParseStream, kind: DeclKind, keyword: Span) -> syn::Result<Item> {
    let content;
    braced!(content in input);
    let mut entries = Vec::new();
    let (mut dependent, mut rate, mut auxiliary) = (false, false, false);
    while !content.is_empty() {
        if content.peek(Token![;]) {
            content.parse::<Token![;]>()?;
            if content.peek(kw::auxiliary) {
                let k = content.parse::<kw::auxiliary>()?;
                if kind != DeclKind::Speeds {
                    return Err(syn::Error::new(
                        k.span,
                        "only speeds can be auxiliary: `speeds { u1; auxiliary ua1 }`",
                    ));
                }
                (auxiliary, dependent) = (true, false);
            } else if content.peek(kw::rates) {
                let k = content.parse::<kw::rates>()?;
                if kind != DeclKind::Specified {
                    return Err(syn::Error::new(
                        k.span,
                        "only specified inputs have given rates: `specified { m; rates m }`",
                    ));
                }
                rate = true;
            } else {
                let k = content.parse::<kw::dependent>()?;
                if !matches!(kind, DeclKind::Coordinates | DeclKind::Speeds) {
                    return Err(syn::Error::new(k.span, "only coordinates and speeds can be dependent"));
                }
                (dependent, auxiliary) = (true, false);
            }
            continue;
        }
        let mut e: DeclEntry = content.parse()?;
        e.dependent = dependent;
        e.rate = rate;
        e.auxiliary = auxiliary;
        entries.push(e);
        if content.peek(Token![,]) {
            content.parse::<Token![,]>()?;
        } else if !content.is_empty() && !content.peek(Token![;]) {
            return Err(content.error("expected `,` between names, or `; dependent` before the dependent ones"));
        }
    }
    Ok(Item::Decl { kind, keyword, entries })
}

impl Parse for Item {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let brace_follows = input.peek2(syn::token::Brace);
        if input.peek(kw::constants) && brace_follows {
            let k = input.parse::<kw::constants>()?.span;
            return decl_block(input, DeclKind::Constants, k);
        }
        if input.peek(kw::coordinates) && brace_follows {
            let k = input.parse::<kw::coordinates>()?.span;
            return decl_block(input, DeclKind::Coordinates, k);
        }
        if input.peek(kw::speeds) && brace_follows {
            let k = input.parse::<kw::speeds>()?.span;
            return decl_block(input, DeclKind::Speeds, k);
        }
        if input.peek(kw::specified) && brace_follows {
            let k = input.parse::<kw::specified>()?.span;
            return decl_block(input, DeclKind::Specified, k);
        }
        if input.peek(kw::reactions) && brace_follows {
            let k = input.parse::<kw::reactions>()?.span;
            return decl_block(input, DeclKind::Reactions, k);
        }
        if input.peek(kw::kinematics) && brace_follows {
            let keyword = input.parse::<kw::kinematics>()?.span;
            let content;
            braced!(content in input);
            let body = content.call(syn::Block::parse_within)?;
            return Ok(Item::Kinematics { keyword, body });
        }
        if input.peek(kw::constraints) && brace_follows {
            let keyword = input.parse::<kw::constraints>()?.span;
            let content;
            braced!(content in input);
            let mut equations = Vec::new();
            let mut kind = None;
            while !content.is_empty() {
                if content.peek(kw::configuration) && content.peek2(Token![:]) {
                    content.parse::<kw::configuration>()?;
                    content.parse::<Token![:]>()?;
                    kind = Some(ConstraintKind::Configuration);
                } else if content.peek(kw::velocity) && content.peek2(Token![:]) {
                    content.parse::<kw::velocity>()?;
                    content.parse::<Token![:]>()?;
                    kind = Some(ConstraintKind::Velocity);
                }
                let Some(k) = kind else {
                    return Err(
                        content.error("label the constraint: `configuration: .. == ..;` or `velocity: .. == ..;`")
                    );
                };
                equations.push((k, content.parse::<Expr>()?));
                if !content.is_empty() {
                    content.parse::<Token![;]>()?;
                }
            }
            return Ok(Item::Constraints { keyword, equations });
        }
        if input.peek(kw::outputs) && brace_follows {
            let keyword = input.parse::<kw::outputs>()?.span;
            let content;
            braced!(content in input);
            let body = content.call(syn::Block::parse_within)?;
            return Ok(Item::Outputs { keyword, body });
        }
        if input.peek(kw::events) && brace_follows {
            let keyword = input.parse::<kw::events>()?.span;
            let content;
            braced!(content in input);
            let body = content.call(syn::Block::parse_within)?;
            return Ok(Item::Events { keyword, body });
        }
        if input.peek(kw::visuals) && brace_follows {
            let keyword = input.parse::<kw::visuals>()?.span;
            let content;
            braced!(content in input);
            let body = content.call(syn::Block::parse_within)?;
            return Ok(Item::Visuals { keyword, body });
        }
        if input.peek(Token![for]) {
            return for_item(input);
        }
        if input.peek(Token![if]) {
            return if_item(input);
        }
        if input.peek(Token![const]) {
            input.parse::<Token![const]>()?;
            let name: Ident = input.parse()?;
            if input.peek(Token![:]) {
                input.parse::<Token![:]>()?;
                input.parse::<syn::Type>()?;
            }
            input.parse::<Token![=]>()?;
            let value: Expr = input.parse()?;
            input.parse::<Token![;]>()?;
            return Ok(Item::Const { name, value });
        }
        Ok(Item::Stmt(input.parse()?))
    }
}

/// `crate = $crate;`, which the `macro_rules!` wrappers (`model!`,
/// `urdf_model!`) put first: the runtime's path as the user's crate sees
/// it.
pub fn runtime_path(input: ParseStream) -> syn::Result<TokenStream> {
    input.parse::<Token![crate]>()?;
    input.parse::<Token![=]>()?;
    let mut krate = TokenStream::new();
    while !input.peek(Token![;]) {
        let tt: proc_macro2::TokenTree = input.parse()?;
        krate.extend([tt]);
    }
    input.parse::<Token![;]>()?;
    Ok(krate)
}

impl Parse for ModelAst {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let krate = runtime_path(input)?;

        let mut attrs = input.call(Attribute::parse_outer)?;
        let options = crate::options::options(&mut attrs)?;
        let vis: Visibility = input.parse()?;
        if !input.peek(Token![struct]) {
            return Err(input.error("a model starts with its name: `pub struct MyModel;`"));
        }
        input.parse::<Token![struct]>()?;
        let name: Ident = input.parse()?;
        input.parse::<Token![;]>()?;
        let items = items(input)?;
        Ok(ModelAst { krate, attrs, vis, name, items, options })
    }
}

/// Tokens printed as a person writes them, for messages and names: no
/// spaces around `.`, inside brackets or before `,` and `(` (`x . powi (2)`
/// is `x.powi(2)`), none after a negating minus.
pub fn source_text(tokens: &TokenStream) -> String {
    let text = tokens.to_string();
    let mut out = String::with_capacity(text.len());
    let chars: Vec<char> = text.chars().collect();
    for (i, &c) in chars.iter().enumerate() {
        if c == ' ' {
            let prev = out.chars().last().unwrap_or(' ');
            let next = chars.get(i + 1).copied().unwrap_or(' ');
            if matches!(prev, '.' | '(' | '[') || matches!(next, '.' | ')' | ']' | ',' | '(' | '[') || unary_minus(&out)
            {
                // `a == (b)` keeps its space: an operator before a bracket.
                if !(matches!(next, '(' | '[') && !(prev.is_alphanumeric() || prev == '_' || prev == ')')) {
                    continue;
                }
            }
        }
        out.push(c);
    }
    out
}

/// `text` ends in a minus sign that negates (at the start, or after an
/// opening bracket, a comma or an operator).
fn unary_minus(text: &str) -> bool {
    let Some(before) = text.strip_suffix('-') else { return false };
    let before = before.trim_end();
    before.is_empty() || before.ends_with(['(', '[', ',', '=', '+', '-', '*', '/', '<', '>'])
}
