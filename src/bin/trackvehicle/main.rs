//! `trackvehicle`: the physics core from the command line, and the FMUs of the workspace
//! (clap; `trackvehicle help` and `trackvehicle <command> --help` list every option).
//!
//! ```text
//! trackvehicle modes    [--params FILE] [--config CONFIG] [--json] [--rigid-track]
//! trackvehicle statics  [--params FILE] [--config CONFIG] [--json]
//! trackvehicle simulate [--params FILE] [--config CONFIG] --t-end T --dt H [--initial FILE]
//!                       --csv OUT
//! trackvehicle frf      [--params FILE] [--config CONFIG] --input NAME --output NAME
//!                       --f-min F --f-max F
//!                       --points N [--model] [--probe-xi XI] [--csv OUT]
//! trackvehicle model-description [MODEL] | variables [MODEL] | fmus
//! trackvehicle package MODEL --binary LIB -o OUT.fmu
//! trackvehicle export CONFIG -o OUT.fmu [--binary LIB]
//! ```
//!
//! Usage errors exit 2 (clap), failures of the model or of files exit 1.

mod package;

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use clap::builder::PossibleValuesParser;
use clap::{Parser, Subcommand};

use trackvehicle::model::config::TrainConfig;
use trackvehicle::model::defects::{Defect, WheelDefect, DEFECT_PARAMETERS};
use trackvehicle::model::diagnosis::explain;
use trackvehicle::model::forced::exact::ExactModel;
use trackvehicle::model::forced::realization::PROBE;
use trackvehicle::model::forced::stepper::{ForcedModel, ForcedState, Inputs};
use trackvehicle::model::forced::{ForcedResponse, Input, INPUTS};
use trackvehicle::model::geometry::{Profile, WheelPath};
use trackvehicle::model::spectrum::SearchRegion;
use trackvehicle::model::train::Train;
use trackvehicle::model::{
    Channel, FreeResponse, InitialOffsets, Params, Spectrum, StaticSolution, VehicleSelection,
};

/// The physics core from the command line, and the FMUs of the workspace.
#[derive(Parser)]
#[command(name = "trackvehicle", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The spectrum (every mode: frequency, damping, kind), the critical velocity and the static
    /// part.
    Modes {
        #[command(flatten)]
        params: ParamsArg,
        /// Machine-readable output.
        #[arg(long)]
        json: bool,
        /// The vehicle's modes on a rigid track (its wheels on their contact springs), for any
        /// configuration, each with the body that holds most of its kinetic energy.
        #[arg(long = "rigid-track")]
        rigid_track: bool,
    },
    /// The static part of any configuration (--config; default the paper's wagon): every
    /// wheel's contact force and rail deflection, every suspension element's and coupler's
    /// force, every degree of freedom.
    Statics {
        #[command(flatten)]
        params: ParamsArg,
        /// Machine-readable output.
        #[arg(long)]
        json: bool,
    },
    /// The free response after a release, as CSV (time and every output).
    Simulate {
        #[command(flatten)]
        params: ParamsArg,
        /// End time [s].
        #[arg(long = "t-end", value_name = "T", value_parser = positive)]
        t_end: f64,
        /// Output step [s].
        #[arg(long, value_name = "H", value_parser = positive)]
        dt: f64,
        /// Offsets from static equilibrium as JSON ({"z1", "z2", "Z1", "Z2", "z1_dot",
        /// "z2_dot", "Z1_dot", "Z2_dot"}); missing keys are 0.
        #[arg(long, value_name = "FILE")]
        initial: Option<String>,
        /// CSV file of the free response.
        #[arg(long, value_name = "OUT")]
        csv: String,
        /// A measured track profile under the wheels: CSV with the header `x,r` (metres, r
        /// positive for a dip, x the track coordinate of contactN.x, linear between samples,
        /// zero outside; docs/track.md). The forced response is stepped through every sample
        /// a wheel crosses and added to the free one.
        #[arg(long, value_name = "FILE")]
        geometry: Option<String>,
        /// Wheel defects as JSON: the FMUs' parameter names and values, e.g.
        /// {"wheelset1.flat.depth": 2e-5, "wheelset1.flat.length": 0.05, "wheelset2.oor.order":
        /// 8, "wheelset2.oor.amplitude": 1e-5} (a configuration's wheelsets by their names;
        /// missing keys take the FMUs' defaults; docs/track.md). Stepped exactly, like
        /// --geometry, with which they add.
        #[arg(long, value_name = "FILE")]
        defects: Option<String>,
    },
    /// The exact frequency response from an input to an output (and with --model the stepped
    /// model's), log-spaced, as CSV.
    Frf {
        #[command(flatten)]
        params: ParamsArg,
        /// The input (TrackVehicle.fmu's: irregularity1.r, ..., carbody.M; with --config, one of
        /// the configuration's exported FMU: irregularityN.r, <element>.Fa, <body>.F, <body>.M).
        #[arg(long)]
        input: String,
        /// An output of the FMU (carbody.z_ddot, contact1.F, ..., rail.z_probe; with --config,
        /// one of the configuration's channels: coach.bogie1.z_ddot, contactN.F, ...).
        #[arg(long)]
        output: String,
        /// Lowest frequency [Hz].
        #[arg(long = "f-min", value_name = "F", value_parser = positive)]
        f_min: f64,
        /// Highest frequency [Hz].
        #[arg(long = "f-max", value_name = "F", value_parser = positive)]
        f_max: f64,
        /// Number of frequencies, 2 to 1e6.
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(2..=1_000_000))]
        points: u32,
        /// Also the stepped model's response (vehicle on the fitted continuum).
        #[arg(long)]
        model: bool,
        /// Moving-frame position of rail.z_probe [m].
        #[arg(long = "probe-xi", value_name = "XI", default_value_t = 0.0, value_parser = finite)]
        probe_xi: f64,
        /// CSV file (default: standard output).
        #[arg(long, value_name = "OUT")]
        csv: Option<String>,
    },
    /// An FMU's modelDescription.xml, from its variable table.
    ModelDescription {
        #[arg(default_value = "TrackVehicle", value_parser = model_names())]
        model: String,
    },
    /// An FMU's variable table as markdown (docs/variables.md).
    Variables {
        #[arg(default_value = "TrackVehicle", value_parser = model_names())]
        model: String,
    },
    /// Every FMU: identifier, crate, library, description, template (tab-separated, for
    /// scripts/build-fmu).
    Fmus,
    /// An FMU's .fmu archive: the description generated from its table, LIB as its binary, its
    /// template (paths relative to the working directory, the repository).
    Package {
        #[arg(value_parser = model_names())]
        model: String,
        /// The built shared library.
        #[arg(long, value_name = "LIB")]
        binary: String,
        /// The .fmu to write.
        #[arg(short = 'o', value_name = "OUT.fmu")]
        out: String,
    },
    /// An FMU of the vehicle configuration CONFIG (docs/vehicles.md): its model description
    /// generated from the configuration, TrackVehicleTrain's binary (the same for every
    /// configuration) and the configuration in resources/. Refused if the configuration does not
    /// solve at its start values.
    Export {
        /// The configuration (JSON, docs/vehicles.md).
        config: String,
        /// The .fmu to write.
        #[arg(short = 'o', value_name = "OUT.fmu")]
        out: String,
        /// TrackVehicleTrain's built shared library (default: libtrack_vehicle_train.so next
        /// to this program, as scripts/build-fmu builds it).
        #[arg(long, value_name = "LIB")]
        binary: Option<String>,
    },
}

