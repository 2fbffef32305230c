//! The one variable table of TrackVehicle.fmu: every variable is one row (name, causality,
//! variability, type, unit, description, dependencies and how it is read or written, see
//! [`crate::fmu::table`]). Value references, get/set, modelDescription.xml, the documentation
//! table and the instantiation token all come from it; no value reference is written by hand
//! anywhere.
//!
//! Value references are the position of the row among the rows of the same type (FMI 2.0
//! numbers each type separately): the Real variables are 0, 1, 2, ... in table order, the
//! Integer variables likewise.
//!
//! **Adding an input** (e.g. a rail irregularity under wheel 1): a row with
//! `causality: Causality::Input`, `variability: Variability::Continuous`, an accessor that
//! writes it (a new [`Access`] variant or `Access::Setup` on a field of the input state), and
//! `step` dependencies on the outputs it feeds through; the glue then accepts fmi2SetReal of it
//! in initialisation and step mode, stores it in FMU states and describes it (see
//! docs/fmu.md).

use crate::model::defects::DEFECT_PARAMETERS as D;
use crate::model::forced::Input;
use crate::model::foundation::{FoundationChoice, LAYER_PARAMETERS as F};
use crate::model::geometry::PARAMETERS as G;
use crate::model::{
    Channel, FreeResponse, InitialOffsets, ModalState, Outputs, Params, RailRow, Spectrum,
};

pub use crate::fmu::{Causality, ScalarType, Unit};
use crate::fmu::{Dependencies, Group, Table, Variability};

/// What a parameter's setting belongs to.
#[derive(Debug, Clone, PartialEq)]
pub struct Setup {
    /// The paper's parameter vector and g.
    pub params: Params,
    /// Initial offsets from static equilibrium, eq. (9).
    pub initial: InitialOffsets,
    /// Moving-frame position of the rail-deflection probe [m].
    pub probe_xi: f64,
    /// Fixed track position of the rail-deflection sensor [m].
    pub sensor_x: f64,
    /// The physical release: the rail at rest in its static bowl, not following the modes
    /// (docs/forced.md); false is the paper's problem.
    pub rail_static: bool,
    /// The band the forced response's transfers are held to [Hz] (docs/forced.md, "The 2 kHz
    /// band"): 500 to 2000.
    pub forced_band: f64,
    /// The built-in track geometry under the wheels (docs/track.md).
    pub geometry: crate::model::geometry::Features,
    /// A measured profile's CSV file (`geometry.file`; empty: none): an absolute path, or one
    /// relative to the FMU's resources folder (then to the working directory).
    pub geometry_file: String,
    /// Each wheelset's defects (`wheelsetN.flat.*`, `wheelsetN.oor.*`, docs/track.md).
    pub defects: [crate::model::defects::Defect; 2],
    /// The foundation's type and layer values (`track.foundation`, `track.foundation.*`,
    /// docs/track.md), kept in step with `params.track.layers` by their setters.
    pub foundation: FoundationChoice,
}

impl Default for Setup {
    fn default() -> Self {
        Setup {
            params: Params::default(),
            initial: InitialOffsets::default(),
            probe_xi: 0.0,
            sensor_x: 50.0,
            rail_static: false,
            forced_band: 500.0,
            geometry: Default::default(),
            geometry_file: String::new(),
            defects: Default::default(),
            foundation: FoundationChoice::default(),
        }
    }
}

impl View<'_> {
    /// rail.z_probe: the free response's rail row plus the forced part.
    pub fn probe_value(&self) -> f64 {
        self.probe.value(self.state) + self.forced_probe
    }

    /// rail.z_sensor: the rail at xi = sensor.x - v t (static and free response).
    pub fn sensor_value(&self) -> f64 {
        let xi = self.setup.sensor_x - self.response.params.v * self.state.time();
        self.response.rail_value(self.state, xi)
    }
}

/// The solved model a running instance reads its calculated parameters and outputs from.
pub struct View<'a> {
    pub setup: &'a Setup,
    pub response: &'a FreeResponse,
    pub state: &'a ModalState,
    /// The rail at `probe.xi`, prepared at initialisation.
    pub probe: &'a RailRow,
    /// Every output channel at the state's time (free response plus forced part).
    pub outputs: &'a Outputs,
    /// The forced part of the rail deflection at the probe.
    pub forced_probe: f64,
}

/// How a variable is read and written.
#[derive(Clone, Copy)]
pub enum Access {
    /// A parameter of the setup: fixed, set before initialisation.
    /// The admissible range is checked where the setup is validated (see [`Setup::validate`]).
    Setup {
        get: fn(&Setup) -> f64,
        set: fn(&mut Setup, f64),
        /// The documented range, where the modelDescription states it (min, max): the
        /// geometry's and the wheel defects'.
        range: Option<(f64, f64)>,
    },
    /// Computed from the spectrum at initialisation.
    Spectrum(fn(&Spectrum) -> f64),
    /// One output channel of the free response at the current time.
    Channel(Channel),
    /// The rail deflection at the probe (moving-frame position probe.xi).
    Probe,
    /// The rail deflection at the fixed track position sensor.x.
    Sensor,
    /// An input of the forced response (held or linear over a step).
    Input(Input),
    /// The Boolean parameter initial.rail_static.
    RailStatic,
    /// contact_i.lost: the contact force of wheel i is negative.
    Lost(usize),
    /// The String parameter geometry.file.
    GeometryFile,
}

