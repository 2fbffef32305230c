//! The contact force over the 1 mm x 1 m cosine dip at 30 m/s (the wagon's front wheel) with
//! the dip built into the model (geometry.rs: stepped through every piece a wheel crosses)
//! and fed as an irregularity input the way a master feeds one (held over each step, as
//! fmpy's `simulate_fmu(input=...)` does, or linear over it), at several communication steps
//! (docs/track.md). CSV to stdout: time, the built-in dip at 10 us, then each series at its
//! own sample times (empty elsewhere); the peak dynamic force of each against the first's on
//! stderr.
//!
//! `cargo run --release --example geometry_steps > out/geometry-steps.csv`

use trackvehicle::model::forced::stepper::Inputs;
use trackvehicle::model::forced::{ForcedResponse, Input, INPUTS};
use trackvehicle::model::geometry::{Profile, WheelPath};
use trackvehicle::model::{Channel, Params};

/// How the dip reaches the model.
#[derive(Clone, Copy)]
enum Feed {
    BuiltIn,
    Held,
    Linear,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let p = Params::default();
    let forced = ForcedResponse::new(&p, 0.0, false)?;
    let m = &forced.model;
    let l = p.oriented_lengths();
    let front = l[0].max(l[1]);
    let dip = Profile::cosine_dip("dip", front + 1.5, 1.0, 1e-3)?;
    let path = WheelPath {
        profile: dip.clone(),
        wheel_x: l.to_vec(),
        input: vec![Input::Irregularity1.index(), Input::Irregularity2.index()],
        v: p.v,
        ..Default::default()
    };
    let t_end = 0.12;
    let force = Channel::Contact1F.index();
    let run = |feed: Feed, h: f64| -> Vec<(f64, f64)> {
        let none: Inputs = Inputs::default();
        let mut s = m.quiet();
        let steps = (t_end / h).round() as usize;
        let mut out = vec![(0.0, 0.0)];
        let under = |t: f64| {
            let mut u = [0.0; INPUTS];
            for (j, x) in l.iter().enumerate() {
                u[path.input[j]] = dip.value(x + p.v * t)[0];
            }
            u
        };
        for n in 0..steps {
            let t = n as f64 * h;
            let y = match feed {
                Feed::BuiltIn => {
                    path.step(m, &mut s, &none, t, h).expect("finite");
                    m.output(&s, &path.inputs_at(&none, t + h), force)
                }
                Feed::Held | Feed::Linear => {
                    let (a, b) = (under(t), under(t + h));
                    let mut inputs: Inputs = Inputs {
                        u: a,
                        u_dot: [0.0; INPUTS],
                    };
                    if let Feed::Linear = feed {
                        for i in 0..INPUTS {
                            inputs.u_dot[i] = (b[i] - a[i]) / h;
                        }
                    }
                    m.step(&mut s, &mut inputs, h);
                    // The master sets the next value at the communication point.
                    let next = Inputs {
                        u: b,
                        u_dot: inputs.u_dot,
                    };
                    m.output(&s, &next, force)
                }
            };
            out.push(((n + 1) as f64 * h, y));
        }
        out
    };
    let reference = run(Feed::BuiltIn, 1e-5);
    let series = [
        ("built_in_1ms", run(Feed::BuiltIn, 1e-3), 100),
        ("held_1ms", run(Feed::Held, 1e-3), 100),
        ("held_0.05ms", run(Feed::Held, 5e-5), 5),
        ("held_0.01ms", run(Feed::Held, 1e-5), 1),
        ("linear_1ms", run(Feed::Linear, 1e-3), 100),
    ];
    let peak = |s: &[(f64, f64)]| s.iter().map(|x| x.1).fold(f64::MIN, f64::max);
    let reference_peak = peak(&reference);
    eprintln!("built_in_10us: peak dynamic force {reference_peak:.1} N");
    for (name, s, _) in &series {
        let p = peak(s);
        eprintln!(
            "{name}: peak {p:.1} N ({:+.2} %)",
            100.0 * (p - reference_peak) / reference_peak
        );
    }
    let mut header = vec!["time".to_string(), "built_in_10us".to_string()];
    header.extend(series.iter().map(|s| s.0.to_string()));
    println!("{}", header.join(","));
    for (k, (t, y)) in reference.iter().enumerate() {
        let mut line = format!("{t:.6},{y:.3}");
        for (_, s, every) in &series {
            line.push(',');
            if k % every == 0 {
                line.push_str(&format!("{:.3}", s[k / every].1));
            }
        }
        println!("{line}");
    }
    Ok(())
}
