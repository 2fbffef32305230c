//! SkyhookController.fmu: actuator forces for the two suspensions of TrackVehicle's two-axle
//! vehicle, from the carbody's bounce and pitch rates and the wheelset velocities.
//!
//! Signs follow TrackVehicle: z positive DOWN, psi the pitch, and the carbody point over
//! wheelset i moves with z_i = z_0 - L_i psi, L_1 = l1 (ahead of the mass centre), L_2 = -l2.
//! Actuator i acts between the carbody and wheelset i like the suspension force: positive
//! COMPRESSES the suspension (pushes the carbody up and the wheelset down). The law
//!
//! ```text
//! zdot_i    = carbody.z_dot - L_i carbody.psi_dot      (absolute, down positive)
//! F_i       = c_sky zdot_i - c_ground wheelset<i>.Z_dot
//! actuator_i.F = clamp(F_i, -F_max, F_max),  actuator_i.saturated = |F_i| > F_max
//! ```
//!
//! is a damper to the inertial "sky" on the carbody (Karnopp, Crosby & Harwood, "Vibration
//! control using semi-active force generators", J. Eng. Industry 96 (1974) 619-626) and one to
//! the ground on the wheelset (groundhook): the force on the carbody, -F_i in the down-positive
//! sense, always opposes zdot_i, so with c_ground = 0 it only removes energy from the carbody
//! (tested). Direct feed-through: the outputs depend on the current inputs (ModelStructure).
//!
//! **c_sky default 4e4 N s/m.** TrackVehicle's carbody (m = 30 t on 2 x 2 MN/m, 2 x 20 kN s/m)
//! bounces at sqrt(4e6 / 3e4) = 11.5 rad/s (1.84 Hz) with the passive damping ratio
//! 4e4 / (2 sqrt(4e6 x 3e4)) = 0.058. Two skyhook dampers of c_sky add c_sky / sqrt(4e6 x 3e4)
//! = 0.115: three times the damping of the passive bounce mode, the range of ride-comfort
//! designs (damping ratios 0.15 to 0.3), with forces of c_sky x 0.1 m/s = 4 kN for a bounce
//! velocity of 0.1 m/s, within what suspension actuators deliver. F_max defaults to 1e6 N (no
//! saturation in practice); c_ground to 0.

use trackvehicle_fmi2::fmu::{
    Causality, Clock, Dependencies, DependencyKind, DocsInfo, FmiState, FmuError, FmuModel, Group,
    LogSink, ModelInfo, ScalarType, Status, Table, Unit, Value, Variability, Variable,
};

/// The controller's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// Mass centre to the leading wheelset l1 [m]. 0.2 to 50. Default 4.5 (TrackVehicle's).
    pub l1: f64,
    /// Mass centre to the trailing wheelset l2 [m]. 0.2 to 50. Default 4.5 (TrackVehicle's).
    pub l2: f64,
    /// Skyhook gain c_sky [N s/m]. 0 to 1e7. Default 4e4 (module docs).
    pub c_sky: f64,
    /// Groundhook gain on the wheelset velocity c_ground [N s/m]. 0 to 1e7. Default 0.
    pub c_ground: f64,
    /// Saturation F_max [N]. 1 to 1e7. Default 1e6.
    pub f_max: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            l1: 4.5,
            l2: 4.5,
            c_sky: 4e4,
            c_ground: 0.0,
            f_max: 1e6,
        }
    }
}

/// The largest magnitude of an input [m/s, rad/s]: far beyond any vehicle's motion (a bounce
/// of 10 km/s), small enough that no force overflows.
pub const INPUT_LIMIT: f64 = 1e4;

/// The inputs [m/s, rad/s].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Inputs {
    pub z_dot: f64,
    pub psi_dot: f64,
    pub wheelset_z_dot: [f64; 2],
}

/// The forces of the law in the module docs, before and after saturation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Forces {
    pub demanded: [f64; 2],
    pub force: [f64; 2],
    pub saturated: [bool; 2],
}

