//! `trackvehicle`: the physics core from the command line.
//!
//! ```text
//! trackvehicle modes    [--params FILE] [--json]
//! trackvehicle simulate [--params FILE] --t-end T --dt H [--initial FILE] --csv OUT
//! trackvehicle frf      [--params FILE] --input NAME --output NAME --f-min F --f-max F
//!                       --points N [--model] [--csv OUT]
//! ```

use std::io::Write;
use std::process::ExitCode;

use trackvehicle::model::diagnosis::explain;
use trackvehicle::model::forced::exact::ExactModel;
use trackvehicle::model::forced::realization::PROBE;
use trackvehicle::model::forced::{ForcedResponse, Input};
use trackvehicle::model::{
    Channel, FreeResponse, InitialOffsets, Params, Spectrum, StaticSolution, VehicleSelection,
};

const USAGE: &str = "usage:
  trackvehicle modes    [--params FILE] [--json]
  trackvehicle simulate [--params FILE] --t-end T --dt H [--initial FILE] --csv OUT
  trackvehicle frf      [--params FILE] --input NAME --output NAME --f-min F --f-max F
                        --points N [--model] [--probe-xi XI] [--csv OUT]
  trackvehicle model-description [MODEL]  (an FMU's modelDescription.xml, from its variable table)
  trackvehicle variables [MODEL]          (its variable table as markdown, docs/variables.md)

  MODEL           TrackVehicle (default), TrackIrregularity or SkyhookController

  --params FILE   parameters as JSON ({\"track\": {...}, \"vehicle\": {...}, \"contact\": {...},
                  \"v\", \"g\"}); missing keys take the defaults of shared/paper/NOTES.md
  --initial FILE  offsets from static equilibrium ({\"z1\", \"z2\", \"Z1\", \"Z2\", \"z1_dot\",
                  \"z2_dot\", \"Z1_dot\", \"Z2_dot\"}); missing keys are 0
  --t-end T       end time [s]        --dt H    output step [s]
  --csv OUT       CSV file of the free response (time and every output)
  --json          machine-readable output
  --input NAME    irregularity1.r, irregularity2.r, actuator1.F, actuator2.F, carbody.F, carbody.M
  --output NAME   an output of the FMU (carbody.z_ddot, contact1.F, ..., rail.z_probe)
  --f-min/--f-max frequency band [Hz], log-spaced --points N (N >= 2)
  --model         also the stepped model's response (vehicle on the fitted continuum)
  --probe-xi XI   moving-frame position of rail.z_probe [m] (default 0)";

/// A command-line failure: a message and whether it was a usage error (exit 2) or not (exit 1).
struct Failure {
    message: String,
    usage: bool,
}

fn fail<T>(message: impl Into<String>) -> Result<T, Failure> {
    Err(Failure {
        message: message.into(),
        usage: false,
    })
}

fn usage<T>(message: impl Into<String>) -> Result<T, Failure> {
    Err(Failure {
        message: message.into(),
        usage: true,
    })
}

/// The parsed options: name -> value ("" for flags).
struct Options(Vec<(String, String)>);

impl Options {
    fn parse(args: &[String], with_value: &[&str], flags: &[&str]) -> Result<Options, Failure> {
        let mut out = Vec::new();
        let mut it = args.iter();
        while let Some(a) = it.next() {
            if flags.contains(&a.as_str()) {
                out.push((a.clone(), String::new()));
            } else if with_value.contains(&a.as_str()) {
                match it.next() {
                    Some(v) => out.push((a.clone(), v.clone())),
                    None => return usage(format!("{a} needs a value")),
                }
            } else {
                return usage(format!("unknown argument '{a}'"));
            }
        }
        Ok(Options(out))
    }

    fn get(&self, name: &str) -> Option<&str> {
        self.0
            .iter()
            .rev()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    fn number(&self, name: &str) -> Result<f64, Failure> {
        let text = match self.get(name) {
            Some(t) => t,
            None => return usage(format!("{name} is required")),
        };
        match text.parse::<f64>() {
            Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
            _ => usage(format!("{name} must be a finite number > 0, got '{text}'")),
        }
    }
}

fn read(path: &str) -> Result<String, Failure> {
    std::fs::read_to_string(path).or_else(|e| fail(format!("cannot read {path}: {e}")))
}

fn params(opts: &Options) -> Result<Params, Failure> {
    let p = match opts.get("--params") {
        Some(path) => Params::from_json(&read(path)?).or_else(|e| fail(format!("{path}: {e}")))?,
        None => Params::default(),
    };
    p.validate_ranges().or_else(|e| fail(e.to_string()))?;
    Ok(p)
}

fn modes(args: &[String]) -> Result<(), Failure> {
    let opts = Options::parse(args, &["--params"], &["--json"])?;
    let p = params(&opts)?;
    let spectrum = Spectrum::solve(&p).or_else(|e| fail(explain(&p, e).to_string()))?;
    let statics = StaticSolution::new(&p).or_else(|e| fail(e.to_string()))?;
    let text = if opts.get("--json").is_some() {
        modes_json(&spectrum, &statics)
    } else {
        modes_text(&p, &spectrum, &statics)
    };
    println!("{text}");
    Ok(())
}

fn modes_json(spectrum: &Spectrum, statics: &StaticSolution) -> String {
    let frequencies: Vec<_> = spectrum
        .modes
        .iter()
        .map(|m| {
            serde_json::json!({
                "re": m.w.re,
                "im": m.w.im,
                "hz": m.hz(),
                "damping_ratio": m.damping_ratio(),
                "kind": m.kind.as_str(),
            })
        })
        .collect();
    let selection = match &spectrum.selection {
        VehicleSelection::FromRigidTrack => "continued from the rigid track".to_string(),
        VehicleSelection::LeastDamped { reason } => format!("eight least damped ({reason})"),
    };
    let region = &spectrum.region;
    let value = serde_json::json!({
        "critical_velocity": spectrum.critical_velocity,
        "count": spectrum.count,
        "unstable": spectrum.is_unstable(),
        "vehicle_mode_rule": selection,
        "search_region": {
            "re_min": region.channel.map_or(region.re_left, |c| c.re_left),
            "re_cut_side": region.re_left,
            "re_max": region.re_right,
            "im_max": region.im_max,
            "channel_half_height": region.channel.map(|c| c.half_height),
        },
        "frequencies": frequencies,
        "static": {
            "contact_force": statics.contact_force,
            "rail_deflection": statics.rail,
            "wheelset": statics.wheelset,
            "carbody": statics.carbody,
            "suspension_force": statics.suspension_force,
        },
    });
    serde_json::to_string_pretty(&value).unwrap_or_default()
}

fn modes_text(p: &Params, spectrum: &Spectrum, statics: &StaticSolution) -> String {
    let mut s = String::new();
    let cut = &spectrum.cut;
    s += &format!(
        "critical velocity v_cr = {:.3} m/s (v = {} m/s, v/v_cr = {:.4})\n",
        spectrum.critical_velocity,
        p.v,
        p.v / spectrum.critical_velocity
    );
    s += &format!(
        "cut: Re w = {:.4} 1/s, {}\n",
        cut.re_max,
        match cut.gap {
            Some(g) => format!("gap |Im w| < {g:.3} 1/s"),
            None => "no gap".into(),
        }
    );
    s += &format!(
        "{} zeros in the search region (argument principle), vehicle modes {}\n\n",
        spectrum.count,
        match &spectrum.selection {
            VehicleSelection::FromRigidTrack => "continued from the rigid track".to_string(),
            VehicleSelection::LeastDamped { reason } =>
                format!("= the eight least damped ({reason})"),
        }
    );
    s += "        Re w [1/s]          Im w [1/s]     f [Hz]   damping   kind\n";
    for m in &spectrum.modes {
        s += &format!(
            "{:>18.10} {:>19.10} {:>10.4} {:>9.5}   {}\n",
            m.w.re,
            m.w.im,
            m.hz(),
            m.damping_ratio(),
            m.kind.as_str()
        );
    }
    if spectrum.is_unstable() {
        s += "\nWARNING: a complex frequency has a positive real part: the moving vehicle is unstable\n";
    }
    s += "\nstatic solution (z down)      wheel 1          wheel 2\n";
    let rows = [
        ("contact force [N]", statics.contact_force),
        ("suspension force [N]", statics.suspension_force),
        ("rail deflection [m]", statics.rail),
        ("wheelset Z [m]", statics.wheelset),
        ("carbody z_i [m]", statics.carbody),
    ];
    for (name, v) in rows {
        s += &format!("{name:<24} {:>16.9e} {:>16.9e}\n", v[0], v[1]);
    }
    s
}

fn simulate(args: &[String]) -> Result<(), Failure> {
    let opts = Options::parse(
        args,
        &["--params", "--t-end", "--dt", "--initial", "--csv"],
        &[],
    )?;
    let p = params(&opts)?;
    let t_end = opts.number("--t-end")?;
    let dt = opts.number("--dt")?;
    let out_path = match opts.get("--csv") {
        Some(path) => path.to_string(),
        None => return usage("--csv is required"),
    };
    let steps = (t_end / dt).round();
    if steps > 1e8 {
        return usage(format!(
            "--t-end / --dt = {steps:.0} steps; at most 1e8 are written"
        ));
    }
    let initial = match opts.get("--initial") {
        Some(path) => {
            InitialOffsets::from_json(&read(path)?).or_else(|e| fail(format!("{path}: {e}")))?
        }
        None => InitialOffsets::default(),
    };
    let response = FreeResponse::new(&p, &initial).or_else(|e| fail(explain(&p, e).to_string()))?;
    let file = std::fs::File::create(&out_path)
        .or_else(|e| fail(format!("cannot create {out_path}: {e}")))?;
    let mut w = std::io::BufWriter::new(file);
    let io = |e: std::io::Error| Failure {
        message: format!("cannot write {out_path}: {e}"),
        usage: false,
    };
    let mut header = String::from("time");
    for c in Channel::ALL {
        header.push(',');
        header.push_str(c.name());
    }
    writeln!(w, "{header}").map_err(io)?;
    let mut state = response.state_at(0.0);
    for n in 0..=(steps as u64) {
        if n > 0 {
            state.step(dt).or_else(|e| fail(e.to_string()))?;
        }
        let o = response.outputs(&state);
        let mut line = format!("{}", state.time());
        for v in o.0 {
            line.push(',');
            line.push_str(&format!("{v:e}"));
        }
        writeln!(w, "{line}").map_err(io)?;
    }
    w.flush().map_err(io)?;
    Ok(())
}

/// The exact frequency response (and with --model the stepped model's) as CSV.
fn frf(args: &[String]) -> Result<(), Failure> {
    let opts = Options::parse(
        args,
        &[
            "--params",
            "--input",
            "--output",
            "--f-min",
            "--f-max",
            "--points",
            "--csv",
            "--probe-xi",
        ],
        &["--model"],
    )?;
    let p = params(&opts)?;
    let input_name = opts.get("--input").unwrap_or("");
    let input = match Input::from_name(input_name) {
        Some(i) => i,
        None => {
            let names: Vec<_> = Input::ALL.iter().map(|i| i.name()).collect();
            return usage(format!(
                "--input '{input_name}' is not an input; allowed: {}",
                names.join(", ")
            ));
        }
    };
    let output_name = opts.get("--output").unwrap_or("");
    let row = match Channel::ALL.iter().find(|c| c.name() == output_name) {
        Some(c) => c.index(),
        None if output_name == "rail.z_probe" => PROBE,
        None => {
            let mut names: Vec<_> = Channel::ALL.iter().map(|c| c.name()).collect();
            names.push("rail.z_probe");
            return usage(format!(
                "--output '{output_name}' is not an output; allowed: {}",
                names.join(", ")
            ));
        }
    };
    let f_min = opts.number("--f-min")?;
    let f_max = opts.number("--f-max")?;
    if f_max < f_min {
        return usage(format!("--f-max {f_max} is below --f-min {f_min}"));
    }
    let points = opts.number("--points")?;
    if !((2.0..=1e6).contains(&points) && points.fract() == 0.0) {
        return usage(format!(
            "--points must be an integer from 2 to 1e6, got {points}"
        ));
    }
    let probe_xi = match opts.get("--probe-xi") {
        Some(t) => match t.parse::<f64>() {
            Ok(x) if x.is_finite() => x,
            _ => return usage(format!("--probe-xi must be a finite number, got '{t}'")),
        },
        None => 0.0,
    };
    let exact = ExactModel::new(&p, probe_xi);
    let model = if opts.get("--model").is_some() {
        let growing = Spectrum::solve(&p)
            .or_else(|e| fail(e.to_string()))?
            .modes
            .iter()
            .any(|m| m.w.re > 0.0);
        Some(ForcedResponse::new(&p, probe_xi, growing).or_else(|e| fail(e.to_string()))?)
    } else {
        None
    };
    let mut text = String::from("f_hz,exact_re,exact_im");
    if model.is_some() {
        text.push_str(",model_re,model_im");
    }
    text.push('\n');
    let n = points as usize;
    for j in 0..n {
        let f = f_min * (f_max / f_min).powf(j as f64 / (n - 1) as f64);
        let s = num_complex::Complex64::new(0.0, 2.0 * std::f64::consts::PI * f);
        let t = exact.transfer(s).or_else(|e| fail(e.to_string()))?[input.index()];
        let h = if row == PROBE {
            t.probe
        } else {
            t.channels[row]
        };
        text.push_str(&format!("{f:e},{:e},{:e}", h.re, h.im));
        if let Some(m) = &model {
            let hm = m.model.transfer(s, row, input.index());
            text.push_str(&format!(",{:e},{:e}", hm.re, hm.im));
        }
        text.push('\n');
    }
    match opts.get("--csv") {
        Some(path) => {
            std::fs::write(path, text).or_else(|e| fail(format!("cannot write {path}: {e}")))
        }
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("modes") => modes(&args[1..]),
        Some("simulate") => simulate(&args[1..]),
        Some("frf") => frf(&args[1..]),
        Some(what @ ("model-description" | "variables")) if args.len() <= 2 => {
            let name = args.get(1).map_or("TrackVehicle", String::as_str);
            match trackvehicle::catalogue::find(name) {
                Some(e) if what == "variables" => {
                    print!("{}", (e.variables_markdown)());
                    Ok(())
                }
                Some(e) => {
                    print!("{}", (e.model_description)());
                    Ok(())
                }
                None => {
                    let known: Vec<&str> = trackvehicle::catalogue::ENTRIES
                        .iter()
                        .map(|e| e.identifier)
                        .collect();
                    usage(format!(
                        "unknown model '{name}'; the models are {}",
                        known.join(", ")
                    ))
                }
            }
        }
        Some("-h") | Some("--help") | Some("help") => {
            println!("{USAGE}");
            Ok(())
        }
        Some(other) => usage(format!("unknown command '{other}'")),
        None => usage("a command is required"),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("trackvehicle: {}", f.message);
            if f.usage {
                eprintln!("{USAGE}");
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}
