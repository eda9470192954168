//! The source text of every example model and library family, for tests and
//! benches that run the macro's pipeline outside the compiler.

use std::path::PathBuf;

/// Examples by file stem (`stem#k`: its `k`-th model), and library
/// families as `family:n`.
pub const MODELS: &[&str] = &[
    "mass_spring_damper",
    "chaos_pendulum",
    "multi_dof_holonomic",
    "astrobee",
    "three_link_conical_pendulum",
    "carvallo_whipple",
    "rolling_disc",
    "rolling_disc#2",
    "multi_mass_spring_damper:1",
    "multi_mass_spring_damper:10",
    "n_link_pendulum_on_cart:1",
    "n_link_pendulum_on_cart:3",
    "n_link_pendulum_on_cart:10",
    "n_body_pendulum_relative:2",
    "n_body_pendulum:2",
    "n_body_pendulum:3",
];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The text inside the braces that follow `marker` in `text`.
fn braced_after(text: &str, marker: &str) -> String {
    let start = text.find(marker).unwrap_or_else(|| panic!("`{marker}` not found")) + marker.len();
    let open = start + text[start..].find('{').expect("an opening brace");
    let mut depth = 0;
    for (i, c) in text[open..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    return text[open + 1..open + i].to_string();
                }
            }
            _ => {}
        }
    }
    panic!("unbalanced braces after `{marker}`")
}

/// The macro's input for a model: `crate = rudy;` and the model body.
pub fn model_source(name: &str) -> String {
    let body = match name.split_once(':') {
        None => {
            let (stem, k) = name.split_once('#').map_or((name, 1), |(s, k)| (s, k.parse().unwrap()));
            let text = std::fs::read_to_string(root().join("examples").join(format!("{stem}.rs"))).unwrap();
            // The text from the `k`-th model on.
            let text = text.match_indices("rudy::model!").nth(k - 1).map_or(&text[..], |(i, _)| &text[i..]);
            // A model written inside a `macro_rules!` (the bicycle) names itself
            // through the macro's arguments.
            // Its further outputs (`$($($outputs)*)?`) are left out.
            braced_after(text, "rudy::model!")
                .replace("$(#[$attr])* pub struct $name", "pub struct Model")
                .replace("$($($outputs)*)?", "")
        }
        Some((family, n)) => {
            // `family_kane:n`: a family written for `#[recursive]`, by
            // Kane's method instead.
            let (family, attr) = match family.strip_suffix("_kane") {
                Some(f) => (f, "#[method(kane)]"),
                None => (family, "#[recursive]"),
            };
            // `family_collisions:n`: with the seed's collision springs.
            let (family, collide) = match family.strip_suffix("_collisions") {
                Some(f) => (f, "true"),
                None => (family, "false"),
            };
            let text = std::fs::read_to_string(root().join("src/models.rs")).unwrap();
            let rule = braced_after(&text, &format!("macro_rules! {family}"));
            braced_after(&rule, "$crate::model!")
                .replace("$(#[$attr])*", "")
                .replace("$($attr)*", attr)
                .replace("$vis struct $name", &format!("pub struct Family{n}"))
                .replace("$n", n)
                // The families' options at `pydy.models`' defaults.
                .replace("$gravity", "false")
                .replace("$forces", "false")
                .replace("$cart_force", "true")
                .replace("$joint_torques", "false")
                .replace("$collide", collide)
        }
    };
    // A macro variable left over: the template changed and this function
    // did not follow (the model would fail to parse, and its benchmark time
    // its error's).
    assert!(!body.contains('$'), "{name}: unsubstituted macro variable in {body}");
    format!("crate = rudy; {body}")
}
