//! The P2 force at a dipped joint against the Jenkins formula used in British practice
//! (Jenkins, Stephenson, Clayton, Morland and Lyon, "The effect of track and vehicle parameters
//! on wheel/rail vertical dynamic forces", Railway Engineering Journal 3 (1974) 2-16), on the
//! two-layer track with the equivalent mass, stiffness and damping derived in docs/track.md
//! ("The P2 force against the Jenkins formula"): independent of the closed form but for the
//! equivalent track's three numbers.

mod common;

use common::jenkins::{equivalent_track, joint_run};
use trackvehicle::model::foundation::Layers;
use trackvehicle::model::Params;

/// A 10 mrad joint with 3 m ramps at 20 to 50 m/s: the closed form's P2 - P0 within 15 % of
/// the formula's (the bar; measured 1.06 to 1.10 times it), and its peak near a
/// quarter of the P2 mode's period after the joint (the formula's instant), after the P1
/// peak.
#[test]
fn the_p2_force_at_a_dipped_joint_matches_the_jenkins_formula() {
    let angle = 0.01;
    for v in [20.0, 30.0, 50.0] {
        let mut p = Params::default();
        p.track.layers = Some(Layers::typical_two_layer());
        p.v = v;
        let eq = equivalent_track(&p);
        let run = joint_run(&p, angle, 3.0);
        let (p1, p2) = run.p1_p2(eq.frequency);
        let formula = eq.p2(angle, v);
        let ratio = p2 / formula;
        let t_p2 = run
            .t
            .iter()
            .zip(&run.force)
            .find(|(_, &f)| f == p2)
            .map(|(&t, _)| t)
            .unwrap();
        let quarter = 0.25 / eq.frequency;
        println!(
            "v = {v}: Kt {:.3e} N/m, Mt {:.0} kg, Ct {:.3e} N s/m, P2 mode {:.1} Hz (zeta {:.3}); \
             P1 - P0 {p1:.0} N; P2 - P0 {p2:.0} N at {:.2} ms (quarter period {:.2} ms), \
             Jenkins {formula:.0} N: ratio {ratio:.3}",
            eq.kt,
            eq.mt,
            eq.ct,
            eq.frequency,
            eq.zeta,
            1e3 * t_p2,
            1e3 * quarter
        );
        assert!((ratio - 1.0).abs() < 0.15, "v = {v}: {ratio}");
        assert!((t_p2 / quarter - 1.0).abs() < 0.25, "{t_p2} {quarter}");
        assert!(p1 > p2, "{p1} {p2}");
    }
}
