//! Track geometry inside the model: the vertical irregularity r(x) of the rail (positive for a
//! dip, z down, like the `irregularityN.r` inputs) as a piecewise cubic in the track coordinate
//! x, zero outside its pieces, and what a wheel at x = X + v t sees of it over a step: a cubic
//! in time between the breakpoints it crosses, which the forced response steps exactly
//! ([`crate::forced::stepper::ForcedModel::step_cubic`]).
//!
//! Built-in features (docs/track.md): the cosine dip, the dipped joint, a sinusoid over a
//! stretch, and a measured profile (CSV `x,r`, linear between samples). Features add: a
//! [`Profile`] is their sum on the union of their breakpoints.
//!
//! The cosine dip and the sinusoid are held as cubic Hermite interpolants of their closed
//! forms (value and slope exact at every breakpoint): with [`PIECES_PER_WAVE`] pieces per
//! period the profile is within (2 pi / 64)^4 / 384 = 2.4e-7 of the feature's amplitude of
//! the closed form everywhere, 1.2e-10 m for a 1 mm dip: 0.3 N of the default contact
//! spring's force. The dipped joint and the measured profile are piecewise linear: held
//! exactly.

use std::fmt;

use num_complex::Complex64 as C64;

use crate::defects::WheelDefect;
use crate::error::ModelError;
use crate::forced::stepper::{ForcedModel, ForcedState, InputVector, Inputs};

/// Pieces per period of a cosine dip or sinusoid.
pub const PIECES_PER_WAVE: usize = 64;

/// The most wavelengths a built-in sinusoid may have.
pub const MAX_WAVES: f64 = 1e3;

/// The largest irregularity a profile may hold [m] (a tenth of a metre: far beyond any track
/// defect; larger values are a unit error).
pub const R_LIMIT: f64 = 0.1;

/// One piece: r(x) = sum_n c[n] (x - x0)^n on [x0, x1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    pub x0: f64,
    pub x1: f64,
    pub c: [f64; 4],
}

impl Piece {
    /// The same cubic expanded about x0 + delta: c'_m = sum_{n >= m} C(n, m) c_n delta^(n - m).
    fn about(&self, delta: f64) -> [f64; 4] {
        let c = self.c;
        [
            c[0] + delta * (c[1] + delta * (c[2] + delta * c[3])),
            c[1] + delta * (2.0 * c[2] + 3.0 * delta * c[3]),
            c[2] + 3.0 * delta * c[3],
            c[3],
        ]
    }

    /// r and dr/dx at x (within the piece).
    fn value(&self, x: f64) -> [f64; 2] {
        let [a, b, c, d] = self.c;
        let xi = x - self.x0;
        [
            a + xi * (b + xi * (c + xi * d)),
            b + xi * (2.0 * c + 3.0 * xi * d),
        ]
    }
}

/// Why a profile was refused: which field, its value, and what is allowed.
#[derive(Debug, Clone, PartialEq)]
pub struct GeometryError {
    pub what: String,
}

impl fmt::Display for GeometryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.what)
    }
}

impl std::error::Error for GeometryError {}

fn refuse<T>(what: String) -> Result<T, GeometryError> {
    Err(GeometryError { what })
}

/// A bound as people write it: 0.1 and 20, but 1e-3 and 1e3.
fn short(x: f64) -> String {
    if x != 0.0 && !(1e-2..1e3).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

fn finite(name: &str, x: f64) -> Result<(), GeometryError> {
    if x.is_finite() {
        Ok(())
    } else {
        refuse(format!("{name} = {x}: must be a finite number"))
    }
}

fn positive(name: &str, x: f64, unit: &str) -> Result<(), GeometryError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        refuse(format!("{name} = {x} {unit}: must be a positive number"))
    }
}

fn bounded(name: &str, x: f64) -> Result<(), GeometryError> {
    if x.is_finite() && x.abs() <= R_LIMIT {
        Ok(())
    } else {
        refuse(format!(
            "{name} = {x} m: must be within +-{R_LIMIT} m (an irregularity in metres)"
        ))
    }
}

/// A vertical profile: sorted pieces that do not overlap (zero between and outside them).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Profile {
    pieces: Vec<Piece>,
}

impl Profile {
    /// No irregularity.
    pub fn flat() -> Profile {
        Profile::default()
    }

    /// Whether the profile is zero everywhere.
    pub fn is_flat(&self) -> bool {
        self.pieces.is_empty()
    }

    /// The pieces, sorted.
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    /// The cosine dip r = depth (1 - cos(2 pi (x - start) / length)) / 2 on [start, start +
    /// length] (the 1 mm x 1 m dip of the finite-element checks: depth 1e-3, length 1).
    /// `name` prefixes the parameters in a refusal (`geometry.dip`: `geometry.dip.length = -1
    /// m: must be a positive number`).
    pub fn cosine_dip(
        name: &str,
        start: f64,
        length: f64,
        depth: f64,
    ) -> Result<Profile, GeometryError> {
        finite(&format!("{name}.x"), start)?;
        positive(&format!("{name}.length"), length, "m")?;
        bounded(&format!("{name}.depth"), depth)?;
        let k = 2.0 * std::f64::consts::PI / length;
        let f = |x: f64| {
            let t = k * (x - start);
            [0.5 * depth * (1.0 - t.cos()), 0.5 * depth * k * t.sin()]
        };
        Ok(Profile::hermite(start, start + length, PIECES_PER_WAVE, f))
    }

