//! Convergence of the finite-element reference to the closed form, and the two starts compared.
//!
//! ```text
//! cargo run --release --example fe_convergence
//! ```
//!
//! Default parameters, the reference release (carbody point 1 +10 mm, point 2 +5 mm, wheelsets
//! at equilibrium and at rest), 1 s. Prints three markdown tables:
//! 1. mesh and step refined together, modal start, against `FreeResponse::outputs`, for the
//!    plain Hermite element and with the element's interior flexibility;
//! 2. the time step alone refined on one mesh (second order, and Richardson extrapolation);
//! 3. the modal start against the static-rail start with the same vehicle offsets;
//! 4. the static check: the vehicle at rest in equilibrium rolling over the mesh, and a
//!    standing load mid-element (the element's interior flexibility);
//! 5. the wheel-rail dynamic stiffness |F_1 / r_1| at the frequencies at which the wheels cross
//!    elements, which sets how the pulsating flexibility of table 4 shows in the force.

use std::time::Instant;

use trackvehicle::model::{Channel, FreeResponse, InitialOffsets, Params, StaticSolution};
use trackvehicle_reference::{
    simulate, FeConfig, FeError, FeSample, FeSeries, FeStart, SmoothRail,
};

const T_END: f64 = 1.0;

/// Element lengths divide l1 = l2 = 4.5 m, so both wheels start on nodes, where the nodal
/// interpolation of the closed-form rail is exact; dt halves with h.
const LEVELS: [(f64, f64); 4] = [
    (4.5 / 20.0, 1e-4),
    (4.5 / 40.0, 5e-5),
    (4.5 / 80.0, 2.5e-5),
    (4.5 / 160.0, 1.25e-5),
];