/// The parameter groups outputs depend on (ModelStructure): the paper's parameter vector and
/// g (split into what the dynamics depend on and the constant load, which only the static part
/// feels), the initial offsets, the probe position, the sensor position.
pub const MODEL: Group = Group("model");
/// The constant load: gravity g and the air-drag moment's height and coefficient (vehicle.h,
/// vehicle.a). They move the static part only, not the frequencies or modes.
pub const LOAD: Group = Group("load");
pub const INITIAL: Group = Group("initial");
pub const PROBE: Group = Group("probe");
pub const SENSOR: Group = Group("sensor");
pub const FORCED: Group = Group("forced");
/// The built-in track geometry (`geometry.*`, crates/model/src/geometry.rs).
pub const GEOMETRY: Group = Group("geometry");

/// TrackVehicle's variable rows.
pub type Variable = crate::fmu::Variable<Access>;

/// Every unit the variables use: the project's vehicle FMUs share one table
/// (crates/configured/src/units.rs).
pub use crate::configured::UNITS;

/// Depends on the groups (at initialisation).
const fn on(groups: &'static [Group]) -> Dependencies {
    Dependencies {
        groups,
        names: &[],
        kind: None,
    }
}
/// Depends on single parameters (at initialisation).
const fn on_names(names: &'static [&'static str]) -> Dependencies {
    Dependencies {
        groups: &[],
        names,
        kind: None,
    }
}
/// The spectrum (modes, their count): the dynamics, not the constant load.
const ON_DYNAMICS: Dependencies = on(&[MODEL]);
const ON_MODEL_INITIAL: Dependencies = on(&[MODEL, LOAD, INITIAL]);
const ON_MODEL_INITIAL_PROBE: Dependencies = on(&[MODEL, LOAD, INITIAL, PROBE]);
const ON_MODEL_INITIAL_SENSOR: Dependencies = on(&[MODEL, LOAD, INITIAL, SENSOR]);
/// At initialisation (ModelStructure/InitialUnknowns) the outputs depend on the model, the
/// offsets and the inputs that reach them at the release: the release has no impulse (an
/// irregularity present from the start is no jump, docs/fmu.md), so only the physical
/// feed-through D_0 of `realization.rs` acts: the contact springs (irregularities to the
/// contact forces and the wheelsets' accelerations) and the forces on the bodies (to their
/// accelerations). Checked against the model by tests/initial_unknowns.rs.
const fn on_model_initial_and(names: &'static [&'static str]) -> Dependencies {
    Dependencies {
        groups: &[MODEL, LOAD, INITIAL],
        names,
        kind: None,
    }
}
const INITIAL_BOUNCE: Dependencies =
    on_model_initial_and(&["actuator1.F", "actuator2.F", "carbody.F"]);
const INITIAL_PITCH: Dependencies =
    on_model_initial_and(&["actuator1.F", "actuator2.F", "carbody.M"]);
/// The irregularities' and the built-in geometry's (a feature under a wheel at the release acts
/// as an irregularity present from the start).
const fn on_model_initial_geometry_and(names: &'static [&'static str]) -> Dependencies {
    Dependencies {
        groups: &[MODEL, LOAD, INITIAL, GEOMETRY],
        names,
        kind: None,
    }
}
const INITIAL_R: Dependencies =
    on_model_initial_geometry_and(&["irregularity1.r", "irregularity2.r"]);
const INITIAL_R_FA1: Dependencies =
    on_model_initial_geometry_and(&["irregularity1.r", "irregularity2.r", "actuator1.F"]);
const INITIAL_R_FA2: Dependencies =
    on_model_initial_geometry_and(&["irregularity1.r", "irregularity2.r", "actuator2.F"]);
/// No dependency on any input during stepping.
const NONE: Dependencies = Dependencies::NONE;
/// Direct feed-through of the inputs (ModelStructure/Outputs), checked against the forced
/// model's feed-through matrix by `tests/forced_fmu.rs`: the contact damper's impulse reaches
/// the wheelset velocities, the suspension and contact forces, the rail and (through the
/// suspension dampers) the accelerations at once; forces on the bodies reach their
/// accelerations.
const ON_R: Dependencies = Dependencies::on(
    &["irregularity1.r", "irregularity2.r"],
    crate::fmu::DependencyKind::Fixed,
);
/// The contact-loss flags: a sign test of the contact force, which the irregularities feed
/// through, but not linearly (no dependenciesKind: "dependent").
const ON_R_SIGN: Dependencies = Dependencies {
    groups: &[],
    names: &["irregularity1.r", "irregularity2.r"],
    kind: None,
};
const ON_BOUNCE_FORCES: Dependencies = Dependencies::on(
    &[
        "irregularity1.r",
        "irregularity2.r",
        "actuator1.F",
        "actuator2.F",
        "carbody.F",
    ],
    crate::fmu::DependencyKind::Fixed,
);
const ON_PITCH_FORCES: Dependencies = Dependencies::on(
    &[
        "irregularity1.r",
        "irregularity2.r",
        "actuator1.F",
        "actuator2.F",
        "carbody.M",
    ],
    crate::fmu::DependencyKind::Fixed,
);
const ON_R_FA1: Dependencies = Dependencies::on(
    &["irregularity1.r", "irregularity2.r", "actuator1.F"],
    crate::fmu::DependencyKind::Fixed,
);
const ON_R_FA2: Dependencies = Dependencies::on(
    &["irregularity1.r", "irregularity2.r", "actuator2.F"],
    crate::fmu::DependencyKind::Fixed,
);