impl Params {
    /// L_1 = l1, L_2 = -l2.
    pub fn lever(&self, i: usize) -> f64 {
        if i == 0 {
            self.l1
        } else {
            -self.l2
        }
    }

    pub fn forces(&self, u: &Inputs) -> Forces {
        let mut f = Forces {
            demanded: [0.0; 2],
            force: [0.0; 2],
            saturated: [false; 2],
        };
        for i in 0..2 {
            let zdot = u.z_dot - self.lever(i) * u.psi_dot;
            let d = self.c_sky * zdot - self.c_ground * u.wheelset_z_dot[i];
            f.demanded[i] = d;
            f.force[i] = d.clamp(-self.f_max, self.f_max);
            f.saturated[i] = d.abs() > self.f_max;
        }
        f
    }

    /// The documented range [lo, hi] of parameter `name` and its unit (docs/companions.md):
    /// the lever arms TrackVehicle's, the gains up to 250 times the default skyhook gain, the
    /// saturation up to TrackVehicle's actuator-force limit. With the inputs' limit
    /// ([`INPUT_LIMIT`]) every force stays below 1e7 x 5.1e5 m/s: finite.
    pub fn range(name: &str) -> (f64, f64, &'static str) {
        match name {
            "vehicle.l1" | "vehicle.l2" => (0.2, 50.0, "m"),
            "c_sky" | "c_ground" => (0.0, 1e7, "N.s/m"),
            _ => (1.0, 1e7, "N"),
        }
    }

    fn check(name: &'static str, x: f64) -> Result<(), FmuError> {
        let (lo, hi, unit) = Self::range(name);
        if (lo..=hi).contains(&x) {
            Ok(())
        } else {
            Err(FmuError::InvalidParameter {
                name,
                value: x.to_string(),
                allowed: format!("{lo:e} to {hi:e} [{unit}]"),
            })
        }
    }

    pub fn validate(&self) -> Result<(), FmuError> {
        for (name, x) in [
            ("vehicle.l1", self.l1),
            ("vehicle.l2", self.l2),
            ("c_sky", self.c_sky),
            ("c_ground", self.c_ground),
            ("F_max", self.f_max),
        ] {
            Self::check(name, x)?;
        }
        Ok(())
    }
}

/// How a row is read and written.
#[derive(Clone, Copy)]
pub enum Access {
    Parameter {
        name: &'static str,
        get: fn(&Params) -> f64,
        set: fn(&mut Params, f64),
    },
    Input {
        name: &'static str,
        get: fn(&Inputs) -> f64,
        set: fn(&mut Inputs, f64),
    },
    Force(usize),
    Saturated(usize),
}

const CONTROLLER: Group = Group("controller");

const UNITS: &[Unit] = &[
    Unit {
        name: "m",
        base: [0, 1, 0, 0],
        display: &[],
    },
    Unit {
        name: "m/s",
        base: [0, 1, -1, 0],
        display: &[("mm/s", 1e3)],
    },
    Unit {
        name: "rad/s",
        base: [0, 0, -1, 1],
        display: &[("deg/s", 180.0 / std::f64::consts::PI)],
    },
    Unit {
        name: "N",
        base: [1, 1, -2, 0],
        display: &[("kN", 1e-3)],
    },
    Unit {
        name: "N.s/m",
        base: [1, 0, -1, 0],
        display: &[("kN.s/m", 1e-3)],
    },
];

macro_rules! parameter {
    ($name:literal, $unit:literal, $display:expr, $variability:ident, $desc:literal, |$p:ident| $field:expr) => {
        Variable {
            name: $name,
            description: $desc,
            causality: Causality::Parameter,
            variability: Variability::$variability,
            ty: ScalarType::Real,
            unit: Some($unit),
            display_unit: $display,
            access: Access::Parameter {
                name: $name,
                get: |$p: &Params| $field,
                set: |$p: &mut Params, x: f64| $field = x,
            },
            group: Some(CONTROLLER),
            initial: Dependencies::NONE,
            step: Dependencies::NONE,
        }
    };
}

