//! Criterion benchmarks of the physics core: the spectrum solve for the default parameters
//! (all zeros, count proof, mode vectors), the free-response set-up, the building blocks of the
//! characteristic function, one exact modal step with every output, the forced response, the
//! geometry, trains and the layered foundations.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use num_complex::Complex64 as C64;
use trackvehicle::model::beam::MovingBeam;
use trackvehicle::model::system::System;
use trackvehicle::model::*;

fn release() -> InitialOffsets {
    InitialOffsets {
        z1: 0.01,
        z2: 0.005,
        ..Default::default()
    }
}

fn spectrum(c: &mut Criterion) {
    let p = Params::default();
    let mut g = c.benchmark_group("spectrum");
    g.bench_function("solve_default", |b| {
        b.iter(|| Spectrum::solve(black_box(&p)).unwrap())
    });
    g.bench_function("solve_default_with_statics_and_fit", |b| {
        b.iter(|| FreeResponse::new(black_box(&p), &release()).unwrap())
    });
    let fast = Params { v: 450.0, ..p };
    g.bench_function("solve_v450_twelve_zeros", |b| {
        b.iter(|| Spectrum::solve(black_box(&fast)).unwrap())
    });
    g.finish();
}

fn characteristic(c: &mut Criterion) {
    let p = Params::default();
    let sys = System::new(&p);
    let beam = MovingBeam::new(&p);
    let w = C64::new(-34.0, 290.0);
    let mut g = c.benchmark_group("characteristic");
    g.bench_function("factor_quartic", |b| {
        b.iter(|| beam.factor(black_box(w)).unwrap())
    });
    let f = beam.factor(w).unwrap();
    g.bench_function("green_value", |b| b.iter(|| f.green_value(black_box(4.5))));
    g.bench_function("green_with_derivatives", |b| {
        b.iter(|| f.green(black_box(4.5)))
    });
    g.bench_function("det_m", |b| b.iter(|| sys.det(black_box(w)).unwrap()));
    g.finish();
}

fn stepping(c: &mut Criterion) {
    let r = FreeResponse::new(&Params::default(), &release()).unwrap();
    let mut g = c.benchmark_group("step");
    let mut s = r.state_at(0.0);
    g.bench_function("step_1ms_and_all_outputs", |b| {
        b.iter(|| {
            s.step(black_box(1e-3)).unwrap();
            if s.time() > 5.0 {
                s = r.state_at(0.0);
            }
            r.outputs(black_box(&s))
        })
    });
    let mut s = r.state_at(0.0);
    let mut h = 1e-3;
    g.bench_function("step_variable_h_and_all_outputs", |b| {
        b.iter(|| {
            h = if h > 1.5e-3 { 0.7e-3 } else { h * 1.01 };
            s.step(black_box(h)).unwrap();
            if s.time() > 5.0 {
                s = r.state_at(0.0);
            }
            r.outputs(black_box(&s))
        })
    });
    let s = r.state_at(0.3);
    g.bench_function("rail_field_at_one_xi", |b| {
        b.iter(|| r.rail_field(&s, black_box(17.0)))
    });
    g.bench_function("rail_value_at_one_xi", |b| {
        b.iter(|| r.rail_value(&s, black_box(17.0)))
    });
    g.bench_function("rail_value_between_the_wheels", |b| {
        b.iter(|| r.rail_value(&s, black_box(1.0)))
    });
    g.bench_function("direct_evaluation_at_t", |b| {
        b.iter(|| r.state_at(black_box(0.37)))
    });
    g.finish();
}

/// The forced response: start-up (fit, realization, diagonalisation) and one step with every
/// input ramping and every output read.
fn forced(c: &mut Criterion) {
    use trackvehicle::model::forced::realization::OUTPUTS;
    use trackvehicle::model::forced::stepper::Inputs;
    use trackvehicle::model::forced::ForcedResponse;
    let p = Params::default();
    let mut g = c.benchmark_group("forced");
    g.bench_function("start-up (fit + realization + modal form)", |b| {
        b.iter(|| ForcedResponse::new(black_box(&p), 0.0, false).unwrap())
    });
    // The softer track (the first attempt suffices) and the set of 300 random ones
    // that needed the most pole pairs (examples/params/hardest_fit.json, docs/forced.md).
    let mut soft = p;
    soft.track.s = 2e7;
    soft.track.k = 1e4;
    soft.v = 40.0;
    let hard = Params::from_json(include_str!("../examples/params/hardest_fit.json")).unwrap();
    for (name, q) in [
        ("softer track", soft),
        ("the hardest of 300 random sets", hard),
    ] {
        g.bench_function(format!("start-up, {name}"), |b| {
            b.iter(|| ForcedResponse::new(black_box(&q), 0.0, false).unwrap())
        });
    }
    let forced = ForcedResponse::new(&p, 0.0, false).unwrap();
    let mut s = forced.model.quiet();
    let mut inputs = Inputs {
        u: [1e-4, 2e-4, 10.0, 20.0, 30.0, 40.0],
        u_dot: [1e-3, -1e-3, 1.0, -1.0, 2.0, -2.0],
    };
    g.bench_function("step, all inputs ramping, all outputs", |b| {
        b.iter(|| {
            forced.model.step(&mut s, &mut inputs, black_box(1e-3));
            let mut y = [0.0; OUTPUTS];
            forced.model.outputs_into(&s, &inputs, &mut y);
            inputs.u = [1e-4, 2e-4, 10.0, 20.0, 30.0, 40.0];
            black_box(y)
        })
    });
    g.finish();
    // The hardest corner found (tests/forced_property.rs, examples/params): a lightly damped
    // track under an 18 m wheelbase, 52 pole pairs; ten samples.
    let corner =
        Params::from_json(include_str!("../examples/params/lightly_damped_18m.json")).unwrap();
    let mut g = c.benchmark_group("forced_corner");
    g.sample_size(10);
    g.bench_function("start-up, lightly damped under an 18 m wheelbase", |b| {
        b.iter(|| ForcedResponse::new(black_box(&corner), 0.0, false).unwrap())
    });
    g.finish();
}

