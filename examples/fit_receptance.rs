//! The fitted beam receptances against the exact ones (docs/forced.md's figure): for a
//! parameter file (JSON, as `trackvehicle --params`), CSV of the frequency [Hz] and, for each
//! fitted function B(0), B(L), B(-L), B(xi_p - L_1), B(xi_p - L_2) (probe at xi_p = 0), the
//! exact and the fitted value (real and imaginary parts), 0.1-1000 Hz.
//!
//! `cargo run --release --example fit_receptance -- PARAMS.json > out/fit.csv`

use num_complex::Complex64 as C64;
use trackvehicle::model::beam::MovingBeam;
use trackvehicle::model::forced::accuracy::log_grid;
use trackvehicle::model::forced::ForcedResponse;
use trackvehicle::model::Params;

fn main() {
    let path = std::env::args().nth(1).expect("a parameter file");
    let text = std::fs::read_to_string(&path).expect("readable parameter file");
    let p = Params::from_json(&text).expect("valid parameters");
    let forced = ForcedResponse::new(&p, 0.0, false).expect("forced model");
    let beam = MovingBeam::new(&p);
    let l = p.oriented_lengths();
    let etas = [0.0, l[0] - l[1], l[1] - l[0], -l[0], -l[1]];
    let names = ["B0", "BL", "BmL", "Bp1", "Bp2"];
    let header: Vec<String> = names
        .iter()
        .flat_map(|n| ["exact_re", "exact_im", "fit_re", "fit_im"].map(|c| format!("{n}_{c}")))
        .collect();
    println!(
        "# {} pole pairs, {} samples, fit error {:.2e}",
        forced.fit.fit.order() / 2,
        forced.fit.samples,
        forced.fit.max_error
    );
    println!("f_hz,{}", header.join(","));
    for f in log_grid(0.1, 1000.0, 2000) {
        let s = C64::new(0.0, 2.0 * std::f64::consts::PI * f);
        let fac = beam.factor(s).expect("off the cut");
        let mut row = vec![format!("{f:.6e}")];
        for (c, eta) in etas.iter().enumerate() {
            let (e, m) = (fac.green_value(*eta), forced.fit.fit.eval(c, s));
            row.extend([e.re, e.im, m.re, m.im].map(|x| format!("{x:.9e}")));
        }
        println!("{}", row.join(","));
    }
}
