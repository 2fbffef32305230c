//! TrackIrregularity.fmu: the vertical rail-surface irregularity under the two wheels of
//! TrackVehicle, from the track positions of the contact points.
//!
//! Inputs `contact1.x`, `contact2.x` [m] (TrackVehicle's outputs of the same names); outputs
//! `irregularity<i>.r` [m], positive DOWNWARD (a dip), and `irregularity<i>.r_dot` [m/s]. The
//! profile ([`profile`]) is chosen by `profile.kind`; the random one samples a track spectrum
//! ([`spectra`]).
//!
//! **Rates.** r_dot_i = r'(x_i) x_dot_i, where x_dot_i is
//! 1. the input derivative the master set with fmi2SetRealInputDerivatives at the current
//!    communication point, if it did; after a step that began with such derivatives, the
//!    derivative carried over the step (x' + x'' h), and the input itself is extrapolated over
//!    the step, x + x' h + x'' h^2 / 2 (canInterpolateInputs);
//! 2. otherwise the finite difference of the contact position between the last two
//!    communication points at which the master set it: (x_now - x_before) / (t_now -
//!    t_before), i.e. over the last communication step whether the master sets the inputs
//!    before or after fmi2DoStep;
//! 3. 0 before the input has been set at two different times.
//!
//! fmi2GetRealOutputDerivatives gives d/dt and d^2/dt^2 of every output from the profile's
//! derivatives and these rates (x_ddot is the second input derivative if set, else 0).

pub mod contact;
pub mod profile;
pub use trackvehicle_spectra as spectra;
pub mod variables;

use contact::Contact;
use profile::{Jet, Profile};
use spectra::Spectrum;
use variables::{Access, ROWS, UNITS};

use trackvehicle_fmi2::fmu::{
    Clock, DocsInfo, FmiState, FmuError, FmuModel, LogSink, ModelInfo, Status, Table, Value,
};

/// The parameters of the profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// profile.kind: 0 none, 1 cosine dip, 2 dipped joint, 3 sinusoid, 4 random. Default 1.
    pub kind: i32,
    /// Start of the dip or joint, phase origin of the sinusoid [m]. Finite. Default 20 (the
    /// leading wheel of TrackVehicle, at 4.5 m at t = 0 and 30 m/s, reaches it at 0.52 s).
    pub x0: f64,
    /// Length of the dip or joint [m]. > 0. Default 5.
    pub length: f64,
    /// Depth of the dip or joint [m] (negative: a hump). Finite. Default 1e-3.
    pub depth: f64,
    /// Sinusoid amplitude [m]. Finite. Default 1e-3.
    pub amplitude: f64,
    /// Sinusoid wavelength [m]. > 0. Default 20.
    pub wavelength: f64,
    /// random.spectrum: 1 to 6 FRA class 1 to 6, 7 German low, 8 German high disturbance.
    /// Default 7.
    pub spectrum: i32,
    /// Shortest wavelength of the random profile [m]. > 0. Default 1.
    pub lambda_min: f64,
    /// Longest wavelength of the random profile [m]. > lambda_min. Default 120.
    pub lambda_max: f64,
    /// Number of harmonics. 1 to 100 000. Default 1000.
    pub harmonics: i32,
    /// Seed of the phases and frequencies. Any. Default 1.
    pub seed: i32,
    /// Factor on the spectral density. >= 0. Default 1 (2 for a two-sided reading).
    pub scale: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            kind: 1,
            x0: 20.0,
            length: 5.0,
            depth: 1e-3,
            amplitude: 1e-3,
            wavelength: 20.0,
            spectrum: 7,
            lambda_min: 1.0,
            lambda_max: 120.0,
            harmonics: 1000,
            seed: 1,
            scale: 1.0,
        }
    }
}

fn invalid(name: &'static str, value: impl std::fmt::Display, allowed: &str) -> FmuError {
    FmuError::InvalidParameter {
        name,
        value: value.to_string(),
        allowed: allowed.into(),
    }
}

/// The largest magnitude of a contact position [m], its rate [m/s] and its second rate
/// [m/s2]: far beyond any run (TrackVehicle's x = v t stays below 1e3 m/s x 1e5 s), small
/// enough that r and its rates stay finite with every parameter in its range (tested).
pub const POSITION_LIMIT: f64 = 1e9;
pub const RATE_LIMITS: [f64; 2] = [1e4, 1e6];

impl Params {
    /// The documented range [lo, hi] of Real parameter `name` [m, or 1 for random.scale]
    /// (docs/companions.md): a dip as deep as TrackVehicle's input limit (0.1 m), lengths
    /// from a 1 mm defect to 10 km; random.lambda_max also above random.lambda_min.
    pub fn range(name: &str) -> (f64, f64) {
        match name {
            "profile.x0" => (-1e6, 1e6),
            "profile.depth" | "sinusoid.amplitude" => (-0.1, 0.1),
            "random.lambda_max" => (1e-3, 1e5),
            "random.scale" => (0.0, 100.0),
            // profile.length, sinusoid.wavelength, random.lambda_min
            _ => (1e-3, 1e4),
        }
    }

