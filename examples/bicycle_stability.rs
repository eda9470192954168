//! The benchmark bicycle's self-stability: the Carvallo-Whipple model
//! (`carvallo_whipple.rs`) linearized about upright, straight-ahead rolling
//! at forward speeds from 0 to 10 m/s, the eigenvalues of its roll/steer
//! part printed as a table and plotted against speed (the root locus of
//! Meijaard et al. 2007, figure 3), with the weave and capsize speeds that
//! bound the stable range found by bisection.

#[allow(dead_code)]
#[path = "carvallo_whipple.rs"]
mod bicycle;

use bicycle::*;
use rudy::nalgebra::{Complex, Matrix4};
use rudy::plot::Plot;

/// The roll/steer eigenvalues at forward speed `v`, sorted by real part.
fn eigenvalues(p: &CarvalloWhippleConstants, v: f64) -> Result<Vec<Complex<f64>>, Box<dyn std::error::Error>> {
    let r = CarvalloWhippleSpecifieds::default();
    let x = upright_state(p, v)?;
    let (a, _) = CarvalloWhipple::linearize(&x, &r, p)?;
    let names = CarvalloWhipple::INDEPENDENT_STATE_NAMES;
    let at = |n: &str| names.iter().position(|m| *m == n).expect("an independent state");
    // Yaw and forward speed decouple from roll and steer at this point.
    let keep = [at("q4"), at("q7"), at("u4"), at("u7")];
    let roll_steer = Matrix4::from_fn(|i, j| a[(keep[i], keep[j])]);
    rudy::linear::eigenvalues(&roll_steer).ok_or_else(|| format!("no eigenvalues at v = {v} m/s").into())
}

/// A sign change of `f` in `[lo, hi]`, bisected to machine precision.
fn bisect(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let below = f(lo) > 0.0;
    while hi - lo > 4.0 * f64::EPSILON * hi {
        let mid = 0.5 * (lo + hi);
        if (f(mid) > 0.0) == below {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let p = benchmark_params();
    let speeds: Vec<f64> = (0..=100).map(|i| 0.1 * i as f64).collect();
    let mut table = Vec::new();
    for &v in &speeds {
        table.push((v, eigenvalues(&p, v)?));
    }

    // The characteristic speeds: where the weave pair turns complex (v_d),
    // where its real part crosses zero (v_w), and where the capsize
    // eigenvalue does (v_c).
    let eig = |v: f64| eigenvalues(&p, v).expect("eigenvalues on the bracket");
    let v_d = bisect(0.3, 1.0, |v| if eig(v).iter().any(|e| e.im > 0.0) { 1.0 } else { -1.0 });
    let v_w = bisect(3.0, 5.0, |v| eig(v).iter().find(|e| e.im > 1e-6).map_or(f64::NAN, |e| e.re));
    let capsize = |v: f64| {
        eig(v)
            .iter()
            .filter(|e| e.im == 0.0)
            .map(|e| e.re)
            .min_by(|a, b| a.abs().total_cmp(&b.abs()))
            .unwrap_or(f64::NAN)
    };
    let v_c = bisect(5.5, 7.0, capsize);

    println!("Benchmark bicycle (Meijaard et al. 2007), roll/steer eigenvalues [1/s] against forward speed");
    println!("{:>6}  {:<79} stable", "v m/s", "eigenvalues");
    for (v, e) in table.iter().step_by(5) {
        let cells: Vec<String> = e.iter().map(|z| format!("{:>9.4}{:+9.4}i", z.re, z.im)).collect();
        let stable = rudy::linear::is_stable(e, 0.0);
        println!("{v:>6.2}  {}  {}", cells.join(" "), if stable { "yes" } else { "" });
    }
    println!("weave pair becomes oscillatory at v_d = {v_d:.12} m/s (published 0.68428307889246)");
    println!("weave speed  v_w = {v_w:.12} m/s (published 4.29238253634111)");
    println!("capsize speed v_c = {v_c:.12} m/s (published 6.02426201538837)");
    println!("self-stable for {v_w:.4} < v < {v_c:.4} m/s");

    let dir = rudy::output_dir("bicycle_stability")?;
    let mut csv = String::from("v,re1,im1,re2,im2,re3,im3,re4,im4\n");
    for (v, e) in &table {
        let cells: Vec<String> = e.iter().map(|z| format!("{},{}", z.re, z.im)).collect();
        csv.push_str(&format!("{v},{}\n", cells.join(",")));
    }
    let csv_path = dir.join("bicycle_stability.csv");
    std::fs::write(&csv_path, csv).map_err(|e| format!("{}: {e}", csv_path.display()))?;
    let real: Vec<(f64, f64)> = table.iter().flat_map(|(v, e)| e.iter().map(move |z| (*v, z.re))).collect();
    let imag: Vec<(f64, f64)> =
        table.iter().flat_map(|(v, e)| e.iter().filter(|z| z.im > 0.0).map(move |z| (*v, z.im))).collect();
    let plot = Plot::new(vec![("real part".into(), real), ("imaginary part".into(), imag)])
        .title("Benchmark bicycle: eigenvalues against forward speed")
        .x_label("forward speed v [m/s]")
        .y_label("eigenvalue [1/s]")
        .y_range(-10.0, 10.0)
        .markers()
        .band(v_w, v_c, "self-stable");
    plot.save_svg(dir.join("bicycle_stability.svg"))?;
    plot.save_png(dir.join("bicycle_stability.png"))?;
    println!("wrote {}/bicycle_stability.{{csv,svg,png}}", dir.display());
    Ok(())
}
