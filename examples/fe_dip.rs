//! The finite-element reference for the forced response: convergence of the cosine-dip metrics
//! and of the physical release (docs/validation.md, "Finite-element reference for the cosine
//! dip").
//!
//! ```text
//! cargo run --release --example fe_dip            # the tables (about 4.5 min on 2 cores)
//! cargo run --release --example fe_dip -- csv     # the dip series at the chosen resolution
//! ```
//!
//! Default parameters, v = 30 m/s; a cosine dip 1 mm deep and 1 m long under both wheels,
//! reached by the leading wheel 0.1 s after the release from the static state (x0 = 7.5 m);
//! window [0, 1] s. Time steps divide the dip's duration 1/30 s and the node-crossing interval
//! h / v, so the instants where r_i'' jumps (the dip's ends) and where the load moves to the
//! next element fall on steps: there the contact force has a corner in F' (the minimum of
//! dF_1 sits on one), and a grid that straddles it misses the extremum by up to |F'| dt.
//! Prints markdown tables:
//! 1. and 2. the element length refined at dt = 1/24000 s with Richardson extrapolation, plain
//!    element and with the interior flexibility;
//! 3. and 4. the time step refined at h = 0.05 m (interior flexibility), without and with
//!    Richardson extrapolation;
//! 5. the converged values at the chosen resolution, with the error estimate: the sum of the
//!    changes to the finest element length (table 2), to the finest time step (table 4) and to
//!    doubled margins;
//! 6. the extremes between the samples: a run at a step 16 times finer, its extremes over all
//!    samples against those over the chosen grid (the correction to continuous time);
//! 7. the physical release (carbody 10 mm below equilibrium, smooth rail): contact forces at a
//!    few times at the chosen resolution, with the changes to h/2, dt/2 and doubled margins.
//!
//! The metrics' extremes are over the samples t_n = n dt; table 5 compares the finer step's
//! run on the chosen run's grid, so its estimate is for that grid's extremes.

use std::time::Instant;

use trackvehicle::model::{InitialOffsets, Params, StaticSolution};
use trackvehicle_reference::{
    cosine_dip, release, sample_at, CosineDip, DipMetrics, DipResponse, FeConfig, FeError, FeSeries,
};

const T_END: f64 = 1.0;
const DELAY: f64 = 0.1;
const DEPTH: f64 = 1e-3;
const LENGTH: f64 = 1.0;
const H_LEVELS: [f64; 4] = [0.2, 0.1, 0.05, 0.025];
/// 1/12000 s and its halvings: 1/30 s (the dip) and h / v are whole numbers of steps.
const DT_LEVELS: [f64; 4] = [1.0 / 12000.0, 1.0 / 24000.0, 1.0 / 48000.0, 1.0 / 96000.0];
/// The chosen resolution: h = 0.05 m, dt = 1/24000 s, Richardson, interior flexibility.
const CHOSEN: (f64, f64) = (0.05, 1.0 / 24000.0);
const RELEASE_TIMES: [f64; 5] = [0.0, 0.01, 0.05, 0.1, 0.5];

fn config(h: f64, dt: f64, richardson: bool, interior: bool) -> FeConfig {
    FeConfig {
        element_length: h,
        dt,
        t_end: T_END,
        richardson,
        interior_flexibility: interior,
        ..Default::default()
    }
}

fn chosen() -> FeConfig {
    config(CHOSEN.0, CHOSEN.1, true, true)
}

/// Dip runs, each made once: (settings, response, wall time [s]).
struct Runs {
    p: Params,
    dip: CosineDip,
    done: Vec<(FeConfig, DipResponse, f64)>,
}

impl Runs {
    fn get(&mut self, cfg: FeConfig) -> Result<(&DipResponse, f64), FeError> {
        let k = match self.done.iter().position(|x| x.0 == cfg) {
            Some(k) => k,
            None => {
                let clock = Instant::now();
                let r = cosine_dip(&self.p, &self.dip, &cfg)?;
                self.done.push((cfg, r, clock.elapsed().as_secs_f64()));
                self.done.len() - 1
            }
        };
        let (_, r, secs) = &self.done[k];
        Ok((r, *secs))
    }