    /// The sinusoid r = amplitude sin(2 pi (x - start) / wavelength) on [start, end].
    pub fn sinusoid(
        name: &str,
        start: f64,
        end: f64,
        wavelength: f64,
        amplitude: f64,
    ) -> Result<Profile, GeometryError> {
        finite(&format!("{name}.start"), start)?;
        finite(&format!("{name}.end"), end)?;
        if end <= start {
            return refuse(format!(
                "{name}.end = {end} m: must be after {name}.start ({start} m)"
            ));
        }
        positive(&format!("{name}.wavelength"), wavelength, "m")?;
        bounded(&format!("{name}.amplitude"), amplitude)?;
        let waves = (end - start) / wavelength;
        // 64 pieces a wavelength: 1e3 wavelengths are 64,000 pieces, built in about 20 ms at
        // initialisation (1e5 took 2.2 s and 300 MB, 10.8 s summed with a dip).
        if waves > MAX_WAVES {
            return refuse(format!(
                "{name}: {waves:.3e} wavelengths from {name}.start to {name}.end: at most {MAX_WAVES} (a shorter stretch or a longer {name}.wavelength; longer stretches as a measured profile, geometry.file)"
            ));
        }
        let k = 2.0 * std::f64::consts::PI / wavelength;
        let f = |x: f64| {
            let t = k * (x - start);
            [amplitude * t.sin(), amplitude * k * t.cos()]
        };
        let pieces = ((waves * PIECES_PER_WAVE as f64).ceil() as usize).max(1);
        Ok(Profile::hermite(start, end, pieces, f))
    }

    /// A random profile (module docs): the TrackIrregularity companion's harmonics of
    /// `r.spectrum` from `r.seed` ([`RANDOM_HARMONICS`] over [lambda_min, lambda_max]), faded
    /// in over [start, start + T] and out over [end - T, end] by a raised cosine,
    /// T = min(lambda_max, end - start) / 4, held as cubic Hermite pieces,
    /// [`PIECES_PER_SHORTEST`] per shortest wavelength (value and slope exact at every
    /// breakpoint; the harmonics advanced from node to node by complex rotation).
    pub fn random(name: &str, r: &RandomProfile) -> Result<Profile, GeometryError> {
        use trackvehicle_spectra::{synthesize, Spectrum};
        let code = r.spectrum;
        let spectrum = (code.fract() == 0.0)
            .then(|| Spectrum::from_code(code as i32))
            .flatten();
        let Some(spectrum) = spectrum else {
            return refuse(format!(
                "{name}.spectrum = {code}: must be 1 to 6 (FRA class 1 to 6), 7 or 8 (German low, high disturbance), or 0 for none"
            ));
        };
        if !(r.seed.fract() == 0.0 && (0.0..=2147483647.0).contains(&r.seed)) {
            return refuse(format!(
                "{name}.seed = {}: must be a whole number from 0 to 2147483647",
                r.seed
            ));
        }
        finite(&format!("{name}.start"), r.start)?;
        finite(&format!("{name}.end"), r.end)?;
        if r.end <= r.start {
            return refuse(format!(
                "{name}.end = {} m: must be after {name}.start ({} m)",
                r.end, r.start
            ));
        }
        positive(&format!("{name}.lambda_min"), r.lambda_min, "m")?;
        if !(r.lambda_max.is_finite() && r.lambda_max > r.lambda_min) {
            return refuse(format!(
                "{name}.lambda_max = {} m: must be above {name}.lambda_min ({} m)",
                r.lambda_max, r.lambda_min
            ));
        }
        let span = r.end - r.start;
        let shortest = span / r.lambda_min;
        if shortest > MAX_SHORTEST {
            return refuse(format!(
                "{name}: {shortest:.3e} shortest wavelengths from {name}.start to {name}.end: at most {MAX_SHORTEST} (a shorter stretch or a longer {name}.lambda_min; longer stretches as a measured profile, geometry.file)"
            ));
        }
        let harmonics = synthesize(
            spectrum,
            r.lambda_min,
            r.lambda_max,
            RANDOM_HARMONICS,
            1.0,
            r.seed as u32 as u64,
        );
        let n = ((shortest * PIECES_PER_SHORTEST as f64).ceil() as usize).max(1);
        let h = span / n as f64;
        // sum_n A_n e^{i (Omega_n x_k + phi_n)} at the nodes x_k = start + k h, by rotation:
        // value the real part, slope the real part of i Omega_n times it.
        let mut value = vec![0.0; n + 1];
        let mut slope = vec![0.0; n + 1];
        for c in &harmonics {
            let step = C64::from_polar(1.0, c.omega * h);
            let mut z = C64::from_polar(c.amplitude, c.omega * r.start + c.phase);
            for k in 0..=n {
                if k % 256 == 0 {
                    // Re-seeded now and then: the rotation's rounding stays at 1e-14.
                    let x = r.start + k as f64 * h;
                    z = C64::from_polar(c.amplitude, c.omega * x + c.phase);
                }
                value[k] += z.re;
                slope[k] -= c.omega * z.im;
                z *= step;
            }
        }
        let fade = 0.25 * r.lambda_max.min(span);
        let window = |x: f64| -> [f64; 2] {
            let u = (x - r.start).min(r.end - x);
            if u >= fade {
                return [1.0, 0.0];
            }
            let sign = if x - r.start <= r.end - x { 1.0 } else { -1.0 };
            let a = std::f64::consts::PI / fade;
            [0.5 * (1.0 - (a * u).cos()), sign * 0.5 * a * (a * u).sin()]
        };
        let nodes: Vec<(f64, [f64; 2])> = (0..=n)
            .map(|k| {
                let x = if k == n {
                    r.end
                } else {
                    r.start + k as f64 * h
                };
                let [w, dw] = window(x);
                (x, [w * value[k], dw * value[k] + w * slope[k]])
            })
            .collect();
        for (x, [v, _]) in &nodes {
            if v.abs() > R_LIMIT {
                return refuse(format!(
                    "{name}: the profile reaches {v:.3e} m at x = {x} m: beyond +-{R_LIMIT} m"
                ));
            }
        }
        Ok(Profile::hermite_nodes(&nodes))
    }

