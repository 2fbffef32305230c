//! The numeric values of a configuration, each with a name a user reads (an exported FMU's
//! parameter): the structure (which bodies, wheelsets and elements, who hangs from whom) is
//! fixed, every number can be changed and is checked by [`TrainConfig::validate`] again.

use super::{ContactConfig, TrainConfig};

/// One number of a configuration (indices into its lists).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Field {
    /// The train's contact: s_H (true) or k_H.
    Contact {
        stiffness: bool,
    },
    /// A vehicle's position along the train.
    Position {
        vehicle: usize,
    },
    BodyMass {
        vehicle: usize,
        body: usize,
    },
    BodyPitchInertia {
        vehicle: usize,
        body: usize,
    },
    BodyX {
        vehicle: usize,
        body: usize,
    },
    WheelsetMass {
        vehicle: usize,
        wheelset: usize,
    },
    WheelsetX {
        vehicle: usize,
        wheelset: usize,
    },
    /// A wheelset's own contact: s_H (true) or k_H.
    WheelsetContact {
        vehicle: usize,
        wheelset: usize,
        stiffness: bool,
    },
    SuspensionX {
        vehicle: usize,
        suspension: usize,
    },
    SuspensionStiffness {
        vehicle: usize,
        suspension: usize,
    },
    SuspensionDamping {
        vehicle: usize,
        suspension: usize,
    },
    DragA {
        vehicle: usize,
    },
    DragH {
        vehicle: usize,
    },
    CouplerX {
        coupler: usize,
        end: usize,
    },
    CouplerStiffness {
        coupler: usize,
    },
    CouplerDamping {
        coupler: usize,
    },
}

/// A field with its names and unit.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedField {
    pub field: Field,
    /// The name a user reads: `coach.bogie1.mass`, `contact.sH`, `coupler1.stiffness`.
    pub name: String,
    /// Its JSON path in the configuration (`vehicles[0].bodies[1].mass`), as errors name it.
    pub path: String,
    /// SI unit, in the FMI unit names (`kg`, `kg.m2`, `N/m`, `N.s/m`, `m`, `N.s2/m2`).
    pub unit: &'static str,
    pub description: String,
    /// The range [`TrainConfig::validate`] holds it to (`None`: any finite number, a vehicle's
    /// position along the train).
    pub range: Option<(f64, f64)>,
}

fn contact_slot(c: &mut ContactConfig, stiffness: bool) -> &mut f64 {
    if stiffness {
        &mut c.s_h
    } else {
        &mut c.k_h
    }
}

impl Field {
    /// Its value in `c` (a configuration of the structure it was listed from). Read through a
    /// copy, so that one accessor serves reading and writing: parameter reads are rare.
    pub fn get(self, c: &TrainConfig) -> f64 {
        let mut copy = c.clone();
        *self.slot(&mut copy)
    }

    /// Sets it in `c` (a configuration of the structure it was listed from).
    pub fn set(self, c: &mut TrainConfig, x: f64) {
        *self.slot(c) = x;
    }

    fn slot(self, c: &mut TrainConfig) -> &mut f64 {
        use Field::*;
        match self {
            Contact { stiffness } => contact_slot(
                c.contact.as_mut().expect("listed: a train contact"),
                stiffness,
            ),
            Position { vehicle } => &mut c.vehicles[vehicle].position,
            BodyMass { vehicle, body } => &mut c.vehicles[vehicle].bodies[body].mass,
            BodyPitchInertia { vehicle, body } => c.vehicles[vehicle].bodies[body]
                .pitch_inertia
                .as_mut()
                .expect("listed: a pitching body"),
            BodyX { vehicle, body } => &mut c.vehicles[vehicle].bodies[body].x,
            WheelsetMass { vehicle, wheelset } => &mut c.vehicles[vehicle].wheelsets[wheelset].mass,
            WheelsetX { vehicle, wheelset } => &mut c.vehicles[vehicle].wheelsets[wheelset].x,
            WheelsetContact {
                vehicle,
                wheelset,
                stiffness,
            } => contact_slot(
                c.vehicles[vehicle].wheelsets[wheelset]
                    .contact
                    .as_mut()
                    .expect("listed: a wheelset contact"),
                stiffness,
            ),
            SuspensionX {
                vehicle,
                suspension,
            } => &mut c.vehicles[vehicle].suspensions[suspension].x,
            SuspensionStiffness {
                vehicle,
                suspension,
            } => &mut c.vehicles[vehicle].suspensions[suspension].stiffness,
            SuspensionDamping {
                vehicle,
                suspension,
            } => &mut c.vehicles[vehicle].suspensions[suspension].damping,
            DragA { vehicle } => &mut c.vehicles[vehicle].drag.as_mut().expect("listed").a,
            DragH { vehicle } => &mut c.vehicles[vehicle].drag.as_mut().expect("listed").h,
            CouplerX { coupler, end } => &mut c.couplers[coupler].x[end],
            CouplerStiffness { coupler } => &mut c.couplers[coupler].stiffness,
            CouplerDamping { coupler } => &mut c.couplers[coupler].damping,
        }
    }
}

