//! Reading the external reference files (`tests/reference/*.json`, made by
//! `tests/reference/make_reference.py`, and `../shared/reference/pydy/*.json`,
//! computed by PyDy): every float is stored as its Python `repr()` text.

use serde_json::Value;
use std::path::PathBuf;

pub fn reference(name: &str) -> Value {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let candidates = [root.join("tests/reference").join(name), root.join("../shared/reference/pydy").join(name)];
    let path = candidates.iter().find(|p| p.exists()).unwrap_or_else(|| panic!("reference file {name} not found"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

pub fn num(v: &Value) -> f64 {
    v.as_str().expect("floats are stored as text").parse().unwrap()
}

pub fn nums(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(num).collect()
}

/// PyDy's printed names to ours: `x0(t)` -> `x0`, `I_{B_bo}` -> `I_B_bo`.
pub fn plain(name: &str) -> String {
    name.trim_end_matches("(t)").replace(['{', '}'], "")
}

/// Values given in the reference's name order, reordered into `names`.
pub fn reorder(ref_names: &Value, values: &[f64], names: &[&str]) -> Vec<f64> {
    let ref_names: Vec<String> = ref_names.as_array().unwrap().iter().map(|n| plain(n.as_str().unwrap())).collect();
    names
        .iter()
        .map(|n| {
            let k = ref_names
                .iter()
                .position(|r| r == n)
                .unwrap_or_else(|| panic!("`{n}` is not in the reference ({ref_names:?})"));
            values[k]
        })
        .collect()
}
