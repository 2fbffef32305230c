//! Vehicle and train configurations (issue 10): rigid bodies, wheelsets, suspension elements
//! and couplers as JSON, validated with errors that name the path of what is wrong
//! (`vehicles[0].suspensions[2].to: no body or wheelset "bogie3" in vehicle "coach"`) and say
//! what to change. docs/vehicles.md has the schema, the shipped configurations (`configs/`) and
//! the sources of their values.
//!
//! The physics of a general vehicle (any number of bodies and wheels on the beam) is not built
//! yet: [`TrainConfig::wagon_params`] maps the configurations of the paper's two-axle wagon onto
//! [`Params`] (the model that exists), and refuses every other shape with that reason.
//!
//! Conventions: x along the vehicle, forward positive (the leading end first), in metres from
//! the vehicle's reference point; `position` places a vehicle's reference point along the train
//! (the front vehicle at 0, those behind at negative positions). Suspension elements act
//! vertically between the body `from` (at x) and the body or wheelset `to` (at the same x).

use std::collections::{HashMap, HashSet};

use serde::Deserialize;

use crate::params::{Contact, Params, Track};

mod fields;
pub use fields::{Field, NamedField};

/// A configuration that cannot be a vehicle: where (a JSON path) and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{path}: {message}")]
pub struct ConfigError {
    /// Where, e.g. `vehicles[0].suspensions[2].to` (empty: the file as a whole).
    pub path: String,
    /// What is wrong and what to change.
    pub message: String,
}

fn error<T>(path: impl Into<String>, message: impl Into<String>) -> Result<T, ConfigError> {
    Err(ConfigError {
        path: path.into(),
        message: message.into(),
    })
}

/// A train: one or more vehicles on the rail, optional vertical couplers between neighbours.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainConfig {
    pub name: String,
    /// What it is and where its values come from.
    #[serde(default)]
    pub description: String,
    /// Contact parameters of every wheel that gives none of its own.
    #[serde(default)]
    pub contact: Option<ContactConfig>,
    pub vehicles: Vec<VehicleConfig>,
    #[serde(default)]
    pub couplers: Vec<CouplerConfig>,
    /// The track the configuration runs on, as a parameter file's `"track"` object (the rail
    /// and its foundation, [`Track`]): the default of its runs (a parameter file's own
    /// `"track"` wins) and the start values of its FMU's track parameters. None: the default
    /// track.
    #[serde(default)]
    pub track: Option<Track>,
}

/// The linearised Hertzian contact of one wheelset (eq. (1)).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactConfig {
    /// Stiffness s_H [N/m].
    #[serde(rename = "sH")]
    pub s_h: f64,
    /// Damping k_H [N s/m].
    #[serde(rename = "kH")]
    pub k_h: f64,
}

/// One vehicle: its bodies, wheelsets and suspension elements.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleConfig {
    pub name: String,
    /// The reference point's position along the train [m] (the front vehicle at 0).
    #[serde(default)]
    pub position: f64,
    pub bodies: Vec<BodyConfig>,
    pub wheelsets: Vec<WheelsetConfig>,
    pub suspensions: Vec<SuspensionConfig>,
    /// The paper's air-drag pitch moment a v^2 h on one body, where the vehicle has one.
    #[serde(default)]
    pub drag: Option<DragConfig>,
}

/// A rigid body: bounce, and pitch if it has a pitch inertia.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyConfig {
    pub name: String,
    /// Mass [kg].
    pub mass: f64,
    /// Pitch inertia about the mass centre [kg m^2]; none: the body only bounces.
    #[serde(default)]
    pub pitch_inertia: Option<f64>,
    /// The mass centre along the vehicle [m].
    #[serde(default)]
    pub x: f64,
}

/// A wheelset: a mass on its contact with the rail.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelsetConfig {
    pub name: String,
    /// Mass [kg].
    pub mass: f64,
    /// Position along the vehicle [m].
    pub x: f64,
    /// Its own contact parameters (default: the train's).
    #[serde(default)]
    pub contact: Option<ContactConfig>,
}

/// A vertical spring and damper in parallel between a body and a body or wheelset.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SuspensionConfig {
    pub name: String,
    /// The body above.
    pub from: String,
    /// The body or wheelset below.
    pub to: String,
    /// Where it acts along the vehicle [m].
    pub x: f64,
    /// Stiffness [N/m].
    pub stiffness: f64,
    /// Damping [N s/m].
    #[serde(default)]
    pub damping: f64,
}