    /// The dipped joint: two straight ramps of slope angle / 2 meeting at the joint, r =
    /// (angle / 2) (half_length - |x - joint|) within half_length of it (`angle` the total dip
    /// angle 2 alpha of the Jenkins formula [rad]; depth at the joint angle half_length / 2).
    pub fn dipped_joint(
        name: &str,
        joint: f64,
        angle: f64,
        half_length: f64,
    ) -> Result<Profile, GeometryError> {
        finite(&format!("{name}.x"), joint)?;
        positive(&format!("{name}.half_length"), half_length, "m")?;
        if !(angle.is_finite() && angle > 0.0 && angle <= 0.1) {
            return refuse(format!(
                "{name}.angle = {angle} rad: must be in (0, 0.1] (the total dip angle 2 alpha; 0.01 to 0.04 on real track)"
            ));
        }
        bounded(
            &format!("{name}.angle x {name}.half_length / 2 (the depth at the joint)"),
            0.5 * angle * half_length,
        )?;
        let a = 0.5 * angle;
        Ok(Profile {
            pieces: vec![
                Piece {
                    x0: joint - half_length,
                    x1: joint,
                    c: [0.0, a, 0.0, 0.0],
                },
                Piece {
                    x0: joint,
                    x1: joint + half_length,
                    c: [a * half_length, -a, 0.0, 0.0],
                },
            ],
        })
    }

    /// A measured profile: CSV with the header `x,r` (metres; x increasing, r positive for a
    /// dip), linear between samples, zero outside them (a sample at either end that is not
    /// zero is a step there).
    pub fn from_csv(text: &str) -> Result<Profile, GeometryError> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(k, l)| (k + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty());
        match lines.next() {
            Some((_, header)) if header.replace(' ', "") == "x,r" => {}
            Some((n, header)) => {
                return refuse(format!(
                    "line {n}: the header is \"{header}\": must be \"x,r\" (metres)"
                ))
            }
            None => {
                return refuse(
                    "the profile is empty: it needs the header x,r and two samples".into(),
                )
            }
        }
        let mut samples: Vec<(f64, f64)> = Vec::new();
        for (n, line) in lines {
            let mut fields = line.split(',').map(str::trim);
            let (Some(x), Some(r), None) = (fields.next(), fields.next(), fields.next()) else {
                return refuse(format!("line {n}: \"{line}\": must be two numbers, x,r"));
            };
            let parse = |name: &str, s: &str| -> Result<f64, GeometryError> {
                s.parse::<f64>().map_err(|_| GeometryError {
                    what: format!("line {n}: {name} = \"{s}\" is not a number"),
                })
            };
            let (x, r) = (parse("x", x)?, parse("r", r)?);
            // (The names formatted only for a refusal: a 1 km profile at 1 cm has 1e5 lines.)
            if !x.is_finite() {
                finite(&format!("line {n}: x"), x)?;
            }
            if !(r.is_finite() && r.abs() <= R_LIMIT) {
                bounded(&format!("line {n}: r"), r)?;
            }
            if let Some(&(last, _)) = samples.last() {
                if x <= last {
                    return refuse(format!(
                        "line {n}: x = {x} m: must be greater than the sample before ({last} m)"
                    ));
                }
            }
            samples.push((x, r));
        }
        if samples.len() < 2 {
            return refuse(format!(
                "the profile has {} sample(s): it needs at least two",
                samples.len()
            ));
        }
        let pieces = samples
            .windows(2)
            .map(|w| {
                let ((x0, r0), (x1, r1)) = (w[0], w[1]);
                Piece {
                    x0,
                    x1,
                    c: [r0, (r1 - r0) / (x1 - x0), 0.0, 0.0],
                }
            })
            .collect();
        Ok(Profile { pieces })
    }

    /// Cubic Hermite pieces of f = [r, dr/dx] on [a, b]: `n` equal pieces.
    pub(crate) fn hermite(a: f64, b: f64, n: usize, f: impl Fn(f64) -> [f64; 2]) -> Profile {
        let at = |k: usize| {
            if k == n {
                b
            } else {
                a + (b - a) * k as f64 / n as f64
            }
        };
        let nodes: Vec<(f64, [f64; 2])> = (0..=n).map(|k| (at(k), f(at(k)))).collect();
        Profile::hermite_nodes(&nodes)
    }

    /// The cubic Hermite interpolant through the nodes (x_k, [r, r']), x increasing.
    fn hermite_nodes(nodes: &[(f64, [f64; 2])]) -> Profile {
        let pieces = nodes
            .windows(2)
            .map(|w| {
                let ((x0, [y0, d0]), (x1, [y1, d1])) = (w[0], w[1]);
                let h = x1 - x0;
                let s = (y1 - y0) / h;
                Piece {
                    x0,
                    x1,
                    c: [
                        y0,
                        d0,
                        (3.0 * s - 2.0 * d0 - d1) / h,
                        (d0 + d1 - 2.0 * s) / (h * h),
                    ],
                }
            })
            .collect();
        Profile { pieces }
    }

    /// The sum of profiles, on the union of their breakpoints.
    pub fn sum(parts: &[Profile]) -> Profile {
        let mut cuts: Vec<f64> = parts
            .iter()
            .flat_map(|p| p.pieces.iter().flat_map(|q| [q.x0, q.x1]))
            .collect();
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        let mut pieces = Vec::new();
        for w in cuts.windows(2) {
            let (x0, x1) = (w[0], w[1]);
            let mid = 0.5 * (x0 + x1);
            let mut c = [0.0; 4];
            let mut any = false;
            for p in parts {
                if let Some(q) = p.piece_at(mid) {
                    for (s, t) in c.iter_mut().zip(q.about(x0 - q.x0)) {
                        *s += t;
                    }
                    any = true;
                }
            }
            if any {
                pieces.push(Piece { x0, x1, c });
            }
        }
        Profile { pieces }
    }

    /// The piece holding x (x0 <= x < x1), if any.
    fn piece_at(&self, x: f64) -> Option<&Piece> {
        let k = self.pieces.partition_point(|p| p.x0 <= x);
        let p = self.pieces.get(k.checked_sub(1)?)?;
        (x < p.x1).then_some(p)
    }

    /// r(x) and dr/dx (from the right at a breakpoint; zero outside the pieces).
    pub fn value(&self, x: f64) -> [f64; 2] {
        self.piece_at(x).map_or([0.0, 0.0], |p| p.value(x))
    }

    /// The first breakpoint after x (a piece's start or end), if any.
    pub fn next_breakpoint(&self, x: f64) -> Option<f64> {
        let k = self.pieces.partition_point(|p| p.x1 <= x);
        let p = self.pieces.get(k)?;
        Some(if p.x0 > x { p.x0 } else { p.x1 })
    }

    /// The cubic of the piece holding `inside`, expanded about x: r(x + xi) = sum_n c[n] xi^n
    /// (`inside` a point of the stretch that starts at x, so that a stretch starting at a
    /// breakpoint takes the piece after it whatever the rounding of x).
    pub fn local(&self, x: f64, inside: f64) -> [f64; 4] {
        self.piece_at(inside)
            .map_or([0.0; 4], |p| p.about(x - p.x0))
    }
}

