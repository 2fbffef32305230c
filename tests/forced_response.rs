//! The forced response (inputs: irregularities, actuator forces, carbody force and moment)
//! against the exact frequency-domain model, the static solution under constant loads worked
//! out by hand, and itself at different step sizes.

use num_complex::Complex64 as C64;
use trackvehicle::model::forced::accuracy::{log_grid, worst_error, CHECKED};
use trackvehicle::model::forced::continuum::FitSettings;
use trackvehicle::model::forced::exact::ExactModel;
use trackvehicle::model::forced::realization::PROBE;
use trackvehicle::model::forced::stepper::Inputs;
use trackvehicle::model::forced::{ForcedResponse, Input, INPUTS};
use trackvehicle::model::{Channel, Params, StaticSolution};

fn asymmetric() -> Params {
    let mut p = Params::default();
    let v = &mut p.vehicle;
    v.l1 = 5.0;
    v.l2 = 4.0;
    v.m1 = 1500.0;
    v.m2 = 1200.0;
    v.s1 = 2.2e6;
    v.s2 = 1.8e6;
    v.k1 = 2.5e4;
    v.k2 = 1.5e4;
    v.theta = 5.2e5;
    p
}

/// The defaults at 0, 30 and 80 m/s and the asymmetric vehicle.
fn cases() -> [(&'static str, Params); 4] {
    let at = |v: f64| Params {
        v,
        ..Params::default()
    };
    [
        ("v = 0", at(0.0)),
        ("v = 30", Params::default()),
        ("v = 80", at(80.0)),
        ("asymmetric", asymmetric()),
    ]
}

/// Worst error / allowance over 0.1-500 Hz (accuracy.rs: allowance max(1 % abs(H_exact),
/// 0.1 % of max_f abs(H_exact)), every input and every checked output, the probe included).
fn worst_frf_error(p: &Params) -> (f64, String) {
    let forced = ForcedResponse::new(p, 0.0, false).expect("forced model");
    let worst = worst_error(p, 0.0, &forced.model, &log_grid(0.1, 500.0, 300)).expect("exact");
    (worst.ratio, worst.to_string())
}

#[test]
fn frequency_responses_match_the_exact_model_at_0_30_80_m_per_s_and_asymmetric() {
    for (label, p) in cases() {
        let (worst, at) = worst_frf_error(&p);
        println!("{label}: worst error / allowance {worst:.3e} ({at})");
        assert!(worst < 1.0, "{label}: {worst} at {at}");
    }
}

/// The same bar to 2 kHz (the band the contact forces of short defects need) with the fit's
/// settings for that band (docs/forced.md, "The 2 kHz band"): 20 pole pairs for the defaults.
#[test]
fn frequency_responses_to_2_khz_match_the_exact_model_with_the_settings_for_that_band() {
    let set = FitSettings::for_band(2000.0);
    for (label, p) in cases() {
        let forced = ForcedResponse::with_settings(&p, 0.0, false, &set).expect("forced model");
        let worst =
            worst_error(&p, 0.0, &forced.model, &log_grid(0.1, 2000.0, 400)).expect("exact");
        println!(
            "{label}: {} pairs, to 2 kHz {worst}",
            forced.fit.fit.order() / 2
        );
        assert!(worst.ratio < 1.0, "{label}: {worst}");
    }
}

/// The static state under constant inputs, by hand: the carbody's force and moment balance
/// give the total suspension forces T_i = S_i + Fa_i, the wheelsets pass them on (F_i = T_i),
/// the rail deflects y_i = sum_j B(L_i - L_j, 0) F_j, the contact spring and the irregularity
/// place the wheelsets (Z_i = y_i + r_i + F_i / s_H), the suspension the carbody
/// (z_i = Z_i + S_i / s_i).
#[test]
fn constant_inputs_give_the_static_solution_under_those_loads() {
    let p = asymmetric();
    let forced = ForcedResponse::new(&p, 0.0, false).expect("forced model");
    let statics = StaticSolution::new(&p).expect("statics");
    let u = [1.0e-3, -0.5e-3, 2.0e3, -1.0e3, 5.0e3, 1.3e4];
    let l = p.oriented_lengths();
    let big_l = p.axle_base();
    let (r, fa, fc, mc) = ([u[0], u[1]], [u[2], u[3]], u[4], u[5]);
    // T_1 + T_2 = F_c, L_1 T_1 + L_2 T_2 = -M_c.
    let t1 = (fc * p.vehicle.l2 - mc) / big_l;
    let t = [t1, fc - t1];
    let f = t;
    let y = [0, 1].map(|i| {
        (0..2)
            .map(|j| statics.green_value(l[i] - l[j]) * f[j])
            .sum::<f64>()
    });
    let zw = [0, 1].map(|i| y[i] + r[i] + f[i] / p.contact.s_h);
    let s = [t[0] - fa[0], t[1] - fa[1]];
    let sw = p.suspension_stiffness();
    let zc = [0, 1].map(|i| zw[i] + s[i] / sw[i]);
    let want = [
        (Channel::Contact1F, f[0]),
        (Channel::Contact2F, f[1]),
        (Channel::Contact1RailZ, y[0]),
        (Channel::Contact2RailZ, y[1]),
        (Channel::Wheelset1Z, zw[0]),
        (Channel::Wheelset2Z, zw[1]),
        (Channel::CarbodyZ1, zc[0]),
        (Channel::CarbodyZ2, zc[1]),
        (Channel::Suspension1F, s[0]),
        (Channel::Suspension2F, s[1]),
    ];
    let zero = C64::new(0.0, 0.0);
    for (ch, value) in want {
        let got: f64 = (0..INPUTS)
            .map(|i| (forced.model.transfer(zero, ch.index(), i) * u[i]).re)
            .sum();
        // The state-space model itself, solved densely, and its modal form.
        let dense = forced.realization.steady_state(&u).expect("steady").1[ch.index()];
        assert!(
            (dense - value).abs() < 1e-9 * value.abs(),
            "{}: dense {dense} vs {value}",
            ch.name()
        );
        let err = (got - value).abs() / value.abs();
        println!("{}: {got:.12e} vs {value:.12e} ({err:.1e})", ch.name());
        assert!(err < 1e-9, "{}: {got} vs {value}", ch.name());
    }
    // And by stepping: 60 s at 1 ms with the inputs held reach it.
    let mut state = forced.model.quiet();
    let mut held = Inputs {
        u,
        ..Inputs::default()
    };
    for _ in 0..60_000 {
        forced.model.step(&mut state, &mut held, 1e-3);
    }
    for (ch, value) in want {
        let got = forced.model.output(&state, &held, ch.index());
        assert!(
            (got - value).abs() < 1e-9 * value.abs(),
            "stepped {}: {got} vs {value}",
            ch.name()
        );
    }
    // The rail at the probe (xi = 0): the static Green's function at the wheel distances.
    let yp: f64 = (0..2).map(|j| statics.green_value(-l[j]) * f[j]).sum();
    let got: f64 = (0..INPUTS)
        .map(|i| (forced.model.transfer(zero, PROBE, i) * u[i]).re)
        .sum();
    assert!((got - yp).abs() < 1e-9 * yp.abs(), "probe {got} vs {yp}");
}

/// A piecewise-linear input (knots every 10 ms) fed with its slopes: the outputs at the knots
/// do not depend on the communication step.
#[test]
fn piecewise_linear_inputs_give_the_same_outputs_at_every_step_size() {
    let p = Params::default();
    let forced = ForcedResponse::new(&p, 0.0, false).expect("forced model");
    let knots: Vec<[f64; INPUTS]> = (0..=60)
        .map(|k| {
            let t = k as f64 * 0.01;
            [
                1e-3 * (7.0 * t).sin(),
                1e-3 * (5.0 * t + 1.0).cos(),
                2e3 * (3.0 * t).sin(),
                -1e3 * t,
                5e3 * (11.0 * t).cos(),
                1e4 * (2.0 * t).sin(),
            ]
        })
        .collect();
    let run = |per_knot: usize| -> Vec<Vec<f64>> {
        let h = 0.01 / per_knot as f64;
        let mut s = forced.model.quiet();
        let mut inputs = Inputs::default();
        let mut out = Vec::new();
        for k in 0..knots.len() - 1 {
            inputs.u = knots[k];
            for _ in 0..per_knot {
                for (i, rate) in inputs.u_dot.iter_mut().enumerate() {
                    *rate = (knots[k + 1][i] - knots[k][i]) / 0.01;
                }
                forced.model.step(&mut s, &mut inputs, h);
            }
            out.push(
                CHECKED
                    .iter()
                    .map(|c| forced.model.output(&s, &inputs, c.index()))
                    .collect(),
            );
        }
        out
    };
    let (a, b, c) = (run(100), run(10), run(1));
    let scale: Vec<f64> = (0..CHECKED.len())
        .map(|o| a.iter().map(|r| r[o].abs()).fold(0.0, f64::max))
        .collect();
    let mut worst: f64 = 0.0;
    for k in 0..a.len() {
        for o in 0..CHECKED.len() {
            worst = worst.max((a[k][o] - b[k][o]).abs() / scale[o]);
            worst = worst.max((a[k][o] - c[k][o]).abs() / scale[o]);
        }
    }
    println!("worst relative difference between 0.1, 1 and 10 ms steps: {worst:.2e}");
    assert!(worst < 1e-10, "{worst}");
}

/// The exact irregularity-to-contact-force receptance against the table in the issue that
/// specified the forced response (two significant digits, computed independently of this
/// code from the pole-free characteristic matrix).
#[test]
fn exact_receptance_matches_the_independently_computed_table() {
    let exact = ExactModel::new(&Params::default(), 0.0);
    let table = [
        (0.5, 1.6e5),
        (1.0, 7.9e5),
        (2.0, 1.0e7),
        (5.0, 1.3e6),
        (10.0, 3.5e6),
        (20.0, 2.2e7),
        (46.0, 4.2e8),
        (100.0, 1.0e8),
        (200.0, 2.2e8),
        (500.0, 1.2e9),
    ];
    for (f, want) in table {
        let h = exact
            .frequency_response(Input::Irregularity1, Channel::Contact1F, f)
            .expect("exact")
            .norm();
        // Two significant digits: within half a unit of the second digit.
        assert!(
            (h - want).abs() <= 0.051 * want,
            "{f} Hz: {h:.3e} vs {want:.1e}"
        );
    }
}

/// The fitted continuum's poles are stable and cluster at the cut (Re w = -k / (2 rho A)), where
/// the exact receptance has its branch cut; every mode of the stepped model decays.
#[test]
fn fitted_poles_cluster_at_the_cut_and_the_model_is_stable() {
    use trackvehicle::model::forced::fit::Pole;
    for p in [
        Params::default(),
        Params {
            v: 0.0,
            ..Params::default()
        },
        Params {
            v: 80.0,
            ..Params::default()
        },
        asymmetric(),
    ] {
        let forced = ForcedResponse::new(&p, 0.0, false).expect("forced model");
        let cut = -p.track.k / (2.0 * p.rho_a());
        let re: Vec<f64> = forced
            .fit
            .fit
            .poles
            .iter()
            .map(|q| match q {
                Pole::Real(a) => *a,
                Pole::Pair(a) => a.re,
            })
            .collect();
        let (lo, hi) = re
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(*x), b.max(*x)));
        println!(
            "v = {}: fitted poles Re from {lo:.1} to {hi:.1}, cut at {cut:.1}",
            p.v
        );
        // The slowest fitted pole sits near the cut (the singularity nearest the axis): within
        // half the cut's distance from the axis (31 % right of it with the defaults).
        assert!(
            hi < 0.0 && (hi - cut).abs() < 0.5 * cut.abs(),
            "{hi} vs {cut}"
        );
        assert!(forced.model.lambda.iter().all(|l| l.re < 0.0));
    }
}

/// All outputs at once equal the outputs one by one.
#[test]
fn outputs_at_once_equal_outputs_one_by_one() {
    use trackvehicle::model::forced::realization::OUTPUTS;
    let forced = ForcedResponse::new(&Params::default(), 0.0, false).expect("forced model");
    let mut s = forced.model.quiet();
    let mut inputs = Inputs {
        u: [1e-3, -2e-3, 10.0, 20.0, -30.0, 40.0],
        u_dot: [1e-2, 0.0, 0.0, 5.0, 0.0, -3.0],
    };
    for _ in 0..37 {
        forced.model.step(&mut s, &mut inputs, 7e-4);
    }
    let mut y = [0.0; OUTPUTS];
    forced.model.outputs_into(&s, &inputs, &mut y);
    for (o, yo) in y.iter().enumerate() {
        let one = forced.model.output(&s, &inputs, o);
        let scale = forced.model.output_scale(&s, &inputs, o);
        assert!(
            (one - yo).abs() <= 1e-14 * scale,
            "{o}: {one} vs {yo} (scale {scale})"
        );
    }
}