#[derive(clap::Args)]
struct ParamsArg {
    /// Parameters as JSON ({"track": {...}, "vehicle": {...}, "contact": {...}, "v", "g"});
    /// missing keys take the defaults of shared/paper/NOTES.md.
    #[arg(long = "params", value_name = "FILE")]
    file: Option<String>,
    /// A vehicle configuration (configs/*.json, docs/vehicles.md): the vehicle and contact,
    /// and its own "track" if it names one; v and g (and a "track" that wins) from --params or
    /// the defaults (frf --model: one vehicle only; a train of several has its exact transfers).
    #[arg(long = "config", value_name = "CONFIG")]
    config: Option<String>,
}

fn positive(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        _ => Err("must be a finite number > 0".into()),
    }
}

fn finite(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err("must be a finite number".into()),
    }
}

fn output_names() -> Vec<&'static str> {
    let mut names: Vec<_> = Channel::ALL.iter().map(|c| c.name()).collect();
    names.push("rail.z_probe");
    names
}

fn model_names() -> PossibleValuesParser {
    PossibleValuesParser::new(
        trackvehicle::catalogue::ENTRIES
            .iter()
            .map(|e| e.identifier),
    )
}

/// A failure after the arguments were parsed (exit 1; clap's usage errors exit 2).
struct Failure(String);

fn fail<T>(message: impl Into<String>) -> Result<T, Failure> {
    Err(Failure(message.into()))
}

/// `text` on standard output. A reader that stops early (`trackvehicle modes | head`) closes
/// the pipe: the rest is not wanted, and that is not a failure (print! would panic).
fn emit(text: &str) -> Result<(), Failure> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            fail(format!("cannot write to standard output: {e}"))
        }
        _ => Ok(()),
    }
}

fn read(path: &str) -> Result<String, Failure> {
    std::fs::read_to_string(path).or_else(|e| fail(format!("cannot read {path}: {e}")))
}

/// A parameter file used with a configuration: the vehicle in one place, the configuration's.
fn track_only(path: &str, text: &str) -> Result<(), Failure> {
    let keys: serde_json::Value = serde_json::from_str(text)
        .or_else(|e| fail(format!("{path}: invalid parameter file: {e}")))?;
    match ["vehicle", "contact"]
        .iter()
        .find(|k| keys.get(**k).is_some())
    {
        Some(k) => fail(format!(
            "{path}: \"{k}\" is given by the configuration with --config; leave only \
             \"track\", \"v\" and \"g\" here"
        )),
        None => Ok(()),
    }
}

