//! TrackVehicle.fmu as an [`FmuModel`]: the setup (parameters and initial offsets), the solved
//! model and its modal state, read through the variable table of [`crate::variables`].
//!
//! The model is solved at fmi2ExitInitializationMode, or earlier if an output is read in
//! initialisation mode; a failure is kept and reported by every later read. The outputs are
//! formed once per step, when first read.

use std::path::{Path, PathBuf};

use crate::fmu::{
    DocsInfo, FmiState, FmuError, FmuModel, LogSink, ModelInfo, Status, Table, Value, LOG_WARNING,
};
use crate::model::defects::WheelDefect;
use crate::model::forced::continuum::FitSettings;
use crate::model::forced::realization::{OUTPUTS, PROBE};
use crate::model::forced::stepper::{ForcedState, Inputs};
use crate::model::forced::{ForcedResponse, Input, INPUTS};
use crate::model::geometry::{Profile, WheelPath};
use crate::model::{
    FreeResponse, InitialOffsets, ModalState, ModelError, Outputs, RailRow, RawModalState,
    VehicleSelection,
};
use crate::variables::{self, Access, Setup, View};

/// logModel: the spectrum at initialisation.
const LOG_MODEL: usize = 3;

/// The solved model: the response fitted for `setup`, its modal state, the rail probe, and
/// the output channels at the modal state's time (formed once per step, on first read).
pub struct Solved {
    pub setup: Setup,
    pub response: FreeResponse,
    pub modal: ModalState,
    pub probe: RailRow,
    /// The forced response (crates/model/src/forced), or why it could not be formed: then the
    /// inputs must stay zero.
    pub forced: Result<Box<ForcedResponse>, String>,
    /// Its state: the modal amplitudes (the inputs are `TrackVehicle::inputs`).
    pub drive: Option<ForcedState>,
    outputs: Outputs,
    forced_probe: f64,
    outputs_fresh: bool,
    /// contact_i.lost at the state's time.
    lost: [bool; 2],
    /// The built-in track geometry under the wheels (`geometry.*`), if any.
    path: Option<WheelPath>,
}

impl Solved {
    fn new(
        setup: Setup,
        response: FreeResponse,
        modal: ModalState,
        forced: Result<Box<ForcedResponse>, String>,
        profile: Profile,
        defects: Vec<Option<WheelDefect>>,
    ) -> Solved {
        let drive = forced.as_ref().ok().map(|f| f.model.quiet());
        let path = WheelPath {
            profile,
            wheel_x: setup.params.oriented_lengths().to_vec(),
            input: vec![Input::Irregularity1.index(), Input::Irregularity2.index()],
            v: setup.params.v,
            defects,
        };
        let path = (!path.is_flat()).then_some(path);
        Solved {
            probe: response.rail_row(setup.probe_xi),
            setup,
            response,
            modal,
            forced,
            drive,
            outputs: Outputs([0.0; crate::model::response::CHANNELS]),
            forced_probe: 0.0,
            outputs_fresh: false,
            lost: [false; 2],
            path,
        }
    }

    /// The inputs the model sees at the state's time: the master's plus the built-in
    /// geometry under each wheel.
    fn effective(&self, inputs: &Inputs) -> Inputs {
        match &self.path {
            Some(path) => path.inputs_at(inputs, self.modal.time()),
            None => *inputs,
        }
    }

    /// The forced part at the release: at rest (the paper's problem) or at the offsets with
    /// the rail in its static bowl (initial.rail_static), with the inputs' start values (a
    /// rail irregularity present from the start is no impulse).
    fn start_drive(&mut self, inputs: &Inputs) {
        let inputs = &self.effective(inputs);
        if let (Ok(f), Some(d)) = (&self.forced, self.drive.as_mut()) {
            let offsets = if self.setup.rail_static {
                self.setup.initial
            } else {
                InitialOffsets::default()
            };
            *d = f.release_from_static_bowl(&offsets, inputs.u);
        }
        self.outputs_fresh = false;
    }

    /// The two contact forces at the state's time, from the outputs (formed if not yet).
    fn contact_forces(&mut self, inputs: &Inputs) -> [f64; 2] {
        use crate::model::Channel;
        if !self.outputs_fresh {
            self.refresh(inputs);
        }
        [Channel::Contact1F, Channel::Contact2F].map(|c| self.outputs.0[c.index()])
    }

    /// Updates contact_i.lost; logs each new loss of contact once (fmi2Warning).
    fn watch_contacts(&mut self, log: &dyn LogSink, inputs: &Inputs) -> Status {
        let f = self.contact_forces(inputs);
        let mut status = Status::Ok;
        for i in 0..2 {
            let lost = f[i] < 0.0;
            if lost && !self.lost[i] {
                log.log(
                    true,
                    LOG_WARNING,
                    &format!(
                        "contact {} lost at t = {:.6} s since release: contact force {:.1} N < 0 (the wheel unloads completely; the linear contact pulls, which a real wheel cannot: results are not valid until contact{}.lost is false again)",
                        i + 1,
                        self.modal.time(),
                        f[i],
                        i + 1
                    ),
                );
                status = Status::Warning;
            }
            self.lost[i] = lost;
        }
        status
    }