/// The built-in features as parameters (the FMU's `geometry.*`, docs/track.md): each absent
/// while its depth, angle or amplitude is zero. Positions in the frame of the `contact1.x`
/// output (x = X_j + v t of wheel j).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Features {
    /// Cosine dip: start [m], length [m], depth [m].
    pub dip_x: f64,
    pub dip_length: f64,
    pub dip_depth: f64,
    /// Dipped joint: position [m], total dip angle 2 alpha [rad], length of each ramp [m].
    pub joint_x: f64,
    pub joint_angle: f64,
    pub joint_half_length: f64,
    /// Sinusoid: start and end [m], wavelength [m], amplitude [m].
    pub sine_start: f64,
    pub sine_end: f64,
    pub sine_wavelength: f64,
    pub sine_amplitude: f64,
    /// Random profile: the spectrum's code (0 none, 1 to 6 FRA class 1 to 6, 7 and 8 German
    /// low and high disturbance), the seed, start and end [m], shortest and longest
    /// wavelength [m].
    pub random_spectrum: f64,
    pub random_seed: f64,
    pub random_start: f64,
    pub random_end: f64,
    pub random_lambda_min: f64,
    pub random_lambda_max: f64,
}

impl Default for Features {
    fn default() -> Self {
        Features {
            dip_x: 20.0,
            dip_length: 1.0,
            dip_depth: 0.0,
            joint_x: 20.0,
            joint_angle: 0.0,
            joint_half_length: 0.5,
            sine_start: 20.0,
            sine_end: 120.0,
            sine_wavelength: 10.0,
            sine_amplitude: 0.0,
            random_spectrum: 0.0,
            random_seed: 1.0,
            random_start: 20.0,
            random_end: 1020.0,
            random_lambda_min: 1.0,
            random_lambda_max: 120.0,
        }
    }
}

impl Features {
    /// Whether every feature is absent.
    pub fn is_flat(&self) -> bool {
        self.dip_depth == 0.0
            && self.joint_angle == 0.0
            && self.sine_amplitude == 0.0
            && self.random_spectrum == 0.0
    }

    /// The sum of the features present, each parameter within its range in [`PARAMETERS`].
    pub fn profile(&self) -> Result<Profile, ModelError> {
        let invalid = |e: GeometryError| ModelError::InvalidGeometry { reason: e.what };
        // Every parameter within its documented range (the table's), used or not.
        for p in &PARAMETERS {
            let x = (p.get)(self);
            let (lo, hi) = p.range;
            if !(x.is_finite() && (lo..=hi).contains(&x)) {
                return Err(ModelError::InvalidParameter {
                    name: p.name,
                    value: x,
                    allowed: format!("{} to {} [{}]", short(lo), short(hi), p.unit),
                });
            }
        }
        let mut parts = Vec::new();
        if self.dip_depth != 0.0 {
            parts.push(
                Profile::cosine_dip("geometry.dip", self.dip_x, self.dip_length, self.dip_depth)
                    .map_err(invalid)?,
            );
        }
        if self.joint_angle != 0.0 {
            parts.push(
                Profile::dipped_joint(
                    "geometry.joint",
                    self.joint_x,
                    self.joint_angle,
                    self.joint_half_length,
                )
                .map_err(invalid)?,
            );
        }
        if self.sine_amplitude != 0.0 {
            parts.push(
                Profile::sinusoid(
                    "geometry.sine",
                    self.sine_start,
                    self.sine_end,
                    self.sine_wavelength,
                    self.sine_amplitude,
                )
                .map_err(invalid)?,
            );
        }
        if self.random_spectrum != 0.0 {
            parts.push(
                Profile::random(
                    "geometry.random",
                    &RandomProfile {
                        spectrum: self.random_spectrum,
                        seed: self.random_seed,
                        start: self.random_start,
                        end: self.random_end,
                        lambda_min: self.random_lambda_min,
                        lambda_max: self.random_lambda_max,
                    },
                )
                .map_err(invalid)?,
            );
        }
        Ok(match parts.len() {
            0 => Profile::flat(),
            1 => parts.remove(0),
            _ => Profile::sum(&parts),
        })
    }
}