/// The configuration at `path`, or the shipped paper's wagon.
fn configuration(path: Option<&str>) -> Result<TrainConfig, Failure> {
    match path {
        Some(path) => {
            TrainConfig::from_json(&read(path)?).or_else(|e| fail(format!("{path}: {e}")))
        }
        None => TrainConfig::from_json(include_str!("../../../configs/wagon.json"))
            .or_else(|e| fail(e.to_string())),
    }
}

/// The track, v and g of --params (or the defaults) for a configuration's vehicle: the file
/// may not give a vehicle of its own.
fn track_params(arg: &ParamsArg) -> Result<Params, Failure> {
    let p = base_params(arg)?;
    p.validate_ranges().or_else(|e| fail(e.to_string()))?;
    Ok(p)
}

/// The parameters of --params (or the defaults), on the configuration's track where it names
/// one and the file gives no "track" of its own (docs/vehicles.md).
fn base_params(arg: &ParamsArg) -> Result<Params, Failure> {
    let (p, own_track) = match arg.file.as_deref() {
        Some(path) => {
            let text = read(path)?;
            if arg.config.is_some() {
                track_only(path, &text)?;
            }
            let keys: serde_json::Value = serde_json::from_str(&text)
                .or_else(|e| fail(format!("{path}: invalid parameter file: {e}")))?;
            (
                Params::from_json(&text).or_else(|e| fail(format!("{path}: {e}")))?,
                keys.get("track").is_some(),
            )
        }
        None => (Params::default(), false),
    };
    match arg.config.as_deref() {
        Some(path) if !own_track => Ok(configuration(Some(path))?.on_track(&p)),
        _ => Ok(p),
    }
}

fn params(arg: &ParamsArg) -> Result<Params, Failure> {
    let mut p = base_params(arg)?;
    if let Some(path) = arg.config.as_deref() {
        p = configuration(Some(path))?
            .wagon_params(&p)
            .or_else(|e| fail(format!("{path}: {}", e.message)))?;
    }
    p.validate_ranges().or_else(|e| fail(e.to_string()))?;
    Ok(p)
}

fn statics(arg: &ParamsArg, json: bool) -> Result<(), Failure> {
    let p = track_params(arg)?;
    let c = configuration(arg.config.as_deref())?;
    let train = Train::new(&c);
    let st = train.statics(&p).or_else(|e| fail(e.to_string()))?;
    let out = if json {
        let wheels: Vec<_> = (0..train.wheels.len())
            .map(|j| {
                serde_json::json!({"name": train.wheels[j], "x": train.wheel_x[j],
                    "contact_force": st.contact_force[j], "rail": st.rail[j]})
            })
            .collect();
        let elements: Vec<_> = st
            .element_force
            .iter()
            .map(|(n, f)| serde_json::json!({"name": n, "force": f}))
            .collect();
        let dofs: Vec<_> = train
            .dofs
            .iter()
            .zip(&st.q)
            .map(|(n, q)| serde_json::json!({"name": n, "value": q}))
            .collect();
        serde_json::json!({"name": c.name, "wheels": wheels, "elements": elements, "dofs": dofs})
            .to_string()
            + "\n"
    } else {
        let mut t = format!("static part of {} (z down)\n", c.name);
        t += &format!(
            "{:<28} {:>10} {:>16} {:>14}\n",
            "wheel", "x [m]", "contact F [N]", "rail [mm]"
        );
        for j in 0..train.wheels.len() {
            t += &format!(
                "{:<28} {:>10.3} {:>16.1} {:>14.4}\n",
                train.wheels[j],
                train.wheel_x[j],
                st.contact_force[j],
                1e3 * st.rail[j]
            );
        }
        t += &format!("{:<28} {:>16}\n", "element", "force [N]");
        for (n, f) in &st.element_force {
            t += &format!("{n:<28} {f:>16.1}\n");
        }
        t
    };
    std::io::stdout()
        .write_all(out.as_bytes())
        .or_else(|e| fail(format!("cannot write: {e}")))
}

fn rigid_modes(arg: &ParamsArg, json: bool) -> Result<(), Failure> {
    track_params(arg)?;
    let c = configuration(arg.config.as_deref())?;
    let modes = Train::new(&c).rigid_track_modes();
    let hz = |w: num_complex::Complex64| w.im / (2.0 * std::f64::consts::PI);
    let ratio = |w: num_complex::Complex64| -w.re / w.norm();
    let text = if json {
        let list: Vec<_> = modes
            .iter()
            .map(|m| {
                serde_json::json!({"re": m.w.re, "im": m.w.im, "hz": hz(m.w),
                    "damping_ratio": ratio(m.w), "dominant": m.dominant, "share": m.share})
            })
            .collect();
        serde_json::json!({"name": c.name, "rigid_track_modes": list}).to_string()
    } else {
        let mut t = format!("{}: modes on a rigid track\n", c.name);
        t += &format!(
            "{:>10} {:>14} {:>28} {:>8}\n",
            "f [Hz]", "damping ratio", "dominant", "share"
        );
        for m in &modes {
            t += &format!(
                "{:>10.3} {:>14.4} {:>28} {:>8.2}\n",
                hz(m.w),
                ratio(m.w),
                m.dominant,
                m.share
            );
        }
        t
    };
    emit(&format!("{text}\n"))
}