    /// Forms every output at the state's time: the free response plus the forced part.
    fn refresh(&mut self, inputs: &Inputs) {
        let inputs = &self.effective(inputs);
        self.response.outputs_into(&self.modal, &mut self.outputs);
        self.forced_probe = 0.0;
        if let (Ok(f), Some(d)) = (&self.forced, &self.drive) {
            if !d.is_quiet(inputs) {
                let mut y = [0.0; OUTPUTS];
                f.model.outputs_into(d, inputs, &mut y);
                for (o, yo) in self.outputs.0.iter_mut().zip(&y) {
                    *o += yo;
                }
                self.forced_probe = y[PROBE];
            }
        }
        self.outputs_fresh = true;
    }
}

/// Validates the setup, solves the spectrum, fits the free response and forms the forced
/// response (a failure of the latter only disables the inputs).
fn solve(setup: &Setup, resources: Option<&Path>) -> Result<Solved, ModelError> {
    setup.validate()?;
    let profile = geometry_profile(setup, resources)?;
    let defects = ["wheelset1", "wheelset2"]
        .iter()
        .zip(&setup.defects)
        .map(|(name, d)| d.build(name))
        .collect::<Result<Vec<_>, _>>()?;
    // The physical release: the paper's free response without offsets (the static state),
    // the offsets carried by the forced response from the rail at rest in its bowl.
    let paper_offsets = if setup.rail_static {
        InitialOffsets::default()
    } else {
        setup.initial
    };
    // The forced response does not depend on the free one: on a second thread while this one
    // solves the spectrum (start-up is the longer of the two instead of their sum), formed
    // accepting growing modes and checked against the spectrum once both are there.
    let band = FitSettings::for_band(setup.forced_band);
    let forced_response =
        || ForcedResponse::with_settings(&setup.params, setup.probe_xi, true, &band);
    let (response, forced) = std::thread::scope(|scope| {
        let worker = std::thread::Builder::new()
            .name("trackvehicle-forced".into())
            .spawn_scoped(scope, forced_response);
        let response = FreeResponse::new(&setup.params, &paper_offsets);
        let forced = match worker {
            Ok(handle) => handle
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic)),
            // No thread to be had: one after the other.
            Err(_) => forced_response(),
        };
        (response, forced)
    });
    let response = response.map_err(|e| crate::model::diagnosis::explain(&setup.params, e))?;
    let modal = response.state_at(0.0);
    let stable = !response.spectrum.is_unstable();
    let forced = forced
        .and_then(|f| match f.model.growing_mode() {
            Some(w) if stable => Err(ModelError::UnstableRealization { w }),
            _ => Ok(f),
        })
        .map(Box::new)
        .map_err(|e| e.to_string());
    if setup.rail_static {
        if let Err(why) = &forced {
            return Err(ModelError::ForcedUnavailable {
                option: "initial.rail_static",
                why: why.clone(),
            });
        }
    }
    if !profile.is_flat() || defects.iter().any(Option::is_some) {
        if let Err(why) = &forced {
            return Err(ModelError::ForcedUnavailable {
                option: "the track geometry (geometry.*) and the wheel defects",
                why: why.clone(),
            });
        }
    }
    let mut solved = Solved::new(setup.clone(), response, modal, forced, profile, defects);
    solved.start_drive(&Inputs::default());
    Ok(solved)
}

/// The built-in features plus the measured profile of geometry.file, if any: an absolute path,
/// else the FMU's resources folder's file of that name if there is one, else the path from the
/// working directory.
fn geometry_profile(setup: &Setup, resources: Option<&Path>) -> Result<Profile, ModelError> {
    let path = crate::model::geometry::resolve_file(&setup.geometry_file, resources);
    crate::model::geometry::with_measured(setup.geometry.profile()?, &setup.geometry_file, &path)
}

/// TrackVehicle's part of an FMU state.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Saved {
    /// The paper's modal state, once the model runs.
    pub modal: Option<RawModalState>,
    /// The inputs and their rates.
    pub inputs: [f64; INPUTS],
    pub rates: [f64; INPUTS],
    /// The forced response's modal amplitudes (re, im), empty before initialisation.
    pub forced: Vec<[f64; 2]>,
}

/// The FMU's model: what the glue of `crates/fmi2/src/c_api` instantiates.
pub struct TrackVehicle {
    setup: Setup,
    /// The FMU's resources folder (fmuResourceLocation), where a relative geometry.file is
    /// looked for first.
    resources: Option<PathBuf>,
    /// The inputs and their rates at the state's time: their one owner (the forced state holds
    /// amplitudes only; a step along the rates advances them).
    inputs: Inputs,
    solved: Option<Solved>,
    /// Why the model could not be solved, if it could not.
    unsolvable: Option<String>,
    /// After fmi2ExitInitializationMode: the release has happened and an input set now acts
    /// from the state's time on. Before it, an input set changes the release itself.
    released: bool,
}