/// The description of the FMUs' String parameter `geometry.file`.
pub const GEOMETRY_FILE_DESCRIPTION: &str = "a measured track profile under the wheels: CSV with the header x,r (metres, r positive for a dip, x the track coordinate of contact1.x, linear between samples, zero outside), an absolute path or one relative to the FMU's resources folder (then to the working directory); empty: none (docs/track.md)";

/// Where the FMUs look for `geometry.file`: an absolute path as it is; a relative one in the
/// FMU's resources folder if the file is there, else from the working directory.
pub fn resolve_file(name: &str, resources: Option<&std::path::Path>) -> std::path::PathBuf {
    let given = std::path::Path::new(name.trim());
    match resources {
        Some(dir) if given.is_relative() && dir.join(given).is_file() => dir.join(given),
        _ => given.to_path_buf(),
    }
}

/// `features` plus the measured profile of `geometry.file` = `name` read from `path` (see
/// [`resolve_file`]); `features` alone for an empty name. The error names the parameter, the
/// path and the reason.
pub fn with_measured(
    features: Profile,
    name: &str,
    path: &std::path::Path,
) -> Result<Profile, ModelError> {
    let name = name.trim();
    if name.is_empty() {
        return Ok(features);
    }
    let invalid = |reason: String| ModelError::InvalidGeometry {
        reason: format!("geometry.file = \"{name}\" ({}): {reason}", path.display()),
    };
    let text = std::fs::read_to_string(path).map_err(|e| invalid(e.to_string()))?;
    let measured = Profile::from_csv(&text).map_err(|e| invalid(e.what))?;
    Ok(if features.is_flat() {
        measured
    } else {
        Profile::sum(&[features, measured])
    })
}

/// One parameter of [`Features`] as the FMUs describe it (TrackVehicle.fmu and the exported
/// vehicles share this table).
#[derive(Debug, Clone, Copy)]
pub struct FeatureParameter {
    pub name: &'static str,
    pub unit: &'static str,
    pub display_unit: Option<&'static str>,
    pub description: &'static str,
    /// The documented range [min, max] (the exported FMUs' `min` and `max`); a depth, angle
    /// or amplitude of 0 leaves its feature out.
    pub range: (f64, f64),
    pub get: fn(&Features) -> f64,
    pub set: fn(&mut Features, f64),
}

