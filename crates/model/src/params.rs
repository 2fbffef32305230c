//! The paper's parameter vector **p** (21 entries) plus the gravitational acceleration g.
//!
//! SI units throughout. The JSON layout mirrors the FMU variable names:
//! `{"track": {"rho", "A", "I", "E", "s", "k"}, "vehicle": {"l1", "l2", "h", "m1", "m2", "m",
//! "Theta", "s1", "s2", "k1", "k2", "a"}, "contact": {"sH", "kH"}, "v", "g"}`.
//! Unknown keys are an error; missing keys take the defaults below, which are the ballasted
//! track with two UIC60 rails and the two-axle freight wagon of `shared/paper/NOTES.md`.

use serde::{Deserialize, Serialize};

use super::error::ModelError;
use super::foundation::{Foundation, Layers};

/// Track: Euler-Bernoulli beam on a damped Winkler foundation, eq. (4), or on a layered one.
///
/// JSON: `{"rho", "A", "I", "E", "s", "k"}` as in the paper, or with the foundation as an
/// object, `"foundation": {"type": "winkler", "s", "k"}`, `{"type": "two_layer", "sp", "kp",
/// "ms", "sb", "kb"}` or `{"type": "three_layer", ... "mb", "sg", "kg"}` ([`Foundation`]);
/// not both.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "TrackFile", into = "TrackFile")]
pub struct Track {
    /// Rail density rho [kg/m^3], eq. (4). Positive. Default: steel, 7850.
    pub rho: f64,
    /// Cross-section area A of the two rails [m^2], eq. (4). Positive. Default 2 x 7.686e-3 (UIC60).
    #[serde(rename = "A")]
    pub area: f64,
    /// Second moment of area I of the two rails [m^4], eq. (4). Positive. Default 2 x 3.055e-5 (UIC60).
    #[serde(rename = "I")]
    pub inertia: f64,
    /// Young's modulus E of the rail [Pa], eq. (4). Positive. Default 2.1e11.
    #[serde(rename = "E")]
    pub young: f64,
    /// Foundation stiffness s per unit length, both rails [N/m^2], eq. (4). Positive. Default 7.0e7.
    pub s: f64,
    /// Foundation damping k per unit length [N s/m^2], eq. (4). Non-negative; zero only below
    /// the critical velocity. Default 6.0e4.
    pub k: f64,
    /// A layered foundation in place of the Winkler layer (s and k then unused). Default none.
    pub layers: Option<Layers>,
}

/// The track as written in a parameter file ([`Track`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct TrackFile {
    rho: f64,
    #[serde(rename = "A")]
    area: f64,
    #[serde(rename = "I")]
    inertia: f64,
    #[serde(rename = "E")]
    young: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    s: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    k: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    foundation: Option<Foundation>,
}

impl Default for TrackFile {
    /// Missing keys: the default track's; s and k absent (they default in the conversion).
    fn default() -> Self {
        TrackFile {
            s: None,
            k: None,
            ..Track::default().into()
        }
    }
}

impl TryFrom<TrackFile> for Track {
    type Error = String;
    fn try_from(f: TrackFile) -> Result<Track, String> {
        let d = Track::default();
        let mut t = Track {
            rho: f.rho,
            area: f.area,
            inertia: f.inertia,
            young: f.young,
            s: f.s.unwrap_or(d.s),
            k: f.k.unwrap_or(d.k),
            layers: None,
        };
        if let Some(foundation) = f.foundation {
            if f.s.is_some() || f.k.is_some() {
                return Err(
                    "track: give s and k either flat or in \"foundation\", not both".into(),
                );
            }
            match foundation {
                Foundation::Winkler { s, k } => (t.s, t.k) = (s, k),
                layered => t.layers = layered.layers(),
            }
        }
        Ok(t)
    }
}

impl From<Track> for TrackFile {
    fn from(t: Track) -> TrackFile {
        let layered = t.layers.is_some();
        TrackFile {
            rho: t.rho,
            area: t.area,
            inertia: t.inertia,
            young: t.young,
            s: (!layered).then_some(t.s),
            k: (!layered).then_some(t.k),
            foundation: t.layers.map(|l| l.foundation()),
        }
    }
}