/// The air-drag moment a v^2 h (the paper's drag/traction moment).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DragConfig {
    /// The body it acts on.
    pub body: String,
    /// Drag coefficient a [N s^2/m^2].
    pub a: f64,
    /// Height of the drag line above the body's mass centre h [m].
    pub h: f64,
}

/// A vertical coupler between the rear of one vehicle and the front of the next.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CouplerConfig {
    /// The two vehicles, front one first (neighbours in `vehicles`).
    pub between: [String; 2],
    /// The bodies it joins (front vehicle's, rear vehicle's).
    pub bodies: [String; 2],
    /// Where on each body [m, in its vehicle's x].
    pub x: [f64; 2],
    /// Stiffness [N/m].
    pub stiffness: f64,
    /// Damping [N s/m].
    #[serde(default)]
    pub damping: f64,
}

/// The physical range of a mass [kg], a pitch inertia [kg m^2], a stiffness [N/m] and a damping
/// [N s/m] of the configuration (those of the wagon's parameters, docs/model.md), and of a
/// position along a vehicle [m].
const MASS: (f64, f64) = (10.0, 1e6);
const INERTIA: (f64, f64) = (10.0, 1e8);
const STIFFNESS: (f64, f64) = (1e3, 1e9);
const DAMPING: (f64, f64) = (0.0, 1e7);
const REACH: f64 = 50.0;
/// Two wheelsets closer than this along the train coincide [m].
const MIN_WHEEL_SPACING: f64 = 0.2;

/// The range the validation holds a field to (the same constants: one place).
fn range_of(field: Field) -> Option<(f64, f64)> {
    let contact = |stiffness: bool| {
        let name = if stiffness {
            "contact.sH"
        } else {
            "contact.kH"
        };
        let k = Params::names()
            .iter()
            .position(|n| *n == name)
            .expect("a parameter");
        Params::ranges()[k]
    };
    Some(match field {
        Field::Position { .. } => return None,
        Field::BodyMass { .. } | Field::WheelsetMass { .. } => MASS,
        Field::BodyPitchInertia { .. } => INERTIA,
        Field::SuspensionStiffness { .. } | Field::CouplerStiffness { .. } => STIFFNESS,
        Field::SuspensionDamping { .. } | Field::CouplerDamping { .. } => DAMPING,
        Field::BodyX { .. }
        | Field::WheelsetX { .. }
        | Field::SuspensionX { .. }
        | Field::CouplerX { .. } => (-REACH, REACH),
        Field::Contact { stiffness } | Field::WheelsetContact { stiffness, .. } => {
            contact(stiffness)
        }
        Field::DragA { .. } => DRAG_A,
        Field::DragH { .. } => DRAG_H,
    })
}

/// The drag coefficient's range [N s^2/m^2] and the drag line's height's [m] (those of the
/// wagon's vehicle.a and vehicle.h).
const DRAG_A: (f64, f64) = (0.0, 1e3);
const DRAG_H: (f64, f64) = (-20.0, 20.0);

/// Checks that `x` is a finite number within `range`, naming `path` and `unit` otherwise.
fn within(path: &str, x: f64, range: (f64, f64), unit: &str) -> Result<(), ConfigError> {
    if x.is_finite() && range.0 <= x && x <= range.1 {
        Ok(())
    } else {
        error(
            path,
            format!(
                "{x:e} {unit} is outside the physical range {:e} to {:e} {unit}",
                range.0, range.1
            ),
        )
    }
}

/// Checks that a position along a vehicle `x` is within [`REACH`] of its reference point.
fn within_reach(path: impl Into<String>, x: f64) -> Result<(), ConfigError> {
    if x.is_finite() && x.abs() <= REACH {
        Ok(())
    } else {
        error(
            path,
            format!("{x:e} m: must be within {REACH} m of the vehicle's reference point"),
        )
    }
}

fn check_contact(path: &str, c: &ContactConfig) -> Result<(), ConfigError> {
    let ranges = Params::ranges();
    let names = Params::names();
    let range = |name: &str| {
        let k = names.iter().position(|n| *n == name).expect("a parameter");
        ranges[k]
    };
    within(&format!("{path}.sH"), c.s_h, range("contact.sH"), "N/m")?;
    within(&format!("{path}.kH"), c.k_h, range("contact.kH"), "N s/m")
}

