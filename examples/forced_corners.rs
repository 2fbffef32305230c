//! The forced model in the corners of the documented ranges that were refused before the
//! orthonormal basis (docs/forced.md, "The corners of the ranges"): a lightly damped foundation
//! under a long wheelbase, at 0, 0.3, 0.6 and 0.9 v_cr; an even lighter damping on the default
//! track; and the undamped foundation, refused by name. For each: the start-up time, the pole
//! pairs and the worst frequency-response error against the exact model over 0.1-500 Hz.
//!
//! `cargo run --release --example forced_corners`

use std::time::Instant;

use trackvehicle::model::forced::accuracy::{log_grid, worst_error};
use trackvehicle::model::forced::ForcedResponse;
use trackvehicle::model::Params;

fn main() {
    // Factors of track.k, of l1 and l2, of rho A (rho and A each by its square root), of s.
    let corners: [(f64, f64, f64, f64); 7] = [
        (0.3, 2.0, 4.0, 3.0),
        (0.45, 1.5, 4.0, 3.0),
        (0.3, 2.0, 2.0, 3.0),
        (0.35, 1.8, 4.0, 2.0),
        (0.3, 2.0, 4.0, 1.0),
        (0.05, 1.0, 1.0, 1.0),
        (0.0, 1.0, 1.0, 1.0),
    ];
    for (kf, lf, rf, sf) in corners {
        for vf in [0.0, 0.3, 0.6, 0.9] {
            let mut p = Params::default();
            p.track.k *= kf;
            p.vehicle.l1 *= lf;
            p.vehicle.l2 *= lf;
            p.track.rho *= rf.sqrt();
            p.track.area *= rf.sqrt();
            p.track.s *= sf;
            p.v = vf * p.critical_velocity();
            let zeta = p.track.k / (2.0 * (p.rho_a() * p.track.s).sqrt());
            let t = Instant::now();
            let r = ForcedResponse::new(&p, 0.0, false);
            let ms = t.elapsed().as_secs_f64() * 1e3;
            let head = format!(
                "k x{kf}, l x{lf}, rho A x{rf}, s x{sf}, v {vf} v_cr (damping ratio {zeta:.3}):"
            );
            match r {
                Ok(f) => {
                    let w = worst_error(&p, 0.0, &f.model, &log_grid(0.1, 500.0, 300))
                        .expect("exact model");
                    println!("{head} {ms:.1} ms, {} pairs, {w}", f.fit.fit.order() / 2);
                }
                Err(e) => println!("{head} {ms:.1} ms, refused: {e}"),
            }
        }
    }
}
