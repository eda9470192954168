//! Reading the external reference files in `tests/reference/` (provenance in
//! its README): `pydy/*.json` and `bicycle/*.json` computed by PyDy and the
//! published benchmarks, the rest by `tests/reference/make_reference.py`.
//! Floats in the PyDy files are stored as their Python `repr()` text.

use serde_json::Value;
use std::path::PathBuf;

/// The reference file `tests/reference/<name>` (`name` may hold a folder,
/// as `"pydy/chaos.json"`); a missing or malformed file fails the test with
/// the path it looked for.
pub fn reference(name: &str) -> Value {
    load(name).unwrap_or_else(|e| panic!("{e}"))
}

/// [`reference`] as a `Result`: the error names the path and the cause.
pub fn load(name: &str) -> Result<Value, String> {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/reference").join(name);
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("reference file {} could not be read: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("reference file {} is not valid JSON: {e}", path.display()))
}

pub fn num(v: &Value) -> f64 {
    let text = v.as_str().unwrap_or_else(|| panic!("floats are stored as text, found {v}"));
    text.parse().unwrap_or_else(|e| panic!("`{text}` is not a float: {e}"))
}

pub fn nums(v: &Value) -> Vec<f64> {
    v.as_array().unwrap_or_else(|| panic!("expected an array, found {v}")).iter().map(num).collect()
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

#[test]
fn a_missing_reference_names_its_path() {
    let e = load("no_such_file.json").unwrap_err();
    assert!(e.contains("tests/reference/no_such_file.json"), "{e}");
}