macro_rules! input {
    ($name:literal, $unit:literal, $display:expr, $desc:literal, |$u:ident| $field:expr) => {
        Variable {
            name: $name,
            description: $desc,
            causality: Causality::Input,
            variability: Variability::Continuous,
            ty: ScalarType::Real,
            unit: Some($unit),
            display_unit: $display,
            access: Access::Input {
                name: $name,
                get: |$u: &Inputs| $field,
                set: |$u: &mut Inputs, x: f64| $field = x,
            },
            group: None,
            initial: Dependencies::NONE,
            step: Dependencies::NONE,
        }
    };
}

const INPUTS_1: &[&str] = &["carbody.z_dot", "carbody.psi_dot", "wheelset1.Z_dot"];
const INPUTS_2: &[&str] = &["carbody.z_dot", "carbody.psi_dot", "wheelset2.Z_dot"];
/// At initialisation actuator i's force depends on its own lever L_i only (F_i = c_sky
/// (z_dot - L_i psi_dot) - c_ground Z_i_dot), the gains, the saturation and its inputs
/// (checked both ways by tests/initial_unknowns.rs).
const INITIAL_1: &[&str] = &[
    "vehicle.l1",
    "c_sky",
    "c_ground",
    "F_max",
    "carbody.z_dot",
    "carbody.psi_dot",
    "wheelset1.Z_dot",
];
const INITIAL_2: &[&str] = &[
    "vehicle.l2",
    "c_sky",
    "c_ground",
    "F_max",
    "carbody.z_dot",
    "carbody.psi_dot",
    "wheelset2.Z_dot",
];

macro_rules! output {
    ($name:literal, $ty:ident, $variability:ident, $unit:expr, $display:expr, $access:expr, $inputs:expr, $initial:expr, $desc:literal) => {
        Variable {
            name: $name,
            description: $desc,
            causality: Causality::Output,
            variability: Variability::$variability,
            ty: ScalarType::$ty,
            unit: $unit,
            display_unit: $display,
            access: $access,
            group: None,
            initial: Dependencies {
                groups: &[],
                names: $initial,
                kind: None,
            },
            // The saturation makes the dependence nonlinear.
            step: Dependencies::on($inputs, DependencyKind::Dependent),
        }
    };
}

const ROWS: [Variable<Access>; 13] = [
    parameter!(
        "vehicle.l1",
        "m",
        None,
        Fixed,
        "mass centre to the leading wheelset l1 (as TrackVehicle's)",
        |p| p.l1
    ),
    parameter!(
        "vehicle.l2",
        "m",
        None,
        Fixed,
        "mass centre to the trailing wheelset l2 (as TrackVehicle's)",
        |p| p.l2
    ),
    parameter!(
        "c_sky",
        "N.s/m",
        Some("kN.s/m"),
        Tunable,
        "skyhook gain: force per absolute carbody velocity over the wheelset (0 to 1e7)",
        |p| p.c_sky
    ),
    parameter!(
        "c_ground",
        "N.s/m",
        Some("kN.s/m"),
        Tunable,
        "groundhook gain: force per wheelset velocity (0 to 1e7)",
        |p| p.c_ground
    ),
    parameter!(
        "F_max",
        "N",
        Some("kN"),
        Tunable,
        "saturation of each actuator force (1 to 1e7)",
        |p| p.f_max
    ),
    input!(
        "carbody.z_dot",
        "m/s",
        Some("mm/s"),
        "carbody bounce velocity (down positive; TrackVehicle's carbody.z_dot)",
        |u| u.z_dot
    ),
    input!(
        "carbody.psi_dot",
        "rad/s",
        Some("deg/s"),
        "carbody pitch rate (TrackVehicle's carbody.psi_dot)",
        |u| u.psi_dot
    ),
    input!(
        "wheelset1.Z_dot",
        "m/s",
        Some("mm/s"),
        "leading wheelset velocity (down positive)",
        |u| u.wheelset_z_dot[0]
    ),
    input!(
        "wheelset2.Z_dot",
        "m/s",
        Some("mm/s"),
        "trailing wheelset velocity (down positive)",
        |u| u.wheelset_z_dot[1]
    ),
    output!(
        "actuator1.F",
        Real,
        Continuous,
        Some("N"),
        Some("kN"),
        Access::Force(0),
        INPUTS_1,
        INITIAL_1,
        "leading actuator force between carbody and wheelset (compression positive: carbody up, wheelset down)"
    ),
    output!(
        "actuator2.F",
        Real,
        Continuous,
        Some("N"),
        Some("kN"),
        Access::Force(1),
        INPUTS_2,
        INITIAL_2,
        "trailing actuator force between carbody and wheelset (compression positive)"
    ),
    output!(
        "actuator1.saturated",
        Boolean,
        Discrete,
        None,
        None,
        Access::Saturated(0),
        INPUTS_1,
        INITIAL_1,
        "the leading actuator's demanded force exceeds F_max"
    ),
    output!(
        "actuator2.saturated",
        Boolean,
        Discrete,
        None,
        None,
        Access::Saturated(1),
        INPUTS_2,
        INITIAL_2,
        "the trailing actuator's demanded force exceeds F_max"
    ),
];