/// Two-axle vehicle: carbody (bounce z_0, pitch psi) and two wheelsets, eqs. (1)-(3).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Vehicle {
    /// Distance l1 from the mass centre forward to the leading wheelset [m]. Positive. Default 4.5.
    pub l1: f64,
    /// Distance l2 from the mass centre back to the trailing wheelset [m]. Positive. Default 4.5.
    pub l2: f64,
    /// Height h of the air-drag action line above the mass centre [m], eq. (3). Finite. Default 1.5.
    pub h: f64,
    /// Mass m_1 of the leading wheelset [kg], eq. (1). Positive. Default 1300.
    pub m1: f64,
    /// Mass m_2 of the trailing wheelset [kg], eq. (1). Positive. Default 1300.
    pub m2: f64,
    /// Carbody mass m [kg], eq. (2). Positive. Default 30000.
    pub m: f64,
    /// Carbody pitch moment of inertia Theta [kg m^2], eq. (3). Positive. Default 4.9e5.
    #[serde(rename = "Theta")]
    pub theta: f64,
    /// Suspension stiffness s_1 of the leading wheelset [N/m], eq. (1). Positive. Default 2.0e6.
    pub s1: f64,
    /// Suspension stiffness s_2 of the trailing wheelset [N/m], eq. (1). Positive. Default 2.0e6.
    pub s2: f64,
    /// Suspension damping k_1 of the leading wheelset [N s/m], eq. (1). Non-negative. Default 2.0e4.
    pub k1: f64,
    /// Suspension damping k_2 of the trailing wheelset [N s/m], eq. (1). Non-negative. Default 2.0e4.
    pub k2: f64,
    /// Air-drag coefficient a, drag force a v^2 [N s^2/m^2], eq. (3). Non-negative. Default 1.1.
    pub a: f64,
}

/// Linearised Hertzian wheel-rail contact, eq. (1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Contact {
    /// Contact stiffness s_H per wheelset (two wheels) [N/m], eq. (1). Positive. Default 2.8e9.
    #[serde(rename = "sH")]
    pub s_h: f64,
    /// Contact damping k_H per wheelset [N s/m], eq. (1). Non-negative. Default 1.0e3.
    #[serde(rename = "kH")]
    pub k_h: f64,
}

/// The full parameter set: the paper's vector **p** and g.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Params {
    pub track: Track,
    pub vehicle: Vehicle,
    pub contact: Contact,
    /// Vehicle speed v [m/s]. Non-negative. Default 30.
    pub v: f64,
    /// Gravitational acceleration g [m/s^2]. Finite. Default 9.81.
    pub g: f64,
}

impl Default for Track {
    fn default() -> Self {
        Track {
            rho: 7850.0,
            area: 2.0 * 7.686e-3,
            inertia: 2.0 * 3.055e-5,
            young: 2.1e11,
            s: 7.0e7,
            k: 6.0e4,
            layers: None,
        }
    }
}

impl Default for Vehicle {
    fn default() -> Self {
        Vehicle {
            l1: 4.5,
            l2: 4.5,
            h: 1.5,
            m1: 1300.0,
            m2: 1300.0,
            m: 30000.0,
            theta: 4.9e5,
            s1: 2.0e6,
            s2: 2.0e6,
            k1: 2.0e4,
            k2: 2.0e4,
            a: 1.1,
        }
    }
}

impl Default for Contact {
    fn default() -> Self {
        Contact {
            s_h: 2.8e9,
            k_h: 1.0e3,
        }
    }
}

impl Default for Params {
    fn default() -> Self {
        Params {
            track: Track::default(),
            vehicle: Vehicle::default(),
            contact: Contact::default(),
            v: 30.0,
            g: 9.81,
        }
    }
}

/// What [`Params::critical_velocity`] depends on, by the FMUs' parameter names: the rail's
/// density, area, second moment and modulus, the Winkler layer's stiffness, the foundation's
/// type and the layers' springs and masses (the undamped track's: not the dampers). The
/// calculated parameter `v_critical` of every vehicle FMU declares these.
pub const CRITICAL_VELOCITY_PARAMETERS: [&str; 11] = [
    "track.rho",
    "track.A",
    "track.I",
    "track.E",
    "track.s",
    "track.foundation",
    "track.foundation.sp",
    "track.foundation.ms",
    "track.foundation.sb",
    "track.foundation.mb",
    "track.foundation.sg",
];

impl Params {
    /// Reads a parameter file (JSON, layout in the module docs).
    pub fn from_json(text: &str) -> Result<Params, ModelError> {
        serde_json::from_str(text).map_err(|e| ModelError::ParameterFile {
            reason: e.to_string(),
        })
    }