impl TrainConfig {
    /// Every number of the configuration, named after its vehicle, body, wheelset or element,
    /// in the file's order.
    pub fn fields(&self) -> Vec<NamedField> {
        let mut out = Vec::new();
        let mut push = |field, name: String, path: String, unit, description: String| {
            let range = super::range_of(field);
            out.push(NamedField {
                field,
                name,
                path,
                unit,
                description,
                range,
            })
        };
        if self.contact.is_some() {
            push(
                Field::Contact { stiffness: true },
                "contact.sH".into(),
                "contact.sH".into(),
                "N/m",
                "contact stiffness s_H of every wheel without its own".into(),
            );
            push(
                Field::Contact { stiffness: false },
                "contact.kH".into(),
                "contact.kH".into(),
                "N.s/m",
                "contact damping k_H of every wheel without its own".into(),
            );
        }
        for (v, vehicle) in self.vehicles.iter().enumerate() {
            let (at, name) = (format!("vehicles[{v}]"), &vehicle.name);
            push(
                Field::Position { vehicle: v },
                format!("{name}.position"),
                format!("{at}.position"),
                "m",
                format!("position of {name}'s reference point along the train (forward positive)"),
            );
            for (b, body) in vehicle.bodies.iter().enumerate() {
                let (p, n) = (format!("{at}.bodies[{b}]"), format!("{name}.{}", body.name));
                let f = |what| {
                    (
                        vehicle_body(v, b, what),
                        format!("{n}.{what}"),
                        format!("{p}.{what}"),
                    )
                };
                let (field, fname, fpath) = f("mass");
                push(field, fname, fpath, "kg", format!("mass of {n}"));
                if body.pitch_inertia.is_some() {
                    let (field, fname, fpath) = f("pitch_inertia");
                    push(
                        field,
                        fname,
                        fpath,
                        "kg.m2",
                        format!("pitch inertia of {n} about its mass centre"),
                    );
                }
                let (field, fname, fpath) = f("x");
                push(
                    field,
                    fname,
                    fpath,
                    "m",
                    format!("mass centre of {n} along {name} (forward positive)"),
                );
            }
            for (w, ws) in vehicle.wheelsets.iter().enumerate() {
                let (p, n) = (
                    format!("{at}.wheelsets[{w}]"),
                    format!("{name}.{}", ws.name),
                );
                push(
                    Field::WheelsetMass {
                        vehicle: v,
                        wheelset: w,
                    },
                    format!("{n}.mass"),
                    format!("{p}.mass"),
                    "kg",
                    format!("mass of {n}"),
                );
                push(
                    Field::WheelsetX {
                        vehicle: v,
                        wheelset: w,
                    },
                    format!("{n}.x"),
                    format!("{p}.x"),
                    "m",
                    format!("position of {n} along {name} (forward positive)"),
                );
                if ws.contact.is_some() {
                    for (stiffness, key, unit) in [(true, "sH", "N/m"), (false, "kH", "N.s/m")] {
                        push(
                            Field::WheelsetContact {
                                vehicle: v,
                                wheelset: w,
                                stiffness,
                            },
                            format!("{n}.contact.{key}"),
                            format!("{p}.contact.{key}"),
                            unit,
                            format!("contact {key} of {n}"),
                        );
                    }
                }
            }
            for (s, susp) in vehicle.suspensions.iter().enumerate() {
                let (p, n) = (
                    format!("{at}.suspensions[{s}]"),
                    format!("{name}.{}", susp.name),
                );
                let fields = [
                    (
                        Field::SuspensionStiffness {
                            vehicle: v,
                            suspension: s,
                        },
                        "stiffness",
                        "N/m",
                    ),
                    (
                        Field::SuspensionDamping {
                            vehicle: v,
                            suspension: s,
                        },
                        "damping",
                        "N.s/m",
                    ),
                    (
                        Field::SuspensionX {
                            vehicle: v,
                            suspension: s,
                        },
                        "x",
                        "m",
                    ),
                ];
                for (field, what, unit) in fields {
                    push(
                        field,
                        format!("{n}.{what}"),
                        format!("{p}.{what}"),
                        unit,
                        format!("{what} of {n} ({} to {})", susp.from, susp.to),
                    );
                }
            }
            if vehicle.drag.is_some() {
                push(
                    Field::DragA { vehicle: v },
                    format!("{name}.drag.a"),
                    format!("{at}.drag.a"),
                    "N.s2/m2",
                    format!("air-drag coefficient a of {name} (moment a v^2 h)"),
                );
                push(
                    Field::DragH { vehicle: v },
                    format!("{name}.drag.h"),
                    format!("{at}.drag.h"),
                    "m",
                    format!("height h of {name}'s drag line above the body's mass centre"),
                );
            }
        }
        for (k, c) in self.couplers.iter().enumerate() {
            let (p, n) = (format!("couplers[{k}]"), format!("coupler{}", k + 1));
            let between = format!(
                "{}.{} to {}.{}",
                c.between[0], c.bodies[0], c.between[1], c.bodies[1]
            );
            push(
                Field::CouplerStiffness { coupler: k },
                format!("{n}.stiffness"),
                format!("{p}.stiffness"),
                "N/m",
                format!("stiffness of {n} ({between})"),
            );
            push(
                Field::CouplerDamping { coupler: k },
                format!("{n}.damping"),
                format!("{p}.damping"),
                "N.s/m",
                format!("damping of {n} ({between})"),
            );
            for (end, which) in [(0, "front"), (1, "rear")] {
                push(
                    Field::CouplerX { coupler: k, end },
                    format!("{n}.x_{which}"),
                    format!("{p}.x[{end}]"),
                    "m",
                    format!("where {n} acts on its {which} body, along its vehicle"),
                );
            }
        }
        out
    }
}

fn vehicle_body(vehicle: usize, body: usize, what: &str) -> Field {
    match what {
        "mass" => Field::BodyMass { vehicle, body },
        "pitch_inertia" => Field::BodyPitchInertia { vehicle, body },
        _ => Field::BodyX { vehicle, body },
    }
}