fn model_error(e: ModelError) -> FmuError {
    FmuError::Model(e.to_string())
}

impl TrackVehicle {
    /// Solves the model for the current setup if it is not solved yet.
    fn ensure_solved(&mut self) -> Result<&Solved, FmuError> {
        let fresh = self.solved.as_ref().is_some_and(|s| s.setup == self.setup);
        if !fresh {
            self.solved = None;
            let solved = solve(&self.setup, self.resources.as_deref()).map_err(|e| {
                let message = format!("the model cannot be initialised: {e}");
                self.unsolvable = Some(message.clone());
                FmuError::Model(message)
            })?;
            self.unsolvable = None;
            let mut solved = solved;
            solved.start_drive(&self.inputs);
            self.solved = Some(solved);
        }
        self.solved
            .as_ref()
            .ok_or_else(|| FmuError::Model("the model is not solved".into()))
    }

    /// A view of the solved model for reading calculated values (solving in initialisation
    /// mode if needed).
    fn view(&mut self, state: FmiState) -> Result<View<'_>, FmuError> {
        if state == FmiState::InitializationMode {
            self.ensure_solved()?;
        }
        if let Some(s) = self.solved.as_mut() {
            if !s.outputs_fresh {
                s.refresh(&self.inputs);
            }
        }
        match &self.solved {
            Some(Solved {
                setup,
                response,
                modal,
                probe,
                outputs,
                forced_probe,
                ..
            }) => Ok(View {
                setup,
                response,
                state: modal,
                probe,
                outputs,
                forced_probe: *forced_probe,
            }),
            _ => Err(FmuError::Model(self.unsolvable.clone().unwrap_or_else(
                || "calculated values are not available before initialisation".into(),
            ))),
        }
    }

    /// Reads `rows` into `out` as f64 (Integers are read through the same accessors).
    fn read(&mut self, state: FmiState, rows: &[Access], out: &mut [f64]) -> Result<(), FmuError> {
        let needs_model = !rows.iter().all(|a| {
            matches!(
                a,
                Access::Setup { .. } | Access::Input(_) | Access::RailStatic
            )
        });
        if !needs_model {
            let u = self.inputs.u;
            for (o, a) in out.iter_mut().zip(rows) {
                match a {
                    Access::Setup { get, .. } => *o = get(&self.setup),
                    Access::Input(i) => *o = u[i.index()],
                    Access::RailStatic => *o = f64::from(u8::from(self.setup.rail_static)),
                    _ => {}
                }
            }
            return Ok(());
        }
        let u = self.inputs.u;
        let view = self.view(state)?;
        for (o, a) in out.iter_mut().zip(rows) {
            *o = match *a {
                Access::Channel(c) => view.outputs.0[c.index()],
                Access::Setup { get, .. } => get(view.setup),
                Access::Spectrum(f) => f(&view.response.spectrum),
                Access::Probe => view.probe_value(),
                Access::Sensor => view.sensor_value(),
                Access::Input(i) => u[i.index()],
                Access::RailStatic => f64::from(u8::from(view.setup.rail_static)),
                Access::Lost(_) | Access::GeometryFile => f64::NAN,
            };
        }
        Ok(())
    }

    /// Sets input i's value (`rate` false) or rate.
    fn set_input(&mut self, i: usize, x: f64, rate: bool) {
        if rate {
            self.inputs.u_dot[i] = x;
        } else {
            self.inputs.u[i] = x;
        }
        if let Some(s) = self.solved.as_mut() {
            if !self.released {
                // Initialization Mode: the release is made again with the inputs as they are
                // now, as fmi2ExitInitializationMode will make it (no impulse of the contact
                // damper: the inputs are there from the start).
                s.start_drive(&self.inputs);
            }
            s.outputs_fresh = false;
        }
    }

    /// logModel: the spectrum and the vehicle-mode choice.
    fn log_spectrum(&self, log: &dyn LogSink) {
        if !log.is_on(LOG_MODEL) {
            return;
        }
        let Some(solved) = &self.solved else { return };
        let s = &solved.response.spectrum;
        let mut text = format!(
            "critical velocity v_cr = {:.6} m/s; {} zeros in the search region (argument principle); vehicle modes {}:",
            s.critical_velocity,
            s.count,
            match &s.selection {
                VehicleSelection::FromRigidTrack => "continued from the rigid track".to_string(),
                VehicleSelection::LeastDamped { reason } => format!("= the eight least damped ({reason})"),
                VehicleSelection::FromVehicles => "continued from its vehicles".to_string(),
            }
        );
        for m in &s.modes {
            text += &format!(
                "\n  w = {:+.10} {:+.10}i 1/s, {:.4} Hz, damping ratio {:.5}, {} mode",
                m.w.re,
                m.w.im,
                m.hz(),
                m.damping_ratio(),
                m.kind.as_str()
            );
        }
        log.log(false, LOG_MODEL, &text);
    }
}