/// The `geometry.*` parameters, in table order.
pub const PARAMETERS: [FeatureParameter; 16] = [
    FeatureParameter {
        name: "geometry.dip.x",
        unit: "m",
        display_unit: None,
        description: "start of a cosine dip r = depth (1 - cos(2 pi (x - geometry.dip.x) / length)) / 2 in the track coordinate of contact1.x (x = wheel position + v t), -1e6 to 1e6 m (docs/track.md)",
        range: (-1e6, 1e6),
        get: |f| f.dip_x,
        set: |f, x| f.dip_x = x,
    },
    FeatureParameter {
        name: "geometry.dip.length",
        unit: "m",
        display_unit: None,
        description: "length of the cosine dip, 1e-3 to 1e3 m",
        range: (1e-3, 1e3),
        get: |f| f.dip_length,
        set: |f, x| f.dip_length = x,
    },
    FeatureParameter {
        name: "geometry.dip.depth",
        unit: "m",
        display_unit: Some("mm"),
        description: "depth of the cosine dip (positive down, like irregularity1.r), within +-0.1 m; 0: no dip",
        range: (-R_LIMIT, R_LIMIT),
        get: |f| f.dip_depth,
        set: |f, x| f.dip_depth = x,
    },
    FeatureParameter {
        name: "geometry.joint.x",
        unit: "m",
        display_unit: None,
        description: "position of a dipped joint (two straight ramps meeting at the joint) in the track coordinate of contact1.x, -1e6 to 1e6 m",
        range: (-1e6, 1e6),
        get: |f| f.joint_x,
        set: |f, x| f.joint_x = x,
    },
    FeatureParameter {
        name: "geometry.joint.angle",
        unit: "rad",
        display_unit: None,
        description: "total dip angle 2 alpha of the dipped joint (each ramp's slope alpha), 0 to 0.1 rad; 0: no joint",
        range: (0.0, 0.1),
        get: |f| f.joint_angle,
        set: |f, x| f.joint_angle = x,
    },
    FeatureParameter {
        name: "geometry.joint.half_length",
        unit: "m",
        display_unit: None,
        description: "length of each ramp of the dipped joint, 1e-3 to 1e3 m (depth at the joint: angle x half_length / 2)",
        range: (1e-3, 1e3),
        get: |f| f.joint_half_length,
        set: |f, x| f.joint_half_length = x,
    },
    FeatureParameter {
        name: "geometry.sine.start",
        unit: "m",
        display_unit: None,
        description: "start of a sinusoid r = amplitude sin(2 pi (x - start) / wavelength), track coordinate of contact1.x, -1e6 to 1e6 m",
        range: (-1e6, 1e6),
        get: |f| f.sine_start,
        set: |f, x| f.sine_start = x,
    },
    FeatureParameter {
        name: "geometry.sine.end",
        unit: "m",
        display_unit: None,
        description: "end of the sinusoid, -1e6 to 1e6 m (after its start, at most 1000 wavelengths)",
        range: (-1e6, 1e6),
        get: |f| f.sine_end,
        set: |f, x| f.sine_end = x,
    },
    FeatureParameter {
        name: "geometry.sine.wavelength",
        unit: "m",
        display_unit: None,
        description: "wavelength of the sinusoid, 1e-3 to 1e4 m",
        range: (1e-3, 1e4),
        get: |f| f.sine_wavelength,
        set: |f, x| f.sine_wavelength = x,
    },
    FeatureParameter {
        name: "geometry.sine.amplitude",
        unit: "m",
        display_unit: Some("mm"),
        description: "amplitude of the sinusoid, within +-0.1 m; 0: no sinusoid",
        range: (-R_LIMIT, R_LIMIT),
        get: |f| f.sine_amplitude,
        set: |f, x| f.sine_amplitude = x,
    },
    FeatureParameter {
        name: "geometry.random.spectrum",
        unit: "1",
        display_unit: None,
        description: "a random profile from a spectrum of vertical track irregularity: 0 none, 1 to 6 FRA class 1 (worst) to 6, 7 German low disturbance, 8 German high disturbance (the TrackIrregularity companion's spectra and synthesis: the same seed, the same harmonics; docs/track.md)",
        range: (0.0, 8.0),
        get: |f| f.random_spectrum,
        set: |f, x| f.random_spectrum = x,
    },
    FeatureParameter {
        name: "geometry.random.seed",
        unit: "1",
        display_unit: None,
        description: "seed of the random profile's frequencies and phases, 0 to 2147483647 (the same seed, the same profile)",
        range: (0.0, 2147483647.0),
        get: |f| f.random_seed,
        set: |f, x| f.random_seed = x,
    },
    FeatureParameter {
        name: "geometry.random.start",
        unit: "m",
        display_unit: None,
        description: "start of the random profile in the track coordinate of contact1.x, -1e6 to 1e6 m (faded in and out by a raised cosine over a quarter of its longest wavelength, at most a quarter of the stretch)",
        range: (-1e6, 1e6),
        get: |f| f.random_start,
        set: |f, x| f.random_start = x,
    },
    FeatureParameter {
        name: "geometry.random.end",
        unit: "m",
        display_unit: None,
        description: "end of the random profile, -1e6 to 1e6 m (after its start, at most 1e4 shortest wavelengths)",
        range: (-1e6, 1e6),
        get: |f| f.random_end,
        set: |f, x| f.random_end = x,
    },
    FeatureParameter {
        name: "geometry.random.lambda_min",
        unit: "m",
        display_unit: None,
        description: "shortest wavelength of the random profile, 0.1 to 1e3 m",
        range: (0.1, 1e3),
        get: |f| f.random_lambda_min,
        set: |f, x| f.random_lambda_min = x,
    },
    FeatureParameter {
        name: "geometry.random.lambda_max",
        unit: "m",
        display_unit: None,
        description: "longest wavelength of the random profile, 1 to 1e4 m (above lambda_min)",
        range: (1.0, 1e4),
        get: |f| f.random_lambda_max,
        set: |f, x| f.random_lambda_max = x,
    },
];

/// Whether `PARAMETERS[k]` takes whole numbers (the FMUs' Integer parameters).
pub fn is_whole(k: usize) -> bool {
    matches!(
        PARAMETERS[k].name,
        "geometry.random.spectrum" | "geometry.random.seed"
    )
}

/// The random profile's settings ([`Features`]' `random_*`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RandomProfile {
    pub spectrum: f64,
    pub seed: f64,
    pub start: f64,
    pub end: f64,
    pub lambda_min: f64,
    pub lambda_max: f64,
}

/// Harmonics of the built-in random profile (the TrackIrregularity companion's default).
pub const RANDOM_HARMONICS: usize = 1000;
/// Hermite pieces per shortest wavelength of the random profile.
pub const PIECES_PER_SHORTEST: usize = 16;
/// The most shortest wavelengths a random profile may span.
pub const MAX_SHORTEST: f64 = 1e4;

/// What the wheels see of a profile: each wheel at x_j(t) = X_j + v t (the `contactN.x`
/// output's frame), its irregularity an input of the forced response.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WheelPath {
    pub profile: Profile,
    /// X_j of each wheel (front first) [m].
    pub wheel_x: Vec<f64>,
    /// The forced response's input of each wheel's irregularity.
    pub input: Vec<usize>,
    /// Speed [m/s].
    pub v: f64,
    /// Each wheel's defect (a flat, an out-of-roundness) in its rolled distance v t: as many as
    /// wheels, or empty for none.
    pub defects: Vec<Option<WheelDefect>>,
}

impl WheelPath {
    /// Wheel j's defect, if it has one.
    fn defect(&self, j: usize) -> Option<&WheelDefect> {
        self.defects.get(j).and_then(Option::as_ref)
    }

