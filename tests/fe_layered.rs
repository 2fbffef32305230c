//! The closed form on layered foundations against the finite-element reference extended to
//! them (crates/reference/src/track.rs): a cosine dip at 30 m/s on both typical tracks, the
//! static state at rest, and the same tracks on discrete sleepers, to state how far the
//! smeared model holds (docs/track.md, "Layered foundations").

mod common;

use common::dip::{closed_form, difference_over_swing, dip, finite_elements};
use trackvehicle::model::foundation::Layers;
use trackvehicle::model::{Params, StaticSolution};
use trackvehicle_reference::{FeConfig, FeStatics, FeTrain};

const T_END: f64 = 0.6;
const DT: f64 = 1.0 / 12000.0;

fn on(layers: Layers, v: f64) -> Params {
    let mut p = Params::default();
    p.track.layers = Some(layers);
    p.v = v;
    p
}

fn config(sleepers: Option<f64>) -> FeConfig {
    FeConfig {
        element_length: 0.1,
        dt: DT,
        t_end: T_END,
        interior_flexibility: true,
        sleepers,
        ..Default::default()
    }
}

fn steps() -> usize {
    (T_END / DT).round() as usize
}

/// The check: the dip at 30 m/s within 1 % of the peak swing of the dynamic contact
/// force, both wheels over the whole run. Measured 0.07 % (two layers) and 0.03 % (three) at
/// h = 0.1 m, dt = 1/12000 s; 0.04 % and 0.01 % at h = 0.05 m, dt = 1/24000 s with Richardson
/// extrapolation (examples/fe_layered.rs), so what is left is mostly the element's.
#[test]
fn the_dip_on_smeared_layers_matches_the_finite_elements() {
    for layers in [Layers::typical_two_layer(), Layers::typical_three_layer()] {
        let p = on(layers, 30.0);
        let d = dip(&p);
        let fe = finite_elements(&p, &d, &config(None));
        let ours = closed_form(&p, &d, DT, steps());
        let (rel, swing) = difference_over_swing(&ours, &fe.response);
        println!(
            "{}: max |closed form - finite elements| = {:.3} % of the swing {swing:.0} N",
            layers.kind(),
            100.0 * rel
        );
        assert!(rel < 0.01, "{} {rel}", layers.kind());
        // The response is the dip's: tens of kN (a dip response of zero would pass the bar
        // above only if the closed form's were zero too).
        assert!(swing > 2e4, "{swing}");
    }
}

/// At rest (v = 0) the finite element's static state on the layers is the closed form's: the
/// rail under the wheels to the element's accuracy (measured below 1e-7 relative at h = 0.1 m;
/// the bar 1e-5), and every layer in equilibrium, so the start of the runs above is the one the
/// closed form would compute.
#[test]
fn at_rest_the_layered_finite_elements_carry_the_closed_form_static_rail() {
    for layers in [Layers::typical_two_layer(), Layers::typical_three_layer()] {
        let p = on(layers, 0.0);
        let fe = FeStatics::new(&p, &FeTrain::wagon(&p), &config(None)).unwrap();
        let st = StaticSolution::new(&p).unwrap();
        for i in 0..2 {
            let rel = (fe.rail[i] / st.rail[i] - 1.0).abs();
            println!(
                "{}: rail under wheel {}: finite elements {:.9e} m, closed form {:.9e} m",
                layers.kind(),
                i + 1,
                fe.rail[i],
                st.rail[i]
            );
            assert!(rel < 1e-5, "{rel}");
            let force = (fe.contact_force[i] / st.contact_force[i] - 1.0).abs();
            assert!(force < 1e-12, "{force}");
        }
    }
}

/// The contact force's amplitude at frequency f [Hz] over the samples (t, x) (a single-bin
/// discrete Fourier transform, the mean removed): 2 |sum (x - mean) e^{-2 pi i f t}| / n.
fn amplitude(t: &[f64], x: &[f64], f: f64) -> f64 {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let w = 2.0 * std::f64::consts::PI * f;
    let (re, im) = t.iter().zip(x).fold((0.0, 0.0), |(re, im), (&t, &x)| {
        (
            re + (x - mean) * (w * t).cos(),
            im - (x - mean) * (w * t).sin(),
        )
    });
    2.0 * (re * re + im * im).sqrt() / x.len() as f64
}

/// On discrete sleepers (d = 0.6 m and 0.3 m, the foundation of each length d concentrated on
/// a sleeper) the wheel rolls over a support whose stiffness varies with period d: without any
/// dip the contact force oscillates at the sleeper-passing frequency v / d (50 Hz at 30 m/s
/// for d = 0.6 m), its largest spectral line; and the dip's response departs from the smeared
/// model's by a fraction of its swing that shrinks with the spacing. The numbers are those of
/// docs/track.md ("Discrete sleepers").
#[test]
fn on_discrete_sleepers_the_force_varies_at_the_sleeper_passing_frequency() {
    let p = on(Layers::typical_two_layer(), 30.0);
    let d = dip(&p);
    let ours = closed_form(&p, &d, DT, steps());
    let mut departures = Vec::new();
    for spacing in [0.6, 0.3] {
        let fe = finite_elements(&p, &d, &config(Some(spacing)));
        let (rel, _) = difference_over_swing(&ours, &fe.response);
        // The run without the dip, after its start (the vehicle set in motion at rest).
        let (t, force): (Vec<f64>, Vec<f64>) = fe
            .without
            .series
            .samples
            .iter()
            .filter(|x| x.t >= 0.2)
            .map(|x| (x.t, x.contact_force[0]))
            .unzip();
        let (lo, hi) = force
            .iter()
            .fold((f64::MAX, f64::MIN), |(lo, hi), &x| (lo.min(x), hi.max(x)));
        let passing = p.v / spacing;
        let (f_peak, a_peak) = (1..=600)
            .map(|k| 0.5 * k as f64)
            .map(|f| (f, amplitude(&t, &force, f)))
            .fold((0.0, 0.0), |best, x| if x.1 > best.1 { x } else { best });
        println!(
            "sleepers {spacing} m: dip response departs by {:.3} % of its swing; without the dip \
             F_1 swings {:.0} N, largest line {a_peak:.1} N at {f_peak} Hz (v / d = {passing} Hz)",
            100.0 * rel,
            hi - lo
        );
        assert!((f_peak - passing).abs() <= 2.5, "{f_peak} {passing}");
        departures.push(rel);
    }
    assert!(departures[1] < 0.5 * departures[0], "{departures:?}");
}
