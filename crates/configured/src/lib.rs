//! TrackVehicleTrain.fmu: any vehicle configuration (docs/vehicles.md) as an FMI 2.0
//! co-simulation unit. One binary serves every configuration: each exported FMU carries its
//! configuration in `resources/configuration.json`, read at fmi2Instantiate, and its variable
//! table is built from it (names after the configuration's bodies, wheelsets and elements).
//!
//! - **Parameters**: the track's (`track.rho` ... `track.k`, TrackVehicle's names and ranges),
//!   `v`, `g`; every number of the configuration under its name (`coach.bogie1.mass`,
//!   `contact.sH`, `coupler1.stiffness`, [`trackvehicle_model::config::Field`]), checked with the
//!   configuration's own rules at fmi2ExitInitializationMode (the error names the parameter and
//!   its path in the file); the initial offset of every degree of freedom and velocity from
//!   static equilibrium (`initial.coach.bogie1.z`, `initial.coach.bogie1.z_dot`).
//! - **Calculated parameters**: `v_critical`, `modes.count` (the argument principle's count of
//!   the zeros in the search region: every one is found, or initialisation fails).
//! - **Outputs**: every channel of the free response ([`Train::channels`]): `x`, each degree of
//!   freedom with `_dot` and `_ddot`, each element's force, each wheel's `contactN.x`,
//!   `contactN.rail_z`, `contactN.F` and `contactN.lost`, N from the front of the train.
//! - **Inputs** (a configuration of one vehicle; docs/vehicles.md says why trains have none
//!   yet): the rail irregularity under each wheel `irregularityN.r`, an actuator force in each
//!   element `<element>.Fa`, a force `<body>.F` and, with a pitch, a moment `<body>.M` on each
//!   body; held over a step or linear (fmi2SetRealInputDerivatives, order 1), as
//!   TrackVehicle.fmu's. Set in Initialization Mode they are there from the release (no
//!   impulse of the contact dampers).
//! - **Stepping**: exact (the modal amplitudes advanced by e^{w h} in double-double, the
//!   forced response's modes by e^{lambda h} and the phi functions of a linear input).
//!
//! The structure (which bodies, wheelsets and elements, who hangs from whom, the order of the
//! wheels) is fixed by the configuration; a position that reorders the wheels is refused.

#![forbid(unsafe_code)]

mod units;
pub use units::UNITS;

use std::collections::HashMap;
use std::path::Path;
use std::sync::Mutex;

use trackvehicle_fmi2::fmu::{
    Causality, Dependencies, DocsInfo, FmiState, FmuError, FmuModel, Group, LogSink, ModelInfo,
    ScalarType, Status, Table, Value, Variability, Variable,
};
use trackvehicle_model::config::{NamedField, TrainConfig};
use trackvehicle_model::defects::{Defect, DEFECT_PARAMETERS};
use trackvehicle_model::forced::continuum::FitSettings;
use trackvehicle_model::forced::stepper::{ForcedState, Inputs};
use trackvehicle_model::foundation::{FoundationChoice, LAYER_PARAMETERS};
use trackvehicle_model::geometry::{self, Features, WheelPath};
use trackvehicle_model::response::RawModalState;
use trackvehicle_model::train::{
    Train, TrainChannel, TrainForced, TrainInput, TrainResponse, TrainState,
};
use trackvehicle_model::{ModelError, Params};

/// The largest initial offset of a displacement [m] or a pitch [rad] from static equilibrium,
/// and of a velocity [m/s] or pitch rate [rad/s]: the linear model's small motions, with room
/// (a metre, a radian), far from where its outputs would leave the floating-point range.
const OFFSET_LIMIT: f64 = 1.0;
const RATE_LIMIT: f64 = 100.0;

/// The file in the FMU's resources that holds its configuration.
pub const CONFIGURATION_FILE: &str = "configuration.json";

/// How a row is read and written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Access {
    /// A track parameter, `v` or `g`: its index in [`Params::names`].
    Track(usize),
    /// Number `i` of the configuration ([`TrainConfig::fields`]).
    Field(usize),
    /// Initial offset `i`: degree of freedom i < n, its velocity n + i.
    Initial(usize),
    VCritical,
    ModesCount,
    /// Output channel `i` of [`Train::channels`].
    Channel(usize),
    /// Whether wheel `j`'s contact force is negative.
    Lost(usize),
    /// Input `i` of [`Definition::inputs`].
    Input(usize),
    /// The built-in track geometry's parameter `geometry::PARAMETERS[i]` (single vehicles).
    Geometry(usize),
    /// Wheel `wheel`'s defect parameter `defects::DEFECT_PARAMETERS[k]` (single vehicles).
    Defect {
        wheel: usize,
        k: usize,
    },
    /// The foundation's type `track.foundation` (an Integer: 0 Winkler, 1 two layers, 2 three).
    FoundationKind,
    /// The layer value `foundation::LAYER_PARAMETERS[k]` (`track.foundation.sp`, ...).
    Layer(usize),
    /// The String parameter `geometry.file`: a measured profile (single vehicles).
    GeometryFile,
}

/// What one configuration defines: its structure, its default values and its table. Interned:
/// one per distinct configuration text per process, never freed (a process loads few).
pub struct Definition {
    /// The configuration as shipped (every start value).
    pub config: TrainConfig,
    pub fields: Vec<NamedField>,
    /// The train assembled from the shipped values (names of dofs, wheels, channels).
    pub train: Train,
    pub channels: Vec<(TrainChannel, String)>,
    /// The inputs with their names and units (none for a train of several vehicles).
    pub inputs: Vec<(TrainInput, String, &'static str)>,
    /// The setups solved last by any instance of this definition (most recent first).
    solved: Mutex<Vec<(Setup, std::sync::Arc<Models>)>>,
    /// The channel of each wheel's contact force.
    contact_force: Vec<usize>,
    table: Table<Access>,
}

/// The indices in [`Params::names`] of the track parameters, `v` and `g`.
const TRACK: [usize; 8] = [0, 1, 2, 3, 4, 5, 20, 21];

/// Groups of parameters for the dependencies of InitialUnknowns.
const EVERY_PARAMETER: Group = Group("every parameter");
const BEAM: Group = Group("the beam");

fn leak(s: String) -> &'static str {
    Box::leak(s.into_boxed_str())
}

/// The interned definitions, by configuration text.
static DEFINITIONS: Mutex<Option<HashMap<String, &'static Definition>>> = Mutex::new(None);

impl Definition {
    /// The definition of the configuration `text` (parsed and validated), built once per
    /// process.
    pub fn of(text: &str) -> Result<&'static Definition, String> {
        let mut map = DEFINITIONS.lock().unwrap_or_else(|e| e.into_inner());
        let map = map.get_or_insert_with(HashMap::new);
        if let Some(d) = map.get(text) {
            return Ok(d);
        }
        let config = TrainConfig::from_json(text).map_err(|e| e.to_string())?;
        let def: &'static Definition = Box::leak(Box::new(Definition::build(config)));
        map.insert(text.to_string(), def);
        Ok(def)
    }

    fn build(config: TrainConfig) -> Definition {
        let train = Train::new(&config);
        let fields = config.fields();
        let channels = train.channels();
        let inputs = if has_inputs(&config) {
            train.inputs()
        } else {
            Vec::new()
        };
        let rows = rows(&train, &fields, &channels, &inputs);
        let contact_force = (0..train.wheels.len())
            .map(|wheel| {
                channels
                    .iter()
                    .position(|c| c.0 == TrainChannel::ContactF { wheel })
                    .expect("every wheel has its contact force")
            })
            .collect();
        Definition {
            solved: Mutex::new(Vec::new()),
            contact_force,
            config,
            fields,
            train,
            channels,
            inputs,
            table: Table::new(rows),
        }
    }
}

/// Whether a configuration gets inputs: one vehicle. A train's forced response couples every
/// wheel through the rail (at 500 Hz a wave loses only a tenth of its amplitude over 30 m), so
/// one fit with common poles holds every wheel pair's receptance: for the four-coach train 16
/// wheels x 120 poles, about 2000 states whose modal form no longer holds (an eigenvalue
/// condition of 6.6e9, measured; docs/vehicles.md).
fn has_inputs(config: &TrainConfig) -> bool {
    config.vehicles.len() == 1 // (TrainForced's rule)
}

/// The unit of a degree of freedom's channel of `order` (a pitch's in rad).
fn dof_unit(dof: &str, order: u32) -> &'static str {
    let pitch = dof.ends_with(".psi");
    match (pitch, order) {
        (false, 0) => "m",
        (false, 1) => "m/s",
        (false, _) => "m/s2",
        (true, 0) => "rad",
        (true, 1) => "rad/s",
        (true, _) => "rad/s2",
    }
}

/// The display unit of `unit`: the first of the shared table's (TrackVehicle's choice: mm,
/// mm/s, kN, kN/mm, t, deg, ...).
fn display(unit: &str) -> Option<&'static str> {
    UNITS
        .iter()
        .find(|u| u.name == unit)
        .and_then(|u| u.display.first())
        .map(|d| d.0)
}

fn parameter(
    name: String,
    unit: &'static str,
    description: String,
    access: Access,
    group: Group,
) -> Variable<Access> {
    Variable {
        name: leak(name),
        description: leak(description),
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        ty: ScalarType::Real,
        unit: Some(unit),
        display_unit: display(unit),
        access,
        group: Some(group),
        initial: Dependencies::NONE,
        step: Dependencies::NONE,
    }
}