impl TrainConfig {
    /// Parses and validates a configuration.
    pub fn from_json(text: &str) -> Result<TrainConfig, ConfigError> {
        let config: TrainConfig = serde_json::from_str(text).map_err(|e| ConfigError {
            path: format!("line {}, column {}", e.line(), e.column()),
            message: e.to_string(),
        })?;
        config.validate()?;
        Ok(config)
    }

    /// Every rule a physical train obeys; the first broken one, with its path.
    pub fn validate(&self) -> Result<(), ConfigError> {
        if self.vehicles.is_empty() {
            return error("vehicles", "a train needs at least one vehicle");
        }
        if let Some(c) = &self.contact {
            check_contact("contact", c)?;
        }
        if let Some(track) = self.track {
            // The track's own ranges and rules (at v = 0: the speed is the run's).
            Params {
                track,
                v: 0.0,
                ..Params::default()
            }
            .validate_ranges()
            .or_else(|e| error("track", e.to_string()))?;
        }
        let mut vehicle_names = HashSet::new();
        // Every wheelset's position along the train, for coinciding wheels.
        let mut wheels: Vec<(f64, String)> = Vec::new();
        for (v, vehicle) in self.vehicles.iter().enumerate() {
            let at = format!("vehicles[{v}]");
            if !vehicle_names.insert(vehicle.name.as_str()) {
                return error(
                    format!("{at}.name"),
                    format!("a second vehicle named \"{}\"", vehicle.name),
                );
            }
            if !vehicle.position.is_finite() {
                return error(format!("{at}.position"), "must be a finite number [m]");
            }
            vehicle.validate(&at, self.contact.is_some())?;
            for (w, wheelset) in vehicle.wheelsets.iter().enumerate() {
                wheels.push((
                    vehicle.position + wheelset.x,
                    format!("{at}.wheelsets[{w}]"),
                ));
            }
        }
        wheels.sort_by(|a, b| b.0.total_cmp(&a.0));
        for pair in wheels.windows(2) {
            if pair[0].0 - pair[1].0 < MIN_WHEEL_SPACING {
                return error(
                    &pair[1].1,
                    format!(
                        "this wheelset is {:.3} m from {} along the train (at {} m): wheels must \
                         be at least {MIN_WHEEL_SPACING} m apart; move one of them or the \
                         vehicle's position",
                        pair[0].0 - pair[1].0,
                        pair[0].1,
                        pair[1].0
                    ),
                );
            }
        }
        for (c, coupler) in self.couplers.iter().enumerate() {
            self.validate_coupler(&format!("couplers[{c}]"), coupler)?;
        }
        Ok(())
    }

    fn validate_coupler(&self, at: &str, c: &CouplerConfig) -> Result<(), ConfigError> {
        let index = |name: &str, k: usize| {
            self.vehicles
                .iter()
                .position(|v| v.name == name)
                .ok_or_else(|| ConfigError {
                    path: format!("{at}.between[{k}]"),
                    message: format!("no vehicle \"{name}\""),
                })
        };
        let (front, rear) = (index(&c.between[0], 0)?, index(&c.between[1], 1)?);
        if rear != front + 1 {
            return error(
                format!("{at}.between"),
                format!(
                    "a coupler joins neighbours: \"{}\" is vehicles[{front}], \"{}\" \
                     vehicles[{rear}]; list the front vehicle first",
                    c.between[0], c.between[1]
                ),
            );
        }
        for (k, v) in [front, rear].into_iter().enumerate() {
            let vehicle = &self.vehicles[v];
            if !vehicle.bodies.iter().any(|b| b.name == c.bodies[k]) {
                return error(
                    format!("{at}.bodies[{k}]"),
                    format!(
                        "no body \"{}\" in vehicle \"{}\"",
                        c.bodies[k], vehicle.name
                    ),
                );
            }
            within_reach(format!("{at}.x[{k}]"), c.x[k])?;
        }
        within(&format!("{at}.stiffness"), c.stiffness, STIFFNESS, "N/m")?;
        within(&format!("{at}.damping"), c.damping, DAMPING, "N s/m")
    }

    /// `base` on the configuration's track, if it names one.
    pub fn on_track(&self, base: &Params) -> Params {
        Params {
            track: self.track.unwrap_or(base.track),
            ..*base
        }
    }

