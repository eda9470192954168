//! Errors collected across the phases (serde_derive's `Ctxt` habit): every
//! phase reports what it finds at the user's token and goes on where it
//! can, and the expansion checks once, before emitting, whether anything
//! was reported.

use proc_macro2::Span;
use quote::ToTokens;
use std::cell::RefCell;

#[derive(Default)]
pub struct Ctxt {
    errors: RefCell<Vec<syn::Error>>,
}

impl Ctxt {
    pub fn new() -> Ctxt {
        Ctxt::default()
    }

    /// An error at `span`.
    pub fn error(&self, span: Span, message: impl std::fmt::Display) {
        self.errors.borrow_mut().push(syn::Error::new(span, message));
    }

    /// An error spanning all of `tokens` (a whole statement).
    pub fn error_spanned_by(&self, tokens: impl ToTokens, message: impl std::fmt::Display) {
        self.errors.borrow_mut().push(syn::Error::new_spanned(tokens, message));
    }

    pub fn push(&self, error: syn::Error) {
        self.errors.borrow_mut().push(error);
    }

    /// Every error reported, in order; the context is empty after.
    pub fn take(&self) -> Vec<syn::Error> {
        std::mem::take(&mut self.errors.borrow_mut())
    }
}
