//! The P2 force at a dipped joint: the closed form's, and the Jenkins formula's with the
//! equivalent track of docs/track.md ("The P2 force against the Jenkins formula";
//! tests/jenkins_p2.rs, examples/jenkins_p2.rs).

use num_complex::Complex64;
use trackvehicle::model::beam::MovingBeam;
use trackvehicle::model::forced::stepper::Inputs;
use trackvehicle::model::forced::{ForcedResponse, Input};
use trackvehicle::model::geometry::{Profile, WheelPath};
use trackvehicle::model::{Channel, ModeKind, Params, Spectrum};

/// The track as one mass on a spring and a damper under the wheelset (per axle, both rails).
#[derive(Debug, Clone, Copy)]
pub struct Equivalent {
    /// The wheelset's (unsprung) mass Mu [kg].
    pub mu: f64,
    /// Static stiffness under the wheel, contact spring in series:
    /// Kt = 1 / (B(0, 0) + 1 / s_H) [N/m].
    pub kt: f64,
    /// Mt = Kt / w0^2 - Mu, w0 the P2 mode's undamped angular frequency [kg].
    pub mt: f64,
    /// Ct = 2 zeta sqrt(Kt (Mu + Mt)), zeta the P2 mode's damping ratio [N s/m].
    pub ct: f64,
    /// The P2 mode: w0 / (2 pi) [Hz] and zeta.
    pub frequency: f64,
    pub zeta: f64,
}

/// The equivalent track of `p` (docs/track.md): its stiffness the static flexibility under the
/// wheel, its mass and damping those that give the wheelset-on-track mode of the closed form's
/// spectrum (the vehicle modes of highest frequency: the two wheelsets, nearly equal; their
/// mean).
pub fn equivalent_track(p: &Params) -> Equivalent {
    let b00 = MovingBeam::new(p)
        .factor(Complex64::new(0.0, 0.0))
        .unwrap()
        .green_value(0.0)
        .re;
    let kt = 1.0 / (b00 + 1.0 / p.contact.s_h);
    let spectrum = Spectrum::solve(p).unwrap();
    let mut vehicle: Vec<Complex64> = spectrum
        .modes
        .iter()
        .filter(|m| m.kind == ModeKind::Vehicle && m.w.im > 0.0)
        .map(|m| m.w)
        .collect();
    vehicle.sort_by(|a, b| b.im.total_cmp(&a.im));
    let w = 0.5 * (vehicle[0] + vehicle[1]);
    let (w0, zeta) = (w.norm(), -w.re / w.norm());
    let mu = p.vehicle.m1;
    let total = kt / (w0 * w0);
    Equivalent {
        mu,
        kt,
        mt: total - mu,
        ct: 2.0 * zeta * (kt * total).sqrt(),
        frequency: w0 / (2.0 * std::f64::consts::PI),
        zeta,
    }
}

impl Equivalent {
    /// The Jenkins formula's P2 - P0 for the total dip angle 2 alpha = `angle` [rad] at speed
    /// v [m/s]: 2 alpha v sqrt(Mu / (Mu + Mt)) (1 - Ct pi / (4 sqrt(Kt (Mu + Mt)))) sqrt(Kt Mu).
    pub fn p2(&self, angle: f64, v: f64) -> f64 {
        let total = self.mu + self.mt;
        angle
            * v
            * (self.mu / total).sqrt()
            * (1.0 - self.ct * std::f64::consts::PI / (4.0 * (self.kt * total).sqrt()))
            * (self.kt * self.mu).sqrt()
    }
}

/// The leading wheel's dynamic contact force F_1 - P0 around a dipped joint.
pub struct JointRun {
    /// Time since the leading wheel passed the joint [s] (from the start of its first ramp).
    pub t: Vec<f64>,
    pub force: Vec<f64>,
}

/// Time step of [`joint_run`] [s].
pub const DT: f64 = 1e-5;

/// The closed form rolling over a dipped joint of total angle `angle` with ramps of
/// `half_length` each, the first ramp reached 0.05 s after the start, stepped at [`DT`] to
/// 0.1 s after the joint.
pub fn joint_run(p: &Params, angle: f64, half_length: f64) -> JointRun {
    let forced = ForcedResponse::new(p, 0.0, false).unwrap();
    let l = p.oriented_lengths();
    let (v, front) = (p.v, l[0]);
    let joint = front + v * 0.05 + half_length;
    let path = WheelPath {
        profile: Profile::dipped_joint("joint", joint, angle, half_length).unwrap(),
        wheel_x: l.to_vec(),
        input: vec![Input::Irregularity1.index(), Input::Irregularity2.index()],
        v,
        ..Default::default()
    };
    let at_joint = (joint - front) / v;
    let steps = ((at_joint + 0.1) / DT).round() as usize;
    let none: Inputs = Inputs::default();
    let mut s = forced.model.quiet();
    let mut run = JointRun {
        t: Vec::new(),
        force: Vec::new(),
    };
    for n in 1..=steps {
        let t = n as f64 * DT;
        path.step(&forced.model, &mut s, &none, t - DT, DT).unwrap();
        if t >= 0.05 {
            let u = path.inputs_at(&none, t);
            run.t.push(t - at_joint);
            run.force
                .push(forced.model.output(&s, &u, Channel::Contact1F.index()));
        }
    }
    run
}

impl JointRun {
    /// P1 - P0, the largest force within 1 ms after the joint, and P2 - P0, the largest after
    /// the P1 oscillation, between 1/8 and 1/2 of the P2 mode's period `1 / f_p2` (its peak
    /// comes near a quarter period).
    pub fn p1_p2(&self, f_p2: f64) -> (f64, f64) {
        let max_in = |a: f64, b: f64| {
            self.t
                .iter()
                .zip(&self.force)
                .filter(|(&t, _)| t >= a && t <= b)
                .map(|(_, &f)| f)
                .fold(f64::MIN, f64::max)
        };
        (max_in(0.0, 1e-3), max_in(0.125 / f_p2, 0.5 / f_p2))
    }
}
