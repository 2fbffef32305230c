//! Wheel defects (docs/track.md, "Wheel defects"): a wheel flat and an out-of-roundness per
//! wheelset, seen by the contact as an irregularity of the wheel's rolled distance s = v t,
//! periodic with the circumference 2 pi R. In the in-plane model a wheelset's two wheels are
//! one contact: the defect is the wheelset's (both wheels alike).
//!
//! - The flat is the rounded (haversine) flat of the impact-load literature (Newton and Clark,
//!   J. Mech. Eng. Sci. 21 (1979) 287; Wu and Thompson, J. Sound Vib. 251 (2002) 115): r(s) =
//!   depth (1 - cos(2 pi s / length)) / 2 over its length, once per revolution. A fresh flat of
//!   chord length L has the depth L^2 / (8 R) (50 mm on R = 0.46 m: 0.68 mm).
//! - The out-of-roundness of order n is r(s) = amplitude sin(n s / R + phase): n wavelengths
//!   per revolution (n = 1 an eccentricity, higher orders polygonisation).
//!
//! The flat's revolution is held as a [`Profile`] on [0, 2 pi R) of 64 cubic Hermite pieces
//! (like the track's dip); the out-of-roundness in closed form, its drive of the forced
//! response integrated exactly over any step.

use crate::error::ModelError;
use crate::geometry::{Profile, PIECES_PER_WAVE};

/// The defect parameters of one wheelset (each absent while its depth or amplitude is 0; a
/// negative depth is a build-up on the tread, a negative amplitude the harmonic's phase
/// shifted by pi).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Defect {
    /// Rolling radius R [m]: the period 2 pi R.
    pub radius: f64,
    /// Rolled distance at which the flat's leading edge first reaches the rail [m].
    pub flat_start: f64,
    /// The flat's length [m] and depth [m].
    pub flat_length: f64,
    pub flat_depth: f64,
    /// Order n (wavelengths per revolution), amplitude [m] and phase [rad] of the
    /// out-of-roundness.
    pub oor_order: f64,
    pub oor_amplitude: f64,
    pub oor_phase: f64,
}

impl Default for Defect {
    fn default() -> Self {
        Defect {
            radius: 0.46,
            flat_start: 1.0,
            flat_length: 0.05,
            flat_depth: 0.0,
            oor_order: 1.0,
            oor_amplitude: 0.0,
            oor_phase: 0.0,
        }
    }
}

/// One parameter of [`Defect`], named after its wheelset by the FMU that has it
/// (`wheelset1.flat.depth`, `coach.wheelset3.flat.depth`).
#[derive(Debug, Clone, Copy)]
pub struct DefectParameter {
    /// The name after the wheelset's (`flat.depth`).
    pub suffix: &'static str,
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    pub description: &'static str,
    /// The documented range [min, max].
    pub range: (f64, f64),
    /// A whole number: the FMUs' Integer parameter (the order), the others Real.
    pub whole: bool,
    pub get: fn(&Defect) -> f64,
    pub set: fn(&mut Defect, f64),
}

const TAU: f64 = 2.0 * std::f64::consts::PI;