    /// The paper's wagon as [`Params`]: `base` (track, speed, g) with this configuration's
    /// vehicle and contact. Refused, saying so, for any other shape than one vehicle of one
    /// pitching body on two wheelsets, one suspension from the body to each, and one contact
    /// for both wheels.
    pub fn wagon_params(&self, base: &Params) -> Result<Params, ConfigError> {
        let unsupported = |what: String| ConfigError {
            path: String::new(),
            message: format!(
                "{what}: the forced response (frf, and TrackVehicle.fmu's inputs) exists only \
                     for the paper's two-axle wagon (one vehicle, one pitching body, two \
                     wheelsets, a suspension from the body to each, one contact for both \
                     wheels); other configurations have modes, statics, simulate (the free \
                     response) and export (docs/vehicles.md)"
            ),
        };
        let [vehicle] = self.vehicles.as_slice() else {
            return Err(unsupported(format!(
                "\"{}\" has {} vehicles",
                self.name,
                self.vehicles.len()
            )));
        };
        let ([body], [w1, w2]) = (vehicle.bodies.as_slice(), vehicle.wheelsets.as_slice()) else {
            return Err(unsupported(format!(
                "\"{}\" has {} bodies and {} wheelsets",
                vehicle.name,
                vehicle.bodies.len(),
                vehicle.wheelsets.len()
            )));
        };
        let Some(theta) = body.pitch_inertia else {
            return Err(unsupported(format!(
                "body \"{}\" does not pitch",
                body.name
            )));
        };
        let (front, rear) = if w1.x > w2.x { (w1, w2) } else { (w2, w1) };
        if !(front.x > body.x && rear.x < body.x) {
            return Err(unsupported(format!(
                "the wheelsets are not on either side of \"{}\"'s mass centre",
                body.name
            )));
        }
        let suspension = |w: &WheelsetConfig| match vehicle
            .suspensions
            .iter()
            .filter(|s| s.to == w.name)
            .collect::<Vec<_>>()[..]
        {
            [s] if s.x == w.x => Ok(s),
            _ => Err(unsupported(format!(
                "wheelset \"{}\" needs exactly one suspension from the body, at its own x",
                w.name
            ))),
        };
        let (s1, s2) = (suspension(front)?, suspension(rear)?);
        if vehicle.suspensions.len() != 2 || !self.couplers.is_empty() {
            return Err(unsupported(format!(
                "\"{}\" has {} suspension elements and {} couplers",
                vehicle.name,
                vehicle.suspensions.len(),
                self.couplers.len()
            )));
        }
        let contact_of = |w: &WheelsetConfig| w.contact.or(self.contact).expect("validated");
        let (c1, c2) = (contact_of(front), contact_of(rear));
        if c1 != c2 {
            return Err(unsupported("the two wheels have different contacts".into()));
        }
        let mut p = *base;
        let v = &mut p.vehicle;
        v.l1 = front.x - body.x;
        v.l2 = body.x - rear.x;
        v.m1 = front.mass;
        v.m2 = rear.mass;
        v.m = body.mass;
        v.theta = theta;
        v.s1 = s1.stiffness;
        v.s2 = s2.stiffness;
        v.k1 = s1.damping;
        v.k2 = s2.damping;
        (v.a, v.h) = vehicle.drag.as_ref().map_or((0.0, 0.0), |d| (d.a, d.h));
        p.contact = Contact {
            s_h: c1.s_h,
            k_h: c1.k_h,
        };
        Ok(p)
    }
}