    /// Whether Real parameter `name` may be `x`, or the error naming its range.
    pub fn check(name: &'static str, x: f64) -> Result<(), FmuError> {
        let (lo, hi) = Self::range(name);
        if (lo..=hi).contains(&x) {
            Ok(())
        } else {
            let unit = if name == "random.scale" { "" } else { " [m]" };
            Err(invalid(name, x, &format!("{lo:e} to {hi:e}{unit}")))
        }
    }

    /// The profile of these parameters; the parameters of the chosen kind are checked.
    pub fn profile(&self) -> Result<Profile, FmuError> {
        let positive = |name, x: f64| {
            if x > 0.0 {
                Ok(x)
            } else {
                Err(invalid(name, x, "a finite number > 0 [m]"))
            }
        };
        Ok(match self.kind {
            0 => Profile::None,
            1 | 2 => {
                let length = positive("profile.length", self.length)?;
                let (x0, depth) = (self.x0, self.depth);
                if self.kind == 1 {
                    Profile::CosineDip { x0, length, depth }
                } else {
                    Profile::DippedJoint { x0, length, depth }
                }
            }
            3 => Profile::Sinusoid {
                x0: self.x0,
                amplitude: self.amplitude,
                wavelength: positive("sinusoid.wavelength", self.wavelength)?,
            },
            4 => {
                let spectrum = Spectrum::from_code(self.spectrum).ok_or_else(|| {
                    invalid(
                        "random.spectrum",
                        self.spectrum,
                        "1 to 6 (FRA class 1 to 6), 7 (German low disturbance) or 8 (German high disturbance)",
                    )
                })?;
                let lambda_min = positive("random.lambda_min", self.lambda_min)?;
                if self.lambda_max <= lambda_min {
                    return Err(invalid(
                        "random.lambda_max",
                        self.lambda_max,
                        &format!("a finite number > random.lambda_min = {lambda_min} [m]"),
                    ));
                }
                if !(1..=100_000).contains(&self.harmonics) {
                    return Err(invalid("random.harmonics", self.harmonics, "1 to 100000"));
                }
                if self.scale < 0.0 {
                    return Err(invalid("random.scale", self.scale, "a finite number >= 0"));
                }
                Profile::Random(spectra::synthesize(
                    spectrum,
                    lambda_min,
                    self.lambda_max,
                    self.harmonics as usize,
                    self.scale,
                    self.seed as u32 as u64,
                ))
            }
            k => {
                return Err(invalid(
                    "profile.kind",
                    k,
                    "0 (none), 1 (cosine dip), 2 (dipped joint), 3 (sinusoid) or 4 (random)",
                ))
            }
        })
    }

    fn describe(&self, profile: &Profile) -> String {
        match profile {
            Profile::None => "profile: none (level rail)".into(),
            Profile::CosineDip { x0, length, depth } => format!(
                "profile: cosine dip of depth {depth} m over [{x0}, {}] m",
                x0 + length
            ),
            Profile::DippedJoint { x0, length, depth } => format!(
                "profile: dipped joint of depth {depth} m at x = {} m, over [{x0}, {}] m",
                x0 + 0.5 * length,
                x0 + length
            ),
            Profile::Sinusoid {
                amplitude,
                wavelength,
                ..
            } => format!("profile: sinusoid of amplitude {amplitude} m, wavelength {wavelength} m"),
            Profile::Random(h) => {
                let s = Spectrum::from_code(self.spectrum).map_or_else(String::new, |s| s.name());
                format!(
                    "profile: random, {s}, {} harmonics over wavelengths {} to {} m, seed {}, rms {:.4e} m",
                    h.len(),
                    self.lambda_min,
                    self.lambda_max,
                    self.seed,
                    profile.rms()
                )
            }
        }
    }
}

/// The start values of the inputs: TrackVehicle's contact positions at t = 0 (l1 = l2 = 4.5 m).
const START: [f64; 2] = [4.5, -4.5];

/// The FMU's model.
pub struct TrackIrregularity {
    params: Params,
    /// The profile and the parameters it was built from.
    built: Option<(Params, Profile)>,
    clock: Clock,
    contacts: [Contact; 2],
}

/// logModel: the profile at initialisation.
const LOG_MODEL: usize = 3;

impl TrackIrregularity {
    /// The profile of the current parameters (built when they changed).
    fn profile(&mut self) -> Result<&Profile, FmuError> {
        if self.built.as_ref().map(|b| b.0) != Some(self.params) {
            self.built = None;
            let p = self.params.profile()?;
            self.built = Some((self.params, p));
        }
        match &self.built {
            Some((_, p)) => Ok(p),
            None => Err(FmuError::Model("the profile is not built".into())),
        }
    }