    /// Metrics and wall time.
    fn metrics(&mut self, cfg: FeConfig) -> Result<(DipMetrics, f64), FeError> {
        self.get(cfg).map(|(r, secs)| (r.metrics, secs))
    }
}

/// x to 8 significant digits.
fn sig(x: f64) -> String {
    let digits = 7 - x.abs().log10().floor().clamp(-20.0, 7.0) as i32;
    format!("{x:.*}", digits.max(0) as usize)
}

/// Relative change from a to b.
fn rel(a: f64, b: f64) -> f64 {
    (b - a) / a.abs()
}

/// A table of the metrics over refinement levels: the first level's values, the relative change
/// from each level to the next, the last level's values; wall times in the last row.
fn study(title: &str, labels: &[String], runs: &[(DipMetrics, f64)]) {
    println!("### {title}\n");
    let mut head = format!("| metric | {} |", labels[0]);
    for w in labels.windows(2) {
        head += &format!(" {} -> {} |", w[0], w[1]);
    }
    head += &format!(" {} |", labels[labels.len() - 1]);
    println!("{head}");
    println!("|{}", "---|".repeat(labels.len() + 2));
    let names = runs[0].0.named();
    for (k, (name, first)) in names.iter().enumerate() {
        let values: Vec<f64> = runs.iter().map(|r| r.0.named()[k].1).collect();
        let changes: Vec<String> = values
            .windows(2)
            .map(|w| format!("{:+.1e}", rel(w[0], w[1])))
            .collect();
        println!(
            "| {name} | {} | {} | {} |",
            sig(*first),
            changes.join(" | "),
            sig(values[values.len() - 1])
        );
    }
    let walls: Vec<String> = runs.iter().map(|r| format!("{:.1}", r.1)).collect();
    println!("| wall [s] | {} |\n", walls.join(" | "));
}

