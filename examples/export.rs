//! Code generation (seed 1.4): a model's equations as C99, Octave/MATLAB,
//! NumPy and LaTeX, from `#[export]` models.
//!
//! `cargo run --example export -- NAME DIR` writes the files of NAME
//! (`chaos_pendulum`, `mass_spring_damper`, `multi_dof_holonomic`,
//! `carvallo_whipple`, `pend10`) into DIR (default `target/rudy/export/NAME`);
//! without NAME, every model.

#[allow(dead_code)]
#[path = "carvallo_whipple.rs"]
mod bicycle;
#[allow(dead_code)]
#[path = "chaos_pendulum.rs"]
mod chaos;
#[allow(dead_code)]
#[path = "mass_spring_damper.rs"]
mod msd;
#[allow(dead_code)]
#[path = "multi_dof_holonomic.rs"]
mod multidof;

rudy::n_link_pendulum_on_cart!(
    /// PyDy's `n_link_pendulum_on_cart(10)`.
    #[export]
    pub struct Pend10,
    10
);

/// Every exported model: its name and its files.
const MODELS: [(&str, &[(&str, &str)]); 5] = [
    ("chaos_pendulum", chaos::ChaosPendulum::EXPORTS),
    ("mass_spring_damper", msd::MassSpringDamper::EXPORTS),
    ("multi_dof_holonomic", multidof::MultiDof::EXPORTS),
    ("carvallo_whipple", bicycle::CarvalloWhipple::EXPORTS),
    ("pend10", Pend10::EXPORTS),
];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let name = args.next();
    let dir = args.next();
    let chosen: Vec<_> = MODELS.iter().filter(|(n, _)| name.as_deref().is_none_or(|want| want == *n)).collect();
    if chosen.is_empty() {
        let known: Vec<&str> = MODELS.iter().map(|m| m.0).collect();
        return Err(format!("no model `{}`: the models are {}", name.unwrap_or_default(), known.join(", ")).into());
    }
    for (model, files) in chosen {
        let dir = match &dir {
            Some(d) => std::path::PathBuf::from(d),
            None => rudy::output_dir("export")?.join(model),
        };
        for path in rudy::export::write(&dir, files)? {
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}