fn main() -> Result<(), FeError> {
    let p = Params::default();
    let initial = InitialOffsets {
        z1: 0.01,
        z2: 0.005,
        ..Default::default()
    };
    let resp = FreeResponse::new(&p, &initial)?;
    let closed = |t: f64| {
        let o = resp.outputs(&resp.state_at(t));
        (
            [o.get(Channel::Contact1F), o.get(Channel::Contact2F)],
            [o.get(Channel::CarbodyZ1), o.get(Channel::CarbodyZ2)],
        )
    };
    let c0 = resp.statics.contact_force;
    // Dynamic amplitude of the closed form, max_t,i |F_i - c_i0|, on a 1e-5 s grid.
    let amplitude = (0..=(T_END / 1e-5) as usize)
        .map(|n| closed(n as f64 * 1e-5).0)
        .flat_map(|f| [(f[0] - c0[0]).abs(), (f[1] - c0[1]).abs()])
        .fold(0.0, f64::max);
    let run = |h: f64, dt: f64, start: FeStart<'_>, richardson: bool, interior: bool| {
        let cfg = FeConfig {
            element_length: h,
            dt,
            t_end: T_END,
            richardson,
            interior_flexibility: interior,
            ..Default::default()
        };
        let clock = Instant::now();
        let series = simulate(&p, &cfg, start, &SmoothRail)?;
        Ok::<_, FeError>((series, clock.elapsed().as_secs_f64()))
    };
    // Largest |F_FE - F_closed| and |z_FE - z_closed| over both wheels and every step.
    let errors = |s: &FeSeries| {
        s.samples.iter().fold((0.0f64, 0.0f64), |(ef, ez), x| {
            let (f, z) = closed(x.t);
            let df = (0..2).map(|i| (x.contact_force[i] - f[i]).abs());
            let dz = (0..2).map(|i| (x.carbody[i] - z[i]).abs());
            (df.fold(ef, f64::max), dz.fold(ez, f64::max))
        })
    };

    println!("Default parameters, release z1 = +10 mm, z2 = +5 mm, t = 0..{T_END} s.");
    println!("Dynamic amplitude of the closed form, max |F_i - c_i0|: {amplitude:.1} N.\n");
    println!("### 1. Mesh and step refined together (modal start)\n");
    println!("| element | h [m] | dt [s] | elements | max abs(F_FE - F) [N] | % of amplitude | order | max abs(z_FE - z) [m] | order | wall [s] |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (name, interior) in [("plain", false), ("interior flex.", true)] {
        let mut previous: Option<(f64, f64)> = None;
        for (h, dt) in LEVELS {
            let (s, secs) = run(h, dt, FeStart::Modal(&resp), false, interior)?;
            let (ef, ez) = errors(&s);
            let order = |e: Option<f64>, now: f64| {
                e.map_or("".into(), |e| format!("{:.2}", (e / now).log2()))
            };
            println!(
                "| {name} | {h:.6} | {dt:.3e} | {} | {ef:.3} | {:.4} | {} | {ez:.2e} | {} | {secs:.1} |",
                s.mesh.elements,
                100.0 * ef / amplitude,
                order(previous.map(|p| p.0), ef),
                order(previous.map(|p| p.1), ez),
            );
            previous = Some((ef, ez));
        }
    }

    println!(
        "\n### 2. Time step alone, h = {:.4} m (modal start)\n",
        LEVELS[1].0
    );
    println!("Against the same mesh at dt = 1.25e-5 s with Richardson extrapolation, so the");
    println!("spatial error cancels and the temporal error remains.\n");
    println!("| dt [s] | Richardson | max abs(F - F_ref) [N] | order | wall [s] |");
    println!("|---|---|---|---|---|");
    let h = LEVELS[1].0;
    let (reference, _) = run(h, 1.25e-5, FeStart::Modal(&resp), true, false)?;
    let vs_reference = |s: &FeSeries| s.max_force_difference(&reference);
    let mut previous: Option<f64> = None;
    for dt in [4e-4, 2e-4, 1e-4, 5e-5] {
        let (s, secs) = run(h, dt, FeStart::Modal(&resp), false, false)?;
        let e = vs_reference(&s);
        let order = previous.map_or("".into(), |p| format!("{:.2}", (p / e).log2()));
        println!("| {dt:.1e} | no | {e:.3} | {order} | {secs:.1} |");
        previous = Some(e);
    }
    for dt in [4e-4, 2e-4] {
        let (s, secs) = run(h, dt, FeStart::Modal(&resp), true, false)?;
        println!("| {dt:.1e} | yes | {:.3} | | {secs:.1} |", vs_reference(&s));
    }

    let (h, dt) = LEVELS[2];
    println!(
        "\n### 3. Modal start against static-rail start (h = {h:.5} m, dt = {dt:.2e} s, interior \
         flexibility)\n"
    );
    let (modal, _) = run(h, dt, FeStart::Modal(&resp), false, true)?;
    let (physical, _) = run(h, dt, FeStart::StaticRail { initial }, false, true)?;
    // Largest |dF_1|, |dF_2| and |dz_1| between the two runs over t_from <= t <= t_to.
    let window = |t_from: f64, t_to: f64| {
        let mut out = [0.0f64; 3];
        for (a, b) in modal.samples.iter().zip(&physical.samples) {
            if a.t < t_from - 1e-12 || a.t > t_to + 1e-12 {
                continue;
            }
            let forces = a.contact_force.iter().zip(&b.contact_force);
            for (o, (fa, fb)) in out.iter_mut().zip(forces) {
                *o = o.max((fa - fb).abs());
            }
            out[2] = out[2].max((a.carbody[0] - b.carbody[0]).abs());
        }
        out
    };
    println!("Swing = the dynamic amplitude above ({amplitude:.1} N).\n");
    println!("| window [s] | max abs(dF_1) [N] | % of swing | max abs(dF_2) [N] | % of swing | max abs(dz_1) [m] |");
    println!("|---|---|---|---|---|---|");
    for (t_from, t_to) in [
        (0.0, 0.1),
        (0.0, T_END),
        (0.01, 0.1),
        (0.1, 0.5),
        (0.5, T_END),
    ] {
        let [f1, f2, z1] = window(t_from, t_to);
        println!(
            "| {t_from} - {t_to} | {f1:.3} | {:.4} | {f2:.3} | {:.4} | {z1:.2e} |",
            100.0 * f1 / amplitude,
            100.0 * f2 / amplitude
        );
    }
    let f0 = |s: &FeSeries| s.samples[0].contact_force;
    println!(
        "\nContact forces at t = 0: modal start {:.0} N, {:.0} N; static-rail start {:.0} N, {:.0} N \
         (static {:.0} N, {:.0} N).",
        f0(&modal)[0],
        f0(&modal)[1],
        f0(&physical)[0],
        f0(&physical)[1],
        c0[0],
        c0[1]
    );

    println!("\n### 4. Static check (static-rail start, no offsets)\n");
    println!("Rolling: max abs(F_i - c_i0) over 0.2 s at v = 30 m/s, dt = 2.5e-5 s (the wheels");
    println!("cross elements at v/h). Standing (v = 0, leading wheel mid-element, settled 1 s):");
    println!("rail deflection under it minus the exact static value, against the clamped");
    println!("element's F h^3 / (192 E I).\n");
    println!("| h [m] | v/h [Hz] | rolling, plain [N] | rolling, interior flex. [N] | standing, plain [m] | standing, interior flex. [m] | F h^3/(192 E I) [m] | wall [s] |");
    println!("|---|---|---|---|---|---|---|---|");
    let static_rail = FeStart::StaticRail {
        initial: InitialOffsets::default(),
    };
    let statics = StaticSolution::new(&p)?;
    for n in [20.0, 40.0, 80.0, 160.0] {
        let h = 4.5 / n;
        let clock = Instant::now();
        let mut rolling = [0.0; 2];
        let mut standing = [0.0; 2];
        let mut bubble = 0.0;
        for (k, interior) in [false, true].into_iter().enumerate() {
            let cfg = FeConfig {
                element_length: h,
                dt: 2.5e-5,
                t_end: 0.2,
                interior_flexibility: interior,
                ..Default::default()
            };
            let s = simulate(&p, &cfg, static_rail, &SmoothRail)?;
            rolling[k] = s
                .samples
                .iter()
                .flat_map(|x| {
                    (0..2).map(move |i| (x.contact_force[i] - statics.contact_force[i]).abs())
                })
                .fold(0.0, f64::max);
            let mut q = p;
            q.v = 0.0;
            q.vehicle.l1 += 0.5 * h;
            let st = StaticSolution::new(&q)?;
            let cfg = FeConfig {
                dt: 2e-4,
                t_end: 1.0,
                ..cfg
            };
            let s = simulate(&q, &cfg, static_rail, &SmoothRail)?;
            let x = s.samples.last().map_or(FeSample::default(), |x| *x);
            // What is left of the start transient (the exact static state is not the FE's)
            // is taken out through the point flexibility A_0(L_1) / c_10.
            let df = x.contact_force[0] - st.contact_force[0];
            standing[k] = x.rail[0] - st.rail[0] - df * st.rail[0] / st.contact_force[0];
            bubble = st.contact_force[0] * h.powi(3) / (192.0 * q.ei());
        }
        println!(
            "| {h:.6} | {:.0} | {:.3e} | {:.3e} | {:.3e} | {:.3e} | {bubble:.3e} | {:.1} |",
            p.v / h,
            rolling[0],
            rolling[1],
            standing[0],
            standing[1],
            clock.elapsed().as_secs_f64()
        );
    }

    println!("\n### 5. Wheel-rail dynamic stiffness at the element-passing frequencies\n");
    println!(
        "A 10 nm sinusoidal irregularity under wheel 1 (ramped in over 10 ms), h = 0.028125 m,"
    );
    println!(
        "dt = 1e-5 s, interior flexibility; the run minus the same run without it (the system"
    );
    println!("is linear); amplitude of F_1 over 0.04-0.06 s.\n");
    println!("| f [Hz] | abs(F_1 / r_1) [N/m] | / s_H | wall [s] |");
    println!("|---|---|---|---|");
    let cfg = FeConfig {
        element_length: 4.5 / 160.0,
        dt: 1e-5,
        t_end: 0.06,
        interior_flexibility: true,
        ..Default::default()
    };
    let base = simulate(&p, &cfg, static_rail, &SmoothRail)?;
    for f in [133.0, 267.0, 533.0, 1067.0, 2133.0] {
        let clock = Instant::now();
        let (w, a, ramp) = (2.0 * std::f64::consts::PI * f, 1e-8, 0.01);
        let sine = move |i: usize, t: f64| {
            if i != 0 {
                return (0.0, 0.0);
            }
            let (u, du) = if t < ramp {
                (t / ramp, 1.0 / ramp)
            } else {
                (1.0, 0.0)
            };
            let (sin, cos) = (w * t).sin_cos();
            (a * u * sin, a * (du * sin + u * w * cos))
        };
        let s = simulate(&p, &cfg, static_rail, &sine)?;
        let amplitude = s
            .samples
            .iter()
            .zip(&base.samples)
            .filter(|(x, _)| x.t > 0.04)
            .map(|(x, y)| (x.contact_force[0] - y.contact_force[0]).abs())
            .fold(0.0, f64::max);
        println!(
            "| {f:.0} | {:.3e} | {:.2} | {:.1} |",
            amplitude / a,
            amplitude / a / p.contact.s_h,
            clock.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