    /// Every parameter with its FMU name, value and unit, in the order of the paper's vector
    /// **p** followed by g.
    fn entries(&self) -> [(&'static str, f64, &'static str); 22] {
        let (t, c, s) = (&self.track, &self.vehicle, &self.contact);
        [
            ("track.rho", t.rho, "kg/m3"),
            ("track.A", t.area, "m2"),
            ("track.I", t.inertia, "m4"),
            ("track.E", t.young, "Pa"),
            ("track.s", t.s, "N/m2"),
            ("track.k", t.k, "N.s/m2"),
            ("vehicle.l1", c.l1, "m"),
            ("vehicle.l2", c.l2, "m"),
            ("vehicle.h", c.h, "m"),
            ("vehicle.m1", c.m1, "kg"),
            ("vehicle.m2", c.m2, "kg"),
            ("vehicle.m", c.m, "kg"),
            ("vehicle.Theta", c.theta, "kg.m2"),
            ("vehicle.s1", c.s1, "N/m"),
            ("vehicle.s2", c.s2, "N/m"),
            ("vehicle.k1", c.k1, "N.s/m"),
            ("vehicle.k2", c.k2, "N.s/m"),
            ("vehicle.a", c.a, "N.s2/m2"),
            ("contact.sH", s.s_h, "N/m"),
            ("contact.kH", s.k_h, "N.s/m"),
            ("v", self.v, "m/s"),
            ("g", self.g, "m/s2"),
        ]
    }

    /// The documented range [lo, hi] of each parameter (in the order of [`Params::names`]),
    /// checked by [`Params::validate`]: wide enough for any vehicle and track this model
    /// describes (docs/model.md, "Parameter ranges"), narrow enough to keep the solver's work
    /// bounded (`examples/range_edges.rs`).
    pub fn ranges() -> [(f64, f64); 22] {
        [
            (500.0, 5e4),    // track.rho [kg/m3]
            (1e-4, 0.5),     // track.A [m2]
            (1e-7, 1e-2),    // track.I [m4]
            (1e9, 1e12),     // track.E [Pa]
            (1e5, 5e9),      // track.s [N/m2]
            (0.0, 5e6),      // track.k [N s/m2]
            (0.2, 50.0),     // vehicle.l1 [m]
            (0.2, 50.0),     // vehicle.l2 [m]
            (-20.0, 20.0),   // vehicle.h [m]
            (10.0, 1e5),     // vehicle.m1 [kg]
            (10.0, 1e5),     // vehicle.m2 [kg]
            (100.0, 1e6),    // vehicle.m [kg]
            (10.0, 1e8),     // vehicle.Theta [kg m2]
            (1e3, 1e9),      // vehicle.s1 [N/m]
            (1e3, 1e9),      // vehicle.s2 [N/m]
            (0.0, 1e7),      // vehicle.k1 [N s/m]
            (0.0, 1e7),      // vehicle.k2 [N s/m]
            (0.0, 1e3),      // vehicle.a [N s2/m2]
            (1.0, 1e12),     // contact.sH [N/m]
            (0.0, 1e8),      // contact.kH [N s/m]
            (0.0, 1e3),      // v [m/s]
            (-100.0, 100.0), // g [m/s2]
        ]
    }

    /// The FMU names of the parameters, in the order of [`Params::value`].
    pub fn names() -> [&'static str; 22] {
        Params::default().entries().map(|e| e.0)
    }

    /// Parameter `k` (in the order of [`Params::names`]) and its unit.
    pub fn value(&self, k: usize) -> (f64, &'static str) {
        let e = self.entries()[k];
        (e.1, e.2)
    }

    /// The parameter set with parameter `k` (in the order of [`Params::names`]) set to `x`.
    pub fn with_value(&self, k: usize, x: f64) -> Params {
        let mut p = *self;
        let (t, c, s) = (&mut p.track, &mut p.vehicle, &mut p.contact);
        let field: &mut f64 = match k {
            0 => &mut t.rho,
            1 => &mut t.area,
            2 => &mut t.inertia,
            3 => &mut t.young,
            4 => &mut t.s,
            5 => &mut t.k,
            6 => &mut c.l1,
            7 => &mut c.l2,
            8 => &mut c.h,
            9 => &mut c.m1,
            10 => &mut c.m2,
            11 => &mut c.m,
            12 => &mut c.theta,
            13 => &mut c.s1,
            14 => &mut c.s2,
            15 => &mut c.k1,
            16 => &mut c.k2,
            17 => &mut c.a,
            18 => &mut s.s_h,
            19 => &mut s.k_h,
            20 => &mut p.v,
            _ => &mut p.g,
        };
        *field = x;
        p
    }