/// Every row of a configuration's table, in ScalarVariable order.
fn rows(
    train: &Train,
    fields: &[NamedField],
    channels: &[(TrainChannel, String)],
    inputs: &[(TrainInput, String, &'static str)],
) -> Vec<Variable<Access>> {
    let names = Params::names();
    let defaults = Params::default();
    let mut rows = Vec::new();
    for k in TRACK {
        let (_, unit) = defaults.value(k);
        let what = match names[k] {
            "v" => "speed v".to_string(),
            "g" => "gravitational acceleration g".to_string(),
            n => format!("{n} as in TrackVehicle.fmu (docs/variables.md)"),
        };
        let group = if k < 6 { BEAM } else { EVERY_PARAMETER };
        let mut row = parameter(names[k].to_string(), unit, what, Access::Track(k), group);
        if names[k] == "v" {
            row.display_unit = Some("km/h");
        }
        rows.push(row);
    }
    for (i, f) in fields.iter().enumerate() {
        rows.push(parameter(
            f.name.clone(),
            f.unit,
            format!("{} (configuration: {})", f.description, f.path),
            Access::Field(i),
            EVERY_PARAMETER,
        ));
    }
    let n = train.dofs.len();
    for (i, dof) in train.dofs.iter().enumerate() {
        for (order, suffix, what) in [(0, "", "displacement"), (1, "_dot", "velocity")] {
            rows.push(parameter(
                format!("initial.{dof}{suffix}"),
                dof_unit(dof, order),
                format!("initial {what} of {dof} from static equilibrium"),
                Access::Initial(i + order as usize * n),
                EVERY_PARAMETER,
            ));
        }
    }
    // The built-in track geometry where there is a forced response to carry it.
    if !inputs.is_empty() {
        for (i, g) in geometry::PARAMETERS.iter().enumerate() {
            let mut row = parameter(
                g.name.to_string(),
                g.unit,
                g.description.to_string(),
                Access::Geometry(i),
                EVERY_PARAMETER,
            );
            row.display_unit = g.display_unit;
            if geometry::is_whole(i) {
                row.ty = ScalarType::Integer;
                row.unit = None;
            }
            rows.push(row);
        }
        for (wheel, name) in train.wheels.iter().enumerate() {
            for (k, d) in DEFECT_PARAMETERS.iter().enumerate() {
                let mut row = parameter(
                    format!("{name}.{}", d.suffix),
                    d.unit.unwrap_or("1"),
                    d.description.to_string(),
                    Access::Defect { wheel, k },
                    EVERY_PARAMETER,
                );
                row.unit = d.unit;
                row.display_unit = d.display_unit;
                if d.whole {
                    row.ty = ScalarType::Integer;
                }
                rows.push(row);
            }
        }
    }
    let every = Dependencies {
        groups: &[EVERY_PARAMETER, BEAM],
        names: &[],
        kind: None,
    };
    rows.push(Variable {
        name: "v_critical",
        description: "critical velocity of the beam on its foundation (the minimum phase velocity of free waves)",
        causality: Causality::CalculatedParameter,
        variability: Variability::Fixed,
        ty: ScalarType::Real,
        unit: Some("m/s"),
        display_unit: Some("km/h"),
        access: Access::VCritical,
        group: None,
        // v_cr = (4 E I s / (rho A)^2)^(1/4), on the layers their masses and springs: not the
        // foundation's damping.
        initial: Dependencies {
            groups: &[],
            names: &trackvehicle_model::params::CRITICAL_VELOCITY_PARAMETERS,
            kind: None,
        },
        step: Dependencies::NONE,
    });
    rows.push(Variable {
        name: "modes.count",
        description: "number of zeros of the characteristic function in the search region (vehicle and track modes), every one found",
        causality: Causality::CalculatedParameter,
        variability: Variability::Fixed,
        ty: ScalarType::Integer,
        unit: None,
        display_unit: None,
        access: Access::ModesCount,
        group: None,
        initial: every,
        step: Dependencies::NONE,
    });
    let input_names: Vec<&'static str> = inputs.iter().map(|i| leak(i.1.clone())).collect();
    let feed = (!inputs.is_empty()).then(|| train.feedthrough());
    // The inputs that reach channel c directly, from `pattern` (step or initial) of `feed`.
    let fed = |c: usize, initial: bool| -> Vec<&'static str> {
        let Some(f) = &feed else { return Vec::new() };
        let pattern = if initial { &f.initial } else { &f.step };
        (0..f.inputs)
            .filter(|&i| pattern[c * f.inputs + i])
            .map(|i| input_names[i])
            .collect()
    };
    let leak_names = |names: Vec<&'static str>| -> &'static [&'static str] {
        Box::leak(names.into_boxed_slice())
    };
    for (c, (channel, name)) in channels.iter().enumerate() {
        let (unit, description) = describe(train, *channel);
        // At t = 0, x is 0 and a contact's position its wheel's place in the train; every
        // other output depends on the whole setup.
        let initial = match channel {
            TrainChannel::X => Dependencies::NONE,
            TrainChannel::ContactX { wheel } => {
                let w = &train.wheels[*wheel];
                let vehicle = w.split('.').next().unwrap_or_default();
                let names: Vec<&'static str> = fields
                    .iter()
                    .filter(|f| {
                        f.name == format!("{vehicle}.position") || f.name == format!("{w}.x")
                    })
                    .map(|f| leak(f.name.clone()))
                    .collect();
                Dependencies {
                    groups: &[],
                    names: Box::leak(names.into_boxed_slice()),
                    kind: None,
                }
            }
            // Every parameter, and the inputs present at the release that reach it at once.
            _ => Dependencies {
                names: leak_names(fed(c, true)),
                ..every
            },
        };
        rows.push(Variable {
            name: leak(name.clone()),
            description: leak(description),
            causality: Causality::Output,
            variability: Variability::Continuous,
            ty: ScalarType::Real,
            unit: Some(unit),
            display_unit: display(unit),
            access: Access::Channel(c),
            group: None,
            initial,
            step: Dependencies {
                groups: &[],
                names: leak_names(fed(c, false)),
                kind: None,
            },
        });
    }
    for j in 0..train.wheels.len() {
        let force = channels
            .iter()
            .position(|c| c.0 == TrainChannel::ContactF { wheel: j })
            .expect("every wheel has its contact force");
        rows.push(Variable {
            name: leak(format!("contact{}.lost", j + 1)),
            description: leak(format!(
                "the contact force of {} is negative: the wheel would lift off, and the linear contact (which pulls) is no longer valid",
                train.wheels[j]
            )),
            causality: Causality::Output,
            variability: Variability::Discrete,
            ty: ScalarType::Boolean,
            unit: None,
            display_unit: None,
            access: Access::Lost(j),
            group: None,
            initial: Dependencies {
                names: leak_names(fed(force, true)),
                ..every
            },
            step: Dependencies {
                groups: &[],
                names: leak_names(fed(force, false)),
                kind: None,
            },
        });
    }
    for (i, (input, name, unit)) in inputs.iter().enumerate() {
        let what = match *input {
            TrainInput::Irregularity { wheel } => format!(
                "rail-surface irregularity under {} (wheel {} from the front), positive down (a dip): the contact force is s_H (Z - rail - r) + k_H d/dt(...)",
                train.wheels[wheel],
                wheel + 1
            ),
            TrainInput::Actuator { .. } => format!(
                "actuator force in {}, positive compressing it (acting on both ends, as its spring)",
                name.trim_end_matches(".Fa")
            ),
            TrainInput::Load { dof } if unit == &"N.m" => {
                format!("pitch moment on {}, positive in the sense of its pitch", train.dofs[dof])
            }
            TrainInput::Load { dof } => format!(
                "vertical force on {} at its mass centre, positive down",
                train.dofs[dof]
            ),
        };
        rows.push(Variable {
            name: input_names[i],
            description: leak(what),
            causality: Causality::Input,
            variability: Variability::Continuous,
            ty: ScalarType::Real,
            unit: Some(unit),
            display_unit: display(unit),
            access: Access::Input(i),
            group: None,
            initial: Dependencies::NONE,
            step: Dependencies::NONE,
        });
    }
    // A measured profile, where the built-in geometry is (the String rows: none before).
    if !inputs.is_empty() {
        rows.push(Variable {
            name: "geometry.file",
            description: geometry::GEOMETRY_FILE_DESCRIPTION,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            ty: ScalarType::String,
            unit: None,
            display_unit: None,
            access: Access::GeometryFile,
            group: Some(EVERY_PARAMETER),
            initial: Dependencies::NONE,
            step: Dependencies::NONE,
        });
    }
    // The foundation (appended, so that the rows before keep their value references).
    let mut kind = parameter(
        "track.foundation".to_string(),
        "1",
        "the rail's foundation as in TrackVehicle.fmu: 0 the Winkler layer (track.s, track.k), 1 two layers (track.foundation.sp to .kb), 2 three layers (.sp to .kg); docs/track.md".to_string(),
        Access::FoundationKind,
        BEAM,
    );
    kind.ty = ScalarType::Integer;
    kind.unit = None;
    kind.display_unit = None;
    rows.push(kind);
    for (k, l) in LAYER_PARAMETERS.iter().enumerate() {
        let mut row = parameter(
            l.name.to_string(),
            l.unit,
            l.description.to_string(),
            Access::Layer(k),
            BEAM,
        );
        row.display_unit = l.display_unit;
        rows.push(row);
    }
    rows
}

/// The unit and description of a channel.
fn describe(train: &Train, channel: TrainChannel) -> (&'static str, String) {
    match channel {
        TrainChannel::X => ("m", "distance travelled by the train, v t".into()),
        TrainChannel::Dof { dof, order } => {
            let name = &train.dofs[dof];
            let what = ["", "velocity of ", "acceleration of "][order as usize];
            let sense = if name.ends_with(".psi") {
                "pitch, positive raising the front"
            } else {
                "vertical displacement, positive down, absolute"
            };
            (dof_unit(name, order), format!("{what}{name} ({sense})"))
        }
        TrainChannel::Element { element } => (
            "N",
            format!(
                "force of {} (compression positive)",
                train.element_names()[element]
            ),
        ),
        TrainChannel::ContactX { wheel } => (
            "m",
            format!("track position of the contact of {}", train.wheels[wheel]),
        ),
        TrainChannel::ContactRailZ { wheel } => (
            "m",
            format!(
                "rail deflection under {} (positive down)",
                train.wheels[wheel]
            ),
        ),
        TrainChannel::ContactF { wheel } => (
            "N",
            format!(
                "contact force of {} (compression positive)",
                train.wheels[wheel]
            ),
        ),
    }
}

/// Every value the master can set.
#[derive(Debug, Clone, PartialEq)]
struct Setup {
    config: TrainConfig,
    params: Params,
    offsets: Vec<f64>,
    geometry: Features,
    /// Each wheel's (wheelset's) defects.
    defects: Vec<Defect>,
    /// The foundation's type and layer values, kept in step with `params.track.layers`.
    foundation: FoundationChoice,
    /// `geometry.file` as set, and the path it resolved to when set (the FMU's resources
    /// folder first: two FMUs of one configuration in two folders hold different files).
    geometry_file: String,
    geometry_path: std::path::PathBuf,
}

/// What a setup solves to: the free response and, for a configuration with inputs, the
/// forced response (or why it could not be formed: then the inputs must stay zero).
pub struct Models {
    pub response: TrainResponse,
    pub forced: Result<TrainForced, String>,
    /// The wheels over the built-in track geometry, if any (geometry.rs).
    pub path: Option<WheelPath>,
}

impl Models {
    /// The inputs the model sees at time t: the master's plus the built-in geometry under
    /// each wheel.
    fn effective(&self, inputs: &Inputs<Vec<f64>>, t: f64) -> Inputs<Vec<f64>> {
        match &self.path {
            Some(path) => path.inputs_at(inputs, t),
            None => inputs.clone(),
        }
    }
}

/// A setup solved (shared with the definition's cache).
struct Solved {
    setup: Setup,
    models: std::sync::Arc<Models>,
}

/// How many solved setups a definition keeps for its instances: a master that instantiates one
/// FMU many times with the same parameters (or resets it) solves the train once, not at every
/// fmi2ExitInitializationMode (four coaches take seconds).
const SOLVED_KEPT: usize = 4;

/// The model of one instance.
pub struct ConfiguredVehicle {
    def: &'static Definition,
    setup: Setup,
    /// The FMU's resources folder (where a relative geometry.file is looked for first).
    resources: Option<std::path::PathBuf>,
    solved: Option<Solved>,
    /// The last setup that failed to solve, and why.
    failed: Option<(Setup, FmuError)>,
    /// The state once initialised (None before fmi2ExitInitializationMode).
    state: Option<TrainState>,
    /// Every channel at the state's time, and whether it is current (after initialisation:
    /// masters read the outputs of one step in several calls).
    outputs: Vec<f64>,
    fresh: bool,
    /// contactN.lost at the last communication point (a new loss is logged once).
    lost: Vec<bool>,
    /// The inputs and their rates at the state's time: their one owner (the forced state holds
    /// amplitudes only; a step along the rates advances them).
    inputs: Inputs<Vec<f64>>,
    /// The forced response's state once initialised.
    drive: Option<ForcedState>,
}

/// What an FMU state holds besides parameters: the modal state once initialised, the inputs
/// and their rates, the forced response's modal amplitudes (re, im).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Saved {
    state: Option<RawModalState>,
    inputs: Vec<f64>,
    rates: Vec<f64>,
    forced: Vec<[f64; 2]>,
}