/// The parameters of one wheelset's defects, in table order.
pub const DEFECT_PARAMETERS: [DefectParameter; 7] = [
    DefectParameter {
        suffix: "radius",
        unit: Some("m"),
        display_unit: None,
        description: "rolling radius of the wheelset's wheels (its defects repeat every 2 pi radius of rolled distance), 0.2 to 0.7 m",
        range: (0.2, 0.7),
        whole: false,
        get: |d| d.radius,
        set: |d, x| d.radius = x,
    },
    DefectParameter {
        suffix: "flat.start",
        unit: Some("m"),
        display_unit: None,
        description: "rolled distance at which the wheel flat's leading edge first reaches the rail (v t at that time), -1e6 to 1e6 m",
        range: (-1e6, 1e6),
        whole: false,
        get: |d| d.flat_start,
        set: |d, x| d.flat_start = x,
    },
    DefectParameter {
        suffix: "flat.length",
        unit: Some("m"),
        display_unit: Some("mm"),
        description: "length of the wheel flat (rounded: r = depth (1 - cos(2 pi s / length)) / 2), 1e-3 to 0.3 m",
        range: (1e-3, 0.3),
        whole: false,
        get: |d| d.flat_length,
        set: |d, x| d.flat_length = x,
    },
    DefectParameter {
        suffix: "flat.depth",
        unit: Some("m"),
        display_unit: Some("mm"),
        description: "depth of the wheel flat, -5e-3 to 5e-3 m (a fresh flat of length L: L^2 / (8 radius); negative: a build-up on the tread); 0: no flat",
        range: (-5e-3, 5e-3),
        whole: false,
        get: |d| d.flat_depth,
        set: |d, x| d.flat_depth = x,
    },
    DefectParameter {
        suffix: "oor.order",
        unit: None,
        display_unit: None,
        description: "order n of the wheel's out-of-roundness r = amplitude sin(n s / radius + phase) (1: eccentricity), 1 to 40",
        range: (1.0, 40.0),
        whole: true,
        get: |d| d.oor_order,
        set: |d, x| d.oor_order = x,
    },
    DefectParameter {
        suffix: "oor.amplitude",
        unit: Some("m"),
        display_unit: Some("mm"),
        description: "amplitude of the out-of-roundness, -1e-3 to 1e-3 m; 0: none",
        range: (-1e-3, 1e-3),
        whole: false,
        get: |d| d.oor_amplitude,
        set: |d, x| d.oor_amplitude = x,
    },
    DefectParameter {
        suffix: "oor.phase",
        unit: Some("rad"),
        display_unit: None,
        description: "phase of the out-of-roundness at rolled distance 0, -2 pi to 2 pi rad",
        range: (-TAU, TAU),
        whole: false,
        get: |d| d.oor_phase,
        set: |d, x| d.oor_phase = x,
    },
];

impl Defect {
    /// Whether the wheelset has neither a flat nor an out-of-roundness.
    pub fn is_absent(&self) -> bool {
        self.flat_depth == 0.0 && self.oor_amplitude == 0.0
    }

    /// The defect's revolution, each parameter within its range (refused naming
    /// `{wheelset}.{suffix}`, its value and the range); `None` where it is absent.
    pub fn build(&self, wheelset: &str) -> Result<Option<WheelDefect>, ModelError> {
        let refuse = |suffix: &str, x: f64, allowed: String| ModelError::InvalidGeometry {
            reason: format!("{wheelset}.{suffix} = {x}: allowed is {allowed}"),
        };
        for p in &DEFECT_PARAMETERS {
            let x = (p.get)(self);
            let (lo, hi) = p.range;
            if !(x.is_finite() && (lo..=hi).contains(&x)) {
                let unit = p.unit.map_or(String::new(), |u| format!(" [{u}]"));
                return Err(refuse(p.suffix, x, format!("{lo} to {hi}{unit}")));
            }
        }
        if self.oor_order.fract() != 0.0 {
            return Err(refuse(
                "oor.order",
                self.oor_order,
                "a whole number (wavelengths per revolution)".into(),
            ));
        }
        // A flat of at most 0.3 m is within half the smallest circumference (2 pi 0.2 m).
        let circumference = TAU * self.radius;
        if self.is_absent() {
            return Ok(None);
        }
        let one = if self.flat_depth != 0.0 {
            let (d, l) = (self.flat_depth, self.flat_length);
            Profile::hermite(0.0, l, PIECES_PER_WAVE, |s| {
                let a = TAU * s / l;
                [0.5 * d * (1.0 - a.cos()), 0.5 * d * TAU / l * a.sin()]
            })
        } else {
            Profile::flat()
        };
        let mut defect = WheelDefect::new(one, circumference, self.flat_start);
        if self.oor_amplitude != 0.0 {
            defect.harmonic = Some(Harmonic {
                amplitude: self.oor_amplitude,
                wavenumber: self.oor_order / self.radius,
                phase: self.oor_phase,
            });
        }
        Ok(Some(defect))
    }
}