impl VehicleConfig {
    fn validate(&self, at: &str, train_contact: bool) -> Result<(), ConfigError> {
        if self.bodies.is_empty() {
            return error(format!("{at}.bodies"), "a vehicle needs at least one body");
        }
        if self.wheelsets.is_empty() {
            return error(
                format!("{at}.wheelsets"),
                "a vehicle needs at least one wheelset",
            );
        }
        // Bodies and wheelsets share one namespace: a suspension's ends name either.
        let mut kinds: HashMap<&str, bool> = HashMap::new(); // name -> is a body
        for (b, body) in self.bodies.iter().enumerate() {
            let p = format!("{at}.bodies[{b}]");
            if kinds.insert(&body.name, true).is_some() {
                return error(
                    format!("{p}.name"),
                    format!("a second body or wheelset named \"{}\"", body.name),
                );
            }
            within(&format!("{p}.mass"), body.mass, MASS, "kg")?;
            if let Some(i) = body.pitch_inertia {
                within(&format!("{p}.pitch_inertia"), i, INERTIA, "kg m2")?;
            }
            within_reach(format!("{p}.x"), body.x)?;
        }
        for (w, wheelset) in self.wheelsets.iter().enumerate() {
            let p = format!("{at}.wheelsets[{w}]");
            if kinds.insert(&wheelset.name, false).is_some() {
                return error(
                    format!("{p}.name"),
                    format!("a second body or wheelset named \"{}\"", wheelset.name),
                );
            }
            within(&format!("{p}.mass"), wheelset.mass, MASS, "kg")?;
            within_reach(format!("{p}.x"), wheelset.x)?;
            match &wheelset.contact {
                Some(c) => check_contact(&format!("{p}.contact"), c)?,
                None if !train_contact => {
                    return error(
                        format!("{p}.contact"),
                        "no contact parameters: give them here or for the whole train \
                         (\"contact\": {\"sH\": ..., \"kH\": ...})",
                    )
                }
                None => {}
            }
        }
        // Each suspension: its ends, its values; the points where each body is held.
        let mut held: HashMap<&str, Vec<f64>> = HashMap::new();
        let mut links: Vec<(&str, &str)> = Vec::new();
        for (s, susp) in self.suspensions.iter().enumerate() {
            let p = format!("{at}.suspensions[{s}]");
            match kinds.get(susp.from.as_str()) {
                Some(true) => {}
                Some(false) => {
                    return error(
                        format!("{p}.from"),
                        format!(
                            "\"{}\" is a wheelset: a suspension hangs from a body (swap from \
                             and to)",
                            susp.from
                        ),
                    )
                }
                None => {
                    return error(
                        format!("{p}.from"),
                        format!("no body \"{}\" in vehicle \"{}\"", susp.from, self.name),
                    )
                }
            }
            if !kinds.contains_key(susp.to.as_str()) {
                return error(
                    format!("{p}.to"),
                    format!(
                        "no body or wheelset \"{}\" in vehicle \"{}\"",
                        susp.to, self.name
                    ),
                );
            }
            if susp.from == susp.to {
                return error(format!("{p}.to"), "a suspension joins two different bodies");
            }
            within_reach(format!("{p}.x"), susp.x)?;
            within(&format!("{p}.stiffness"), susp.stiffness, STIFFNESS, "N/m")?;
            within(&format!("{p}.damping"), susp.damping, DAMPING, "N s/m")?;
            held.entry(&susp.from).or_default().push(susp.x);
            held.entry(&susp.to).or_default().push(susp.x);
            links.push((&susp.from, &susp.to));
        }
        for (w, wheelset) in self.wheelsets.iter().enumerate() {
            if !held.contains_key(wheelset.name.as_str()) {
                return error(
                    format!("{at}.wheelsets[{w}]"),
                    format!(
                        "\"{}\" carries nothing: no suspension ends on it",
                        wheelset.name
                    ),
                );
            }
        }
        // Every body must rest on the wheels through the suspensions (else it floats), and a
        // pitching body must be held at two different points (else its pitch floats).
        let mut resting: HashSet<&str> = self.wheelsets.iter().map(|w| w.name.as_str()).collect();
        loop {
            let before = resting.len();
            for (a, b) in &links {
                if resting.contains(a) || resting.contains(b) {
                    resting.insert(a);
                    resting.insert(b);
                }
            }
            if resting.len() == before {
                break;
            }
        }
        for (b, body) in self.bodies.iter().enumerate() {
            let p = format!("{at}.bodies[{b}]");
            if !resting.contains(body.name.as_str()) {
                return error(
                    p,
                    format!(
                        "\"{}\" floats: no chain of suspension elements connects it to a \
                         wheelset",
                        body.name
                    ),
                );
            }
            let points = held.get(body.name.as_str()).map_or(&[][..], |x| x);
            let spread = points.iter().any(|x| (x - points[0]).abs() > 1e-6);
            if body.pitch_inertia.is_some() && !spread {
                return error(
                    format!("{p}.pitch_inertia"),
                    format!(
                        "\"{}\" pitches but is held at one point only: its pitch floats; hold \
                         it at two points along it or give no pitch inertia (bounce only)",
                        body.name
                    ),
                );
            }
        }
        if let Some(d) = &self.drag {
            if kinds.get(d.body.as_str()) != Some(&true) {
                return error(
                    format!("{at}.drag.body"),
                    format!("no body \"{}\" in vehicle \"{}\"", d.body, self.name),
                );
            }
            within(&format!("{at}.drag.a"), d.a, DRAG_A, "N s2/m2")?;
            within(&format!("{at}.drag.h"), d.h, DRAG_H, "m")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