impl ConfiguredVehicle {
    /// An instance of the configuration `text` with every start value (what fmi2Instantiate
    /// builds from the FMU's resources; the command line builds one to describe it).
    pub fn from_text(text: &str) -> Result<ConfiguredVehicle, FmuError> {
        let def = Definition::of(text)
            .map_err(|e| FmuError::Model(format!("the configuration is invalid: {e}")))?;
        Ok(ConfiguredVehicle::fresh(def))
    }

    fn fresh(def: &'static Definition) -> ConfiguredVehicle {
        ConfiguredVehicle {
            def,
            setup: Setup {
                config: def.config.clone(),
                params: def.config.on_track(&Params::default()),
                offsets: vec![0.0; 2 * def.train.dofs.len()],
                geometry: Features::default(),
                defects: vec![Defect::default(); def.train.wheels.len()],
                foundation: FoundationChoice::of(def.config.track.and_then(|t| t.layers)),
                geometry_file: String::new(),
                geometry_path: std::path::PathBuf::new(),
            },
            resources: None,
            solved: None,
            failed: None,
            state: None,
            outputs: vec![0.0; def.channels.len()],
            fresh: false,
            lost: vec![false; def.train.wheels.len()],
            inputs: Inputs::zeros(def.inputs.len()),
            drive: None,
        }
    }

    /// Whether the configuration solves at its start values (what `trackvehicle export` checks
    /// before it writes an FMU that could not initialise).
    pub fn check_start_values(&mut self) -> Result<(), FmuError> {
        self.solve().map(|_| ())
    }

    /// The definition (configuration, fields, train) of this instance.
    pub fn definition(&self) -> &'static Definition {
        self.def
    }

    /// Validates the setup and solves it (once per setup): the configuration's rules with the
    /// parameter's name, the track parameters' ranges, the wheels' order, the spectrum and the
    /// fit.
    fn solve(&mut self) -> Result<&Solved, FmuError> {
        if self.solved.as_ref().map(|s| &s.setup) != Some(&self.setup) {
            self.solved = None;
            // A setup that failed is not solved again (a master reading outputs after a failed
            // initialisation would pay the failure once a read).
            if let Some((setup, e)) = &self.failed {
                if *setup == self.setup {
                    return Err(e.clone());
                }
            }
            let kept = {
                let cache = self.def.solved.lock().unwrap_or_else(|e| e.into_inner());
                cache
                    .iter()
                    .find(|(setup, _)| *setup == self.setup)
                    .map(|(_, r)| r.clone())
            };
            let solved = match kept {
                Some(models) => Ok(models),
                None => self.solve_setup().map(std::sync::Arc::new),
            };
            match solved {
                Ok(models) => {
                    let mut cache = self.def.solved.lock().unwrap_or_else(|e| e.into_inner());
                    cache.retain(|(setup, _)| *setup != self.setup);
                    cache.insert(0, (self.setup.clone(), models.clone()));
                    cache.truncate(SOLVED_KEPT);
                    drop(cache);
                    self.solved = Some(Solved {
                        setup: self.setup.clone(),
                        models,
                    });
                }
                Err(e) => {
                    self.failed = Some((self.setup.clone(), e.clone()));
                    return Err(e);
                }
            }
        }
        Ok(self.solved.as_ref().expect("solved above"))
    }

    /// Checks the setup (the configuration's rules with the parameter's name, the track
    /// parameters' documented ranges, the offsets' ranges, the wheels' order) and solves it:
    /// the free response, and the forced one (on a second thread) for a configuration with
    /// inputs.
    fn solve_setup(&self) -> Result<Models, FmuError> {
        let s = &self.setup;
        s.config.validate().map_err(|e| {
            let field = self
                .def
                .fields
                .iter()
                .find(|f| e.path == f.path || e.path.starts_with(&format!("{}.", f.path)));
            // An error about a whole wheelset (two wheels too close) is about its position.
            let position = self
                .def
                .fields
                .iter()
                .find(|f| f.path == format!("{}.x", e.path));
            let name = match field.or(position) {
                Some(f) => format!("parameter {} ({}): ", f.name, e.path),
                None => format!("{}: ", e.path),
            };
            FmuError::Model(format!("invalid {name}{}", e.message))
        })?;
        s.foundation.validate().map_err(model_error)?;
        s.params.validate_ranges().map_err(model_error)?;
        let n = self.def.train.dofs.len();
        for (i, x) in s.offsets.iter().enumerate() {
            let (dof, velocity) = (&self.def.train.dofs[i % n], i >= n);
            let pitch = dof.ends_with(".psi");
            let (limit, unit) = match (pitch, velocity) {
                (false, false) => (OFFSET_LIMIT, "m"),
                (true, false) => (OFFSET_LIMIT, "rad"),
                (false, true) => (RATE_LIMIT, "m/s"),
                (true, true) => (RATE_LIMIT, "rad/s"),
            };
            if x.abs() > limit {
                let suffix = if velocity { "_dot" } else { "" };
                return Err(FmuError::Model(format!(
                    "invalid parameter initial.{dof}{suffix} = {x:e}: allowed is -{limit} to \
                     {limit} {unit} (an offset from static equilibrium of a linear model)"
                )));
            }
        }
        let profile = s.geometry.profile().map_err(model_error)?;
        let profile = geometry::with_measured(profile, &s.geometry_file, &s.geometry_path)
            .map_err(model_error)?;
        let defects = self
            .def
            .train
            .wheels
            .iter()
            .zip(&s.defects)
            .map(|(name, d)| d.build(name))
            .collect::<Result<Vec<_>, _>>()
            .map_err(model_error)?;
        let train = Train::new(&s.config);
        if train.wheels != self.def.train.wheels {
            return Err(FmuError::Model(format!(
                "the positions reorder the wheels ({} from the front, the FMU's outputs \
                 name {}): the order of the wheels is the FMU's structure; export another \
                 configuration to change it",
                train.wheels.join(", "),
                self.def.train.wheels.join(", ")
            )));
        }
        let forced_response = || -> Result<TrainForced, String> {
            if self.def.inputs.is_empty() {
                return Err("this configuration has no inputs".into());
            }
            // Formed accepting growing modes, checked against the exact spectrum below.
            TrainForced::new(&train, &s.params, true, &FitSettings::default())
                .map_err(|e| e.to_string())
        };
        let (response, forced) = std::thread::scope(|scope| {
            let worker = std::thread::Builder::new()
                .name("trackvehicle-forced".into())
                .spawn_scoped(scope, forced_response);
            let response = TrainResponse::new(&train, &s.params, &s.offsets);
            let forced = match worker {
                Ok(handle) => handle
                    .join()
                    .unwrap_or_else(|_| Err("the forced response's solver panicked".into())),
                Err(_) => forced_response(),
            };
            (response, forced)
        });
        let response = response.map_err(model_error)?;
        let stable = response.spectrum.modes.iter().all(|m| m.w.re <= 0.0);
        let forced = forced.and_then(|f| match f.model.growing_mode() {
            Some(w) if stable => Err(ModelError::UnstableRealization { w }.to_string()),
            _ => Ok(f),
        });
        let path = match &forced {
            _ if profile.is_flat() && defects.iter().all(Option::is_none) => None,
            Ok(f) => Some(WheelPath {
                profile,
                wheel_x: train.wheel_x.clone(),
                input: (0..train.wheels.len())
                    .map(|wheel| {
                        let i = TrainInput::Irregularity { wheel };
                        f.inputs.iter().position(|x| *x == i).unwrap_or(0)
                    })
                    .collect(),
                v: s.params.v,
                defects,
            }),
            Err(why) => {
                return Err(model_error(ModelError::ForcedUnavailable {
                    option: "the track geometry (geometry.*) and the wheel defects",
                    why: why.clone(),
                }))
            }
        };
        let mut out = vec![0.0; self.def.channels.len()];
        response.outputs_into(&response.state_at(0.0), &mut out);
        if let Some(c) = out.iter().position(|x| !x.is_finite()) {
            return Err(FmuError::Model(format!(
                "{} is not finite at the start: the parameters lie outside what floating-point \
                 numbers represent for this configuration",
                self.def.channels[c].1
            )));
        }
        Ok(Models {
            response,
            forced,
            path,
        })
    }

    /// Every channel at the current time (at t = 0 before initialisation ends): the free
    /// response plus the forced part.
    fn current_outputs(&mut self) -> Result<&[f64], FmuError> {
        if !self.fresh {
            self.solve()?;
            let models = &self.solved.as_ref().expect("solved").models;
            let response = &models.response;
            match &self.state {
                Some(state) => response.outputs_into(state, &mut self.outputs),
                None => response.outputs_into(&response.state_at(0.0), &mut self.outputs),
            }
            if let Ok(f) = &models.forced {
                let mut y = vec![0.0; f.model.outputs()];
                let time = self.state.as_ref().map_or(0.0, |s| s.time());
                let inputs = models.effective(&self.inputs, time);
                match (&self.state, &self.drive) {
                    (Some(_), Some(d)) if !d.is_quiet(&inputs) => {
                        f.model.outputs_into(d, &inputs, &mut y)
                    }
                    // Before the release: the state at rest with the inputs present.
                    (None, _) => f.model.at_rest_into(&inputs, &mut y),
                    _ => {}
                }
                for (o, yo) in self.outputs.iter_mut().zip(&y) {
                    *o += yo;
                }
            }
            self.fresh = self.state.is_some();
        }
        Ok(&self.outputs)
    }

    /// Input `i`'s value (or rate) `x` within its range, or the message that says it is not.
    fn check_input(&self, i: usize, x: f64, rate: bool) -> Result<(), String> {
        let (input, name, _) = &self.def.inputs[i];
        self.def.train.check_input(*input, name, x, rate)
    }
}