    /// r and its x-derivatives under wheel i, and x', x'' of its contact point.
    fn wheel(&self, profile: &Profile, i: usize) -> (Jet, [f64; 2]) {
        let c = &self.contacts[i];
        let rates = c.rates(self.clock.elapsed());
        (profile.jet_toward(c.x, rates[0]), rates)
    }

    fn needs_profile(rows: &[Access]) -> bool {
        rows.iter()
            .any(|a| matches!(a, Access::R(_) | Access::RDot(_) | Access::Rms))
    }
}

fn wrong_type() -> FmuError {
    FmuError::Model("a row was read as a type it is not".into())
}

/// The start values (fmi2Instantiate and fmi2Reset).
impl Default for TrackIrregularity {
    fn default() -> TrackIrregularity {
        TrackIrregularity {
            params: Params::default(),
            built: None,
            clock: Clock::default(),
            contacts: [Contact::new(START[0]), Contact::new(START[1])],
        }
    }
}

impl FmuModel for TrackIrregularity {
    type Access = Access;
    type Saved = (Clock, [Contact; 2]);

    const INFO: ModelInfo = ModelInfo {
        identifier: "TrackIrregularity",
        description: "Vertical rail-surface irregularity under the two wheels of a two-axle vehicle (down positive: a dip): cosine dip, dipped joint, sinusoid or a random profile from the German or FRA track spectra, with its rate",
        log_categories: &[
            ("logStatusWarning", "warnings: a status the slave cannot give"),
            ("logStatusError", "errors: invalid parameters or calls, with what is allowed"),
            ("logAll", "every message, including each call"),
            ("logModel", "the profile at initialisation: kind, extent, spectrum, harmonics, rms"),
        ],
        default_experiment: (0.0, 3.0, 1e-3),
        units: UNITS,
        can_interpolate_inputs: true,
        max_output_derivative_order: 2,
        provides_directional_derivative: false,
        state_magic: b"TIFMUSTA",
        state_version: 2,
        docs: DocsInfo {
            table_source: "crates/companions/src/irregularity/variables.rs",
            page: "docs/variables-TrackIrregularity.md",
            command: "variables TrackIrregularity",
            conventions: "SI units, r positive down (a dip), x along the track.",
        },
    };