/// A parameter row.
macro_rules! param {
    ($name:literal, $unit:literal, $display:expr, $group:expr, $desc:literal, |$s:ident| $field:expr) => {
        Variable {
            name: $name,
            description: $desc,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            ty: ScalarType::Real,
            unit: Some($unit),
            display_unit: $display,
            access: Access::Setup {
                get: |$s: &Setup| $field,
                set: |$s: &mut Setup, x: f64| $field = x,
                range: None,
            },
            group: Some($group),
            initial: NONE,
            step: NONE,
        }
    };
}

/// The row of `geometry::PARAMETERS[k]` (the table TrackVehicle.fmu shares with the exported
/// vehicles).
macro_rules! geometry {
    ($k:literal) => {
        Variable {
            name: G[$k].name,
            description: G[$k].description,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            ty: ScalarType::Real,
            unit: Some(G[$k].unit),
            display_unit: G[$k].display_unit,
            access: Access::Setup {
                get: |s: &Setup| (G[$k].get)(&s.geometry),
                set: |s: &mut Setup, x: f64| (G[$k].set)(&mut s.geometry, x),
                range: Some(G[$k].range),
            },
            group: Some(GEOMETRY),
            initial: NONE,
            step: NONE,
        }
    };
}

/// The layered foundation's parameter `foundation::LAYER_PARAMETERS[k]` (`track.foundation.*`,
/// the one table of the layers' names, units and ranges), applied to the parameters' layers.
macro_rules! layer {
    ($k:literal) => {
        Variable {
            name: F[$k].name,
            description: F[$k].description,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            ty: ScalarType::Real,
            unit: Some(F[$k].unit),
            display_unit: F[$k].display_unit,
            access: Access::Setup {
                get: |s: &Setup| s.foundation.values[$k],
                set: |s: &mut Setup, x: f64| {
                    s.foundation.values[$k] = x;
                    s.params.track.layers = s.foundation.layers();
                },
                range: Some(F[$k].range),
            },
            group: Some(MODEL),
            initial: NONE,
            step: NONE,
        }
    };
}

/// The whole-number row of `geometry::PARAMETERS[k]` (the random profile's spectrum and seed):
/// an Integer parameter.
macro_rules! geometry_whole {
    ($k:literal) => {
        Variable {
            ty: ScalarType::Integer,
            unit: None,
            ..geometry!($k)
        }
    };
}

/// A wheelset's defect parameter: its full name, the wheelset (0, 1) and the row of
/// `defects::DEFECT_PARAMETERS` (one table for every vehicle FMU).
macro_rules! defect {
    ($name:literal, $w:literal, $k:literal) => {
        defect!($name, $w, $k, ScalarType::Real)
    };
    ($name:literal, $w:literal, $k:literal, $ty:expr) => {
        Variable {
            name: $name,
            description: D[$k].description,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            ty: $ty,
            unit: D[$k].unit,
            display_unit: D[$k].display_unit,
            access: Access::Setup {
                get: |s: &Setup| (D[$k].get)(&s.defects[$w]),
                set: |s: &mut Setup, x: f64| (D[$k].set)(&mut s.defects[$w], x),
                range: Some(D[$k].range),
            },
            group: Some(GEOMETRY),
            initial: NONE,
            step: NONE,
        }
    };
}

/// An output row reading one channel of the free response.
macro_rules! channel {
    ($channel:ident, $unit:literal, $display:expr, $desc:literal) => {
        channel!($channel, $unit, $display, $desc, NONE)
    };
    ($channel:ident, $unit:literal, $display:expr, $desc:literal, $step:expr) => {
        channel!($channel, $unit, $display, $desc, $step, ON_MODEL_INITIAL)
    };
    ($channel:ident, $unit:literal, $display:expr, $desc:literal, $step:expr, $initial:expr) => {
        Variable {
            name: Channel::$channel.name(),
            description: $desc,
            causality: Causality::Output,
            variability: Variability::Continuous,
            ty: ScalarType::Real,
            unit: Some($unit),
            display_unit: $display,
            access: Access::Channel(Channel::$channel),
            group: None,
            initial: $initial,
            step: $step,
        }
    };
}

