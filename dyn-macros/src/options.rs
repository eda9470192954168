//! The model's attributes, parsed once into typed [`Options`]: how the
//! equations are formed, how the Jacobian is computed, where the
//! constraints are reduced, and whether the model is exported. Two
//! attributes that ask for different things of one option are an error at
//! the second, naming both.

use proc_macro2::Span;
use syn::{Attribute, Ident};

pub use crate::derive::{ConstraintForm, Formulation};

/// How `jacobian` and `linearize` are computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JacobianKind {
    /// The default: `rhs_generic` on dual numbers (on the interpreter past
    /// `plan::TAPE_MIN_OPS`).
    Automatic,
    /// `#[tape_jacobian]`: on the runtime's interpreter whatever the size.
    Tape,
    /// `#[symbolic_jacobian]`: the macro differentiates the equations.
    Symbolic,
    /// `#[no_jacobian]`: none (implicit integrators difference).
    None,
}

/// Every option a model's attributes set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    pub formulation: Formulation,
    pub jacobian: JacobianKind,
    pub constraints: ConstraintForm,
    /// `#[export]`: the C, Octave, NumPy and LaTeX texts (`emit/export/`).
    pub export: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            formulation: Formulation::Smaller,
            jacobian: JacobianKind::Automatic,
            constraints: ConstraintForm::RunTime,
            export: false,
        }
    }
}

impl Options {
    /// The Jacobian is emitted (by any method).
    pub fn exact_jacobian(&self) -> bool {
        self.jacobian != JacobianKind::None
    }

    /// The constraints are reduced at run time.
    pub fn numeric_constraints(&self) -> bool {
        self.constraints == ConstraintForm::RunTime
    }

    /// The recursive form is asked for.
    pub fn recursive(&self) -> bool {
        self.formulation == Formulation::Recursive
    }

    /// What the derivation is asked for.
    pub fn request(&self) -> crate::derive::Request {
        crate::derive::Request {
            formulation: self.formulation,
            constraints: self.constraints,
            symbolic_jacobian: self.jacobian == JacobianKind::Symbolic,
        }
    }
}

/// One option as an attribute set it, for the conflict message.
struct Set<T> {
    value: T,
    attribute: String,
}

/// Records `value` for one option, or an error at `span` when another
/// attribute set it otherwise.
fn set<T: Copy + PartialEq>(
    slot: &mut Option<Set<T>>,
    value: T,
    attribute: String,
    span: Span,
    what: &str,
    errors: &mut Vec<syn::Error>,
) {
    match slot {
        Some(prev) if prev.value != value => {
            errors.push(syn::Error::new(span, format!("`{attribute}` and `{}` conflict: {what}", prev.attribute)))
        }
        Some(_) => {}
        None => *slot = Some(Set { value, attribute }),
    }
}

/// The options of `attrs`, which keeps the attributes that are not the
/// model's (doc comments, `#[derive]`s); every conflict and unknown method
/// reported together.
pub fn options(attrs: &mut Vec<Attribute>) -> syn::Result<Options> {
    const JACOBIAN: &str =
        "a model has one Jacobian: automatic (the default), `#[tape_jacobian]`, `#[symbolic_jacobian]` or `#[no_jacobian]`";
    const METHOD: &str =
        "a model takes one method: `#[method(kane)]`, `#[method(lagrange)]` or `#[method(recursive)]` (`#[recursive]`)";
    let (mut formulation, mut jacobian) = (None, None);
    let mut constraints = None;
    let mut export = false;
    let mut errors = Vec::new();
    attrs.retain(|a| {
        let span = a.path().get_ident().map_or_else(Span::call_site, Ident::span);
        let Some(name) = a.path().get_ident().map(Ident::to_string) else { return true };
        let attribute = format!("#[{name}]");
        match name.as_str() {
            "no_jacobian" => set(&mut jacobian, JacobianKind::None, attribute, span, JACOBIAN, &mut errors),
            "symbolic_jacobian" => set(&mut jacobian, JacobianKind::Symbolic, attribute, span, JACOBIAN, &mut errors),
            "tape_jacobian" => set(&mut jacobian, JacobianKind::Tape, attribute, span, JACOBIAN, &mut errors),
            "symbolic_constraints" => constraints = Some(ConstraintForm::Symbolic),
            "recursive" => set(&mut formulation, Formulation::Recursive, attribute, span, METHOD, &mut errors),
            "export" => export = true,
            "method" => match a.parse_args::<Ident>() {
                Ok(m) => {
                    let chosen = match m.to_string().as_str() {
                        "kane" => Formulation::Kane,
                        "lagrange" => Formulation::Lagrange,
                        "recursive" => Formulation::Recursive,
                        _ => {
                            errors.push(syn::Error::new(
                                m.span(),
                                format!("unknown method `{m}`: `kane`, `lagrange` or `recursive`"),
                            ));
                            return false;
                        }
                    };
                    set(&mut formulation, chosen, format!("#[method({m})]"), m.span(), METHOD, &mut errors);
                }
                Err(e) => errors.push(e),
            },
            _ => return true,
        }
        false
    });
    if let Some(mut first) = errors.first().cloned() {
        for e in errors.into_iter().skip(1) {
            first.combine(e);
        }
        return Err(first);
    }
    Ok(Options {
        formulation: formulation.map_or(Formulation::Smaller, |s| s.value),
        jacobian: jacobian.map_or(JacobianKind::Automatic, |s| s.value),
        constraints: constraints.unwrap_or(ConstraintForm::RunTime),
        export,
    })
}