/// The start values (fmi2Instantiate and fmi2Reset).
impl Default for TrackVehicle {
    fn default() -> TrackVehicle {
        TrackVehicle {
            setup: Setup::default(),
            resources: None,
            inputs: Inputs::default(),
            solved: None,
            unsolvable: None,
            released: false,
        }
    }
}

impl FmuModel for TrackVehicle {
    type Access = Access;
    type Saved = Saved;

    const INFO: ModelInfo = ModelInfo {
        identifier: "TrackVehicle",
        description: "Railway track-vehicle in-plane dynamics in closed form: an infinite Euler-Bernoulli beam on a damped Winkler foundation or on rail pads, sleepers, ballast and subgrade (track.foundation), carrying a two-axle vehicle at constant speed (z positive down, SI units)",
        log_categories: &[
            ("logStatusWarning", "warnings: a growing mode, a step that needed care"),
            ("logStatusError", "errors: invalid parameters or calls, with what is allowed"),
            ("logAll", "every message, including each call"),
            ("logModel", "the spectrum at initialisation: critical velocity, every complex frequency, the vehicle-mode choice"),
        ],
        default_experiment: (0.0, 3.0, 1e-3),
        units: variables::UNITS,
        can_interpolate_inputs: true,
        max_output_derivative_order: 2,
        provides_directional_derivative: true,
        state_magic: b"TVFMUSTA",
        // 3: the forced modes in a canonical order (2 had the eigenvalue solver's).
        state_version: 4,
        docs: DocsInfo {
            table_source: "src/variables.rs",
            page: "docs/variables.md",
            command: "variables",
            conventions: "SI units, z positive down, displacements absolute.",
        },
    };