    /// Wheel j's r and dr/dt at time t: the track's under it plus its own defect's.
    pub fn at(&self, j: usize, t: f64) -> [f64; 2] {
        let [mut r, mut slope] = self.profile.value(self.wheel_x[j] + self.v * t);
        if let Some(d) = self.defect(j) {
            let [a, b] = d.value(self.v * t);
            r += a;
            slope += b;
        }
        [r, self.v * slope]
    }

    /// The times in (t, t + h) at which a wheel crosses a breakpoint of the track's profile or
    /// of its own defect, sorted, without duplicates closer than 1e-12 h (a cut shorter than
    /// that would be rounding).
    pub fn cuts(&self, t: f64, h: f64) -> Vec<f64> {
        let mut out = Vec::new();
        if self.v <= 0.0 {
            return out;
        }
        let end = t + h;
        if !self.profile.is_flat() {
            for &x in &self.wheel_x {
                let mut at = x + self.v * t;
                while let Some(b) = self.profile.next_breakpoint(at) {
                    let tb = (b - x) / self.v;
                    if tb >= end {
                        break;
                    }
                    if tb > t {
                        out.push(tb);
                    }
                    at = b;
                }
            }
        }
        let mut rolled = Vec::new();
        for d in self.defects.iter().flatten() {
            d.crossings(self.v * t, self.v * end, &mut rolled);
        }
        out.extend(rolled.iter().map(|s| s / self.v));
        out.sort_by(f64::total_cmp);
        out.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * h);
        out.retain(|c| *c - t > 1e-12 * h && end - *c > 1e-12 * h);
        out
    }

    /// Each input's cubic in time over [t, t + h) (a stretch between cuts): the wheels'
    /// irregularity, zero for every other input.
    pub fn cubics(&self, t: f64, h: f64, inputs: usize) -> Vec<[f64; 4]> {
        let mut c = vec![[0.0; 4]; inputs];
        let v = self.v;
        for (j, &x) in self.wheel_x.iter().enumerate() {
            let mut l = self.profile.local(x + v * t, x + v * (t + 0.5 * h));
            if let Some(d) = self.defect(j) {
                let own = d.local(v * t, v * (t + 0.5 * h));
                for (a, b) in l.iter_mut().zip(own) {
                    *a += b;
                }
            }
            let k = self.input[j];
            for (n, (s, a)) in c[k].iter_mut().zip(l).enumerate() {
                *s += a * v.powi(n as i32);
            }
        }
        c
    }

    /// Whether any wheel is on a piece of the profile or of its defect during [t, t + h].
    pub fn active(&self, t: f64, h: f64) -> bool {
        let (s0, s1) = (self.v * t, self.v * (t + h));
        if self.defects.iter().flatten().any(|d| d.touches(s0, s1)) {
            return true;
        }
        let Some((first, last)) = self.profile.pieces.first().zip(self.profile.pieces.last())
        else {
            return false;
        };
        self.wheel_x
            .iter()
            .any(|&x| x + s1 >= first.x0 && x + s0 < last.x1)
    }

    /// Whether the path has nothing under any wheel, ever.
    pub fn is_flat(&self) -> bool {
        self.profile.is_flat() && self.defects.iter().all(Option::is_none)
    }
}