/// Track geometry and wheel defects (docs/track.md): a measured 1 km profile parsed (1 cm
/// and 25 cm samples, from text: the file's read is the disk's), and a 1 ms step of the
/// forced response over a flat track, over a dipped joint and with an eighth-order
/// out-of-roundness on both wheels (every breakpoint a wheel crosses is a sub-step).
fn geometry(c: &mut Criterion) {
    use trackvehicle::model::defects::Defect;
    use trackvehicle::model::forced::stepper::Inputs;
    use trackvehicle::model::forced::{ForcedResponse, Input};
    use trackvehicle::model::geometry::{Profile, WheelPath};
    let mut g = c.benchmark_group("geometry");
    for dx in [0.01, 0.25] {
        let n = (1000.0 / dx) as usize;
        let mut text = String::from("x,r\n");
        for k in 0..=n {
            let x = k as f64 * dx;
            let r = 1e-3 * (0.37 * x).sin() + 3e-4 * (2.9 * x).cos();
            text.push_str(&format!("{x},{r:e}\n"));
        }
        g.bench_function(format!("load a 1 km profile, {} samples", n + 1), |b| {
            b.iter(|| Profile::from_csv(black_box(&text)).unwrap())
        });
    }
    let p = Params::default();
    let forced = ForcedResponse::new(&p, 0.0, false).unwrap();
    let path = |profile: Profile, defect: Option<Defect>| WheelPath {
        profile,
        wheel_x: p.oriented_lengths().to_vec(),
        input: vec![Input::Irregularity1.index(), Input::Irregularity2.index()],
        v: p.v,
        defects: defect
            .map(|d| vec![d.build("wheelset1").unwrap(), d.build("wheelset2").unwrap()])
            .unwrap_or_default(),
    };
    let oor = Defect {
        oor_order: 8.0,
        oor_amplitude: 1e-5,
        ..Default::default()
    };
    // The joint under the front wheel during the step measured (t = 0.1 s).
    let x_joint = p.oriented_lengths()[0] + p.v * 0.1005;
    for (name, path) in [
        ("flat track", path(Profile::flat(), None)),
        (
            "a dipped joint under a wheel",
            path(
                Profile::dipped_joint("j", x_joint, 0.01, 0.5).unwrap(),
                None,
            ),
        ),
        (
            "out-of-roundness of order 8",
            path(Profile::flat(), Some(oor)),
        ),
    ] {
        let s0 = forced.model.quiet();
        let external = Inputs::<[f64; 6]>::default();
        g.bench_function(format!("1 ms step, {name}"), |b| {
            b.iter(|| {
                let mut s = s0.clone();
                if path.active(0.1, 1e-3) {
                    path.step(&forced.model, &mut s, &external, 0.1, black_box(1e-3))
                        .unwrap();
                } else {
                    let mut e = external;
                    forced.model.step(&mut s, &mut e, black_box(1e-3));
                }
                black_box(s)
            })
        });
    }
    g.finish();
}