    fn table(&self) -> &'static Table<Access> {
        variables::table()
    }

    /// Needs nothing from the resources: one definition, the start values.
    fn instantiate(resources: Option<&std::path::Path>) -> Result<TrackVehicle, FmuError> {
        Ok(TrackVehicle {
            resources: resources.map(Path::to_path_buf),
            ..TrackVehicle::default()
        })
    }

    fn reset(&self) -> TrackVehicle {
        TrackVehicle {
            resources: self.resources.clone(),
            ..TrackVehicle::default()
        }
    }

    fn exit_initialization(&mut self, log: &dyn LogSink) -> Result<Status, FmuError> {
        self.ensure_solved()?;
        let mut status = Status::Ok;
        if let Some(s) = self.solved.as_mut() {
            s.start_drive(&self.inputs);
            status = s.watch_contacts(log, &self.inputs);
        }
        self.released = true;
        self.log_spectrum(log);
        // Valid but physically useless parameters (contact.sH = 1: a static compression of
        // 160 km) warn.
        if let Some(s) = &self.solved {
            for what in s.response.statics.implausible(&s.setup.params) {
                log.log(
                    true,
                    LOG_WARNING,
                    &format!("physically implausible parameters (the results are those of the linear model): {what}"),
                );
                status = Status::Warning;
            }
        }
        let Some(solved) = &self.solved else {
            return Err(FmuError::Model("the model is not solved".into()));
        };
        match &solved.forced {
            Ok(f) => {
                if log.is_on(LOG_MODEL) {
                    log.log(
                        false,
                        LOG_MODEL,
                        &format!(
                            "forced response: beam receptances fitted with {} poles (largest relative error {:.2e} at {:.1} Hz), {} modes on the fitted track",
                            f.fit.fit.order(),
                            f.fit.max_error,
                            f.fit.worst_f,
                            f.model.modes()
                        ),
                    );
                }
            }
            Err(why) => {
                log.log(
                    true,
                    LOG_WARNING,
                    &format!("the inputs are not available (they must stay 0): {why}"),
                );
            }
        }
        let spectrum = &solved.response.spectrum;
        if spectrum.is_unstable() {
            let growing: Vec<String> = spectrum
                .modes
                .iter()
                .filter(|m| m.w.re > 0.0)
                .map(|m| format!("{:.6}", m.w))
                .collect();
            log.log(
                true,
                LOG_WARNING,
                &format!(
                    "unstable configuration: complex frequencies with positive real part \
                     (growing modes) at w = {} 1/s; v = {} m/s, v_critical = {:.3} m/s",
                    growing.join(", "),
                    self.setup.params.v,
                    spectrum.critical_velocity
                ),
            );
            return Ok(Status::Warning);
        }
        Ok(status)
    }

    /// Time since release: the modal state's double-double sum of the steps.
    fn elapsed(&self) -> f64 {
        self.solved.as_ref().map_or(0.0, |s| s.modal.time())
    }

    fn do_step(&mut self, h: f64, log: &dyn LogSink) -> Result<Status, FmuError> {
        let Some(solved) = self.solved.as_mut() else {
            return Err(FmuError::Model(
                "fmi2DoStep: the model is not solved".into(),
            ));
        };
        // Atomic: both parts are checked (and their factors formed) before either moves, so a
        // step that cannot be completed leaves the state as it was.
        let step_failed = |e: ModelError| match e {
            ModelError::Overflow { .. } | ModelError::ForcedOverflow { .. } => {
                FmuError::StepFailed(e.to_string())
            }
            e => model_error(e),
        };
        // A ramp must end within the input's range.
        let inputs = &mut self.inputs;
        for i in crate::model::forced::Input::ALL {
            let k = i.index();
            if inputs.u_dot[k] != 0.0 {
                i.check(inputs.u[k] + h * inputs.u_dot[k], false)
                    .map_err(|what| FmuError::InvalidArgument {
                        function: "fmi2DoStep",
                        what: format!("the input's ramp would end at {what}"),
                        allowed: "a step within which every ramp stays in its input's range".into(),
                    })?;
            }
        }
        solved.modal.check_step(h).map_err(step_failed)?;
        let t = solved.modal.time();
        if let (Ok(f), Some(d)) = (&solved.forced, solved.drive.as_mut()) {
            match &solved.path {
                // Through every breakpoint a wheel crosses, exactly (atomic: the forced state
                // is unchanged if a stretch fails).
                Some(path) if path.active(t, h) => {
                    path.step(&f.model, d, inputs, t, h).map_err(step_failed)?;
                    inputs.advance(h);
                }
                _ if !d.is_quiet(inputs) => {
                    f.model.check_step(d, inputs, h).map_err(step_failed)?;
                    f.model.step(d, inputs, h);
                }
                _ => {}
            }
        } else if !inputs.is_zero() {
            let why = solved.forced.as_ref().err().cloned().unwrap_or_default();
            return Err(FmuError::Model(format!(
                "fmi2DoStep: the inputs are not zero but the forced response is not available: {why}"
            )));
        }
        // (Checked above: it cannot fail now.)
        solved.modal.step(h).map_err(step_failed)?;
        solved.outputs_fresh = false;
        Ok(solved.watch_contacts(log, inputs))
    }

    fn get_real(
        &mut self,
        state: FmiState,
        rows: &[Access],
        out: &mut [f64],
    ) -> Result<(), FmuError> {
        self.read(state, rows, out)
    }

    fn get_integer(
        &mut self,
        state: FmiState,
        rows: &[Access],
        out: &mut [i32],
    ) -> Result<(), FmuError> {
        let mut values = vec![0.0; rows.len()];
        self.read(state, rows, &mut values)?;
        for (o, x) in out.iter_mut().zip(values) {
            *o = x as i32;
        }
        Ok(())
    }

    fn get_boolean(
        &mut self,
        state: FmiState,
        rows: &[Access],
        out: &mut [bool],
    ) -> Result<(), FmuError> {
        if rows.iter().any(|a| matches!(a, Access::Lost(_))) {
            self.view(state)?;
        }
        for (o, a) in out.iter_mut().zip(rows) {
            *o = match a {
                Access::RailStatic => self.setup.rail_static,
                // The sign of the contact force at the state's time (in Initialization Mode
                // too, where no step has watched it yet).
                Access::Lost(i) => self
                    .solved
                    .as_mut()
                    .is_some_and(|s| s.contact_forces(&self.inputs)[*i] < 0.0),
                _ => false,
            };
        }
        Ok(())
    }

    /// Inputs within their ranges (`Input::limit`), refused at the set with the range.
    fn check(&self, row: &Access, value: Value) -> Result<(), FmuError> {
        if let (Access::Input(i), Value::Real(x)) = (row, value) {
            i.check(x, false)
                .map_err(|what| FmuError::InvalidArgument {
                    function: "fmi2SetReal",
                    what,
                    allowed: "the input's range (docs/fmu.md)".into(),
                })?;
        }
        Ok(())
    }

    fn set(&mut self, row: &Access, value: Value) {
        match (row, value) {
            (Access::RailStatic, Value::Boolean(b)) => self.setup.rail_static = b,
            (Access::Setup { set, .. }, Value::Real(x)) => set(&mut self.setup, x),
            // The Integer parameters (the wheels' out-of-roundness orders).
            (Access::Setup { set, .. }, Value::Integer(n)) => set(&mut self.setup, f64::from(n)),
            (Access::Input(i), Value::Real(x)) => self.set_input(i.index(), x, false),
            (Access::GeometryFile, Value::String(s)) => self.setup.geometry_file = s,
            _ => {}
        }
    }

    /// The geometry's and the wheel defects' ranges (written as min and max).
    fn range(&self, row: &Access) -> Option<(f64, f64)> {
        match *row {
            Access::Setup { range, .. } => range,
            _ => None,
        }
    }

    fn get_string(
        &mut self,
        _state: FmiState,
        rows: &[Access],
        out: &mut [String],
    ) -> Result<(), FmuError> {
        for (o, a) in out.iter_mut().zip(rows) {
            *o = match a {
                Access::GeometryFile => self.setup.geometry_file.clone(),
                _ => {
                    return Err(FmuError::Model(
                        "a row was read as a String it is not".into(),
                    ))
                }
            };
        }
        Ok(())
    }

    /// First derivatives only: an input is linear over the step, u(t) = u + u' (t - t_set);
    /// the rate stays in effect until set again (and carries the value on between steps).
    fn set_input_derivatives(
        &mut self,
        rows: &[Access],
        orders: &[i32],
        values: &[f64],
    ) -> Result<(), FmuError> {
        crate::fmu::check_input_derivatives(
            rows,
            orders,
            |row| matches!(row, Access::Input(_)),
            "the inputs irregularity1.r ... carbody.M",
        )?;
        for (row, x) in rows.iter().zip(values) {
            if let Access::Input(i) = row {
                i.check(*x, true)
                    .map_err(|what| FmuError::InvalidArgument {
                        function: "fmi2SetRealInputDerivatives",
                        what,
                        allowed: "the input rate's range (docs/fmu.md)".into(),
                    })?;
            }
        }
        for (row, x) in rows.iter().zip(values) {
            if let Access::Input(i) = row {
                self.set_input(i.index(), *x, true);
            }
        }
        Ok(())
    }

    /// The modal state once the model runs (not in Instantiated or InitializationMode), the
    /// inputs and their rates, and the forced response's modal amplitudes.
    fn save(&self, state: FmiState) -> Saved {
        let (inputs, rates) = (self.inputs.u, self.inputs.u_dot);
        let running = self
            .solved
            .as_ref()
            .filter(|_| !state.before_exit_initialization());
        Saved {
            modal: running.map(|s| s.modal.to_raw()),
            inputs,
            rates,
            forced: running
                .and_then(|s| s.drive.as_ref())
                .map(|d| {
                    (0..d.modes())
                        .map(|k| [d.zeta(k).re, d.zeta(k).im])
                        .collect()
                })
                .unwrap_or_default(),
        }
    }

    /// The modal state present exactly when the model runs, every value finite, the inputs and
    /// their rates within their ranges (as fmi2SetReal and fmi2SetRealInputDerivatives hold
    /// them). Whether the modal state fits the model is checked when it is restored.
    fn check_saved(state: FmiState, saved: &Saved) -> Result<(), String> {
        let modal = saved.modal.as_ref();
        if state.is_running() != modal.is_some() && state != FmiState::Error {
            return Err(format!(
                "the FMI state {} does not fit the {} modal state",
                state.name(),
                if modal.is_some() {
                    "present"
                } else {
                    "missing"
                }
            ));
        }
        let finite = |x: &f64| x.is_finite();
        if !modal.is_none_or(|m| m.time.iter().chain(m.q.iter().flatten()).all(finite)) {
            return Err("a modal amplitude or the modal time is not finite".into());
        }
        if !saved.inputs.iter().chain(&saved.rates).all(finite) {
            return Err("an input or input rate is not finite".into());
        }
        for i in crate::model::forced::Input::ALL {
            i.check(saved.inputs[i.index()], false)
                .and_then(|_| i.check(saved.rates[i.index()], true))
                .map_err(|what| format!("out of range: {what}"))?;
        }
        if !saved.forced.iter().flatten().all(finite) {
            return Err("a forced-response amplitude is not finite".into());
        }
        Ok(())
    }

    /// Takes over the modal state, the inputs and the forced amplitudes; re-solves the model
    /// when the state belongs to other parameters (deterministic: the same frequencies and the
    /// same fit to the bit).
    fn restore(&mut self, state: FmiState, saved: &Saved) -> Result<(), FmuError> {
        if state.is_running() && saved.modal.is_none() {
            return Err(FmuError::Model(format!(
                "fmi2SetFMUstate: the state is in {} but carries no modal state",
                state.name()
            )));
        }
        let inputs = Inputs {
            u: saved.inputs,
            u_dot: saved.rates,
        };
        // Every check before anything is taken from the instance: a refused state leaves the
        // model solved for the parameters at hand (a later fmi2SetFMUstate back to an
        // earlier state of the same parameters reuses it instead of solving again).
        self.solved = match &saved.modal {
            None => None,
            Some(raw) => {
                let fresh = match &self.solved {
                    Some(s) if s.setup == self.setup => None,
                    _ => Some(solve(&self.setup, self.resources.as_deref()).map_err(model_error)?),
                };
                let source = fresh
                    .as_ref()
                    .or(self.solved.as_ref())
                    .expect("solved for these parameters or solved anew");
                let modal = source.response.restore(raw).ok_or_else(|| {
                    FmuError::Model(
                        "fmi2SetFMUstate: the modal state does not fit the model".into(),
                    )
                })?;
                match source.forced.as_ref().ok().map(|f| f.model.modes()) {
                    Some(modes) if saved.forced.len() != modes => {
                        return Err(FmuError::Model(format!(
                            "fmi2SetFMUstate: the state has {} forced-response modes, the model {modes}",
                            saved.forced.len(),
                        )));
                    }
                    None if !saved.forced.is_empty() => {
                        return Err(FmuError::Model(
                            "fmi2SetFMUstate: the state carries a forced response the model does not have".into(),
                        ));
                    }
                    _ => {}
                }
                let source = match fresh {
                    Some(s) => s,
                    None => self.solved.take().expect("reused"),
                };
                let path = source.path.unwrap_or_default();
                let mut solved = Solved::new(
                    self.setup.clone(),
                    source.response,
                    modal,
                    source.forced,
                    path.profile,
                    path.defects,
                );
                if let Some(d) = solved.drive.as_mut() {
                    for (k, z) in saved.forced.iter().enumerate() {
                        d.set_zeta(k, num_complex::Complex64::new(z[0], z[1]));
                    }
                }
                solved.lost = solved.contact_forces(&inputs).map(|f| f < 0.0);
                Some(solved)
            }
        };
        self.inputs = inputs;
        self.released = state.is_running();
        self.unsolvable = None;
        Ok(())
    }

    /// Exact: the free response's modal terms carry w_k^n, the forced part's modes
    /// lambda_k^n with the inputs' drive (inputs linear in time; the built-in geometry's
    /// curvature is not in them).
    fn get_output_derivatives(
        &mut self,
        state: FmiState,
        rows: &[Access],
        orders: &[i32],
        out: &mut [f64],
    ) -> Result<(), FmuError> {
        crate::fmu::check_derivative_orders(orders, Self::INFO.max_output_derivative_order)?;
        self.view(state)?;
        let Some(s) = self.solved.as_ref() else {
            return Err(FmuError::Model("the model is not solved".into()));
        };
        // (With the built-in geometry under a wheel: its value and rate now, its curvature
        // not: the derivatives are those of the profile's tangent there, docs/track.md.)
        let inputs = &s.effective(&self.inputs);
        let forced = match (&s.forced, &s.drive) {
            (Ok(f), Some(d)) if !d.is_quiet(inputs) => Some((f, d)),
            _ => None,
        };
        for ((o, row), order) in out.iter_mut().zip(rows).zip(orders) {
            let n = *order as u32;
            *o = match row {
                Access::Channel(c) => {
                    s.response.output_derivative(&s.modal, *c, n)
                        + forced.map_or(0.0, |(f, d)| {
                            f.model.output_derivative(d, inputs, c.index(), n)
                        })
                }
                Access::Probe => {
                    s.probe.derivative(&s.modal, n)
                        + forced
                            .map_or(0.0, |(f, d)| f.model.output_derivative(d, inputs, PROBE, n))
                }
                Access::Sensor => {
                    let xi = s.setup.sensor_x - s.setup.params.v * s.modal.time();
                    s.response.rail_along(&s.modal, xi)[n as usize]
                }
                _ => {
                    return Err(FmuError::InvalidArgument {
                        function: "fmi2GetRealOutputDerivatives",
                        what: "a value reference that is not an output".into(),
                        allowed: "the outputs".into(),
                    })
                }
            };
        }
        Ok(())
    }

    /// d outputs / d inputs: the forced model's feed-through matrix (exact, constant after
    /// initialisation); outputs with no feed-through give 0.
    fn directional_derivative(
        &mut self,
        state: FmiState,
        unknowns: &[Access],
        knowns: &[Access],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Result<(), FmuError> {
        let by_parameters = knowns.iter().any(|a| matches!(a, Access::Setup { .. }));
        if let Some(k) = knowns
            .iter()
            .position(|a| !matches!(a, Access::Input(_) | Access::Setup { .. }))
        {
            return Err(FmuError::InvalidArgument {
                function: "fmi2GetDirectionalDerivative",
                what: format!("known {k} is neither an input nor a Real parameter"),
                allowed: "inputs, and in Initialization Mode Real parameters".into(),
            });
        }
        if by_parameters && state != FmiState::InitializationMode {
            return Err(FmuError::InvalidArgument {
                function: "fmi2GetDirectionalDerivative",
                what: "a parameter as known after Initialization Mode".into(),
                allowed: "inputs as knowns".into(),
            });
        }
        let by_setup = if by_parameters {
            Some(self.derivative_by_parameters(unknowns, knowns, dv_known)?)
        } else {
            None
        };
        self.view(state)?;
        let Some(s) = self.solved.as_ref() else {
            return Err(FmuError::Model("the model is not solved".into()));
        };
        // In Initialization Mode the unknowns are those of the release, which an input moves
        // through the physical feed-through D_0 alone (no impulse of the contact damper);
        // afterwards an input set at a communication point acts through D = C B_1 + D_0.
        let d = match &s.forced {
            Ok(f) if state.before_exit_initialization() => &f.model.d0,
            Ok(f) => &f.model.d,
            Err(why) => {
                return Err(FmuError::Model(format!(
                    "fmi2GetDirectionalDerivative: the forced response is not available: {why}"
                )))
            }
        };
        for (j, (dv, row)) in dv_unknown.iter_mut().zip(unknowns).enumerate() {
            let o = match row {
                Access::Channel(c) => Some(c.index()),
                Access::Probe => Some(PROBE),
                Access::Sensor => None,
                _ => {
                    return Err(FmuError::InvalidArgument {
                        function: "fmi2GetDirectionalDerivative",
                        what: "an unknown that is not an output".into(),
                        allowed: "outputs as unknowns".into(),
                    })
                }
            };
            *dv = 0.0;
            if let Some(o) = o {
                for (k, dk) in knowns.iter().zip(dv_known) {
                    if let Access::Input(i) = k {
                        *dv += d[(o, i.index())] * dk;
                    }
                }
            }
            if let Some(by_setup) = &by_setup {
                *dv += by_setup[j];
            }
        }
        Ok(())
    }
}