impl WheelPath {
    /// Steps the forced response from t to t + h through every cut: each input the profile's
    /// cubic under its wheel plus the external input, linear over the step (u + u_dot tau
    /// from t). Exact for the profile whatever h. The state is unchanged where a stretch
    /// would leave the floating-point range (the error names the mode).
    pub fn step<U: InputVector>(
        &self,
        model: &ForcedModel,
        s: &mut ForcedState,
        external: &Inputs<U>,
        t: f64,
        h: f64,
    ) -> Result<(), ModelError> {
        let mut cuts = self.cuts(t, h);
        cuts.insert(0, t);
        cuts.push(t + h);
        let (u, u_dot) = (external.u.as_ref(), external.u_dot.as_ref());
        let mut next = s.clone();
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            let mut c = self.cubics(a, b - a, model.inputs());
            for (i, ci) in c.iter_mut().enumerate() {
                ci[0] += u[i] + u_dot[i] * (a - t);
                ci[1] += u_dot[i];
            }
            model.step_cubic(&mut next, &c, b - a)?;
        }
        // Each wheel's out-of-roundness over the whole step, in closed form.
        for (j, d) in self.defects.iter().enumerate() {
            if let Some(hm) = d.as_ref().and_then(|d| d.harmonic) {
                let omega = hm.wavenumber * self.v;
                let at_start = hm.wavenumber * self.v * t + hm.phase;
                let amp = C64::from_polar(hm.amplitude, at_start);
                model.step_harmonic(&mut next, self.input[j], amp, omega, h)?;
            }
        }
        *s = next;
        Ok(())
    }

    /// The inputs the outputs see at time t: `external` (its values and rates at t) plus the
    /// profile's value and rate under each wheel.
    pub fn inputs_at<U: InputVector + Clone>(&self, external: &Inputs<U>, t: f64) -> Inputs<U> {
        let mut out = external.clone();
        for j in 0..self.wheel_x.len() {
            let [r, r_dot] = self.at(j, t);
            out.u.as_mut()[self.input[j]] += r;
            out.u_dot.as_mut()[self.input[j]] += r_dot;
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_dip_is_its_cosine_to_the_stated_bound() {
        let p = Profile::cosine_dip("dip", 3.0, 1.0, 1e-3).unwrap();
        let mut worst = 0.0f64;
        for k in 0..=10_000 {
            let x = 2.9 + 1.2 * k as f64 / 10_000.0;
            let exact = if (3.0..=4.0).contains(&x) {
                0.5e-3 * (1.0 - (2.0 * std::f64::consts::PI * (x - 3.0)).cos())
            } else {
                0.0
            };
            worst = worst.max((p.value(x)[0] - exact).abs());
        }
        let bound = 1e-3 * 0.5 * (2.0 * std::f64::consts::PI / 64.0f64).powi(4) / 384.0;
        assert!(worst < bound && worst > 0.0, "{worst} against {bound}");
    }

    #[test]
    fn features_add_and_a_wheel_sees_the_sum_as_cubics_in_time() {
        let dip = Profile::cosine_dip("dip", 0.0, 2.0, 1e-3).unwrap();
        let joint = Profile::dipped_joint("joint", 1.3, 0.02, 0.5).unwrap();
        let both = Profile::sum(&[dip.clone(), joint.clone()]);
        for k in 0..500 {
            let x = -0.5 + 3.0 * k as f64 / 500.0;
            let expect = dip.value(x)[0] + joint.value(x)[0];
            assert!((both.value(x)[0] - expect).abs() < 1e-15, "at {x}");
        }
        let path = WheelPath {
            profile: both.clone(),
            wheel_x: vec![0.4, -1.0],
            input: vec![1, 0],
            v: 20.0,
            ..Default::default()
        };
        let (t, h) = (0.0, 0.2);
        let mut cuts = path.cuts(t, h);
        cuts.insert(0, t);
        cuts.push(t + h);
        for w in cuts.windows(2) {
            let c = path.cubics(w[0], w[1] - w[0], 3);
            for f in [0.1, 0.5, 0.9] {
                let tau = f * (w[1] - w[0]);
                for (j, k) in [(0, 1), (1, 0)] {
                    let poly = c[k][0] + tau * (c[k][1] + tau * (c[k][2] + tau * c[k][3]));
                    let direct = path.at(j, w[0] + tau)[0];
                    assert!(
                        (poly - direct).abs() < 1e-15,
                        "{poly} against {direct}, wheel {j} window {w:?} tau {tau} x {}",
                        path.wheel_x[j] + path.v * (w[0] + tau)
                    );
                }
                assert_eq!(c[2], [0.0; 4]);
            }
        }
    }

    #[test]
    fn a_feature_is_refused_with_its_parameter_value_and_range() {
        let mut f = Features {
            dip_depth: 1e-3,
            dip_length: -1.0,
            ..Default::default()
        };
        let e = f.profile().unwrap_err().to_string();
        assert!(
            e.contains("geometry.dip.length = -1") && e.contains("1e-3 to 1e3 [m]"),
            "{e}"
        );
        f.dip_length = 1.0;
        f.joint_angle = 0.5;
        let e = f.profile().unwrap_err().to_string();
        assert!(
            e.contains("geometry.joint.angle = 0.5") && e.contains("0 to 0.1 [rad]"),
            "{e}"
        );
        // Refused by its range even where its feature is absent (depth 0).
        let absent = Features {
            dip_length: 0.0,
            ..Default::default()
        };
        assert!(absent.profile().is_err());
        f.joint_angle = 0.0;
        f.sine_amplitude = 1e-3;
        f.sine_end = 0.0;
        let e = f.profile().unwrap_err().to_string();
        assert!(
            e.contains("geometry.sine.end = 0 m") && e.contains("after"),
            "{e}"
        );
        // At most MAX_WAVES wavelengths (64 pieces each): 1000 of 10 m accepted, 1001 refused.
        f.sine_start = 0.0;
        f.sine_wavelength = 10.0;
        f.sine_end = 1e4;
        assert!(f.profile().unwrap().pieces().len() >= 64_000);
        f.sine_end = 1.001e4;
        let e = f.profile().unwrap_err().to_string();
        assert!(
            e.contains("at most 1000") && e.contains("geometry.file"),
            "{e}"
        );
        f.sine_start = 20.0;
        f.sine_end = f64::NAN;
        let e = f.profile().unwrap_err().to_string();
        assert!(e.contains("geometry.sine.end") && e.contains("1e6"), "{e}");
        assert!(Features::default().is_flat() && Features::default().profile().unwrap().is_flat());
    }

    #[test]
    fn a_measured_profile_is_refused_with_its_line() {
        let e = Profile::from_csv("x,r\n0,0\n1,0.001\n0.5,0\n").unwrap_err();
        assert!(
            e.what.contains("line 4") && e.what.contains("greater"),
            "{e}"
        );
        let e = Profile::from_csv("x,z\n0,0\n").unwrap_err();
        assert!(e.what.contains("header"), "{e}");
        let e = Profile::from_csv("x,r\n0,abc\n1,0\n").unwrap_err();
        assert!(e.what.contains("line 2") && e.what.contains("abc"), "{e}");
        let e = Profile::from_csv("x,r\n0,1\n1,0\n").unwrap_err();
        assert!(e.what.contains("0.1 m"), "{e}");
        let p = Profile::from_csv("x,r\n0,0\n1,0.001\n3,0\n").unwrap();
        assert_eq!(p.value(0.5), [0.0005, 0.001]);
        assert_eq!(p.value(2.0), [0.0005, -0.0005]);
        assert_eq!(p.value(3.5), [0.0, 0.0]);
    }
}