/// A calculated parameter of one vehicle mode: `mode[k].<what>`.
macro_rules! mode {
    ($k:literal, $what:literal, $unit:expr, $desc:literal, |$m:ident| $value:expr) => {
        Variable {
            name: concat!("mode[", $k, "].", $what),
            description: $desc,
            causality: Causality::CalculatedParameter,
            variability: Variability::Fixed,
            ty: ScalarType::Real,
            unit: $unit,
            display_unit: None,
            access: Access::Spectrum(|s: &Spectrum| {
                s.vehicle_modes().nth($k - 1).map_or(f64::NAN, |$m| $value)
            }),
            group: None,
            initial: ON_DYNAMICS,
            step: NONE,
        }
    };
}

macro_rules! mode_rows {
    ($($k:literal),*) => {
        [$(
            mode!($k, "re", Some("1/s"), "real part of the vehicle mode's complex frequency (decay rate if negative)", |m| m.w.re),
            mode!($k, "im", Some("1/s"), "imaginary part of the vehicle mode's complex frequency", |m| m.w.im),
            mode!($k, "hz", Some("Hz"), "damped natural frequency |Im w| / (2 pi)", |m| m.hz()),
            mode!($k, "damping_ratio", None, "damping ratio -Re w / |w| (negative: growing)", |m| m.damping_ratio()),
        )*]
    };
}

const MODE_ROWS: [Variable; 32] = {
    let rows = mode_rows!(1, 2, 3, 4, 5, 6, 7, 8);
    rows
};

