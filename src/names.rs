//! Names of run-time models' quantities for their errors.

use std::collections::HashSet;
use std::sync::{Mutex, OnceLock};

/// `name` for the life of the program: errors name quantities by
/// `&'static str` (a generated model's are constants), so a run-time
/// model's names are kept once per process, each distinct name once.
pub(crate) fn intern(name: &str) -> &'static str {
    static NAMES: OnceLock<Mutex<HashSet<&'static str>>> = OnceLock::new();
    let mut names = NAMES.get_or_init(Default::default).lock().unwrap_or_else(|e| e.into_inner());
    if let Some(&kept) = names.get(name) {
        return kept;
    }
    let kept: &'static str = Box::leak(name.to_owned().into_boxed_str());
    names.insert(kept);
    kept
}

/// The names of one kind of quantity, interned.
pub(crate) fn interned(names: &[String]) -> Vec<&'static str> {
    names.iter().map(|n| intern(n)).collect()
}
