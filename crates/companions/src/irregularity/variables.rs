//! TrackIrregularity's variable table: parameters of the profile, the two contact positions
//! (inputs), the irregularity and its rate under each wheel (outputs) and the rms of a random
//! profile (calculated parameter).

use super::Params;
use trackvehicle_fmi2::fmu::{
    Causality, Dependencies, DependencyKind, Group, ScalarType, Unit, Variability, Variable,
};

/// How a row is read and written.
#[derive(Clone, Copy)]
pub enum Access {
    Real {
        name: &'static str,
        get: fn(&Params) -> f64,
        set: fn(&mut Params, f64),
    },
    Integer {
        get: fn(&Params) -> i32,
        set: fn(&mut Params, i32),
    },
    /// Input: the track position of contact point i (0, 1).
    Position(usize),
    /// Output: r under wheel i.
    R(usize),
    /// Output: dr/dt under wheel i.
    RDot(usize),
    /// Calculated parameter: the standard deviation of the random profile.
    Rms,
}

/// The profile parameters: every output depends on them.
pub const PROFILE: Group = Group("profile");

pub const UNITS: &[Unit] = &[
    Unit {
        name: "m",
        base: [0, 1, 0, 0],
        display: &[("mm", 1e3)],
    },
    Unit {
        name: "m/s",
        base: [0, 1, -1, 0],
        display: &[("mm/s", 1e3)],
    },
];

macro_rules! real {
    ($name:literal, $display:expr, $desc:literal, |$p:ident| $field:expr) => {
        Variable {
            name: $name,
            description: $desc,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            ty: ScalarType::Real,
            unit: Some("m"),
            display_unit: $display,
            access: Access::Real {
                name: $name,
                get: |$p: &Params| $field,
                set: |$p: &mut Params, x: f64| $field = x,
            },
            group: Some(PROFILE),
            initial: Dependencies::NONE,
            step: Dependencies::NONE,
        }
    };
}

macro_rules! integer {
    ($name:literal, $desc:literal, |$p:ident| $field:expr) => {
        Variable {
            name: $name,
            description: $desc,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            ty: ScalarType::Integer,
            unit: None,
            display_unit: None,
            access: Access::Integer {
                get: |$p: &Params| $field,
                set: |$p: &mut Params, x: i32| $field = x,
            },
            group: Some(PROFILE),
            initial: Dependencies::NONE,
            step: Dependencies::NONE,
        }
    };
}

macro_rules! input {
    ($name:literal, $i:literal, $desc:literal) => {
        Variable {
            name: $name,
            description: $desc,
            causality: Causality::Input,
            variability: Variability::Continuous,
            ty: ScalarType::Real,
            unit: Some("m"),
            display_unit: None,
            access: Access::Position($i),
            group: None,
            initial: Dependencies::NONE,
            step: Dependencies::NONE,
        }
    };
}

macro_rules! output {
    ($name:literal, $unit:literal, $display:literal, $access:expr, $input:literal, $desc:literal) => {
        Variable {
            name: $name,
            description: $desc,
            causality: Causality::Output,
            variability: Variability::Continuous,
            ty: ScalarType::Real,
            unit: Some($unit),
            display_unit: Some($display),
            access: $access,
            group: None,
            initial: Dependencies {
                groups: &[PROFILE],
                names: &[$input],
                kind: None,
            },
            step: Dependencies::on(&[$input], DependencyKind::Dependent),
        }
    };
}

pub const ROWS: [Variable<Access>; 19] = [
    integer!(
        "profile.kind",
        "profile: 0 none, 1 cosine dip, 2 dipped joint, 3 sinusoid, 4 random from a spectrum",
        |p| p.kind
    ),
    real!(
        "profile.x0",
        None,
        "start of the cosine dip or dipped joint; phase origin of the sinusoid (-1e6 to 1e6)",
        |p| p.x0
    ),
    real!(
        "profile.length",
        None,
        "length of the cosine dip or dipped joint (1e-3 to 1e4)",
        |p| p.length
    ),
    real!(
        "profile.depth",
        Some("mm"),
        "depth of the cosine dip or dipped joint (down positive; negative: a hump; -0.1 to 0.1)",
        |p| p.depth
    ),
    real!(
        "sinusoid.amplitude",
        Some("mm"),
        "amplitude of the sinusoid r = A sin(2 pi (x - x0) / wavelength) (-0.1 to 0.1)",
        |p| p.amplitude
    ),
    real!(
        "sinusoid.wavelength",
        None,
        "wavelength of the sinusoid (1e-3 to 1e4)",
        |p| p.wavelength
    ),
    integer!(
        "random.spectrum",
        "spectrum of the random profile: 1 to 6 FRA class 1 to 6, 7 German low disturbance, 8 German high disturbance",
        |p| p.spectrum
    ),
    real!(
        "random.lambda_min",
        None,
        "shortest wavelength of the random profile (1e-3 to 1e4)",
        |p| p.lambda_min
    ),
    real!(
        "random.lambda_max",
        None,
        "longest wavelength of the random profile (> lambda_min, up to 1e5)",
        |p| p.lambda_max
    ),
    integer!(
        "random.harmonics",
        "number of harmonics of the random profile (1 to 100000)",
        |p| p.harmonics
    ),
    integer!(
        "random.seed",
        "seed of the random frequencies and phases (the same seed, the same profile)",
        |p| p.seed
    ),
    Variable {
        name: "random.scale",
        description: "factor on the one-sided spectral density (0 to 100; 2 reads the spectrum as two-sided)",
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        ty: ScalarType::Real,
        unit: None,
        display_unit: None,
        access: Access::Real {
            name: "random.scale",
            get: |p: &Params| p.scale,
            set: |p: &mut Params, x: f64| p.scale = x,
        },
        group: Some(PROFILE),
        initial: Dependencies::NONE,
        step: Dependencies::NONE,
    },
    input!(
        "contact1.x",
        0,
        "track position of the leading contact point (TrackVehicle's contact1.x)"
    ),
    input!(
        "contact2.x",
        1,
        "track position of the trailing contact point (TrackVehicle's contact2.x)"
    ),
    output!(
        "irregularity1.r",
        "m",
        "mm",
        Access::R(0),
        "contact1.x",
        "rail-surface irregularity under the leading wheel (down positive: a dip)"
    ),
    output!(
        "irregularity1.r_dot",
        "m/s",
        "mm/s",
        Access::RDot(0),
        "contact1.x",
        "its rate r'(x) dx/dt"
    ),
    output!(
        "irregularity2.r",
        "m",
        "mm",
        Access::R(1),
        "contact2.x",
        "rail-surface irregularity under the trailing wheel (down positive: a dip)"
    ),
    output!(
        "irregularity2.r_dot",
        "m/s",
        "mm/s",
        Access::RDot(1),
        "contact2.x",
        "its rate r'(x) dx/dt"
    ),
    Variable {
        name: "random.rms",
        description: "standard deviation of the random profile, sqrt(sum of A_n^2 / 2) (0 for the other kinds)",
        causality: Causality::CalculatedParameter,
        variability: Variability::Fixed,
        ty: ScalarType::Real,
        unit: Some("m"),
        display_unit: Some("mm"),
        access: Access::Rms,
        group: None,
        // The random profile's parameters and the kind (0 for the others).
        initial: Dependencies {
            groups: &[],
            names: &[
                "profile.kind",
                "random.spectrum",
                "random.lambda_min",
                "random.lambda_max",
                "random.harmonics",
                "random.seed",
                "random.scale",
            ],
            kind: None,
        },
        step: Dependencies::NONE,
    },
];