const MAIN_ROWS: [Variable; 58] = [
    // Track, eq. (4).
    param!("track.rho", "kg/m3", None, MODEL, "rail density rho", |s| s
        .params
        .track
        .rho),
    param!(
        "track.A",
        "m2",
        Some("cm2"),
        MODEL,
        "cross-section area of the two rails A",
        |s| s.params.track.area
    ),
    param!(
        "track.I",
        "m4",
        Some("cm4"),
        MODEL,
        "second moment of area of the two rails I",
        |s| s.params.track.inertia
    ),
    param!(
        "track.E",
        "Pa",
        Some("GPa"),
        MODEL,
        "Young's modulus of the rail E",
        |s| s.params.track.young
    ),
    param!(
        "track.s",
        "N/m2",
        Some("MN/m2"),
        MODEL,
        "foundation stiffness per unit length s (both rails; the Winkler layer, track.foundation = 0)",
        |s| s.params.track.s
    ),
    param!(
        "track.k",
        "N.s/m2",
        Some("kN.s/m2"),
        MODEL,
        "foundation damping per unit length k (the Winkler layer, track.foundation = 0)",
        |s| s.params.track.k
    ),
    // Vehicle, eqs. (1)-(3).
    param!(
        "vehicle.l1",
        "m",
        None,
        MODEL,
        "mass centre to the leading wheelset l1",
        |s| s.params.vehicle.l1
    ),
    param!(
        "vehicle.l2",
        "m",
        None,
        MODEL,
        "mass centre to the trailing wheelset l2",
        |s| s.params.vehicle.l2
    ),
    param!(
        "vehicle.h",
        "m",
        None,
        LOAD,
        "height of the air-drag line above the mass centre h",
        |s| s.params.vehicle.h
    ),
    param!(
        "vehicle.m1",
        "kg",
        None,
        MODEL,
        "leading wheelset mass m1",
        |s| s.params.vehicle.m1
    ),
    param!(
        "vehicle.m2",
        "kg",
        None,
        MODEL,
        "trailing wheelset mass m2",
        |s| s.params.vehicle.m2
    ),
    param!("vehicle.m", "kg", Some("t"), MODEL, "carbody mass m", |s| s
        .params
        .vehicle
        .m),
    param!(
        "vehicle.Theta",
        "kg.m2",
        None,
        MODEL,
        "carbody pitch moment of inertia Theta",
        |s| s.params.vehicle.theta
    ),
    param!(
        "vehicle.s1",
        "N/m",
        Some("kN/mm"),
        MODEL,
        "leading suspension stiffness s1",
        |s| s.params.vehicle.s1
    ),
    param!(
        "vehicle.s2",
        "N/m",
        Some("kN/mm"),
        MODEL,
        "trailing suspension stiffness s2",
        |s| s.params.vehicle.s2
    ),
    param!(
        "vehicle.k1",
        "N.s/m",
        Some("kN.s/m"),
        MODEL,
        "leading suspension damping k1",
        |s| s.params.vehicle.k1
    ),
    param!(
        "vehicle.k2",
        "N.s/m",
        Some("kN.s/m"),
        MODEL,
        "trailing suspension damping k2",
        |s| s.params.vehicle.k2
    ),
    param!(
        "vehicle.a",
        "N.s2/m2",
        None,
        LOAD,
        "air-drag coefficient a (drag a v^2)",
        |s| s.params.vehicle.a
    ),
    // Contact, eq. (1).
    param!(
        "contact.sH",
        "N/m",
        Some("kN/mm"),
        MODEL,
        "linearised Hertzian contact stiffness per wheelset s_H",
        |s| s.params.contact.s_h
    ),
    param!(
        "contact.kH",
        "N.s/m",
        Some("kN.s/m"),
        MODEL,
        "contact damping per wheelset k_H",
        |s| s.params.contact.k_h
    ),
    param!("v", "m/s", Some("km/h"), MODEL, "vehicle speed v", |s| s
        .params
        .v),
    param!(
        "g",
        "m/s2",
        None,
        LOAD,
        "gravitational acceleration g",
        |s| s.params.g
    ),
    // Initial offsets from static equilibrium, eq. (9).
    param!(
        "initial.z1",
        "m",
        Some("mm"),
        INITIAL,
        "initial offset of the carbody point over wheelset 1 (down)",
        |s| s.initial.z1
    ),
    param!(
        "initial.z2",
        "m",
        Some("mm"),
        INITIAL,
        "initial offset of the carbody point over wheelset 2 (down)",
        |s| s.initial.z2
    ),
    param!(
        "initial.Z1",
        "m",
        Some("mm"),
        INITIAL,
        "initial offset of wheelset 1 (down)",
        |s| s.initial.wheelset_z1
    ),
    param!(
        "initial.Z2",
        "m",
        Some("mm"),
        INITIAL,
        "initial offset of wheelset 2 (down)",
        |s| s.initial.wheelset_z2
    ),
    param!(
        "initial.z1_dot",
        "m/s",
        Some("mm/s"),
        INITIAL,
        "initial velocity of the carbody point over wheelset 1",
        |s| s.initial.z1_dot
    ),
    param!(
        "initial.z2_dot",
        "m/s",
        Some("mm/s"),
        INITIAL,
        "initial velocity of the carbody point over wheelset 2",
        |s| s.initial.z2_dot
    ),
    param!(
        "initial.Z1_dot",
        "m/s",
        Some("mm/s"),
        INITIAL,
        "initial velocity of wheelset 1",
        |s| s.initial.wheelset_z1_dot
    ),
    param!(
        "initial.Z2_dot",
        "m/s",
        Some("mm/s"),
        INITIAL,
        "initial velocity of wheelset 2",
        |s| s.initial.wheelset_z2_dot
    ),
    // Where the rail is observed.
    param!(
        "probe.xi",
        "m",
        None,
        PROBE,
        "moving-frame position xi = x - v t of the rail-deflection probe",
        |s| s.probe_xi
    ),
    param!(
        "sensor.x",
        "m",
        None,
        SENSOR,
        "fixed track position of the rail-deflection sensor",
        |s| s.sensor_x
    ),
    // Calculated parameters.
    Variable {
        name: "v_critical",
        description: "critical velocity of the undamped beam (4 E I s / (rho A)^2)^(1/4); on a layered foundation the smallest local minimum of a free wave's phase velocity (docs/track.md)",
        causality: Causality::CalculatedParameter,
        variability: Variability::Fixed,
        ty: ScalarType::Real,
        unit: Some("m/s"),
        display_unit: Some("km/h"),
        access: Access::Spectrum(|s: &Spectrum| s.critical_velocity),
        group: None,
        // The undamped track's, not its dampers.
        initial: on_names(&crate::model::params::CRITICAL_VELOCITY_PARAMETERS),
        step: NONE,
    },
    // Outputs (z positive down, absolute).
    Variable {
        name: "x",
        description: "track position of the carbody mass centre v t",
        causality: Causality::Output,
        variability: Variability::Continuous,
        ty: ScalarType::Real,
        unit: Some("m"),
        display_unit: None,
        access: Access::Channel(Channel::X),
        group: None,
        initial: NONE,
        step: NONE,
    },
    channel!(
        CarbodyZ,
        "m",
        Some("mm"),
        "carbody mass-centre displacement z_0 (down)"
    ),
    channel!(CarbodyZDot, "m/s", Some("mm/s"), "carbody velocity"),
    channel!(
        CarbodyZDdot,
        "m/s2",
        None,
        "carbody acceleration",
        ON_BOUNCE_FORCES,
        INITIAL_BOUNCE
    ),
    channel!(
        CarbodyPsi,
        "rad",
        Some("deg"),
        "carbody pitch psi (front up positive)"
    ),
    channel!(CarbodyPsiDot, "rad/s", Some("deg/s"), "carbody pitch rate"),
    channel!(
        CarbodyPsiDdot,
        "rad/s2",
        Some("deg/s2"),
        "carbody pitch acceleration",
        ON_PITCH_FORCES,
        INITIAL_PITCH
    ),
    channel!(
        CarbodyZ1,
        "m",
        Some("mm"),
        "carbody displacement over wheelset 1, z_1 = z_0 - l1 psi"
    ),
    channel!(
        CarbodyZ2,
        "m",
        Some("mm"),
        "carbody displacement over wheelset 2, z_2 = z_0 + l2 psi"
    ),
    channel!(
        Wheelset1Z,
        "m",
        Some("mm"),
        "leading wheelset displacement Z_1"
    ),
    channel!(
        Wheelset1ZDot,
        "m/s",
        Some("mm/s"),
        "leading wheelset velocity",
        ON_R
    ),
    channel!(
        Wheelset1ZDdot,
        "m/s2",
        None,
        "leading wheelset acceleration",
        ON_R_FA1,
        INITIAL_R_FA1
    ),
    channel!(
        Wheelset2Z,
        "m",
        Some("mm"),
        "trailing wheelset displacement Z_2"
    ),
    channel!(
        Wheelset2ZDot,
        "m/s",
        Some("mm/s"),
        "trailing wheelset velocity",
        ON_R
    ),
    channel!(
        Wheelset2ZDdot,
        "m/s2",
        None,
        "trailing wheelset acceleration",
        ON_R_FA2,
        INITIAL_R_FA2
    ),
    channel!(
        Suspension1F,
        "N",
        Some("kN"),
        "leading suspension force (compression positive)",
        ON_R
    ),
    channel!(
        Suspension2F,
        "N",
        Some("kN"),
        "trailing suspension force (compression positive)",
        ON_R
    ),
    Variable {
        name: "contact1.x",
        description: "track position of the leading contact point v t + l1",
        causality: Causality::Output,
        variability: Variability::Continuous,
        ty: ScalarType::Real,
        unit: Some("m"),
        display_unit: None,
        access: Access::Channel(Channel::Contact1X),
        group: None,
        initial: on_names(&["vehicle.l1"]),
        step: NONE,
    },
    channel!(
        Contact1RailZ,
        "m",
        Some("mm"),
        "rail deflection under the leading wheel",
        ON_R
    ),
    channel!(
        Contact1F,
        "N",
        Some("kN"),
        "leading wheel-rail contact force (pressing the rail down)",
        ON_R,
        INITIAL_R
    ),
    Variable {
        name: "contact2.x",
        description: "track position of the trailing contact point v t - l2",
        causality: Causality::Output,
        variability: Variability::Continuous,
        ty: ScalarType::Real,
        unit: Some("m"),
        display_unit: None,
        access: Access::Channel(Channel::Contact2X),
        group: None,
        initial: on_names(&["vehicle.l2"]),
        step: NONE,
    },
    channel!(
        Contact2RailZ,
        "m",
        Some("mm"),
        "rail deflection under the trailing wheel",
        ON_R
    ),
    channel!(
        Contact2F,
        "N",
        Some("kN"),
        "trailing wheel-rail contact force (pressing the rail down)",
        ON_R,
        INITIAL_R
    ),
    Variable {
        name: "rail.z_probe",
        description: "rail deflection at the moving-frame position probe.xi",
        causality: Causality::Output,
        variability: Variability::Continuous,
        ty: ScalarType::Real,
        unit: Some("m"),
        display_unit: Some("mm"),
        access: Access::Probe,
        group: None,
        initial: ON_MODEL_INITIAL_PROBE,
        step: ON_R,
    },
    Variable {
        name: "rail.z_sensor",
        description: "rail deflection at the fixed track position sensor.x as the vehicle passes (static and free response; the inputs' forced part of the rail is represented at the wheels and the probe only)",
        causality: Causality::Output,
        variability: Variability::Continuous,
        ty: ScalarType::Real,
        unit: Some("m"),
        display_unit: Some("mm"),
        access: Access::Sensor,
        group: None,
        initial: ON_MODEL_INITIAL_SENSOR,
        step: NONE,
    },
];