    fn table(&self) -> &'static Table<Access> {
        static TABLE: std::sync::OnceLock<Table<Access>> = std::sync::OnceLock::new();
        TABLE.get_or_init(|| Table::new(ROWS.to_vec()))
    }

    /// Needs nothing from the resources: one definition, the start values.
    fn instantiate(_resources: Option<&std::path::Path>) -> Result<TrackIrregularity, FmuError> {
        Ok(TrackIrregularity::default())
    }

    fn reset(&self) -> TrackIrregularity {
        TrackIrregularity::default()
    }

    fn exit_initialization(&mut self, log: &dyn LogSink) -> Result<Status, FmuError> {
        let params = self.params;
        let profile = self.profile()?;
        if log.is_on(LOG_MODEL) {
            log.log(false, LOG_MODEL, &params.describe(profile));
        }
        Ok(Status::Ok)
    }

    fn elapsed(&self) -> f64 {
        self.clock.elapsed()
    }

    fn do_step(&mut self, h: f64, _log: &dyn LogSink) -> Result<Status, FmuError> {
        let t0 = self.clock.elapsed();
        self.clock.advance(h);
        let t1 = self.clock.elapsed();
        for c in &mut self.contacts {
            c.step(t0, h, t1);
        }
        Ok(Status::Ok)
    }

    fn get_real(
        &mut self,
        _state: FmiState,
        rows: &[Access],
        out: &mut [f64],
    ) -> Result<(), FmuError> {
        if Self::needs_profile(rows) {
            self.profile()?;
        }
        let profile = self.built.as_ref().map(|b| &b.1);
        let mut wheels: [Option<(Jet, [f64; 2])>; 2] = [None; 2];
        for (o, a) in out.iter_mut().zip(rows) {
            *o = match *a {
                Access::Real { get, .. } => get(&self.params),
                Access::Position(i) => self.contacts[i].x,
                Access::R(i) | Access::RDot(i) => {
                    let p = profile.ok_or_else(wrong_type)?;
                    let (j, rate) = *wheels[i].get_or_insert_with(|| self.wheel(p, i));
                    if matches!(a, Access::R(_)) {
                        j[0]
                    } else {
                        j[1] * rate[0]
                    }
                }
                Access::Rms => profile.ok_or_else(wrong_type)?.rms(),
                Access::Integer { .. } => return Err(wrong_type()),
            };
        }
        Ok(())
    }

    fn get_integer(
        &mut self,
        _state: FmiState,
        rows: &[Access],
        out: &mut [i32],
    ) -> Result<(), FmuError> {
        for (o, a) in out.iter_mut().zip(rows) {
            match a {
                Access::Integer { get, .. } => *o = get(&self.params),
                _ => return Err(wrong_type()),
            }
        }
        Ok(())
    }

    /// The Real parameters' ranges and the contact positions' limit, when a value is set (and
    /// for every value of a deserialised state).
    fn check(&self, row: &Access, value: Value) -> Result<(), FmuError> {
        match (*row, value) {
            (Access::Real { name, .. }, Value::Real(x)) => Params::check(name, x),
            (Access::Position(i), Value::Real(x)) if x.abs() > POSITION_LIMIT => {
                Err(FmuError::InvalidArgument {
                    function: "fmi2SetReal",
                    what: format!("input contact{}.x = {x:e}", i + 1),
                    allowed: format!("a magnitude of at most {POSITION_LIMIT:e} [m]"),
                })
            }
            _ => Ok(()),
        }
    }

    fn set(&mut self, row: &Access, value: Value) {
        match (*row, value) {
            (Access::Real { set, .. }, Value::Real(x)) => set(&mut self.params, x),
            (Access::Integer { set, .. }, Value::Integer(n)) => set(&mut self.params, n),
            (Access::Position(i), Value::Real(x)) => {
                let now = self.clock.elapsed();
                self.contacts[i].set(now, x);
            }
            _ => {}
        }
    }

    fn save(&self, _state: FmiState) -> (Clock, [Contact; 2]) {
        (self.clock, self.contacts)
    }

    /// The clock a sum of steps, each contact point consistent and dated at or before it.
    fn check_saved(_state: FmiState, saved: &(Clock, [Contact; 2])) -> Result<(), String> {
        let (clock, contacts) = saved;
        clock.check()?;
        for c in contacts {
            c.check()?;
        }
        if contacts.iter().any(|c| c.at > clock.elapsed()) {
            return Err("a contact position is dated after the state's time".into());
        }
        Ok(())
    }

    fn restore(&mut self, state: FmiState, saved: &(Clock, [Contact; 2])) -> Result<(), FmuError> {
        self.clock = saved.0;
        self.contacts = saved.1;
        if !state.before_exit_initialization() && state != FmiState::Error {
            self.profile()?;
        }
        Ok(())
    }

    fn set_input_derivatives(
        &mut self,
        rows: &[Access],
        orders: &[i32],
        values: &[f64],
    ) -> Result<(), FmuError> {
        if let Some(o) = orders.iter().find(|o| !(1..=2).contains(*o)) {
            return Err(FmuError::InvalidArgument {
                function: "fmi2SetRealInputDerivatives",
                what: format!("order {o}"),
                allowed: "1 or 2 (velocity and acceleration of a contact point)".into(),
            });
        }
        let limit = |o: i32| RATE_LIMITS[o as usize - 1];
        if let Some(((_, &o), &d)) = rows
            .iter()
            .zip(orders)
            .zip(values)
            .find(|((_, &o), &d)| d.abs() > limit(o))
        {
            return Err(FmuError::InvalidArgument {
                function: "fmi2SetRealInputDerivatives",
                what: format!("a contact point's derivative of order {o} = {d:e}"),
                allowed: format!(
                    "a magnitude of at most {:e} [{}]",
                    limit(o),
                    if o == 1 { "m/s" } else { "m/s2" }
                ),
            });
        }
        let now = self.clock.elapsed();
        for ((a, &o), &d) in rows.iter().zip(orders).zip(values) {
            if let Access::Position(i) = a {
                self.contacts[*i].set_derivative(now, o as usize, d);
            }
        }
        Ok(())
    }

    /// d/dt r = r' x', d^2/dt^2 r = r'' x'^2 + r' x''; for r_dot one order more (x''' = 0).
    fn get_output_derivatives(
        &mut self,
        _state: FmiState,
        rows: &[Access],
        orders: &[i32],
        out: &mut [f64],
    ) -> Result<(), FmuError> {
        self.profile()?;
        let Some((_, profile)) = &self.built else {
            return Err(FmuError::Model("the profile is not built".into()));
        };
        for ((a, &order), o) in rows.iter().zip(orders).zip(out.iter_mut()) {
            let (i, of_rate) = match *a {
                Access::R(i) => (i, false),
                Access::RDot(i) => (i, true),
                _ => return Err(wrong_type()),
            };
            let (j, [v, acc]) = self.wheel(profile, i);
            // The total order of the time derivative of r.
            *o = match order + of_rate as i32 {
                1 => j[1] * v,
                2 => j[2] * v * v + j[1] * acc,
                _ => j[3] * v * v * v + 3.0 * j[2] * v * acc,
            };
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