    /// Checks every parameter against its admissible range; the error names the parameter, its
    /// value and what is allowed. Zero foundation damping at or above the critical velocity is
    /// refused: P(lambda) then has purely imaginary roots and no decaying Green's function exists.
    /// Supercritical speeds with damping are valid (the spectrum may then report instability).
    pub fn validate(&self) -> Result<(), ModelError> {
        // The sign each parameter must have is that of its documented range's lower end (the
        // mathematical model needs no more; the limit tests go far beyond the ranges).
        for ((name, value, unit), (lo, _)) in self.entries().into_iter().zip(Params::ranges()) {
            let (admits, allowed) = if lo > 0.0 {
                (value > 0.0, "a finite number > 0")
            } else if lo == 0.0 {
                (value >= 0.0, "a finite number >= 0")
            } else {
                (true, "a finite number")
            };
            if !(value.is_finite() && admits) {
                return Err(ModelError::InvalidParameter {
                    name,
                    value,
                    allowed: format!("{allowed} [{unit}]"),
                });
            }
        }
        if let Some(layers) = self.track.layers {
            return layers.validate();
        }
        let v_cr = self.critical_velocity();
        if self.track.k == 0.0 && self.v >= v_cr {
            return Err(ModelError::InvalidParameter {
                name: "v",
                value: self.v,
                allowed: format!(
                    "v < v_cr = {v_cr:.6} m/s when track.k = 0 (an undamped beam has no \
                     decaying steady state at or above its critical velocity); give track.k > 0"
                ),
            });
        }
        Ok(())
    }

    /// [`Params::validate`] and every parameter within its documented range
    /// ([`Params::ranges`]): what the FMU and the command-line tool accept. The error names the
    /// parameter, its value and the range.
    pub fn validate_ranges(&self) -> Result<(), ModelError> {
        for ((name, value, unit), (lo, hi)) in self.entries().into_iter().zip(Params::ranges()) {
            if !(value.is_finite() && (lo..=hi).contains(&value)) {
                return Err(ModelError::InvalidParameter {
                    name,
                    value,
                    allowed: format!("{lo:e} to {hi:e} [{unit}]"),
                });
            }
        }
        self.validate()
    }

    /// Bending stiffness I E [N m^2].
    pub fn ei(&self) -> f64 {
        self.track.inertia * self.track.young
    }

    /// Mass per unit length rho A [kg/m].
    pub fn rho_a(&self) -> f64 {
        self.track.rho * self.track.area
    }

    /// Critical velocity of the undamped beam, v_cr = (4 E I s / (rho A)^2)^(1/4) [m/s]; on a
    /// layered foundation [`Layers::critical_velocity`] (infinite without a tangency).
    pub fn critical_velocity(&self) -> f64 {
        if let Some(l) = self.track.layers {
            return l
                .critical_velocity(self.ei(), self.rho_a())
                .unwrap_or(f64::INFINITY);
        }
        let ra = self.rho_a();
        (4.0 * self.ei() * self.track.s / (ra * ra)).powf(0.25)
    }

    /// Oriented lengths L_1 = l1, L_2 = -l2 [m] (paper, after eq. (1)).
    pub fn oriented_lengths(&self) -> [f64; 2] {
        [self.vehicle.l1, -self.vehicle.l2]
    }

    /// Axle base L = l1 + l2 [m].
    pub fn axle_base(&self) -> f64 {
        self.vehicle.l1 + self.vehicle.l2
    }

    /// Wheelset masses [m_1, m_2] [kg].
    pub fn wheelset_masses(&self) -> [f64; 2] {
        [self.vehicle.m1, self.vehicle.m2]
    }

    /// Suspension stiffnesses [s_1, s_2] [N/m].
    pub fn suspension_stiffness(&self) -> [f64; 2] {
        [self.vehicle.s1, self.vehicle.s2]
    }

    /// Suspension dampings [k_1, k_2] [N s/m].
    pub fn suspension_damping(&self) -> [f64; 2] {
        [self.vehicle.k1, self.vehicle.k2]
    }