/// An input row.
macro_rules! input {
    ($input:ident, $unit:literal, $display:expr, $desc:literal) => {
        Variable {
            name: Input::$input.name(),
            description: $desc,
            causality: Causality::Input,
            variability: Variability::Continuous,
            ty: ScalarType::Real,
            unit: Some($unit),
            display_unit: $display,
            access: Access::Input(Input::$input),
            group: None,
            initial: NONE,
            step: NONE,
        }
    };
}

/// The inputs (after the outputs, so that earlier value references stay).
pub const INPUT_ROWS: [Variable; 6] = [
    input!(
        Irregularity1,
        "m",
        Some("mm"),
        "rail-surface irregularity under the leading wheel, positive down (a dip): the contact force is s_H (Z_1 - rail - r_1) + k_H d/dt(...)"
    ),
    input!(
        Irregularity2,
        "m",
        Some("mm"),
        "rail-surface irregularity under the trailing wheel, positive down (a dip)"
    ),
    input!(
        Actuator1,
        "N",
        Some("kN"),
        "actuator force between carbody and leading wheelset, acting like the suspension force (positive compresses the suspension)"
    ),
    input!(
        Actuator2,
        "N",
        Some("kN"),
        "actuator force between carbody and trailing wheelset (positive compresses the suspension)"
    ),
    input!(
        CarbodyF,
        "N",
        Some("kN"),
        "vertical force on the carbody at its mass centre, positive down"
    ),
    input!(
        CarbodyM,
        "N.m",
        Some("kN.m"),
        "pitch moment on the carbody, positive in the sense of carbody.psi"
    ),
];