fn main() -> Result<(), FeError> {
    let p = Params::default();
    let dip = CosineDip::reached_after(&p, DELAY, DEPTH, LENGTH);
    if std::env::args().nth(1).as_deref() == Some("csv") {
        let r = cosine_dip(&p, &dip, &chosen())?;
        let c0 = r.static_force;
        println!("t,dF1,dF2,z0_ddot");
        for x in &r.series.samples {
            let f = x.contact_force;
            println!(
                "{},{},{},{}",
                x.t,
                f[0] - c0[0],
                f[1] - c0[1],
                x.carbody_z_ddot
            );
        }
        return Ok(());
    }
    let mut runs = Runs {
        p,
        dip,
        done: Vec::new(),
    };
    let c0 = StaticSolution::new(&p)?.contact_force;
    println!(
        "Default parameters, v = {} m/s; cosine dip {} mm deep, {} m long at x0 = {} m under \
         both wheels (leading wheel on it at {DELAY}-{:.4} s, trailing at {:.4}-{:.4} s); \
         window 0-{T_END} s; static contact forces {:.1} N, {:.1} N.\n",
        p.v,
        1e3 * DEPTH,
        LENGTH,
        dip.x0,
        DELAY + LENGTH / p.v,
        DELAY + p.axle_base() / p.v,
        DELAY + (p.axle_base() + LENGTH) / p.v,
        c0[0],
        c0[1]
    );

    let dt_space = DT_LEVELS[1];
    let h_labels: Vec<String> = H_LEVELS.iter().map(|h| format!("h = {h}")).collect();
    for (n, (name, interior)) in [("plain element", false), ("interior flexibility", true)]
        .into_iter()
        .enumerate()
    {
        let rows = H_LEVELS
            .iter()
            .map(|&h| runs.metrics(config(h, dt_space, true, interior)))
            .collect::<Result<Vec<_>, _>>()?;
        let title = format!(
            "{}. Element length, {name} (dt = 1/{:.0} s, Richardson)",
            n + 1,
            1.0 / dt_space
        );
        study(&title, &h_labels, &rows);
    }
    let dt_labels: Vec<String> = DT_LEVELS
        .iter()
        .map(|dt| format!("dt = 1/{:.0}", 1.0 / dt))
        .collect();
    for (n, richardson) in [false, true].into_iter().enumerate() {
        let rows = DT_LEVELS
            .iter()
            .map(|&dt| runs.metrics(config(CHOSEN.0, dt, richardson, true)))
            .collect::<Result<Vec<_>, _>>()?;
        let title = format!(
            "{}. Time step, h = {} m, interior flexibility, {}",
            n + 3,
            CHOSEN.0,
            if richardson {
                "Richardson"
            } else {
                "no Richardson"
            }
        );
        study(&title, &dt_labels, &rows);
    }

    // 5. The converged values and their error estimate: the changes to the finest element
    // length (table 2) and to the finest time step (table 4), and to doubled margins.
    let base = chosen();
    let finer_h = FeConfig {
        element_length: H_LEVELS[3],
        ..base
    };
    let finer_dt = FeConfig {
        dt: DT_LEVELS[3],
        ..base
    };
    let margins = FeConfig {
        margin_behind: 2.0 * base.margin_behind,
        margin_ahead: 2.0 * base.margin_ahead,
        ..base
    };
    let (r, secs) = runs.get(base)?;
    let (m, end) = (r.metrics, r.series.end_deflection);
    let (mh, _) = runs.metrics(finer_h)?;
    // The finer step's run on the chosen run's time grid (module docs: sampled extremes).
    let stride = (base.dt / finer_dt.dt).round() as usize;
    let mt = runs
        .get(finer_dt)
        .map(|(r, _)| DipMetrics::of_every(&r.series, r.static_force, stride))?;
    let (r, secs_m) = runs.get(margins)?;
    let (mm, end_m) = (r.metrics, r.series.end_deflection);
    println!(
        "### 5. Converged values (h = {} m, dt = 1/{:.0} s, Richardson, interior flexibility)\n",
        base.element_length,
        1.0 / base.dt
    );
    println!(
        "Run time {secs:.1} s (doubled margins {secs_m:.1} s). Largest |z| of the initial rail \
         at the clamped ends: {end:.1e} m (doubled margins {end_m:.1e} m). Error estimate = \
         sum of the changes to h = {} m (table 2), to dt = 1/{:.0} s (table 4, taken on this \
         run's grid: every {stride}th sample) and to doubled margins. Extremes are over the \
         samples t_n = n dt.\n",
        finer_h.element_length,
        1.0 / finer_dt.dt
    );
    println!("| metric | value | at t [s] | change to finest h | to finest dt | to margins x2 | error estimate | relative |");
    println!("|---|---|---|---|---|---|---|---|");
    let times = [
        m.dynamic_force[0].t_max,
        m.dynamic_force[0].t_min,
        f64::NAN,
        m.dynamic_force[0].t_min,
        m.dynamic_force[1].t_max,
        m.dynamic_force[1].t_min,
        f64::NAN,
        m.dynamic_force[1].t_min,
        {
            let a = &m.carbody_acceleration;
            if a.max.abs() >= a.min.abs() {
                a.t_max
            } else {
                a.t_min
            }
        },
        f64::NAN,
    ];
    for (k, ((name, x), t)) in m.named().into_iter().zip(times).enumerate() {
        let d = [mh, mt, mm].map(|o| o.named()[k].1 - x);
        let err: f64 = d.iter().map(|d| d.abs()).sum();
        let at = if t.is_nan() {
            String::new()
        } else {
            format!("{t:.5}")
        };
        println!(
            "| {name} | {} | {at} | {:+.2e} | {:+.2e} | {:+.2e} | {err:.2e} | {:.1e} |",
            sig(x),
            d[0],
            d[1],
            d[2],
            err / x.abs()
        );
    }

    // 6. Continuous-time extremes: the correction from the chosen grid to a grid 16 times finer.
    let fine_dt = base.dt / 16.0;
    let cfg = FeConfig {
        element_length: 0.1,
        dt: fine_dt,
        t_end: 0.45,
        richardson: false,
        ..base
    };
    let clock = Instant::now();
    let r = cosine_dip(&p, &dip, &cfg)?;
    let secs = clock.elapsed().as_secs_f64();
    let coarse = DipMetrics::of_every(&r.series, r.static_force, 16);
    let all = r.metrics;
    println!(
        "\n### 6. Extremes between the samples (h = 0.1 m, dt = 1/{:.0} s, interior flexibility, \
         0-0.45 s, {secs:.1} s)\n",
        1.0 / fine_dt
    );
    println!(
        "Every sample against every 16th (the grid t_n = n/{:.0} s).\n",
        1.0 / base.dt
    );
    println!("| extreme | on the grid [N or m/s2] | at t [s] | between samples | at t [s] | correction |");
    println!("|---|---|---|---|---|---|");
    let rows = [
        (
            "max dF_1",
            coarse.dynamic_force[0].max,
            coarse.dynamic_force[0].t_max,
            all.dynamic_force[0].max,
            all.dynamic_force[0].t_max,
        ),
        (
            "min dF_1",
            coarse.dynamic_force[0].min,
            coarse.dynamic_force[0].t_min,
            all.dynamic_force[0].min,
            all.dynamic_force[0].t_min,
        ),
        (
            "max dF_2",
            coarse.dynamic_force[1].max,
            coarse.dynamic_force[1].t_max,
            all.dynamic_force[1].max,
            all.dynamic_force[1].t_max,
        ),
        (
            "min dF_2",
            coarse.dynamic_force[1].min,
            coarse.dynamic_force[1].t_min,
            all.dynamic_force[1].min,
            all.dynamic_force[1].t_min,
        ),
        (
            "max z0''",
            coarse.carbody_acceleration.max,
            coarse.carbody_acceleration.t_max,
            all.carbody_acceleration.max,
            all.carbody_acceleration.t_max,
        ),
    ];
    for (name, a, ta, b, tb) in rows {
        println!(
            "| {name} | {} | {ta:.6} | {} | {tb:.7} | {:+.3e} |",
            sig(a),
            sig(b),
            b - a
        );
    }

    // 7. The physical release.
    let initial = InitialOffsets {
        z1: 0.01,
        z2: 0.01,
        ..Default::default()
    };
    let short = |cfg: FeConfig| FeConfig { t_end: 0.5, ..cfg };
    let half_h = FeConfig {
        element_length: 0.5 * base.element_length,
        ..base
    };
    let half_dt = FeConfig {
        dt: 0.5 * base.dt,
        ..base
    };
    let mut series: Vec<(FeSeries, f64)> = Vec::new();
    for cfg in [base, half_h, half_dt, margins] {
        let clock = Instant::now();
        let s = release(&p, &initial, &short(cfg))?;
        series.push((s, clock.elapsed().as_secs_f64()));
    }
    println!(
        "\n### 7. Physical release: carbody 10 mm below equilibrium (z1 = z2 = +10 mm), \
         wheelsets at equilibrium, all at rest, smooth rail\n"
    );
    println!(
        "Same resolution; run times {} s (0.5 s each; as chosen, h/2, dt/2, margins x2). \
         Error estimate = sum of the three changes.\n",
        series
            .iter()
            .map(|s| format!("{:.1}", s.1))
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!("| t [s] | wheel | F_i [N] | F_i - c_i0 [N] | change to h/2 | to dt/2 | to margins x2 | error estimate [N] |");
    println!("|---|---|---|---|---|---|---|---|");
    for t in RELEASE_TIMES {
        let at: Vec<[f64; 2]> = series
            .iter()
            .map(|(s, _)| sample_at(s, t).map_or([f64::NAN; 2], |x| x.contact_force))
            .collect();
        for i in 0..2 {
            let d: Vec<f64> = (1..4).map(|j| at[j][i] - at[0][i]).collect();
            println!(
                "| {t} | {} | {:.3} | {:.3} | {:+.2e} | {:+.2e} | {:+.2e} | {:.3} |",
                i + 1,
                at[0][i],
                at[0][i] - c0[i],
                d[0],
                d[1],
                d[2],
                d.iter().map(|d| d.abs()).sum::<f64>()
            );
        }
    }
    Ok(())
}