/// The FMU's model.
pub struct SkyhookController {
    params: Params,
    inputs: Inputs,
    clock: Clock,
}

fn wrong_type() -> FmuError {
    FmuError::Model("a row was read as a type it is not".into())
}

/// The start values (fmi2Instantiate and fmi2Reset).
impl Default for SkyhookController {
    fn default() -> SkyhookController {
        SkyhookController {
            params: Params::default(),
            inputs: Inputs::default(),
            clock: Clock::default(),
        }
    }
}

impl FmuModel for SkyhookController {
    type Access = Access;
    type Saved = Clock;

    const INFO: ModelInfo = ModelInfo {
        identifier: "SkyhookController",
        description: "Skyhook (and groundhook) damping law for the two suspension actuators of a two-axle vehicle: forces between carbody and wheelsets from the carbody bounce and pitch rates and the wheelset velocities (z positive down, compression positive), with saturation",
        log_categories: &[
            ("logStatusWarning", "warnings: a status the slave cannot give"),
            ("logStatusError", "errors: invalid parameters or calls, with what is allowed"),
            ("logAll", "every message, including each call"),
        ],
        default_experiment: (0.0, 3.0, 1e-3),
        units: UNITS,
        can_interpolate_inputs: false,
        max_output_derivative_order: 0,
        provides_directional_derivative: true,
        state_magic: b"SCFMUSTA",
        state_version: 2,
        docs: DocsInfo {
            table_source: "crates/companions/src/skyhook.rs",
            page: "docs/variables-SkyhookController.md",
            command: "variables SkyhookController",
            conventions: "SI units, z positive down, forces compression positive.",
        },
    };