/// The Boolean variables: the release option and the contact-loss flags.
pub const BOOLEANS: [Variable; 3] = [
    Variable {
        name: "initial.rail_static",
        description: "release with the rail at rest in its static bowl (the physical release) instead of the paper's rail that follows the eight modes; stepped by the forced response (docs/forced.md)",
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        ty: ScalarType::Boolean,
        unit: None,
        display_unit: None,
        access: Access::RailStatic,
        group: Some(INITIAL),
        initial: NONE,
        step: NONE,
    },
    Variable {
        name: "contact1.lost",
        description: "the leading wheel's contact force is negative: the wheel would lift off, and the linear contact (which pulls) is no longer valid",
        causality: Causality::Output,
        variability: Variability::Discrete,
        ty: ScalarType::Boolean,
        unit: None,
        display_unit: None,
        access: Access::Lost(0),
        group: None,
        initial: INITIAL_R,
        step: ON_R_SIGN,
    },
    Variable {
        name: "contact2.lost",
        description: "the trailing wheel's contact force is negative (see contact1.lost)",
        causality: Causality::Output,
        variability: Variability::Discrete,
        ty: ScalarType::Boolean,
        unit: None,
        display_unit: None,
        access: Access::Lost(1),
        group: None,
        initial: INITIAL_R,
        step: ON_R_SIGN,
    },
];

/// The Integer variables.
pub const INTEGERS: [Variable; 1] = [Variable {
    name: "modes.count",
    description: "number of zeros of the characteristic function in the search region (vehicle and track modes)",
    causality: Causality::CalculatedParameter,
    variability: Variability::Fixed,
    ty: ScalarType::Integer,
    unit: None,
    display_unit: None,
    access: Access::Spectrum(|s: &Spectrum| s.count as f64),
    group: None,
    initial: ON_DYNAMICS,
    step: NONE,
}];

/// The Integer parameters, after the Integer outputs so that their value references stay.
pub const INTEGER_PARAMETERS: [Variable; 5] = [
    defect!("wheelset1.oor.order", 0, 4, ScalarType::Integer),
    defect!("wheelset2.oor.order", 1, 4, ScalarType::Integer),
    Variable {
        name: "track.foundation",
        description: "the rail's foundation: 0 the paper's Winkler layer (track.s, track.k), 1 two layers (rail pads, sleepers, ballast: track.foundation.sp to .kb), 2 three layers (and a ballast mass on the subgrade: .sp to .kg); docs/track.md",
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        ty: ScalarType::Integer,
        unit: None,
        display_unit: None,
        access: Access::Setup {
            get: |s: &Setup| f64::from(s.foundation.kind),
            set: |s: &mut Setup, x: f64| {
                s.foundation.set_kind(x);
                s.params.track.layers = s.foundation.layers();
            },
            range: Some((0.0, 2.0)),
        },
        group: Some(MODEL),
        initial: NONE,
        step: NONE,
    },
    geometry_whole!(10),
    geometry_whole!(11),
];

/// The String variables.
pub const STRINGS: [Variable; 1] = [Variable {
    name: "geometry.file",
    description: crate::model::geometry::GEOMETRY_FILE_DESCRIPTION,
    causality: Causality::Parameter,
    variability: Variability::Fixed,
    ty: ScalarType::String,
    unit: None,
    display_unit: None,
    access: Access::GeometryFile,
    group: Some(GEOMETRY),
    initial: NONE,
    step: NONE,
}];

/// Parameters added after the inputs, so that earlier value references stay.
pub const LATE_PARAMETERS: [Variable; 35] = [
    param!(
        "forced.band",
        "Hz",
        None,
        FORCED,
        "band the forced response's transfers are held to (1 % of abs(H) or 0.1 % of its largest, from 0.1 Hz), 500 to 2000 Hz: 2000 for the contact forces of short defects, at about ten times the start-up and 50 instead of 28 modes with the defaults (docs/forced.md)",
        |s| s.forced_band
    ),
    geometry!(0),
    geometry!(1),
    geometry!(2),
    geometry!(3),
    geometry!(4),
    geometry!(5),
    geometry!(6),
    geometry!(7),
    geometry!(8),
    geometry!(9),
    defect!("wheelset1.radius", 0, 0),
    defect!("wheelset1.flat.start", 0, 1),
    defect!("wheelset1.flat.length", 0, 2),
    defect!("wheelset1.flat.depth", 0, 3),
    defect!("wheelset1.oor.amplitude", 0, 5),
    defect!("wheelset1.oor.phase", 0, 6),
    defect!("wheelset2.radius", 1, 0),
    defect!("wheelset2.flat.start", 1, 1),
    defect!("wheelset2.flat.length", 1, 2),
    defect!("wheelset2.flat.depth", 1, 3),
    defect!("wheelset2.oor.amplitude", 1, 5),
    defect!("wheelset2.oor.phase", 1, 6),
    layer!(0),
    layer!(1),
    layer!(2),
    layer!(3),
    layer!(4),
    layer!(5),
    layer!(6),
    layer!(7),
    geometry!(12),
    geometry!(13),
    geometry!(14),
    geometry!(15),
];

/// Number of Real variables.
pub const REALS: usize =
    MAIN_ROWS.len() + MODE_ROWS.len() + INPUT_ROWS.len() + LATE_PARAMETERS.len();