/// The forced state at the release with the inputs `inputs` there from the start (and the
/// built-in geometry under the wheels at t = 0): the physical state at rest (the rail in its
/// static bowl, the vehicle in equilibrium, since the free response carries the offsets), so
/// an irregularity present at t = 0 is no impulse.
fn release_drive(models: &Models, f: &TrainForced, inputs: &Inputs<Vec<f64>>) -> ForcedState {
    f.release(&models.effective(inputs, 0.0).u)
}

/// Whether a row is a Real parameter (the track's, v, g, a number of the configuration, an
/// initial offset).
fn is_parameter(a: &Access) -> bool {
    matches!(
        a,
        Access::Track(_)
            | Access::Field(_)
            | Access::Initial(_)
            | Access::Geometry(_)
            | Access::Defect { .. }
            | Access::FoundationKind
            | Access::Layer(_)
    )
}

impl ConfiguredVehicle {
    /// The derivative of the release's `unknowns` along the parameters' part of the seed
    /// (`knowns` that are parameters, with their `dv_known`): each seeded parameter moved by t
    /// times its seed in an instance of its own (solved for that setup), differentiated by
    /// [`trackvehicle_fmi2::fmu::derivative::along_seed`] from t = 1e-4 of each value (1e-4 in
    /// its unit where the value is 0), within the parameters' documented ranges.
    fn derivative_by_parameters(
        &self,
        unknowns: &[Access],
        knowns: &[Access],
        dv_known: &[f64],
    ) -> Result<Vec<f64>, FmuError> {
        let value = |a: &Access| match *a {
            Access::Track(k) => self.setup.params.value(k).0,
            Access::Field(i) => self.def.fields[i].field.get(&self.setup.config),
            Access::Initial(i) => self.setup.offsets[i],
            Access::Geometry(i) => (geometry::PARAMETERS[i].get)(&self.setup.geometry),
            Access::Defect { wheel, k } => (DEFECT_PARAMETERS[k].get)(&self.setup.defects[wheel]),
            Access::Layer(k) => self.setup.foundation.values[k],
            _ => 0.0,
        };
        let seed: Vec<(Access, f64, f64)> = knowns
            .iter()
            .zip(dv_known)
            .filter(|(a, d)| is_parameter(a) && **d != 0.0)
            .map(|(a, d)| (*a, value(a), *d))
            .collect();
        if seed.is_empty() {
            return Ok(vec![0.0; unknowns.len()]);
        }
        let t = seed
            .iter()
            .map(|&(_, x, d)| 1e-4 * if x != 0.0 { x.abs() } else { 1.0 } / d.abs())
            .fold(f64::INFINITY, f64::min);
        let valid = |t: f64| {
            seed.iter().all(|&(a, x, d)| {
                self.range(&a)
                    .is_none_or(|(lo, hi)| (lo..=hi).contains(&(x + t * d)))
            })
        };
        let y = |t: f64| -> Result<Vec<f64>, FmuError> {
            let mut m = ConfiguredVehicle::fresh(self.def);
            m.setup = self.setup.clone();
            m.inputs = self.inputs.clone();
            for &(a, x, d) in &seed {
                m.set(&a, Value::Real(x + t * d));
            }
            let mut out = vec![0.0; unknowns.len()];
            m.get_real(FmiState::InitializationMode, unknowns, &mut out)?;
            Ok(out)
        };
        trackvehicle_fmi2::fmu::derivative::along_seed(t, valid, y)
    }
}

impl ConfiguredVehicle {
    /// Updates contactN.lost; logs each new loss of contact once (fmi2Warning), as
    /// TrackVehicle.fmu does.
    fn watch_contacts(&mut self, log: &dyn LogSink) -> Result<Status, FmuError> {
        let time = self.elapsed();
        let def = self.def;
        let forces: Vec<f64> = {
            let out = self.current_outputs()?;
            def.contact_force.iter().map(|&c| out[c]).collect()
        };
        let mut status = Status::Ok;
        for (j, f) in forces.iter().enumerate() {
            let lost = *f < 0.0;
            if lost && !self.lost[j] {
                log.log(
                    true,
                    trackvehicle_fmi2::fmu::LOG_WARNING,
                    &format!(
                        "contact {} ({}) lost at t = {time:.6} s since release: contact force \
                         {f:.1} N < 0 (the wheel unloads completely; the linear contact pulls, \
                         which a real wheel cannot: results are not valid until contact{}.lost \
                         is false again)",
                        j + 1,
                        self.def.train.wheels[j],
                        j + 1
                    ),
                );
                status = Status::Warning;
            }
            self.lost[j] = lost;
        }
        Ok(status)
    }
}

fn model_error(e: ModelError) -> FmuError {
    FmuError::Model(e.to_string())
}

fn wrong_type() -> FmuError {
    FmuError::Model("a row was read as a type it is not".into())
}

impl FmuModel for ConfiguredVehicle {
    type Access = Access;
    type Saved = Saved;

    const INFO: ModelInfo = ModelInfo {
        identifier: "TrackVehicleTrain",
        description: "A vehicle or train of any configuration on an infinite Euler-Bernoulli beam on a damped Winkler foundation at constant speed, solved in closed form (docs/vehicles.md)",
        log_categories: &[
            ("logStatusWarning", "warnings: a status the slave cannot give"),
            ("logStatusError", "errors: invalid parameters or calls, with what is allowed"),
            ("logAll", "every message, including each call"),
        ],
        default_experiment: (0.0, 2.0, 1e-3),
        units: UNITS,
        can_interpolate_inputs: true,
        max_output_derivative_order: 2,
        provides_directional_derivative: true,
        state_magic: b"TVTRAIN1",
        state_version: 1,
        docs: DocsInfo {
            table_source: "crates/configured/src/lib.rs",
            page: "docs/vehicles.md",
            command: "export CONFIG -o OUT.fmu",
            conventions: "SI units, z positive down, displacements absolute, forces compression positive.",
        },
    };

    fn instantiate(resources: Option<&Path>) -> Result<Self, FmuError> {
        let dir = resources.ok_or_else(|| {
            FmuError::Model(format!(
                "TrackVehicleTrain reads its configuration from resources/{CONFIGURATION_FILE}: \
                 fmuResourceLocation must be a file: URI of the unzipped FMU's resources folder"
            ))
        })?;
        let path = dir.join(CONFIGURATION_FILE);
        let text = std::fs::read_to_string(&path)
            .map_err(|e| FmuError::Model(format!("{}: {e}", path.display())))?;
        let mut m = ConfiguredVehicle::from_text(&text)
            .map_err(|e| FmuError::Model(format!("{}: {e}", path.display())))?;
        m.resources = Some(dir.to_path_buf());
        Ok(m)
    }

    fn reset(&self) -> Self {
        ConfiguredVehicle {
            resources: self.resources.clone(),
            ..ConfiguredVehicle::fresh(self.def)
        }
    }