fn modes(arg: &ParamsArg, json: bool) -> Result<(), Failure> {
    // A configuration of another shape than the paper's wagon: the general vehicle.
    if arg.config.is_some() {
        let c = configuration(arg.config.as_deref())?;
        if c.wagon_params(&Params::default()).is_err() {
            return general_modes(arg, &c, json);
        }
    }
    let p = params(arg)?;
    let spectrum = Spectrum::solve(&p).or_else(|e| fail(explain(&p, e).to_string()))?;
    let statics = StaticSolution::new(&p).or_else(|e| fail(e.to_string()))?;
    let text = if json {
        modes_json(&spectrum, &statics)
    } else {
        modes_text(&p, &spectrum, &statics)
    };
    emit(&format!("{text}\n"))
}

/// `modes` for any configuration (train.rs): every zero of the region with its kind and the
/// body holding most of its kinetic energy, the static part per wheel and element; the JSON
/// keys of the wagon's where they exist.
fn general_modes(arg: &ParamsArg, c: &TrainConfig, json: bool) -> Result<(), Failure> {
    let p = track_params(arg)?;
    let train = Train::new(c);
    let spectrum = train.spectrum(&p).or_else(|e| fail(e.to_string()))?;
    let statics = train.statics(&p).or_else(|e| fail(e.to_string()))?;
    let hz = |w: num_complex::Complex64| w.im.abs() / (2.0 * std::f64::consts::PI);
    let ratio = |w: num_complex::Complex64| -w.re / w.norm();
    let rule = if spectrum.from_rigid_track {
        "continued from the rigid track".to_string()
    } else if spectrum.from_vehicles {
        "continued from its vehicles, each from the rigid track, into the clusters their copies \
         split into"
            .to_string()
    } else {
        format!(
            "the {} least damped (the continuation from the rigid track does not start from \
             near-equal roots)",
            train.rigid_track_eigenvalues().len()
        )
    };
    let text = if json {
        let frequencies: Vec<_> = spectrum
            .modes
            .iter()
            .map(|m| {
                serde_json::json!({"re": m.w.re, "im": m.w.im, "hz": hz(m.w),
                    "damping_ratio": ratio(m.w), "kind": m.kind.as_str(),
                    "dominant": m.dominant, "share": m.share})
            })
            .collect();
        let value = serde_json::json!({
            "name": c.name,
            "critical_velocity": spectrum.critical_velocity,
            "count": spectrum.count,
            "unstable": spectrum.modes.iter().any(|m| m.w.re > 0.0),
            "vehicle_mode_rule": rule,
            "search_region": region_json(&spectrum.region),
            "frequencies": frequencies,
            "static": {
                "wheels": train.wheels,
                "contact_force": statics.contact_force,
                "rail_deflection": statics.rail,
                "wheelset": train.wheel_dof.iter().map(|d| statics.q[*d]).collect::<Vec<_>>(),
                "elements": statics.element_force.iter().map(|(n, f)| serde_json::json!({"name": n, "force": f})).collect::<Vec<_>>(),
                "dofs": train.dofs.iter().zip(&statics.q).map(|(n, q)| serde_json::json!({"name": n, "value": q})).collect::<Vec<_>>(),
            },
        });
        serde_json::to_string_pretty(&value).unwrap_or_default()
    } else {
        let mut t = format!(
            "{}: {} zeros in the search region (the argument principle's count); vehicle modes: {rule}\n",
            c.name, spectrum.count
        );
        t += &format!(
            "{:>10} {:>12} {:>14} {:>8} {:>28} {:>6}\n",
            "f [Hz]", "Re w [1/s]", "damping ratio", "kind", "dominant", "share"
        );
        for m in spectrum.modes.iter().filter(|m| m.w.im >= 0.0) {
            t += &format!(
                "{:>10.4} {:>12.4} {:>14.4} {:>8} {:>28} {:>6.2}\n",
                hz(m.w),
                m.w.re,
                ratio(m.w),
                m.kind.as_str(),
                m.dominant,
                m.share
            );
        }
        t
    };
    emit(&format!("{text}\n"))
}