impl TrackVehicle {
    /// `unknowns` (outputs) at the release for `setup`, with the current inputs: what
    /// fmi2GetReal reads in Initialization Mode.
    fn release_outputs(&self, setup: Setup, unknowns: &[Access]) -> Result<Vec<f64>, FmuError> {
        let mut m = TrackVehicle {
            setup,
            resources: self.resources.clone(),
            inputs: self.inputs,
            solved: None,
            unsolvable: None,
            released: false,
        };
        let mut out = vec![0.0; unknowns.len()];
        m.read(FmiState::InitializationMode, unknowns, &mut out)?;
        Ok(out)
    }

    /// The derivative of the release's `unknowns` along the parameters' part of the seed
    /// (`knowns` that are parameters, with their `dv_known`): the closed form differentiated
    /// numerically, by central differences of the whole solution (spectrum, static part, modal
    /// constants) along the seed with one Richardson step, D = (4 D(t/2) - D(t)) / 3, error
    /// O(t^4); t moves each parameter by 1e-4 of its value (1e-4 in its unit where the value is
    /// 0), and is halved until the four points are in the parameters' ranges; at the end of a
    /// range the one-sided second-order difference is used instead.
    fn derivative_by_parameters(
        &self,
        unknowns: &[Access],
        knowns: &[Access],
        dv_known: &[f64],
    ) -> Result<Vec<f64>, FmuError> {
        // (read, write, seed) of each parameter the seed moves.
        type Along = (fn(&Setup) -> f64, fn(&mut Setup, f64), f64);
        let seed: Vec<Along> = knowns
            .iter()
            .zip(dv_known)
            .filter_map(|(k, &d)| match *k {
                Access::Setup { get, set, .. } if d != 0.0 => Some((get, set, d)),
                _ => None,
            })
            .collect();
        if seed.is_empty() {
            return Ok(vec![0.0; unknowns.len()]);
        }
        let along = |t: f64| {
            let mut s = self.setup.clone();
            for &(get, set, d) in &seed {
                set(&mut s, get(&self.setup) + t * d);
            }
            s
        };
        let t = seed
            .iter()
            .map(|&(get, _, d)| {
                let x = get(&self.setup).abs();
                1e-4 * if x > 0.0 { x } else { 1.0 } / d.abs()
            })
            .fold(f64::INFINITY, f64::min);
        let valid = |t: f64| along(t).validate().is_ok();
        let y = |t: f64| self.release_outputs(along(t), unknowns);
        crate::fmu::derivative::along_seed(t, valid, y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Quiet;

    impl LogSink for Quiet {
        fn is_on(&self, _: usize) -> bool {
            false
        }
        fn log(&self, _: bool, _: usize, _: &str) {}
    }

    /// A state the model refuses (a forced-mode count that does not fit) leaves the model as
    /// it was: still solved and stepping on (before, the solution was taken out before the
    /// check and dropped with it, so the next restore had to solve again).
    #[test]
    fn refused_restore_keeps_the_solved_model() {
        let mut m = TrackVehicle::default();
        m.exit_initialization(&Quiet).expect("defaults solve");
        let running = FmiState::StepComplete;
        let good = m.save(running);
        let mut bad = good.clone();
        bad.forced.pop();
        assert!(m.restore(running, &bad).is_err());
        assert!(
            m.solved.is_some(),
            "the solution survived the refused state"
        );
        m.do_step(1e-3, &Quiet).expect("steps on");
        m.restore(running, &good).expect("its own state");
        assert_eq!(m.save(running).modal, good.modal);
    }
}