    fn table(&self) -> &'static Table<Access> {
        &self.def.table
    }

    fn model_name(&self) -> String {
        self.def.config.name.clone()
    }

    fn description(&self) -> String {
        let c = &self.def.config;
        format!(
            "{}: {} degrees of freedom on {} wheels, solved in closed form on an infinite beam on a damped Winkler foundation (docs/vehicles.md). {}",
            c.name,
            self.def.train.dofs.len(),
            self.def.train.wheels.len(),
            c.description
        )
    }

    fn exit_initialization(&mut self, log: &dyn LogSink) -> Result<Status, FmuError> {
        let models = self.solve()?.models.clone();
        let solved = &models;
        let state = solved.response.state_at(0.0);
        let drive = solved
            .forced
            .as_ref()
            .ok()
            .map(|f| release_drive(solved, f, &self.inputs));
        let spectrum = &solved.response.spectrum;
        let growing: Vec<String> = spectrum
            .modes
            .iter()
            .filter(|m| m.w.re > 0.0)
            .map(|m| format!("{:.6}", m.w))
            .collect();
        let critical = spectrum.critical_velocity;
        self.state = Some(state);
        self.drive = drive;
        self.fresh = false;
        self.lost.iter_mut().for_each(|l| *l = false);
        let mut status = self.watch_contacts(log)?;
        if !growing.is_empty() {
            log.log(
                true,
                trackvehicle_fmi2::fmu::LOG_WARNING,
                &format!(
                    "unstable configuration: complex frequencies with positive real part \
                     (growing modes) at w = {} 1/s; v = {} m/s, v_critical = {critical:.3} m/s",
                    growing.join(", "),
                    self.setup.params.v,
                ),
            );
            status = Status::Warning;
        }
        Ok(status)
    }

    fn elapsed(&self) -> f64 {
        self.state.as_ref().map_or(0.0, |s| s.time())
    }

    fn do_step(&mut self, h: f64, log: &dyn LogSink) -> Result<Status, FmuError> {
        let step_failed = |e: ModelError| match e {
            ModelError::Overflow { .. } | ModelError::ForcedOverflow { .. } => {
                FmuError::StepFailed(e.to_string())
            }
            e => model_error(e),
        };
        // A ramp must end within the input's range.
        for i in 0..self.inputs.u.len() {
            let rate = self.inputs.u_dot[i];
            if rate != 0.0 {
                self.check_input(i, self.inputs.u[i] + h * rate, false)
                    .map_err(|what| FmuError::InvalidArgument {
                        function: "fmi2DoStep",
                        what: format!("the input's ramp would end at {what}"),
                        allowed: "a step within which every ramp stays in its input's range".into(),
                    })?;
            }
        }
        let solved = self
            .solved
            .as_ref()
            .ok_or_else(|| FmuError::Model("not initialised".into()))?;
        let state = self
            .state
            .as_mut()
            .ok_or_else(|| FmuError::Model("not initialised".into()))?;
        // Atomic: both parts are checked (and their factors formed) before either moves, so a
        // step that cannot be completed leaves the state as it was.
        state.check_step(h).map_err(step_failed)?;
        let inputs = &mut self.inputs;
        let t = state.time();
        match (&solved.models.forced, self.drive.as_mut()) {
            // Through every breakpoint a wheel crosses, exactly (atomic: the forced state is
            // unchanged if a stretch fails).
            (Ok(f), Some(d)) if solved.models.path.as_ref().is_some_and(|p| p.active(t, h)) => {
                let path = solved.models.path.as_ref().expect("active");
                path.step(&f.model, d, inputs, t, h).map_err(step_failed)?;
                inputs.advance(h);
            }
            (Ok(f), Some(d)) if !d.is_quiet(inputs) => {
                f.model.check_step(d, inputs, h).map_err(step_failed)?;
                f.model.step(d, inputs, h);
            }
            (Ok(_), Some(_)) => {}
            (forced, _) if !inputs.is_zero() => {
                let why = forced.as_ref().err().cloned().unwrap_or_default();
                return Err(FmuError::Model(format!(
                    "fmi2DoStep: the inputs are not zero but the forced response is not available: {why}"
                )));
            }
            _ => {}
        }
        // (Checked above: it cannot fail now.)
        state.step(h).map_err(step_failed)?;
        self.fresh = false;
        self.watch_contacts(log)
    }

    fn get_real(
        &mut self,
        _state: FmiState,
        rows: &[Access],
        out: &mut [f64],
    ) -> Result<(), FmuError> {
        for (o, a) in out.iter_mut().zip(rows) {
            *o = match *a {
                Access::Track(k) => self.setup.params.value(k).0,
                Access::Field(i) => self.def.fields[i].field.get(&self.setup.config),
                Access::Initial(i) => self.setup.offsets[i],
                Access::Geometry(i) => (geometry::PARAMETERS[i].get)(&self.setup.geometry),
                Access::Defect { wheel, k } => {
                    (DEFECT_PARAMETERS[k].get)(&self.setup.defects[wheel])
                }
                Access::VCritical => self.solve()?.models.response.spectrum.critical_velocity,
                Access::Channel(c) => self.current_outputs()?[c],
                Access::Input(i) => self.inputs.u[i],
                Access::Layer(k) => self.setup.foundation.values[k],
                // (As the Integer defect parameters are: the glue reads by the table's type.)
                Access::FoundationKind => f64::from(self.setup.foundation.kind),
                Access::ModesCount | Access::Lost(_) | Access::GeometryFile => {
                    return Err(wrong_type())
                }
            };
        }
        Ok(())
    }

    fn get_integer(
        &mut self,
        _state: FmiState,
        rows: &[Access],
        out: &mut [i32],
    ) -> Result<(), FmuError> {
        for (o, a) in out.iter_mut().zip(rows) {
            match a {
                Access::ModesCount => *o = self.solve()?.models.response.spectrum.count as i32,
                &Access::Defect { wheel, k } if DEFECT_PARAMETERS[k].whole => {
                    *o = (DEFECT_PARAMETERS[k].get)(&self.setup.defects[wheel]) as i32
                }
                &Access::Geometry(i) if geometry::is_whole(i) => {
                    *o = (geometry::PARAMETERS[i].get)(&self.setup.geometry) as i32
                }
                Access::FoundationKind => *o = self.setup.foundation.kind,
                _ => return Err(wrong_type()),
            }
        }
        Ok(())
    }

    fn get_boolean(
        &mut self,
        _state: FmiState,
        rows: &[Access],
        out: &mut [bool],
    ) -> Result<(), FmuError> {
        for (o, a) in out.iter_mut().zip(rows) {
            match *a {
                Access::Lost(j) => {
                    let channel = self.def.contact_force[j];
                    *o = self.current_outputs()?[channel] < 0.0;
                }
                _ => return Err(wrong_type()),
            }
        }
        Ok(())
    }

    fn get_string(
        &mut self,
        _state: FmiState,
        rows: &[Access],
        out: &mut [String],
    ) -> Result<(), FmuError> {
        for (o, a) in out.iter_mut().zip(rows) {
            match *a {
                Access::GeometryFile => *o = self.setup.geometry_file.clone(),
                _ => return Err(wrong_type()),
            }
        }
        Ok(())
    }

    /// The documented ranges: the track's, v's and g's (TrackVehicle's), each number's of the
    /// configuration's rules, the offsets' limits, the geometry's.
    fn range(&self, row: &Access) -> Option<(f64, f64)> {
        match *row {
            Access::Track(k) => Some(Params::ranges()[k]),
            Access::Field(i) => self.def.fields[i].range,
            Access::Geometry(i) => Some(geometry::PARAMETERS[i].range),
            Access::Defect { k, .. } => Some(DEFECT_PARAMETERS[k].range),
            Access::FoundationKind => Some((0.0, 2.0)),
            Access::Layer(k) => Some(LAYER_PARAMETERS[k].range),
            Access::Initial(i) => {
                let limit = if i < self.def.train.dofs.len() {
                    OFFSET_LIMIT
                } else {
                    RATE_LIMIT
                };
                Some((-limit, limit))
            }
            _ => None,
        }
    }

    /// Inputs within their ranges (TrackVehicle's for inputs of the same kind), refused at the
    /// set with the range.
    fn check(&self, row: &Access, value: Value) -> Result<(), FmuError> {
        if let (Access::Input(i), Value::Real(x)) = (row, value) {
            self.check_input(*i, x, false)
                .map_err(|what| FmuError::InvalidArgument {
                    function: "fmi2SetReal",
                    what,
                    allowed: "the input's range (docs/vehicles.md)".into(),
                })?;
        }
        Ok(())
    }

    fn set(&mut self, row: &Access, value: Value) {
        let x = match value {
            Value::Real(x) => x,
            // The Integer parameters (the wheels' out-of-roundness orders).
            Value::Integer(n) => f64::from(n),
            Value::String(name) => {
                if *row == Access::GeometryFile {
                    self.setup.geometry_path =
                        geometry::resolve_file(&name, self.resources.as_deref());
                    self.setup.geometry_file = name;
                    self.fresh = false;
                }
                return;
            }
            _ => return,
        };
        match *row {
            Access::Track(k) => self.setup.params = self.setup.params.with_value(k, x),
            Access::Field(i) => self.def.fields[i].field.set(&mut self.setup.config, x),
            Access::Initial(i) => self.setup.offsets[i] = x,
            Access::Geometry(i) => (geometry::PARAMETERS[i].set)(&mut self.setup.geometry, x),
            Access::Defect { wheel, k } => {
                (DEFECT_PARAMETERS[k].set)(&mut self.setup.defects[wheel], x)
            }
            Access::FoundationKind | Access::Layer(_) => {
                let f = &mut self.setup.foundation;
                match *row {
                    Access::FoundationKind => f.set_kind(x),
                    Access::Layer(k) => f.values[k] = x,
                    _ => {}
                }
                self.setup.params.track.layers = f.layers();
            }
            // Before the release it changes the release (built with it at
            // fmi2ExitInitializationMode); after, it acts from the state's time on.
            Access::Input(i) => self.inputs.u[i] = x,
            _ => {}
        }
        self.fresh = false;
    }

    /// First derivatives only: an input is linear over the step, u(t) = u + u' (t - t_set);
    /// the rate stays in effect until set again (and carries the value on between steps).
    fn set_input_derivatives(
        &mut self,
        rows: &[Access],
        orders: &[i32],
        values: &[f64],
    ) -> Result<(), FmuError> {
        trackvehicle_fmi2::fmu::check_input_derivatives(
            rows,
            orders,
            |row| matches!(row, Access::Input(_)),
            "the inputs (irregularityN.r, <element>.Fa, <body>.F, <body>.M)",
        )?;
        for (row, x) in rows.iter().zip(values) {
            if let Access::Input(i) = row {
                self.check_input(*i, *x, true)
                    .map_err(|what| FmuError::InvalidArgument {
                        function: "fmi2SetRealInputDerivatives",
                        what,
                        allowed: "the input rate's range (docs/vehicles.md)".into(),
                    })?;
            }
        }
        for (row, x) in rows.iter().zip(values) {
            if let Access::Input(i) = row {
                self.inputs.u_dot[*i] = *x;
            }
        }
        self.fresh = false;
        Ok(())
    }

    /// d^n y / dt^n, n = 1 or 2, of outputs (exact: each mode carries w^n).
    fn get_output_derivatives(
        &mut self,
        _state: FmiState,
        rows: &[Access],
        orders: &[i32],
        out: &mut [f64],
    ) -> Result<(), FmuError> {
        trackvehicle_fmi2::fmu::check_derivative_orders(
            orders,
            Self::INFO.max_output_derivative_order,
        )?;
        self.solve()?;
        let models = &self.solved.as_ref().expect("solved").models;
        let response = &models.response;
        let initial;
        let state = match &self.state {
            Some(s) => s,
            None => {
                initial = response.state_at(0.0);
                &initial
            }
        };
        let forced = models.forced.as_ref().ok();
        let release;
        let drive = match (forced, &self.drive) {
            (Some(_), Some(d)) if self.state.is_some() => Some(d),
            (Some(f), _) => {
                release = release_drive(models, f, &self.inputs);
                Some(&release)
            }
            _ => None,
        };
        // (With the built-in geometry under a wheel: its value and rate now, its curvature
        // not, as TrackVehicle.fmu.)
        let inputs = models.effective(&self.inputs, state.time());
        for ((o, row), order) in out.iter_mut().zip(rows).zip(orders) {
            *o = match row {
                Access::Channel(c) => {
                    let n = *order as u32;
                    let forced_part = match (forced, drive) {
                        (Some(f), Some(d)) => f.model.output_derivative(d, &inputs, *c, n),
                        _ => 0.0,
                    };
                    response.output_derivative(state, *c, n) + forced_part
                }
                _ => {
                    return Err(FmuError::InvalidArgument {
                        function: "fmi2GetRealOutputDerivatives",
                        what: "a value reference that is not a Real output".into(),
                        allowed: "the Real outputs".into(),
                    })
                }
            };
        }
        Ok(())
    }

    /// Outputs by inputs (the forced model's feed-through: D_0 in Initialization Mode, where
    /// an input is there from the release, D = C B_1 + D_0 afterwards, where one set at a
    /// communication point acts at once through the contact dampers' impulse too), and in
    /// Initialization Mode by Real parameters (the solution differentiated numerically,
    /// `fmu::derivative::along_seed`).
    fn directional_derivative(
        &mut self,
        state: FmiState,
        unknowns: &[Access],
        knowns: &[Access],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Result<(), FmuError> {
        let invalid = |what: String, allowed: &str| FmuError::InvalidArgument {
            function: "fmi2GetDirectionalDerivative",
            what,
            allowed: allowed.into(),
        };
        if let Some(k) = knowns
            .iter()
            .position(|a| !matches!(a, Access::Input(_)) && !is_parameter(a))
        {
            return Err(invalid(
                format!("known {k} is neither an input nor a Real parameter"),
                "inputs, and in Initialization Mode Real parameters",
            ));
        }
        if let Some(k) = unknowns
            .iter()
            .position(|a| !matches!(a, Access::Channel(_)))
        {
            return Err(invalid(
                format!("unknown {k} is not a Real output"),
                "Real outputs as unknowns",
            ));
        }
        let by_parameters = knowns.iter().any(is_parameter);
        if by_parameters && state != FmiState::InitializationMode {
            return Err(invalid(
                "a parameter as known after Initialization Mode".into(),
                "inputs as knowns",
            ));
        }
        let by_setup = if by_parameters {
            Some(self.derivative_by_parameters(unknowns, knowns, dv_known)?)
        } else {
            None
        };
        let models = self.solve()?.models.clone();
        let seeded = knowns
            .iter()
            .zip(dv_known)
            .any(|(a, d)| matches!(a, Access::Input(_)) && *d != 0.0);
        let d = match &models.forced {
            Ok(f) if state.before_exit_initialization() => Some(&f.realization.d0),
            Ok(f) => Some(&f.realization.d),
            Err(why) if seeded => {
                return Err(FmuError::Model(format!(
                    "fmi2GetDirectionalDerivative: the forced response is not available: {why}"
                )))
            }
            Err(_) => None,
        };
        for (j, (dv, row)) in dv_unknown.iter_mut().zip(unknowns).enumerate() {
            let Access::Channel(c) = *row else {
                unreachable!("checked above")
            };
            *dv = by_setup.as_ref().map_or(0.0, |b| b[j]);
            if let Some(d) = d {
                for (k, dk) in knowns.iter().zip(dv_known) {
                    if let Access::Input(i) = *k {
                        *dv += d[(c, i)] * dk;
                    }
                }
            }
        }
        Ok(())
    }

    fn save(&self, _state: FmiState) -> Saved {
        Saved {
            state: self.state.as_ref().map(|s| s.to_raw()),
            inputs: self.inputs.u.clone(),
            rates: self.inputs.u_dot.clone(),
            forced: self
                .drive
                .as_ref()
                .filter(|_| self.state.is_some())
                .map(|d| {
                    (0..d.modes())
                        .map(|k| [d.zeta(k).re, d.zeta(k).im])
                        .collect()
                })
                .unwrap_or_default(),
        }
    }

    fn check_saved(state: FmiState, saved: &Saved) -> Result<(), String> {
        let initialised = !matches!(state, FmiState::Instantiated | FmiState::InitializationMode);
        if initialised != saved.state.is_some() {
            return Err(format!(
                "a state in {state:?} {} a modal state",
                if initialised { "needs" } else { "has no" }
            ));
        }
        if saved.inputs.len() != saved.rates.len() {
            return Err("the inputs and their rates differ in number".into());
        }
        let finite = |x: &f64| x.is_finite();
        if !saved.inputs.iter().chain(&saved.rates).all(finite) {
            return Err("an input or input rate is not finite".into());
        }
        if !saved.forced.iter().flatten().all(finite) {
            return Err("a forced-response amplitude is not finite".into());
        }
        Ok(())
    }

    fn restore(&mut self, _state: FmiState, saved: &Saved) -> Result<(), FmuError> {
        // Every check before anything is taken over: a refused state leaves the instance as
        // it was.
        let n_inputs = self.def.inputs.len();
        if saved.inputs.len() != n_inputs {
            return Err(FmuError::Model(format!(
                "the FMU state has {} inputs, this configuration {n_inputs}",
                saved.inputs.len()
            )));
        }
        for i in 0..n_inputs {
            self.check_input(i, saved.inputs[i], false)
                .and_then(|_| self.check_input(i, saved.rates[i], true))
                .map_err(|what| {
                    FmuError::Model(format!("the FMU state's input is out of range: {what}"))
                })?;
        }
        let inputs = Inputs {
            u: saved.inputs.clone(),
            u_dot: saved.rates.clone(),
        };
        let Some(raw) = &saved.state else {
            self.fresh = false;
            self.state = None;
            self.drive = None;
            self.inputs = inputs;
            return Ok(());
        };
        let def = self.def;
        let models = self.solve()?.models.clone();
        let response = &models.response;
        let restored = response.restore(raw).ok_or_else(|| {
            FmuError::Model("the FMU state does not fit this configuration's modes".into())
        })?;
        let drive = match &models.forced {
            Ok(f) => Some(f.state_from_parts(&saved.forced).ok_or_else(|| {
                FmuError::Model(format!(
                    "the FMU state has {} forced-response modes, this setup {}",
                    saved.forced.len(),
                    f.model.modes()
                ))
            })?),
            Err(_) if saved.forced.is_empty() => None,
            Err(why) => {
                return Err(FmuError::Model(format!(
                    "the FMU state has forced-response modes, but this setup's forced response is not available: {why}"
                )))
            }
        };
        // No instance reaches a state whose outputs are not finite (a forged one).
        let mut out = vec![0.0; def.channels.len()];
        response.outputs_into(&restored, &mut out);
        if let (Ok(f), Some(d)) = (&models.forced, &drive) {
            let mut y = vec![0.0; f.model.outputs()];
            f.model.outputs_into(d, &inputs, &mut y);
            for (o, yo) in out.iter_mut().zip(&y) {
                *o += yo;
            }
        }
        if out.iter().any(|x| !x.is_finite()) {
            return Err(FmuError::Model(
                "the FMU state's outputs are not finite: no instance has such a state".into(),
            ));
        }
        self.state = Some(restored);
        self.drive = drive;
        self.inputs = inputs;
        self.fresh = false;
        // contactN.lost as the restored state has it (a loss already there is not reported
        // again).
        let out = self.current_outputs()?;
        let lost = def.contact_force.iter().map(|&c| out[c] < 0.0).collect();
        self.lost = lost;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SHIPPED: [(&str, &str); 4] = [
        ("wagon", include_str!("../../../configs/wagon.json")),
        ("coach", include_str!("../../../configs/coach.json")),
        ("freight", include_str!("../../../configs/freight.json")),
        ("train4", include_str!("../../../configs/train4.json")),
    ];

    /// The paper's wagon on a track of the configuration's own: `foundation` the JSON of its
    /// foundation object, the rail lighter than the default.
    fn wagon_on(foundation: &str) -> String {
        let mut c: serde_json::Value =
            serde_json::from_str(SHIPPED[0].1).expect("the wagon as JSON");
        c["track"] = serde_json::from_str(&format!(
            r#"{{"rho": 7850.0, "A": 0.0132, "foundation": {foundation}}}"#
        ))
        .expect("JSON");
        c.to_string()
    }

    const ZHAI: &str = r#"{"type": "three_layer", "sp": 2.5e8, "kp": 2.0e5, "ms": 400.0,
        "sb": 4.0e8, "kb": 2.0e5, "mb": 1700.0, "sg": 2.5e8, "kg": 1.0e5}"#;

    /// A log that drops everything.
    pub(super) struct Quiet;
    impl LogSink for Quiet {
        fn is_on(&self, _category: usize) -> bool {
            false
        }
        fn log(&self, _warning: bool, _category: usize, _message: &str) {}
    }

    /// The accessor of the row named `name`.
    pub(super) fn access(m: &ConfiguredVehicle, name: &str) -> Access {
        m.table()
            .rows()
            .iter()
            .find(|v| v.name == name)
            .expect(name)
            .access
    }

    /// Sets the Real row named `name`.
    pub(super) fn set(m: &mut ConfiguredVehicle, name: &str, x: f64) {
        let a = access(m, name);
        m.set(&a, Value::Real(x));
    }

    /// Records the warnings.
    #[derive(Default)]
    struct Recorder(std::cell::RefCell<Vec<String>>);
    impl LogSink for Recorder {
        fn is_on(&self, _category: usize) -> bool {
            true
        }
        fn log(&self, warning: bool, _category: usize, message: &str) {
            if warning {
                self.0.borrow_mut().push(message.to_string());
            }
        }
    }

    /// A wheelset lifted 5 mm above its static place pulls on the rail: the contact is lost,
    /// said once with fmi2Warning and contactN.lost, and regained later without a warning.
    #[test]
    fn a_lost_contact_is_reported_once() {
        let mut m = ConfiguredVehicle::from_text(SHIPPED[1].1).expect("valid");
        let lift = access(&m, "initial.coach.wheelset1.Z");
        m.set(&lift, Value::Real(-5e-3));
        let log = Recorder::default();
        assert_eq!(
            m.exit_initialization(&log).expect("solved"),
            Status::Warning
        );
        assert_eq!(log.0.borrow().len(), 1, "{:?}", log.0.borrow());
        assert!(log.0.borrow()[0].contains("contact 1 (coach.wheelset1) lost"));
        let lost = access(&m, "contact1.lost");
        let mut flag = [false];
        m.get_boolean(FmiState::StepComplete, &[lost], &mut flag)
            .expect("read");
        assert!(flag[0]);
        let mut statuses = Vec::new();
        for _ in 0..2000 {
            statuses.push(m.do_step(1e-4, &log).expect("a step"));
        }
        m.get_boolean(FmiState::StepComplete, &[lost], &mut flag)
            .expect("read");
        assert!(!flag[0], "the wheel is back on the rail after 0.2 s");
        // Every later warning (a new loss while the wheel bounces) comes with its step's
        // fmi2Warning, and only then.
        let warned = statuses.iter().filter(|s| **s == Status::Warning).count();
        assert_eq!(warned, log.0.borrow().len() - 1);
    }

    /// Every row of every shipped configuration's table (and of the wagon on tracks of its
    /// own): a unique name, a declared unit with a display unit of that unit, and a parameter's
    /// start value equal to the configuration's number (or the track's default, or 0 for an
    /// offset).
    #[test]
    fn every_row_is_named_once_with_a_declared_unit_and_its_start_value() {
        let own = [
            wagon_on(ZHAI),
            wagon_on(r#"{"type": "winkler", "s": 5e7, "k": 4e4}"#),
        ];
        let cases = SHIPPED
            .iter()
            .map(|(n, t)| (*n, *t))
            .chain(own.iter().map(|t| ("wagon on its own track", t.as_str())));
        for (name, text) in cases {
            let mut m = ConfiguredVehicle::from_text(text).expect("valid");
            let rows = m.table().rows();
            let mut names: Vec<&str> = rows.iter().map(|v| v.name).collect();
            names.sort();
            let n = names.len();
            names.dedup();
            assert_eq!(names.len(), n, "{name}: a name twice");
            for v in rows {
                if let Some(u) = v.unit {
                    let unit = UNITS.iter().find(|x| x.name == u).expect(u);
                    if let Some(d) = v.display_unit {
                        assert!(unit.display.iter().any(|(x, _)| *x == d), "{}", v.name);
                    }
                }
            }
            let c = TrainConfig::from_json(text).expect("valid");
            // A value the configuration's own "track" gives, read from its JSON.
            let json: serde_json::Value = serde_json::from_str(text).expect("JSON");
            let given = |name: &str| -> Option<f64> {
                let track = json.get("track")?;
                let key = name.strip_prefix("track.")?;
                let foundation = track.get("foundation");
                if key == "foundation" {
                    let kind = foundation.map_or(Some("winkler"), |f| f["type"].as_str())?;
                    return ["winkler", "two_layer", "three_layer"]
                        .iter()
                        .position(|k| *k == kind)
                        .map(|i| i as f64);
                }
                let winkler = foundation.filter(|f| f["type"] == "winkler");
                match key.strip_prefix("foundation.") {
                    Some(k) => foundation?.get(k)?.as_f64(),
                    None => track
                        .get(key)
                        .or(winkler.and_then(|f| f.get(key)))?
                        .as_f64(),
                }
            };
            for v in rows.iter().filter(|v| v.causality == Causality::Parameter) {
                if v.ty == ScalarType::String {
                    // geometry.file: empty, no profile.
                    let mut s = [String::from("unread")];
                    m.get_string(FmiState::Instantiated, &[v.access], &mut s)
                        .expect("read");
                    assert_eq!(s[0], "", "{name}: {}", v.name);
                    continue;
                }
                let mut x = [f64::NAN];
                m.get_real(FmiState::Instantiated, &[v.access], &mut x)
                    .expect("read");
                let expected = match v.access {
                    Access::Field(i) => c.fields()[i].field.get(&c),
                    Access::Track(k) => Params::default().value(k).0,
                    Access::Initial(_) => 0.0,
                    Access::Geometry(i) => (geometry::PARAMETERS[i].get)(&Features::default()),
                    Access::Defect { k, .. } => (DEFECT_PARAMETERS[k].get)(&Defect::default()),
                    Access::Layer(k) => FoundationChoice::default().values[k],
                    Access::FoundationKind => 0.0,
                    _ => unreachable!("parameters only"),
                };
                let expected = given(v.name).unwrap_or(expected);
                assert_eq!(x[0], expected, "{name}: {}", v.name);
            }
        }
    }

    /// A number set as a parameter reaches the solved model (the coach on a heavier carbody
    /// bounces slower and loads its wheels more), an invalid one is refused naming the
    /// parameter and its path, and a refusal leaves the instance as it was.
    #[test]
    fn parameters_reach_the_model_and_invalid_ones_are_named() {
        let text = SHIPPED[1].1;
        let mut m = ConfiguredVehicle::from_text(text).expect("valid");
        let force = |m: &mut ConfiguredVehicle| {
            let mut x = [0.0];
            let a = access(m, "contact1.F");
            m.get_real(FmiState::Instantiated, &[a], &mut x)
                .expect("read");
            x[0]
        };
        let light = force(&mut m);
        let mass = access(&m, "coach.carbody.mass");
        m.set(&mass, Value::Real(40000.0));
        let heavy = force(&mut m);
        // A quarter of the 8 t more on each of the four wheels, statically determinate.
        assert!((heavy - light - 8000.0 * 9.81 / 4.0).abs() < 1e-6 * heavy);
        m.set(&mass, Value::Real(-1.0));
        let e = m.exit_initialization(&Quiet).expect_err("refused");
        let text = e.to_string();
        assert!(
            text.contains("coach.carbody.mass") && text.contains("vehicles[0].bodies[0].mass"),
            "{text}"
        );
        m.set(&mass, Value::Real(40000.0));
        assert_eq!(m.exit_initialization(&Quiet).expect("solved"), Status::Ok);
        assert_eq!(force(&mut m), heavy);
    }
}

#[cfg(test)]
mod refusals {
    use super::tests::{access, set, Quiet};
    use super::*;

    fn coach() -> ConfiguredVehicle {
        ConfiguredVehicle::from_text(include_str!("../../../configs/coach.json")).expect("valid")
    }

    fn freight() -> ConfiguredVehicle {
        ConfiguredVehicle::from_text(include_str!("../../../configs/freight.json")).expect("valid")
    }

    /// The track, v and g are held to their documented ranges (a red team's g = 1e308 gave
    /// NaN outputs with fmi2OK, track.I = 1e-12 a 30 s failure), offsets to a metre, a radian
    /// and 100 m/s or rad/s; each refusal names the parameter, and the same failing setup is
    /// not solved again.
    #[test]
    fn out_of_range_values_are_refused_by_name() {
        for (name, x, needle) in [
            ("g", 1e308, "g"),
            ("track.I", 1e-12, "track.I"),
            ("v", 1001.0, "v"),
            ("initial.coach.carbody.z", 1e305, "initial.coach.carbody.z"),
            (
                "initial.coach.bogie1.psi_dot",
                -101.0,
                "initial.coach.bogie1.psi_dot",
            ),
        ] {
            let mut m = coach();
            set(&mut m, name, x);
            let e = m.exit_initialization(&Quiet).expect_err(name).to_string();
            assert!(e.contains(needle), "{name}: {e}");
            assert!(m.failed.is_some());
            assert_eq!(
                m.exit_initialization(&Quiet).expect_err(name).to_string(),
                e
            );
        }
    }

    /// The foundation's parameters (`track.foundation`, `track.foundation.*`, as in
    /// TrackVehicle.fmu): the freight wagon on the typical two-layer track solves with the
    /// layered track's critical velocity and its vehicle modes; an unknown type and a layer
    /// value out of range are refused naming them.
    #[test]
    fn the_foundation_parameters_put_the_vehicle_on_the_layers() {
        use trackvehicle_model::foundation::Layers;
        let two = Layers::typical_two_layer();
        let mut m = freight();
        m.set(&Access::FoundationKind, Value::Integer(1));
        for (l, x) in LAYER_PARAMETERS.iter().zip(two.values()) {
            set(&mut m, l.name, x);
        }
        m.exit_initialization(&Quiet).expect("solved");
        let mut v = [0.0];
        m.get_real(FmiState::StepComplete, &[Access::VCritical], &mut v)
            .expect("read");
        let mut p = Params::default();
        p.track.layers = Some(two);
        assert_eq!(v[0], p.critical_velocity());
        assert!((v[0] - 284.5).abs() < 0.1, "{}", v[0]);
        let mut kind = [0];
        m.get_integer(FmiState::StepComplete, &[Access::FoundationKind], &mut kind)
            .expect("read");
        assert_eq!(kind[0], 1);
        for (name, value, needle) in [
            ("track.foundation", 5.0, "track.foundation"),
            ("track.foundation.kb", 1.0, "track.foundation.kb"),
        ] {
            let mut m = freight();
            m.set(&Access::FoundationKind, Value::Integer(1));
            if name == "track.foundation" {
                m.set(&Access::FoundationKind, Value::Integer(value as i32));
            } else {
                set(&mut m, name, value);
            }
            let e = m.exit_initialization(&Quiet).expect_err(name).to_string();
            assert!(e.contains(needle), "{name}: {e}");
        }
    }

    /// `geometry.file` in an exported single vehicle: the freight wagon over a measured dipped
    /// joint (its three samples, found in the FMU's resources folder) runs as over the joint
    /// built in (`geometry.joint.*`), to 1e-9 of the force swing; a missing file is refused
    /// naming the parameter and the path.
    #[test]
    fn a_measured_profile_in_the_resources_folder_equals_the_built_in_joint() {
        let dir = std::env::temp_dir().join(format!("tv-configured-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("joint.csv"), "x,r\n7.5,0\n8,0.0025\n8.5,0\n").unwrap();
        let run = |m: &mut ConfiguredVehicle| -> Vec<f64> {
            m.exit_initialization(&Quiet).expect("solved");
            let f = access(m, "contact1.F");
            (0..300)
                .map(|_| {
                    m.do_step(1e-3, &Quiet).expect("step");
                    let mut x = [0.0];
                    m.get_real(FmiState::StepComplete, &[f], &mut x)
                        .expect("read");
                    x[0]
                })
                .collect()
        };
        let mut measured = freight();
        measured.resources = Some(dir.clone());
        let file = access(&measured, "geometry.file");
        measured.set(&file, Value::String("joint.csv".into()));
        let mut built_in = freight();
        set(&mut built_in, "geometry.joint.x", 8.0);
        set(&mut built_in, "geometry.joint.angle", 0.01);
        set(&mut built_in, "geometry.joint.half_length", 0.5);
        let (a, b) = (run(&mut measured), run(&mut built_in));
        let flat = run(&mut freight());
        let swing = b
            .iter()
            .zip(&flat)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        let worst = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(swing > 1e4 && worst < 1e-9 * swing, "{worst} of {swing}");
        let mut missing = freight();
        missing.resources = Some(dir.clone());
        missing.set(&file, Value::String("nothing.csv".into()));
        let e = missing
            .exit_initialization(&Quiet)
            .expect_err("missing")
            .to_string();
        assert!(
            e.contains("geometry.file") && e.contains("nothing.csv"),
            "{e}"
        );
    }

    /// Instances of one definition with the same parameters share one solved train (the
    /// second initialises without solving); other parameters are solved for themselves; a
    /// reset instance finds its solution again.
    #[test]
    fn instances_with_the_same_setup_share_the_solved_train() {
        let text = include_str!("../../../configs/freight.json");
        let mut a = ConfiguredVehicle::from_text(text).expect("valid");
        let mut b = ConfiguredVehicle::from_text(text).expect("valid");
        a.exit_initialization(&Quiet).expect("solved");
        b.exit_initialization(&Quiet).expect("solved");
        let response = |m: &ConfiguredVehicle| m.solved.as_ref().expect("solved").models.clone();
        assert!(std::sync::Arc::ptr_eq(&response(&a), &response(&b)));
        let mut c = b.reset();
        set(&mut c, "v", 20.0);
        c.exit_initialization(&Quiet).expect("solved");
        assert!(!std::sync::Arc::ptr_eq(&response(&a), &response(&c)));
        let mut d = c.reset();
        d.exit_initialization(&Quiet).expect("solved");
        assert!(std::sync::Arc::ptr_eq(&response(&a), &response(&d)));
    }

    /// fmi2GetRealOutputDerivatives: the first derivative of every displacement is its `_dot`
    /// channel and the second its `_ddot` (formed from the mode vectors, not differentiated),
    /// x's is v; orders beyond 2 are refused.
    #[test]
    fn output_derivatives_are_the_rate_channels() {
        let mut m = coach();
        set(&mut m, "initial.coach.carbody.z", 0.01);
        set(&mut m, "initial.coach.bogie2.psi_dot", 0.3);
        m.exit_initialization(&Quiet).expect("solved");
        for _ in 0..37 {
            m.do_step(1e-3, &Quiet).expect("a step");
        }
        // (d, rates) of every degree of freedom; compared against the largest rate of each
        // order: a pitch's acceleration can be the small difference of the modes' large terms.
        let mut pairs = Vec::new();
        for dof in m.def.train.dofs.clone() {
            let (y, dot, ddot) = (
                access(&m, &dof),
                access(&m, &format!("{dof}_dot")),
                access(&m, &format!("{dof}_ddot")),
            );
            let mut d = [0.0; 2];
            m.get_output_derivatives(FmiState::StepComplete, &[y, y], &[1, 2], &mut d)
                .expect("derivatives");
            let mut rates = [0.0; 2];
            m.get_real(FmiState::StepComplete, &[dot, ddot], &mut rates)
                .expect("read");
            pairs.push((dof, d, rates));
        }
        for k in 0..2 {
            let scale = pairs.iter().map(|p| p.2[k].abs()).fold(0.0, f64::max);
            for (dof, d, rates) in &pairs {
                assert!(
                    (d[k] - rates[k]).abs() <= 1e-12 * scale,
                    "{dof}: order {}: {:e} vs {:e}",
                    k + 1,
                    d[k],
                    rates[k]
                );
            }
        }
        let mut v = [0.0];
        m.get_output_derivatives(FmiState::StepComplete, &[access(&m, "x")], &[1], &mut v)
            .expect("x");
        assert_eq!(v[0], Params::default().v);
        assert!(m
            .get_output_derivatives(FmiState::StepComplete, &[access(&m, "x")], &[3], &mut v)
            .is_err());
    }

    /// InitialUnknowns both ways for the rows declared narrowly: each parameter moved by 1 %
    /// (down where up would leave its range; a zero one set to a small value) moves x never, contact1.x and contact4.x exactly when
    /// it is one they list, v_critical exactly when it is one it declares.
    #[test]
    fn narrow_initial_dependencies_are_exact() {
        // (The freight wagon: as structured as the coach, its forced response five times
        // faster to form, and each of its 60 parameters makes a setup of its own.)
        let base = freight();
        let rows = base.table().rows();
        let watched: Vec<_> = ["x", "contact1.x", "contact4.x", "v_critical"]
            .iter()
            .map(|n| rows.iter().find(|v| v.name == *n).expect(n))
            .collect();
        let read = |m: &mut ConfiguredVehicle| -> Vec<f64> {
            let access: Vec<Access> = watched.iter().map(|v| v.access).collect();
            let mut out = vec![0.0; access.len()];
            m.get_real(FmiState::InitializationMode, &access, &mut out)
                .expect("read");
            out
        };
        // The layers' values at a base on two layers (on the Winkler layer they move nothing);
        // the subgrade's three (mb, sg, kg) only act on three layers, where the freight
        // wagon's wheelset modes lie behind the continuous spectrum (docs/track.md): checked on
        // TrackVehicle.fmu, whose v_critical declares the same (tests/initial_unknowns.rs).
        let on = |kind: f64| {
            let mut m = freight();
            m.set(&Access::FoundationKind, Value::Integer(kind as i32));
            m
        };
        let before_winkler = read(&mut freight());
        let before_layers = read(&mut on(1.0));
        for p in rows
            .iter()
            .filter(|v| v.causality == Causality::Parameter && v.ty == ScalarType::Real)
        {
            let (mut m, before) = match p.access {
                Access::Layer(k) if k >= 5 => continue,
                Access::Layer(_) => (on(1.0), &before_layers),
                _ => (freight(), &before_winkler),
            };
            let mut x = [0.0];
            m.get_real(FmiState::Instantiated, &[p.access], &mut x)
                .expect("read");
            // Up by 1 %, or down where that would leave the documented range.
            let up = x[0] * 1.01;
            let moved = match m.range(&p.access) {
                _ if x[0] == 0.0 => 1e-4,
                Some((_, max)) if up > max => x[0] * 0.99,
                _ => up,
            };
            m.set(&p.access, Value::Real(moved));
            let after = read(&mut m);
            for (k, v) in watched.iter().enumerate() {
                let declared = v.initial.names.contains(&p.name);
                let changed = after[k] != before[k];
                assert_eq!(changed, declared, "{} by {}", v.name, p.name);
            }
        }
    }

    /// A forged FMU state (a valid envelope around an amplitude of 1e308) is refused, and the
    /// instance keeps its state.
    #[test]
    fn a_state_with_outputs_beyond_the_double_range_is_refused() {
        let mut m = coach();
        set(&mut m, "initial.coach.carbody.z", 0.01);
        m.exit_initialization(&Quiet).expect("solved");
        m.do_step(0.01, &Quiet).expect("a step");
        let good = m.save(FmiState::StepComplete);
        let mut forged = good.clone();
        forged.state.as_mut().expect("initialised").q[0][0] = 1e308;
        assert!(m.restore(FmiState::StepComplete, &forged).is_err());
        assert_eq!(m.save(FmiState::StepComplete), good);
    }
}

#[cfg(test)]
mod inputs;