/// The search region as `modes --json` writes it.
fn region_json(region: &SearchRegion) -> serde_json::Value {
    serde_json::json!({
        "re_min": region.channel.map_or(region.re_left, |c| c.re_left),
        "re_cut_side": region.re_left,
        "re_max": region.re_right,
        "im_max": region.im_max,
        "channel_half_height": region.channel.map(|c| c.half_height),
    })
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
        VehicleSelection::FromVehicles => "continued from its vehicles".to_string(),
    };
    let value = serde_json::json!({
        "critical_velocity": spectrum.critical_velocity,
        "count": spectrum.count,
        "unstable": spectrum.is_unstable(),
        "vehicle_mode_rule": selection,
        "search_region": region_json(&spectrum.region),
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
            VehicleSelection::FromVehicles => "continued from its vehicles".to_string(),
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

/// The forced response driven by a measured profile (`simulate --geometry`): its model and
/// state, the wheels' path over the profile, and the model's output row of each CSV column.
struct Driven<'a> {
    model: &'a ForcedModel,
    state: ForcedState,
    path: WheelPath,
    rows: Vec<Option<usize>>,
}

impl Driven<'_> {
    /// The profile of `--geometry FILE`, or none.
    fn profile(path: Option<&str>) -> Result<Profile, Failure> {
        match path {
            Some(path) => Profile::from_csv(&read(path)?).or_else(|e| fail(format!("{path}: {e}"))),
            None => Ok(Profile::flat()),
        }
    }

    /// The wheel defects of `--defects FILE` for the wheelsets `names` (the FMUs' parameter
    /// names `<wheelset>.<suffix>` of `defects::DEFECT_PARAMETERS`), one per wheel; empty
    /// without the option.
    fn defects(path: Option<&str>, names: &[String]) -> Result<Vec<Option<WheelDefect>>, Failure> {
        let Some(path) = path else {
            return Ok(Vec::new());
        };
        let map: std::collections::BTreeMap<String, f64> =
            serde_json::from_str(&read(path)?).or_else(|e| fail(format!("{path}: {e}")))?;
        let mut defects = vec![Defect::default(); names.len()];
        for (key, value) in map {
            let found = names.iter().enumerate().find_map(|(j, name)| {
                let suffix = key.strip_prefix(name.as_str())?.strip_prefix('.')?;
                DEFECT_PARAMETERS
                    .iter()
                    .find(|p| p.suffix == suffix)
                    .map(|p| (j, p))
            });
            let Some((j, p)) = found else {
                let suffixes: Vec<&str> = DEFECT_PARAMETERS.iter().map(|p| p.suffix).collect();
                return fail(format!(
                    "{path}: \"{key}\" is not a wheel defect parameter; they are <wheelset>.<{}> with the wheelsets {}",
                    suffixes.join("|"),
                    names.join(", ")
                ));
            };
            (p.set)(&mut defects[j], value);
        }
        names
            .iter()
            .zip(&defects)
            .map(|(name, d)| d.build(name).or_else(|e| fail(format!("{path}: {e}"))))
            .collect()
    }

    /// Steps from t to t + h through every sample a wheel crosses.
    fn step(&mut self, t: f64, h: f64) -> Result<(), Failure> {
        let none = Inputs::zeros(self.model.inputs());
        self.path
            .step(self.model, &mut self.state, &none, t, h)
            .or_else(|e| fail(e.to_string()))
    }

    /// Adds the forced part at t to the columns `out`.
    fn add_into(&self, t: f64, out: &mut [f64]) {
        let inputs = self.path.inputs_at(&Inputs::zeros(self.model.inputs()), t);
        let mut y = vec![0.0; self.model.outputs()];
        self.model.outputs_into(&self.state, &inputs, &mut y);
        for (o, row) in out.iter_mut().zip(&self.rows) {
            if let Some(r) = row {
                *o += y[*r];
            }
        }
    }
}

/// What `simulate` rolls over: a measured profile (`--geometry`) and wheel defects
/// (`--defects`).
#[derive(Clone, Copy)]
struct Track<'a> {
    geometry: Option<&'a str>,
    defects: Option<&'a str>,
}

impl Track<'_> {
    fn any(&self) -> bool {
        self.geometry.is_some() || self.defects.is_some()
    }

    /// The options given, for messages.
    fn options(&self) -> &'static str {
        match (self.geometry, self.defects) {
            (Some(_), Some(_)) => "--geometry and --defects need",
            (None, Some(_)) => "--defects needs",
            _ => "--geometry needs",
        }
    }
}