/// The table in ScalarVariable order: the Reals (parameters, v_critical, then the mode rows,
/// then the outputs, the inputs and the parameters added later), then the Integers and the
/// Booleans.
pub fn table() -> &'static Table<Access> {
    static TABLE: std::sync::OnceLock<Table<Access>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        Table::new(
            MAIN_ROWS[..33]
                .iter()
                .chain(MODE_ROWS.iter())
                .chain(MAIN_ROWS[33..].iter())
                .chain(INPUT_ROWS.iter())
                .chain(LATE_PARAMETERS.iter())
                .chain(INTEGERS.iter())
                .chain(INTEGER_PARAMETERS.iter())
                .chain(BOOLEANS.iter())
                .chain(STRINGS.iter())
                .copied()
                .collect(),
        )
    })
}

/// Every variable in table order. Index i of this list is the ScalarVariable index i + 1.
pub fn all() -> impl Iterator<Item = &'static Variable> {
    table().rows().iter()
}

/// The Real variables; value reference = position.
pub fn reals() -> impl Iterator<Item = &'static Variable> {
    table().of_type(ScalarType::Real)
}

/// The Real variable with value reference `vr`.
pub fn real(vr: u32) -> Option<&'static Variable> {
    table().get(ScalarType::Real, vr)
}

/// The Integer variable with value reference `vr`.
pub fn integer(vr: u32) -> Option<&'static Variable> {
    table().get(ScalarType::Integer, vr)
}

/// The value reference of the variable named `name` and its type.
pub fn lookup(name: &str) -> Option<(ScalarType, u32)> {
    table().lookup(name)
}

/// How far beyond a wheel the probe may be [m] (`Setup::validate`).
pub const PROBE_REACH: f64 = 10.0;

impl Setup {
    /// Validates the whole setup: the model parameters (with their own messages), the initial
    /// offsets, and the probe and sensor positions (finite).
    pub fn validate(&self) -> Result<(), crate::model::ModelError> {
        self.foundation.validate()?;
        self.params.validate_ranges()?;
        self.initial.validate()?;
        self.geometry.profile()?;
        for (name, d) in ["wheelset1", "wheelset2"].iter().zip(&self.defects) {
            d.build(name)?;
        }
        // The probe within PROBE_REACH of a wheel (the forced response fits the rail there:
        // farther, its waves need many more poles, docs/forced.md); the sensor anywhere on a
        // line of 2000 km.
        let l = &self.params.vehicle;
        let probe = (-(l.l2 + PROBE_REACH), l.l1 + PROBE_REACH);
        let sensor = (-1e6, 1e6);
        for (name, value, (lo, hi), range) in [
            (
                "probe.xi",
                self.probe_xi,
                probe,
                format!(
                    "-(vehicle.l2 + {PROBE_REACH}) to vehicle.l1 + {PROBE_REACH} = {:e} to {:e} [m] (within {PROBE_REACH} m of a wheel)",
                    probe.0, probe.1
                ),
            ),
            ("sensor.x", self.sensor_x, sensor, "-1e6 to 1e6 [m]".into()),
        ] {
            if !(value.is_finite() && (lo..=hi).contains(&value)) {
                return Err(crate::model::ModelError::InvalidParameter {
                    name,
                    value,
                    allowed: range,
                });
            }
        }
        self.geometry.profile()?;
        if !(500.0..=2000.0).contains(&self.forced_band) {
            return Err(crate::model::ModelError::InvalidParameter {
                name: "forced.band",
                value: self.forced_band,
                allowed: "500 to 2000 [Hz]".into(),
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_value_references_round_trip() {
        let names: Vec<&str> = all().map(|v| v.name).collect();
        let mut sorted = names.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), names.len());
        for (i, v) in reals().enumerate() {
            assert_eq!(real(i as u32).map(|r| r.name), Some(v.name));
            assert_eq!(lookup(v.name), Some((ScalarType::Real, i as u32)));
        }
        assert!(real(REALS as u32).is_none());
        assert_eq!(lookup("modes.count"), Some((ScalarType::Integer, 0)));
    }

    #[test]
    fn every_unit_is_declared_and_every_display_unit_belongs_to_it() {
        for v in all() {
            if let Some(u) = v.unit {
                let unit = UNITS
                    .iter()
                    .find(|x| x.name == u)
                    .unwrap_or_else(|| panic!("{u}"));
                if let Some(d) = v.display_unit {
                    assert!(unit.display.iter().any(|(n, _)| *n == d), "{} {d}", v.name);
                }
            } else {
                assert!(v.display_unit.is_none());
            }
        }
    }

    #[test]
    fn parameters_write_what_they_read() {
        let mut s = Setup::default();
        for (i, v) in reals().enumerate() {
            if let Access::Setup { get, set, .. } = v.access {
                set(&mut s, 1000.0 + i as f64);
                assert_eq!(get(&s), 1000.0 + i as f64, "{}", v.name);
            }
        }
        // Every field of the setup was reached: all differ from the defaults.
        let d = Setup::default();
        assert_ne!(s.params.track, d.params.track);
        assert_ne!(s.initial, d.initial);
        assert!(s.probe_xi != d.probe_xi && s.sensor_x != d.sensor_x && s.params.g != d.params.g);
    }
}