/// A shipped configuration, assembled.
fn train(name: &str) -> trackvehicle::model::train::Train {
    let path = format!("{}/configs/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).expect("a shipped configuration");
    let c = trackvehicle::model::config::TrainConfig::from_json(&text).expect("valid");
    trackvehicle::model::train::Train::new(&c)
}

/// The general vehicle (issue 10): every zero with its count for the coach, the freight
/// wagon and four coaches (from its coach's, train/coupled.rs), and one exact step of the coach's free response with every channel.
fn trains(c: &mut Criterion) {
    use trackvehicle::model::train::TrainResponse;
    let p = Params::default();
    let mut g = c.benchmark_group("train");
    g.sample_size(10);
    for name in ["coach", "freight", "train4"] {
        let t = train(name);
        g.bench_function(format!("spectrum, {name}"), |b| {
            b.iter(|| t.spectrum(black_box(&p)).unwrap())
        });
    }
    let t = train("coach");
    let mut offsets = vec![0.0; 2 * t.dofs.len()];
    offsets[0] = 0.01;
    let r = TrainResponse::new(&t, &p, &offsets).unwrap();
    let mut out = vec![0.0; r.channels().len()];
    let mut s = r.state_at(0.0);
    g.sample_size(100);
    g.bench_function("coach step_1ms_and_all_outputs", |b| {
        b.iter(|| {
            s.step(black_box(1e-3)).unwrap();
            if s.time() > 5.0 {
                s = r.state_at(0.0);
            }
            r.outputs_into(black_box(&s), &mut out);
            out[0]
        })
    });
    // The forced response of the bogie vehicles: start-up (fit, realisation, modal form and
    // the check against the exact transfers) and a step with every input ramping and every
    // channel read.
    {
        use trackvehicle::model::forced::continuum::FitSettings;
        use trackvehicle::model::forced::stepper::Inputs;
        use trackvehicle::model::train::TrainForced;
        g.sample_size(10);
        for name in ["coach", "freight"] {
            let t = train(name);
            g.bench_function(format!("forced start-up, {name}"), |b| {
                b.iter(|| {
                    TrainForced::new(&t, black_box(&p), false, &FitSettings::default()).unwrap()
                })
            });
        }
        let f = TrainForced::new(&t, &p, false, &FitSettings::default()).unwrap();
        let mut s = f.model.quiet();
        let mut inputs = Inputs::zeros(f.model.inputs());
        for (k, (u, r)) in inputs.u.iter_mut().zip(inputs.u_dot.iter_mut()).enumerate() {
            *u = 1e-6 * (k as f64 + 1.0);
            *r = 1e-9;
        }
        let start = inputs.clone();
        let mut y = vec![0.0; f.model.outputs()];
        g.sample_size(100);
        g.bench_function("coach forced step, all inputs ramping, all outputs", |b| {
            b.iter(|| {
                f.model.step(&mut s, &mut inputs, black_box(1e-3));
                if inputs.u[0] > 1e-3 {
                    inputs = start.clone();
                }
                f.model.outputs_into(&s, &inputs, &mut y);
                y[0]
            })
        });
    }
    g.finish();
}

/// The layered foundations (docs/performance.md, "Layered foundations"): one factorisation of
/// N(lambda; w), the cut's extent, the wagon's spectrum with its count and the forced
/// response's start-up (500 Hz band), on the typical two- and three-layer tracks at 30 m/s.
fn layered(c: &mut Criterion) {
    use trackvehicle::model::forced::ForcedResponse;
    use trackvehicle::model::foundation::Layers;
    let mut g = c.benchmark_group("layered");
    g.sample_size(10);
    for (name, layers) in [
        ("two_layer", Layers::typical_two_layer()),
        ("three_layer", Layers::typical_three_layer()),
    ] {
        let mut p = Params::default();
        p.track.layers = Some(layers);
        let beam = MovingBeam::new(&p);
        let w = C64::new(-34.0, 290.0);
        g.bench_function(format!("{name} factor"), |b| {
            b.iter(|| beam.factor(black_box(w)).unwrap())
        });
        // The cut computed (a first solve's; a thread remembers its last four).
        let layered =
            trackvehicle::model::foundation::LayeredBeam::new(p.ei(), p.rho_a(), p.v, layers);
        g.bench_function(format!("{name} cut"), |b| {
            b.iter(|| black_box(&layered).compute_cut())
        });
        g.bench_function(format!("{name} spectrum at 30 m/s"), |b| {
            b.iter(|| Spectrum::solve(black_box(&p)).unwrap())
        });
        // The same as a first solve: v moved by 1e-9 m/s at each of 1000 calls in turn, so that
        // the thread's remembered cuts never match.
        let mut i = 0u32;
        g.bench_function(format!("{name} spectrum at 30 m/s, first solve"), |b| {
            b.iter(|| {
                i = (i + 1) % 1000;
                let q = Params {
                    v: 30.0 + 1e-9 * f64::from(i),
                    ..p
                };
                Spectrum::solve(black_box(&q)).unwrap()
            })
        });
        g.bench_function(format!("{name} forced start-up at 30 m/s"), |b| {
            b.iter(|| ForcedResponse::new(black_box(&p), 0.0, false).unwrap())
        });
    }
    g.finish();
}

criterion_group!(
    benches,
    spectrum,
    characteristic,
    stepping,
    forced,
    geometry,
    trains,
    layered
);
criterion_main!(benches);