fn simulate(
    arg: &ParamsArg,
    t_end: f64,
    dt: f64,
    initial: Option<&str>,
    out_path: &str,
    track: Track<'_>,
) -> Result<(), Failure> {
    let steps = (t_end / dt).round();
    if steps > 1e8 {
        return fail(format!(
            "--t-end / --dt = {steps:.0} steps; at most 1e8 are written"
        ));
    }
    if let Some(path) = arg.config.as_deref() {
        let c = configuration(Some(path))?;
        if c.wagon_params(&Params::default()).is_err() {
            return simulate_train(arg, &c, steps as u64, dt, initial, out_path, track);
        }
    }
    let p = params(arg)?;
    let initial = match initial {
        Some(path) => {
            InitialOffsets::from_json(&read(path)?).or_else(|e| fail(format!("{path}: {e}")))?
        }
        None => InitialOffsets::default(),
    };
    let response = FreeResponse::new(&p, &initial).or_else(|e| fail(explain(&p, e).to_string()))?;
    let forced = match track.any() {
        true => Some(
            ForcedResponse::new(&p, 0.0, response.spectrum.is_unstable())
                .or_else(|e| fail(format!("{} the forced response: {e}", track.options())))?,
        ),
        false => None,
    };
    let mut driven = match &forced {
        Some(f) => {
            let names = ["wheelset1".to_string(), "wheelset2".to_string()];
            let path = WheelPath {
                profile: Driven::profile(track.geometry)?,
                wheel_x: p.oriented_lengths().to_vec(),
                input: vec![Input::Irregularity1.index(), Input::Irregularity2.index()],
                v: p.v,
                defects: Driven::defects(track.defects, &names)?,
            };
            let start = path.inputs_at(&Inputs::zeros(INPUTS), 0.0);
            let mut u = [0.0; INPUTS];
            u.copy_from_slice(&start.u);
            Some(Driven {
                model: &f.model,
                state: f.release_from_static_bowl(&InitialOffsets::default(), u),
                path,
                rows: Channel::ALL.iter().map(|c| Some(c.index())).collect(),
            })
        }
        _ => None,
    };
    let file = std::fs::File::create(out_path)
        .or_else(|e| fail(format!("cannot create {out_path}: {e}")))?;
    let mut w = std::io::BufWriter::new(file);
    let io = |e: std::io::Error| Failure(format!("cannot write {out_path}: {e}"));
    let mut header = String::from("time");
    for c in Channel::ALL {
        header.push(',');
        header.push_str(c.name());
    }
    writeln!(w, "{header}").map_err(io)?;
    let mut state = response.state_at(0.0);
    for n in 0..=(steps as u64) {
        if n > 0 {
            if let Some(d) = driven.as_mut() {
                d.step(state.time(), dt)?;
            }
            state.step(dt).or_else(|e| fail(e.to_string()))?;
        }
        let mut o = response.outputs(&state);
        if let Some(d) = &driven {
            d.add_into(state.time(), &mut o.0);
        }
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

/// `simulate --config` for any configuration but the wagon's shape: the general free response
/// from the offsets of `initial` (a JSON object: a degree of freedom's name, or its name with
/// `_dot` for its velocity, to its offset from static equilibrium; missing ones are 0), every
/// channel of the configuration as a CSV column.
fn simulate_train(
    arg: &ParamsArg,
    c: &TrainConfig,
    steps: u64,
    dt: f64,
    initial: Option<&str>,
    out_path: &str,
    track: Track<'_>,
) -> Result<(), Failure> {
    use trackvehicle::model::forced::continuum::FitSettings;
    use trackvehicle::model::train::{TrainForced, TrainInput, TrainResponse};
    let p = track_params(arg)?;
    let train = Train::new(c);
    let n = train.dofs.len();
    let mut offsets = vec![0.0; 2 * n];
    if let Some(path) = initial {
        let map: std::collections::BTreeMap<String, f64> =
            serde_json::from_str(&read(path)?).or_else(|e| fail(format!("{path}: {e}")))?;
        for (key, value) in map {
            let (name, velocity) = match key.strip_suffix("_dot") {
                Some(name) => (name, true),
                None => (key.as_str(), false),
            };
            let Some(d) = train.dofs.iter().position(|d| d == name) else {
                return fail(format!(
                    "{path}: \"{key}\" is not a degree of freedom of {}; they are {} (and each \
                     with _dot)",
                    c.name,
                    train.dofs.join(", ")
                ));
            };
            if !value.is_finite() {
                return fail(format!("{path}: \"{key}\" must be finite"));
            }
            offsets[d + usize::from(velocity) * n] = value;
        }
    }
    let response = TrainResponse::new(&train, &p, &offsets).or_else(|e| fail(e.to_string()))?;
    let channels = train.channels();
    let forced = match track.any() {
        true if train.inputs().is_empty() || c.vehicles.len() > 1 => {
            return fail(format!(
                "{} the forced response, which {} (a train of several vehicles) \
                 does not have yet (docs/vehicles.md, \"The forced response of any vehicle\")",
                track.options(),
                c.name
            ))
        }
        true => Some(
            TrainForced::new(&train, &p, false, &FitSettings::default())
                .or_else(|e| fail(format!("{} the forced response: {e}", track.options())))?,
        ),
        false => None,
    };
    let mut driven = match &forced {
        Some(f) => {
            let input = (0..train.wheels.len())
                .map(|wheel| {
                    let i = TrainInput::Irregularity { wheel };
                    f.inputs
                        .iter()
                        .position(|x| *x == i)
                        .expect("every wheel's input")
                })
                .collect();
            let path = WheelPath {
                profile: Driven::profile(track.geometry)?,
                wheel_x: train.wheel_x.clone(),
                input,
                v: p.v,
                defects: Driven::defects(track.defects, &train.wheels)?,
            };
            let start = path.inputs_at(&Inputs::zeros(f.inputs.len()), 0.0);
            Some(Driven {
                model: &f.model,
                state: f.release(&start.u),
                path,
                rows: channels
                    .iter()
                    .map(|c| f.channels.iter().position(|x| *x == c.0))
                    .collect(),
            })
        }
        _ => None,
    };
    let file = std::fs::File::create(out_path)
        .or_else(|e| fail(format!("cannot create {out_path}: {e}")))?;
    let mut w = std::io::BufWriter::new(file);
    let io = |e: std::io::Error| Failure(format!("cannot write {out_path}: {e}"));
    let header: Vec<&str> = std::iter::once("time")
        .chain(channels.iter().map(|c| c.1.as_str()))
        .collect();
    writeln!(w, "{}", header.join(",")).map_err(io)?;
    let mut state = response.state_at(0.0);
    let mut out = vec![0.0; channels.len()];
    for k in 0..=steps {
        if k > 0 {
            if let Some(d) = driven.as_mut() {
                d.step(state.time(), dt)?;
            }
            state.step(dt).or_else(|e| fail(e.to_string()))?;
        }
        response.outputs_into(&state, &mut out);
        if let Some(d) = &driven {
            d.add_into(state.time(), &mut out);
        }
        let mut line = format!("{}", state.time());
        for v in &out {
            line.push_str(&format!(",{v:e}"));
        }
        writeln!(w, "{line}").map_err(io)?;
    }
    w.flush().map_err(io)?;
    Ok(())
}

/// The frequency band and grid of `frf`.
#[derive(Clone, Copy)]
struct Band {
    f_min: f64,
    f_max: f64,
    points: usize,
}

/// The exact frequency response (and with --model the stepped model's) as CSV.
fn frf(
    arg: &ParamsArg,
    input_name: &str,
    output_name: &str,
    band: Band,
    with_model: bool,
    probe_xi: f64,
    csv: Option<&str>,
) -> Result<(), Failure> {
    if band.f_max < band.f_min {
        return fail(format!(
            "--f-max {} is below --f-min {}",
            band.f_max, band.f_min
        ));
    }
    if let Some(path) = arg.config.as_deref() {
        let c = configuration(Some(path))?;
        if c.wagon_params(&Params::default()).is_err() {
            return frf_train(arg, &c, input_name, output_name, band, with_model, csv);
        }
    }
    let p = params(arg)?;
    let Some(input) = Input::from_name(input_name) else {
        return fail(format!(
            "--input {input_name}: not an input; possible: {}",
            Input::ALL.map(Input::name).join(", ")
        ));
    };
    let row = match Channel::ALL.iter().find(|c| c.name() == output_name) {
        Some(c) => c.index(),
        None if output_name == "rail.z_probe" => PROBE,
        None => {
            return fail(format!(
                "--output {output_name}: not an output; possible: {}",
                output_names().join(", ")
            ))
        }
    };
    let exact = ExactModel::new(&p, probe_xi);
    let model = if with_model {
        let growing = Spectrum::solve(&p)
            .or_else(|e| fail(e.to_string()))?
            .modes
            .iter()
            .any(|m| m.w.re > 0.0);
        Some(ForcedResponse::new(&p, probe_xi, growing).or_else(|e| fail(e.to_string()))?)
    } else {
        None
    };
    let text = frf_csv(&band, |s| {
        let t = exact.transfer(s).or_else(|e| fail(e.to_string()))?[input.index()];
        let h = if row == PROBE {
            t.probe
        } else {
            t.channels[row]
        };
        Ok((
            h,
            model
                .as_ref()
                .map(|m| m.model.transfer(s, row, input.index())),
        ))
    })?;
    write_text(csv, &text)
}

/// The CSV of `frf`: each of the band's log-spaced frequencies f [Hz] with the exact transfer
/// and, where `at` gives one, the model's (`at(s)` at s = 2 pi i f).
fn frf_csv(
    band: &Band,
    at: impl Fn(
        num_complex::Complex64,
    ) -> Result<(num_complex::Complex64, Option<num_complex::Complex64>), Failure>,
) -> Result<String, Failure> {
    let Band {
        f_min,
        f_max,
        points: n,
    } = *band;
    let mut text = String::new();
    let mut with_model = false;
    for j in 0..n {
        let f = f_min * (f_max / f_min).powf(j as f64 / (n - 1) as f64);
        let (h, hm) = at(num_complex::Complex64::new(
            0.0,
            2.0 * std::f64::consts::PI * f,
        ))?;
        text.push_str(&format!("{f:e},{:e},{:e}", h.re, h.im));
        if let Some(hm) = hm {
            with_model = true;
            text.push_str(&format!(",{:e},{:e}", hm.re, hm.im));
        }
        text.push('\n');
    }
    let header = if with_model {
        "f_hz,exact_re,exact_im,model_re,model_im\n"
    } else {
        "f_hz,exact_re,exact_im\n"
    };
    Ok(format!("{header}{text}"))
}

/// `text` into the file `path`, or on standard output.
fn write_text(path: Option<&str>, text: &str) -> Result<(), Failure> {
    match path {
        Some(path) => {
            std::fs::write(path, text).or_else(|e| fail(format!("cannot write {path}: {e}")))
        }
        None => emit(text),
    }
}

/// `frf --config` for any configuration: the exact transfer of the train's equations with the
/// Green's function (`Train::transfer`) and, with --model, the general forced model's
/// (`TrainForced`), named as the configuration's exported FMU names them.
fn frf_train(
    arg: &ParamsArg,
    c: &TrainConfig,
    input_name: &str,
    output_name: &str,
    band: Band,
    with_model: bool,
    csv: Option<&str>,
) -> Result<(), Failure> {
    use trackvehicle::model::forced::continuum::FitSettings;
    use trackvehicle::model::train::TrainForced;
    let p = track_params(arg)?;
    let train = Train::new(c);
    let inputs = train.inputs();
    let Some(col) = inputs.iter().position(|i| i.1 == input_name) else {
        let names: Vec<&str> = inputs.iter().map(|i| i.1.as_str()).collect();
        return fail(format!(
            "--input {input_name}: not an input of \"{}\"; possible: {}",
            c.name,
            names.join(", ")
        ));
    };
    let channels = train.channels();
    let Some(row) = channels.iter().position(|ch| ch.1 == output_name) else {
        return fail(format!(
            "--output {output_name}: not an output of \"{}\" (its channels: x, each degree of \
             freedom with _dot and _ddot, each element's .F, contactN.x, contactN.rail_z, \
             contactN.F)",
            c.name
        ));
    };
    if with_model && train.vehicles > 1 {
        // (Before the spectrum, which takes seconds for a long train.)
        let e = trackvehicle::model::ModelError::TrainInputs {
            vehicles: train.vehicles,
        };
        return fail(e.to_string());
    }
    let model = if with_model {
        let growing = train
            .spectrum(&p)
            .or_else(|e| fail(e.to_string()))?
            .modes
            .iter()
            .any(|m| m.w.re > 0.0);
        Some(
            TrainForced::new(&train, &p, growing, &FitSettings::default())
                .or_else(|e| fail(e.to_string()))?,
        )
    } else {
        None
    };
    let text = frf_csv(&band, |s| {
        let h = train
            .transfer(&p, s, &[channels[row].0], &[inputs[col].0])
            .or_else(|e| fail(e.to_string()))?[(0, 0)];
        Ok((h, model.as_ref().map(|m| m.model.transfer(s, row, col))))
    })?;
    write_text(csv, &text)
}

fn run(command: Command) -> Result<(), Failure> {
    let entry = |name: &str| trackvehicle::catalogue::find(name).expect("a possible value");
    match command {
        Command::Modes {
            params,
            json,
            rigid_track: true,
        } => rigid_modes(&params, json),
        Command::Modes { params, json, .. } => modes(&params, json),
        Command::Statics { params, json } => statics(&params, json),
        Command::Simulate {
            params,
            t_end,
            dt,
            initial,
            csv,
            geometry,
            defects,
        } => simulate(
            &params,
            t_end,
            dt,
            initial.as_deref(),
            &csv,
            Track {
                geometry: geometry.as_deref(),
                defects: defects.as_deref(),
            },
        ),
        Command::Frf {
            params,
            input,
            output,
            f_min,
            f_max,
            points,
            model,
            probe_xi,
            csv,
        } => frf(
            &params,
            &input,
            &output,
            Band {
                f_min,
                f_max,
                points: points as usize,
            },
            model,
            probe_xi,
            csv.as_deref(),
        ),
        Command::ModelDescription { model } => {
            let xml =
                (entry(&model).model_description)().or_else(|e| fail(format!("{model}: {e}")))?;
            emit(&xml)
        }
        Command::Variables { model } => {
            let page =
                (entry(&model).variables_markdown)().or_else(|e| fail(format!("{model}: {e}")))?;
            emit(&page)
        }
        Command::Fmus => emit(
            &trackvehicle::catalogue::ENTRIES
                .iter()
                .map(|e| {
                    format!(
                        "{}\t{}\t{}\t{}\t{}\n",
                        e.identifier, e.crate_dir, e.library, e.description_path, e.template
                    )
                })
                .collect::<String>(),
        ),
        Command::Export {
            config,
            out,
            binary,
        } => export(&config, &out, binary.as_deref()),
        Command::Package { model, binary, out } => package::write_fmu(
            entry(&model),
            Path::new("."),
            Path::new(&binary),
            Path::new(&out),
        )
        .or_else(|e| fail(format!("cannot write {out}: {e}"))),
    }
}

/// `export`: checks that the configuration solves at its start values, then writes the FMU.
fn export(config: &str, out: &str, binary: Option<&str>) -> Result<(), Failure> {
    use trackvehicle::configured::ConfiguredVehicle;
    let text = read(config)?;
    let mut model =
        ConfiguredVehicle::from_text(&text).or_else(|e| fail(format!("{config}: {e}")))?;
    model
        .check_start_values()
        .or_else(|e| fail(format!("{config}: at its start values: {e}")))?;
    let binary = match binary {
        Some(b) => std::path::PathBuf::from(b),
        None => std::env::current_exe()
            .ok()
            .and_then(|p| p.parent().map(|d| d.join(package::CONFIGURED_LIBRARY)))
            .unwrap_or_default(),
    };
    if !binary.is_file() {
        return fail(format!(
            "no binary {}: build it with scripts/build-fmu (target/fmu/{}) or name it with \
             --binary",
            binary.display(),
            package::CONFIGURED_LIBRARY
        ));
    }
    package::write_configured(&model, &text, &binary, Path::new(out))
        .or_else(|e| fail(format!("cannot write {out}: {e}")))
}

fn main() -> ExitCode {
    match run(Cli::parse().command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure(message)) => {
            eprintln!("trackvehicle: {message}");
            ExitCode::from(1)
        }
    }
}