/// The out-of-roundness: r(s) = amplitude sin(wavenumber s + phase) of the rolled distance s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    pub amplitude: f64,
    /// n / R [1/m].
    pub wavenumber: f64,
    pub phase: f64,
}

impl Harmonic {
    /// r and dr/ds at rolled distance s.
    pub fn value(&self, s: f64) -> [f64; 2] {
        let angle = self.wavenumber * s + self.phase;
        [
            self.amplitude * angle.sin(),
            self.amplitude * self.wavenumber * angle.cos(),
        ]
    }
}

/// A wheel's defect as the contact sees it: one revolution `one` on [0, circumference) (the
/// flat's pieces), repeated, its s = 0 at rolled distance `start`, and the out-of-roundness
/// in closed form (stepped exactly by [`crate::forced::stepper::ForcedModel::step_harmonic`]).
#[derive(Debug, Clone, PartialEq)]
pub struct WheelDefect {
    one: Profile,
    circumference: f64,
    start: f64,
    pub harmonic: Option<Harmonic>,
    /// The revolution's breakpoints, sorted, in [0, circumference].
    breakpoints: Vec<f64>,
}

impl WheelDefect {
    /// A revolution `one` (pieces within [0, circumference]) whose s = 0 meets the rail at
    /// rolled distance `start`.
    pub fn new(one: Profile, circumference: f64, start: f64) -> WheelDefect {
        let mut breakpoints: Vec<f64> = one.pieces().iter().flat_map(|p| [p.x0, p.x1]).collect();
        breakpoints.dedup();
        WheelDefect {
            one,
            circumference,
            start,
            harmonic: None,
            breakpoints,
        }
    }

    /// The revolution (an integer) and the position in it of rolled distance s.
    fn fold(&self, s: f64) -> (f64, f64) {
        let m = ((s - self.start) / self.circumference).floor();
        let x = s - self.start - m * self.circumference;
        if x >= self.circumference {
            (m + 1.0, x - self.circumference)
        } else {
            (m, x.max(0.0))
        }
    }

    /// r and dr/ds at rolled distance s: the flat's and the harmonic's.
    pub fn value(&self, s: f64) -> [f64; 2] {
        let [mut r, mut slope] = self.one.value(self.fold(s).1);
        if let Some(h) = &self.harmonic {
            let [a, b] = h.value(s);
            r += a;
            slope += b;
        }
        [r, slope]
    }

    /// The rolled distances in (s0, s1) at which a breakpoint meets the rail, in order.
    pub fn crossings(&self, s0: f64, s1: f64, out: &mut Vec<f64>) {
        if self.breakpoints.is_empty() {
            return;
        }
        let (first, _) = self.fold(s0);
        let (last, _) = self.fold(s1);
        let mut m = first;
        while m <= last {
            let base = self.start + m * self.circumference;
            out.extend(
                self.breakpoints
                    .iter()
                    .map(|b| base + b)
                    .filter(|s| *s > s0 && *s < s1),
            );
            m += 1.0;
        }
    }

    /// The cubic of the flat's piece holding rolled distance `inside`, expanded about s (as
    /// [`Profile::local`]; the harmonic is stepped on its own).
    pub fn local(&self, s: f64, inside: f64) -> [f64; 4] {
        let (m, x) = self.fold(inside);
        let base = self.start + m * self.circumference;
        self.one.local(s - base, x)
    }

