//! The closed form on layered foundations against the finite-element reference
//! (docs/track.md, "Layered foundations" and "Discrete sleepers"): a cosine dip 1 mm deep and
//! 1 m long on each typical track, smeared as in the closed form and on discrete sleepers.
//!
//! ```text
//! cargo run --release --example fe_layered                       # h 0.05 m, 1/dt 24000, Richardson
//! cargo run --release --example fe_layered -- 0.1 12000 plain    # h [m], 1/dt [1/s], no Richardson
//! ```
//!
//! Columns: the dip's response (the finite element's runs with and without the dip,
//! differenced) against the closed form's, as a fraction of its swing; the peak contact force
//! of the leading wheel with the dip (static part included, after the first 0.05 s of the
//! finite element's start at rest); the swing of F_1 without the dip from 0.2 s on (on
//! sleepers: the sleeper-passing variation at v / d).

#[path = "../tests/common/dip.rs"]
#[allow(dead_code)]
mod dip;

use std::time::Instant;

use trackvehicle::model::foundation::Layers;
use trackvehicle::model::{Params, StaticSolution};
use trackvehicle_reference::FeConfig;

fn main() {
    let arg = |k: usize| std::env::args().nth(k);
    let h: f64 = arg(1).map_or(0.05, |a| a.parse().expect("an element length [m]"));
    let dt = 1.0 / arg(2).map_or(24000.0, |a| a.parse::<f64>().expect("steps per second"));
    let richardson = arg(3).is_none_or(|a| a != "plain");
    let t_end: f64 = 0.6;
    let steps = (t_end / dt).round() as usize;
    println!("h = {h} m, dt = {dt:.3e} s, Richardson {richardson}, t_end = {t_end} s\n");
    println!("| track | v [m/s] | support | dip response: max diff / swing | peak F_1 with dip [N] | F_1 swing without dip [N] | FE time |");
    println!("|---|---|---|---|---|---|---|");
    for (name, layers) in [
        ("winkler", None),
        ("two_layer", Some(Layers::typical_two_layer())),
        ("three_layer", Some(Layers::typical_three_layer())),
    ] {
        for v in [30.0, 60.0] {
            let mut p = Params::default();
            p.track.layers = layers;
            p.v = v;
            let d = dip::dip(&p);
            let closed = dip::closed_form(&p, &d, dt, steps);
            let c0 = StaticSolution::new(&p).unwrap().contact_force[0];
            let peak = closed.iter().map(|x| x[0]).fold(f64::MIN, f64::max);
            println!("| {name} | {v} | closed form | | {:.0} | 0 | |", c0 + peak);
            for sleepers in [None, Some(0.6)] {
                let cfg = FeConfig {
                    element_length: h,
                    dt,
                    t_end,
                    interior_flexibility: true,
                    richardson,
                    sleepers,
                    ..Default::default()
                };
                let clock = Instant::now();
                let fe = dip::finite_elements(&p, &d, &cfg);
                let time = clock.elapsed().as_secs_f64();
                let (rel, _) = dip::difference_over_swing(&closed, &fe.response);
                let extremes = |s: &[trackvehicle_reference::TrainSample], from: f64| {
                    s.iter()
                        .filter(|x| x.t >= from)
                        .map(|x| x.contact_force[0])
                        .fold((f64::MAX, f64::MIN), |(lo, hi), x| (lo.min(x), hi.max(x)))
                };
                let (_, peak) = extremes(&fe.with.series.samples, 0.05);
                let (lo, hi) = extremes(&fe.without.series.samples, 0.2);
                println!(
                    "| {name} | {v} | {} | {:.3} % | {peak:.0} | {:.0} | {time:.1} s |",
                    sleepers.map_or("FE smeared".to_string(), |d| format!("FE sleepers {d} m")),
                    100.0 * rel,
                    hi - lo,
                );
            }
        }
    }
}
