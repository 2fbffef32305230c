//! The units of the project's vehicle FMUs (TrackVehicle.fmu and every exported configuration):
//! SI units with their base-unit exponents [kg, m, s, rad] and the display units engineers
//! expect. One table, so that a quantity has the same unit and display in every FMU.

use trackvehicle_fmi2::fmu::Unit;

/// Every unit the vehicle FMUs use.
pub const UNITS: &[Unit] = &[
    Unit {
        name: "m",
        base: [0, 1, 0, 0],
        display: &[("mm", 1e3)],
    },
    Unit {
        name: "m/s",
        base: [0, 1, -1, 0],
        display: &[("mm/s", 1e3), ("km/h", 3.6)],
    },
    Unit {
        name: "m/s2",
        base: [0, 1, -2, 0],
        display: &[],
    },
    Unit {
        name: "m2",
        base: [0, 2, 0, 0],
        display: &[("cm2", 1e4)],
    },
    Unit {
        name: "m4",
        base: [0, 4, 0, 0],
        display: &[("cm4", 1e8)],
    },
    Unit {
        name: "kg",
        base: [1, 0, 0, 0],
        display: &[("t", 1e-3)],
    },
    Unit {
        name: "kg/m",
        base: [1, -1, 0, 0],
        display: &[],
    },
    Unit {
        name: "kg/m3",
        base: [1, -3, 0, 0],
        display: &[],
    },
    Unit {
        name: "kg.m2",
        base: [1, 2, 0, 0],
        display: &[],
    },
    Unit {
        name: "N",
        base: [1, 1, -2, 0],
        display: &[("kN", 1e-3)],
    },
    Unit {
        name: "Pa",
        base: [1, -1, -2, 0],
        display: &[("GPa", 1e-9)],
    },
    Unit {
        name: "N.m",
        base: [1, 2, -2, 0],
        display: &[("kN.m", 1e-3)],
    },
    Unit {
        name: "N/m",
        base: [1, 0, -2, 0],
        display: &[("kN/mm", 1e-6)],
    },
    Unit {
        name: "N/m2",
        base: [1, -1, -2, 0],
        display: &[("MN/m2", 1e-6)],
    },
    Unit {
        name: "N.s/m",
        base: [1, 0, -1, 0],
        display: &[("kN.s/m", 1e-3)],
    },
    Unit {
        name: "N.s/m2",
        base: [1, -1, -1, 0],
        display: &[("kN.s/m2", 1e-3)],
    },
    Unit {
        name: "N.s2/m2",
        base: [1, -1, 0, 0],
        display: &[],
    },
    Unit {
        name: "rad",
        base: [0, 0, 0, 1],
        display: &[("deg", 180.0 / std::f64::consts::PI)],
    },
    Unit {
        name: "rad/s",
        base: [0, 0, -1, 1],
        display: &[("deg/s", 180.0 / std::f64::consts::PI)],
    },
    Unit {
        name: "rad/s2",
        base: [0, 0, -2, 1],
        display: &[("deg/s2", 180.0 / std::f64::consts::PI)],
    },
    Unit {
        name: "1/s",
        base: [0, 0, -1, 0],
        display: &[],
    },
    Unit {
        name: "Hz",
        base: [0, 0, -1, 0],
        display: &[],
    },
];