    /// Whether any piece meets the rail while the wheel rolls from s0 to s1 (always, with an
    /// out-of-roundness).
    pub fn touches(&self, s0: f64, s1: f64) -> bool {
        if self.harmonic.is_some() {
            return true;
        }
        let (Some(a), Some(b)) = (self.breakpoints.first(), self.breakpoints.last()) else {
            return false;
        };
        if s1 - s0 >= self.circumference {
            return true;
        }
        let (_, x0) = self.fold(s0);
        let x1 = x0 + (s1 - s0);
        // The stretch [x0, x1] within this revolution and the next.
        (x1 >= *a && x0 < *b) || (x1 >= a + self.circumference)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat() -> WheelDefect {
        Defect {
            flat_depth: 1e-3,
            ..Default::default()
        }
        .build("wheelset1")
        .unwrap()
        .unwrap()
    }

    /// The flat against its closed form, once per revolution, zero between.
    #[test]
    fn a_flat_repeats_with_the_circumference() {
        let d = flat();
        let c = TAU * 0.46;
        let bound = 1e-3 * 0.5 * (TAU / 64.0f64).powi(4) / 384.0;
        let mut worst = 0.0f64;
        for k in 0..20_000 {
            let s = -2.0 + 12.0 * k as f64 / 20_000.0;
            let x = (s - 1.0).rem_euclid(c);
            let exact = if x < 0.05 {
                0.5e-3 * (1.0 - (TAU * x / 0.05).cos())
            } else {
                0.0
            };
            worst = worst.max((d.value(s)[0] - exact).abs());
        }
        assert!(worst < bound, "{worst} against {bound}");
    }

    /// Crossings: every breakpoint of every revolution met between s0 and s1, in order; a
    /// wheel touches the flat only near it.
    #[test]
    fn crossings_and_touches_follow_the_revolutions() {
        let d = flat();
        let c = TAU * 0.46;
        let mut out = Vec::new();
        d.crossings(0.0, 1.0 + 2.0 * c + 0.01, &mut out);
        // 65 breakpoints of the first flat, 65 of the second, the third's first ones.
        assert!(out.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(out.first().copied(), Some(1.0));
        let second = out.iter().filter(|s| **s >= 1.0 + c - 1e-12).count();
        assert!(second > 65, "{second}");
        assert!(d.touches(0.99, 1.001) && !d.touches(1.06, 1.0 + c - 0.01));
        assert!(d.touches(1.06, 1.0 + c + 0.001));
    }

    /// Out-of-roundness of order 3: the closed form, with its phase at rolled distance 0.
    #[test]
    fn an_out_of_roundness_is_its_harmonic() {
        let d = Defect {
            oor_order: 3.0,
            oor_amplitude: 1e-4,
            oor_phase: 0.7,
            flat_start: 0.3,
            ..Default::default()
        }
        .build("wheelset2")
        .unwrap()
        .unwrap();
        for k in 0..10_000 {
            let s = -5.0 + 10.0 * k as f64 / 10_000.0;
            let exact = 1e-4 * (3.0 * s / 0.46 + 0.7).sin();
            let got = d.value(s)[0];
            assert!((got - exact).abs() < 1e-17, "at {s}: {got} against {exact}");
        }
    }

    #[test]
    fn a_defect_is_refused_naming_its_wheelset_parameter_and_range() {
        let e = |d: Defect| d.build("coach.wheelset3").unwrap_err().to_string();
        let m = e(Defect {
            flat_depth: 0.02,
            ..Default::default()
        });
        assert!(m.contains("coach.wheelset3.flat.depth = 0.02") && m.contains("-0.005 to 0.005"));
        let m = e(Defect {
            oor_order: 2.5,
            ..Default::default()
        });
        assert!(
            m.contains("oor.order = 2.5") && m.contains("whole number"),
            "{m}"
        );
        let m = e(Defect {
            radius: 0.2,
            flat_length: 0.7,
            ..Default::default()
        });
        assert!(
            m.contains("flat.length = 0.7") && m.contains("0.001 to 0.3 [m]"),
            "{m}"
        );
        let m = e(Defect {
            radius: f64::NAN,
            ..Default::default()
        });
        assert!(m.contains("radius = NaN"), "{m}");
        assert_eq!(Defect::default().build("w").unwrap(), None);
    }
}