    /// The same parameters with the track's bending stiffness E and foundation stiffness s
    /// divided by `epsilon` (mass and damping kept): epsilon -> 0 is the rigid track, where
    /// B -> 0 and the gap of the cut widens without bound.
    pub fn with_track_stiffened(&self, epsilon: f64) -> Params {
        let mut p = *self;
        p.track.young /= epsilon;
        p.track.s /= epsilon;
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_match_notes() {
        let p = Params::default();
        p.validate().unwrap();
        // NOTES.md: critical velocity about 705 m/s with these values.
        assert!((p.critical_velocity() - 705.0).abs() < 1.0);
    }

    #[test]
    fn missing_keys_take_defaults() {
        let p = Params::from_json(r#"{"v": 50, "track": {"k": 1e5}}"#).unwrap();
        assert_eq!(p.v, 50.0);
        assert_eq!(p.track.k, 1e5);
        assert_eq!(p.track.s, Track::default().s);
        assert_eq!(p.vehicle, Vehicle::default());
    }

    #[test]
    fn unknown_keys_are_an_error() {
        for text in [
            r#"{"speed": 3}"#,
            r#"{"track": {"EI": 1}}"#,
            r#"{"contact": {"sh": 1}}"#,
        ] {
            let err = Params::from_json(text).unwrap_err();
            assert!(err.to_string().contains("unknown field"), "{err}");
        }
    }

    #[test]
    fn json_round_trip_uses_fmu_names() {
        let p = Params::default();
        let text = serde_json::to_string(&p).unwrap();
        for key in ["\"A\"", "\"I\"", "\"E\"", "\"Theta\"", "\"sH\"", "\"kH\""] {
            assert!(text.contains(key), "{key} missing in {text}");
        }
        assert_eq!(Params::from_json(&text).unwrap(), p);
    }

    #[test]
    fn with_value_sets_the_parameter_of_that_name() {
        let d = Params::default();
        for k in 0..22 {
            let p = d.with_value(k, 12345.0);
            for j in 0..22 {
                let want = if j == k { 12345.0 } else { d.value(j).0 };
                assert_eq!(
                    p.value(j).0,
                    want,
                    "{} via {}",
                    Params::names()[j],
                    Params::names()[k]
                );
            }
        }
    }

    #[test]
    fn validate_names_parameter_value_and_range() {
        let mut p = Params::default();
        p.vehicle.m1 = -5.0;
        let msg = p.validate().unwrap_err().to_string();
        assert!(
            msg.contains("vehicle.m1") && msg.contains("-5") && msg.contains("> 0"),
            "{msg}"
        );
        let msg = p.validate_ranges().unwrap_err().to_string();
        assert!(
            msg.contains("vehicle.m1") && msg.contains("1e1 to 1e5 [kg]"),
            "{msg}"
        );

        let mut p = Params::default();
        p.track.k = f64::NAN;
        let msg = p.validate().unwrap_err().to_string();
        assert!(msg.contains("track.k") && msg.contains("NaN"), "{msg}");

        let mut p = Params::default();
        p.vehicle.k2 = -1.0;
        assert!(p.validate().unwrap_err().to_string().contains(">= 0"));
        assert!(p
            .validate_ranges()
            .unwrap_err()
            .to_string()
            .contains("0e0 to 1e7"));
        // The values that hung the solver (issue 9): refused by their ranges at once.
        for (k, x) in [
            (19, f64::MAX),
            (0, 7850e-12),
            (4, 7e19),
            (6, 1e100),
            (9, 1e-300),
            (11, 1e300),
            (13, f64::MAX),
            (18, 1e300),
        ] {
            let q = Params::default().with_value(k, x);
            let msg = q.validate_ranges().unwrap_err().to_string();
            assert!(
                msg.contains(Params::names()[k]) && msg.contains(" to "),
                "{msg}"
            );
        }
        // The ends of every range are valid.
        for (k, (lo, hi)) in Params::ranges().into_iter().enumerate() {
            for x in [lo, hi] {
                Params::default()
                    .with_value(k, x)
                    .validate_ranges()
                    .unwrap();
            }
        }
    }

    #[test]
    fn undamped_foundation_at_critical_speed_is_refused() {
        let mut p = Params::default();
        p.track.k = 0.0;
        p.v = p.critical_velocity() * 1.01;
        let msg = p.validate().unwrap_err().to_string();
        assert!(msg.contains("v_cr") && msg.contains("track.k"), "{msg}");
        // Damped and supercritical: valid physics.
        p.track.k = 6.0e4;
        p.validate().unwrap();
        // Undamped and subcritical: valid.
        p.track.k = 0.0;
        p.v = 100.0;
        p.validate().unwrap();
    }
}