    fn table(&self) -> &'static Table<Access> {
        static TABLE: std::sync::OnceLock<Table<Access>> = std::sync::OnceLock::new();
        TABLE.get_or_init(|| Table::new(ROWS.to_vec()))
    }

    /// Needs nothing from the resources: one definition, the start values.
    fn instantiate(_resources: Option<&std::path::Path>) -> Result<SkyhookController, FmuError> {
        Ok(SkyhookController::default())
    }

    fn reset(&self) -> SkyhookController {
        SkyhookController::default()
    }

    fn exit_initialization(&mut self, _log: &dyn LogSink) -> Result<Status, FmuError> {
        self.params.validate()?;
        Ok(Status::Ok)
    }

    fn elapsed(&self) -> f64 {
        self.clock.elapsed()
    }

    /// Nothing to integrate: the law is algebraic.
    fn do_step(&mut self, h: f64, _log: &dyn LogSink) -> Result<Status, FmuError> {
        self.clock.advance(h);
        Ok(Status::Ok)
    }

    fn get_real(
        &mut self,
        _state: FmiState,
        rows: &[Access],
        out: &mut [f64],
    ) -> Result<(), FmuError> {
        let forces = self.params.forces(&self.inputs);
        for (o, a) in out.iter_mut().zip(rows) {
            *o = match *a {
                Access::Parameter { get, .. } => get(&self.params),
                Access::Input { get, .. } => get(&self.inputs),
                Access::Force(i) => forces.force[i],
                Access::Saturated(_) => return Err(wrong_type()),
            };
        }
        Ok(())
    }

    fn get_boolean(
        &mut self,
        _state: FmiState,
        rows: &[Access],
        out: &mut [bool],
    ) -> Result<(), FmuError> {
        let forces = self.params.forces(&self.inputs);
        for (o, a) in out.iter_mut().zip(rows) {
            match *a {
                Access::Saturated(i) => *o = forces.saturated[i],
                _ => return Err(wrong_type()),
            }
        }
        Ok(())
    }

    /// The ranges are checked when a value is set (c_sky, c_ground and F_max are tunable
    /// between steps), and all together at initialisation.
    fn check(&self, row: &Access, value: Value) -> Result<(), FmuError> {
        match (row, value) {
            (Access::Parameter { name, .. }, Value::Real(x)) => Params::check(name, x),
            (Access::Input { name, .. }, Value::Real(x)) if x.abs() > INPUT_LIMIT => {
                Err(FmuError::InvalidArgument {
                    function: "fmi2SetReal",
                    what: format!("input {name} = {x:e}"),
                    allowed: format!("a magnitude of at most {INPUT_LIMIT:e} [m/s, rad/s]"),
                })
            }
            _ => Ok(()),
        }
    }

    fn set(&mut self, row: &Access, value: Value) {
        match (*row, value) {
            (Access::Parameter { set, .. }, Value::Real(x)) => set(&mut self.params, x),
            (Access::Input { set, .. }, Value::Real(x)) => set(&mut self.inputs, x),
            _ => {}
        }
    }

    fn save(&self, _state: FmiState) -> Clock {
        self.clock
    }

    /// The clock a sum of steps.
    fn check_saved(_state: FmiState, saved: &Clock) -> Result<(), String> {
        saved.check()
    }

    fn restore(&mut self, _state: FmiState, saved: &Clock) -> Result<(), FmuError> {
        self.params.validate()?;
        self.clock = *saved;
        Ok(())
    }

    /// The Jacobian of the forces: dF_i/d(z_dot) = c_sky, dF_i/d(psi_dot) = -L_i c_sky,
    /// dF_i/d(Z_i_dot) = -c_ground, zero for the other wheelset; all zero while saturated.
    fn directional_derivative(
        &mut self,
        _state: FmiState,
        unknowns: &[Access],
        knowns: &[Access],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Result<(), FmuError> {
        let (p, u) = (self.params, self.inputs);
        let forces = p.forces(&u);
        // The change of the inputs and (in Initialization Mode) of the parameters along the
        // seed.
        let mut du = Inputs::default();
        let mut dp = Params {
            l1: 0.0,
            l2: 0.0,
            c_sky: 0.0,
            c_ground: 0.0,
            f_max: 0.0,
        };
        for (k, &d) in knowns.iter().zip(dv_known) {
            match *k {
                Access::Input { get, set, .. } => {
                    let now = get(&du);
                    set(&mut du, now + d);
                }
                Access::Parameter { get, set, .. } => {
                    let now = get(&dp);
                    set(&mut dp, now + d);
                }
                _ => return Err(wrong_type()),
            }
        }
        for (row, o) in unknowns.iter().zip(dv_unknown.iter_mut()) {
            let Access::Force(i) = *row else {
                return Err(wrong_type());
            };
            // The law's exact derivative: F_i = clamp(c_sky zdot_i - c_ground Z_dot_i,
            // -F_max, F_max), zdot_i = z_dot - L_i psi_dot with L_1 = l1, L_2 = -l2.
            *o = if forces.saturated[i] {
                forces.demanded[i].signum() * dp.f_max
            } else {
                let zdot = u.z_dot - p.lever(i) * u.psi_dot;
                // dL_1 = dl1, dL_2 = -dl2.
                let dlever = dp.lever(i);
                p.c_sky * (du.z_dot - p.lever(i) * du.psi_dot) - p.c_ground * du.wheelset_z_dot[i]
                    + dp.c_sky * zdot
                    - dp.c_ground * u.wheelset_z_dot[i]
                    - p.c_sky * dlever * u.psi_dot
            };
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use trackvehicle_fmi2::fmu::{LogSink, LOG_ALL};

    struct Quiet;
    impl LogSink for Quiet {
        fn is_on(&self, category: usize) -> bool {
            category < LOG_ALL
        }
        fn log(&self, _warning: bool, _category: usize, _message: &str) {}
    }

    fn vr(name: &str) -> &'static Access {
        let t = SkyhookController::default().table();
        let (ty, vr) = t.lookup(name).unwrap();
        t.access(ty, vr).unwrap()
    }

    fn forces(m: &mut SkyhookController) -> [f64; 2] {
        let mut out = [0.0; 2];
        m.get_real(
            FmiState::StepComplete,
            &[*vr("actuator1.F"), *vr("actuator2.F")],
            &mut out,
        )
        .unwrap();
        out
    }

    #[test]
    fn the_law_uses_the_absolute_velocity_over_each_wheelset() {
        let mut m = SkyhookController::default();
        m.set(vr("carbody.z_dot"), Value::Real(0.1));
        m.set(vr("carbody.psi_dot"), Value::Real(0.02));
        // z_1_dot = 0.1 - 4.5 x 0.02 = 0.01, z_2_dot = 0.1 + 4.5 x 0.02 = 0.19 m/s.
        let f = forces(&mut m);
        assert!((f[0] - 4e4 * 0.01).abs() < 1e-9 && (f[1] - 4e4 * 0.19).abs() < 1e-9);
        m.set(vr("c_ground"), Value::Real(1e4));
        m.set(vr("wheelset2.Z_dot"), Value::Real(0.05));
        assert!((forces(&mut m)[1] - (4e4 * 0.19 - 1e4 * 0.05)).abs() < 1e-9);
        m.set(vr("F_max"), Value::Real(1000.0));
        let f = forces(&mut m);
        assert!((f[0] - 400.0).abs() < 1e-9 && f[1] == 1000.0, "{f:?}");
        let mut sat = [false; 2];
        let rows = [*vr("actuator1.saturated"), *vr("actuator2.saturated")];
        m.get_boolean(FmiState::StepComplete, &rows, &mut sat)
            .unwrap();
        assert_eq!(sat, [false, true]);
    }

    #[test]
    fn the_force_always_removes_energy_from_the_carbody() {
        // The power the actuators feed the carbody, with the force -F_i on it (down positive)
        // at the velocity zdot_i of its point over wheelset i: -(F_1 zdot_1 + F_2 zdot_2) <= 0
        // for any motion when c_ground = 0 (here over a grid of bounce and pitch rates).
        let p = Params::default();
        for a in -5..=5 {
            for b in -5..=5 {
                let u = Inputs {
                    z_dot: 0.03 * a as f64,
                    psi_dot: 0.007 * b as f64,
                    wheelset_z_dot: [0.01 * b as f64, -0.02 * a as f64],
                };
                let f = p.forces(&u);
                let power: f64 = (0..2)
                    .map(|i| -f.force[i] * (u.z_dot - p.lever(i) * u.psi_dot))
                    .sum();
                assert!(power <= 0.0, "{u:?}: {power}");
            }
        }
    }

    #[test]
    fn a_bouncing_carbody_loses_its_energy_to_the_skyhook() {
        // The carbody on its two springs (TrackVehicle's m, Theta, s1 = s2, l1 = l2; wheelsets
        // fixed), released 10 mm down and pitched, integrated by the symplectic Euler rule with
        // 50 us steps (its energy error oscillates with relative amplitude ~ w h / 2 = 3e-4),
        // the controller driven through its FmuModel interface each step. Skyhook on: damping
        // ratios 0.115 (bounce, 11.5 rad/s) and 0.129 (pitch, 12.9 rad/s) leave
        // e^(-2 zeta w t) < 0.6 % of the energy after 2 s, so below 1 %; off: within 1e-3.
        let (m, theta, s, l) = (3.0e4, 4.9e5, 2.0e6, 4.5);
        let energy = |z: f64, zd: f64, psi: f64, psid: f64| {
            let (z1, z2) = (z - l * psi, z + l * psi);
            0.5 * m * zd * zd + 0.5 * theta * psid * psid + 0.5 * s * (z1 * z1 + z2 * z2)
        };
        let run = |c_sky: f64| {
            let mut ctl = SkyhookController::default();
            ctl.set(vr("c_sky"), Value::Real(c_sky));
            ctl.exit_initialization(&Quiet).unwrap();
            let (mut z, mut zd, mut psi, mut psid) = (0.01, 0.0, 0.002, 0.0);
            let h = 5e-5;
            for _ in 0..40_000 {
                ctl.set(vr("carbody.z_dot"), Value::Real(zd));
                ctl.set(vr("carbody.psi_dot"), Value::Real(psid));
                let f = forces(&mut ctl);
                let (z1, z2) = (z - l * psi, z + l * psi);
                // Spring forces on the carbody (down positive) and the actuators' -F_i.
                let (q1, q2) = (-s * z1 - f[0], -s * z2 - f[1]);
                zd += h * (q1 + q2) / m;
                // Moment: a downward force at +l1 (ahead) lowers z_1 = z_0 - l psi, i.e.
                // raises psi by -l q1; at the rear (-l2) +l q2.
                psid += h * (-l * q1 + l * q2) / theta;
                z += h * zd;
                psi += h * psid;
                ctl.do_step(h, &Quiet).unwrap();
            }
            energy(z, zd, psi, psid) / energy(0.01, 0.0, 0.002, 0.0)
        };
        let with = run(4e4);
        let without = run(0.0);
        assert!(with < 0.01, "skyhook left {with} of the energy");
        assert!((without - 1.0).abs() < 1e-3, "passive undamped: {without}");
    }

    #[test]
    fn the_directional_derivative_is_the_jacobian_of_the_law() {
        let mut m = SkyhookController::default();
        m.set(vr("c_ground"), Value::Real(5e3));
        m.set(vr("carbody.z_dot"), Value::Real(0.02));
        let names = [
            "carbody.z_dot",
            "carbody.psi_dot",
            "wheelset1.Z_dot",
            "wheelset2.Z_dot",
        ];
        let knowns: Vec<Access> = names.iter().map(|n| *vr(n)).collect();
        let unknowns = [*vr("actuator1.F"), *vr("actuator2.F")];
        let seed = [0.3, -0.1, 0.2, 0.7];
        let mut got = [0.0; 2];
        m.directional_derivative(FmiState::StepComplete, &unknowns, &knowns, &seed, &mut got)
            .unwrap();
        // Against a central difference along the seed (the law is linear here: exact up to
        // rounding of forces of 1e3 N, 1e-9 relative).
        let eps = 1e-4;
        let at = |m: &mut SkyhookController, t: f64| {
            let base = [0.02, 0.0, 0.0, 0.0];
            for (k, n) in names.iter().enumerate() {
                m.set(vr(n), Value::Real(base[k] + t * seed[k]));
            }
            forces(m)
        };
        let (hi, lo) = (at(&mut m, eps), at(&mut m, -eps));
        for i in 0..2 {
            let fd = (hi[i] - lo[i]) / (2.0 * eps);
            assert!(
                (fd - got[i]).abs() < 1e-9 * fd.abs().max(1.0),
                "{i}: {fd} vs {}",
                got[i]
            );
        }
    }

    /// In Initialization Mode the parameters are knowns too: the derivative of each force by
    /// each parameter equals the central difference of the law (linear in each parameter away
    /// from saturation: exact to rounding), saturated as well.
    #[test]
    fn the_directional_derivative_by_a_parameter_is_that_of_the_law() {
        let names = ["vehicle.l1", "vehicle.l2", "c_sky", "c_ground", "F_max"];
        let forces = [vr("actuator1.F"), vr("actuator2.F")];
        for (f_max, saturated) in [(1e6, false), (100.0, true)] {
            let mut m = SkyhookController::default();
            m.params.f_max = f_max;
            m.params.c_ground = 5e3;
            m.inputs = Inputs {
                z_dot: 0.03,
                psi_dot: -0.004,
                wheelset_z_dot: [0.01, -0.02],
            };
            assert_eq!(m.params.forces(&m.inputs).saturated[0], saturated);
            for name in names {
                let mut got = [0.0; 2];
                m.directional_derivative(
                    FmiState::InitializationMode,
                    &[*forces[0], *forces[1]],
                    &[*vr(name)],
                    &[1.0],
                    &mut got,
                )
                .expect("a parameter as known");
                let Access::Parameter { get, set, .. } = *vr(name) else {
                    panic!("a parameter");
                };
                let h = 1e-3 * get(&m.params);
                let at = |x: f64| {
                    let mut p = m.params;
                    set(&mut p, x);
                    p.forces(&m.inputs).force
                };
                let (up, down) = (at(get(&m.params) + h), at(get(&m.params) - h));
                for i in 0..2 {
                    let fd = (up[i] - down[i]) / (2.0 * h);
                    assert!(
                        (got[i] - fd).abs() <= 1e-9 * fd.abs().max(1.0),
                        "d actuator{}.F / d {name} (saturated {saturated}): {} vs {fd}",
                        i + 1,
                        got[i]
                    );
                }
            }
        }
    }

    #[test]
    fn out_of_range_gains_are_refused_when_set() {
        let m = SkyhookController::default();
        let e = m.check(vr("c_sky"), Value::Real(-1.0)).unwrap_err();
        assert!(
            e.to_string().contains("c_sky = -1") && e.to_string().contains("0e0 to 1e7 [N.s/m]"),
            "{e}"
        );
        assert!(m.check(vr("F_max"), Value::Real(0.0)).is_err());
        // Finite but absurd: before the ranges, c_sky = c_ground = 1e308 gave Inf - Inf = NaN.
        assert!(m.check(vr("c_ground"), Value::Real(1e308)).is_err());
        assert!(m.check(vr("vehicle.l1"), Value::Real(1e300)).is_err());
        assert!(m.check(vr("carbody.z_dot"), Value::Real(-1.0)).is_ok());
        let e = m
            .check(vr("carbody.z_dot"), Value::Real(1e300))
            .unwrap_err();
        assert!(e.to_string().contains("carbody.z_dot = 1e300"), "{e}");
    }

    /// Every corner of the parameter ranges with every input at its limit, of either sign:
    /// the forces are finite (and within F_max), so no output can be NaN or Inf after fmi2OK.
    #[test]
    fn forces_are_finite_at_every_corner_of_the_ranges() {
        let names = ["vehicle.l1", "vehicle.l2", "c_sky", "c_ground", "F_max"];
        for corner in 0..(1u32 << names.len()) {
            let end = |k: usize| {
                let (lo, hi, _) = Params::range(names[k]);
                if corner >> k & 1 == 0 {
                    lo
                } else {
                    hi
                }
            };
            let p = Params {
                l1: end(0),
                l2: end(1),
                c_sky: end(2),
                c_ground: end(3),
                f_max: end(4),
            };
            p.validate().expect("a corner is in the ranges");
            for signs in 0..16u32 {
                let sign = |k: u32| {
                    if signs >> k & 1 == 0 {
                        INPUT_LIMIT
                    } else {
                        -INPUT_LIMIT
                    }
                };
                let u = Inputs {
                    z_dot: sign(0),
                    psi_dot: sign(1),
                    wheelset_z_dot: [sign(2), sign(3)],
                };
                let f = p.forces(&u);
                for i in 0..2 {
                    assert!(f.demanded[i].is_finite(), "{p:?} {u:?}");
                    assert!(f.force[i].abs() <= p.f_max, "{p:?} {u:?}");
                }
            }
        }
    }
}
