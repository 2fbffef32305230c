//! One FMU instance of any [`FmuModel`]: its state in the FMI state machine, the start and stop
//! times, the model, the logger and the read plan. Everything that is the same for every model
//! lives here: value-reference checks, settability by causality, variability and state, finite
//! values, the communication-point and stop-time checks, FMU states, logging. Everything here
//! is safe Rust except the call of the master's logger.
//!
//! **Time.** The instance's time is the start time of fmi2SetupExperiment plus the model's
//! exact time since the start ([`FmuModel::elapsed`]); every fmi2DoStep checks the master's
//! currentCommunicationPoint against it.

use std::ffi::{CStr, CString};

use super::bindings::{
    fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status, fmi2Status_fmi2Discard,
    fmi2Status_fmi2Error, fmi2Status_fmi2OK, fmi2Status_fmi2Warning,
};
use super::snapshot::Snapshot;
use super::state::Func;
use crate::fmu::{
    Causality, FmiState, FmuError, FmuModel, LogSink, ScalarType, Status, Table, Value, Variable,
    LOG_ALL, LOG_ERROR, LOG_WARNING,
};

/// A call that did not succeed: the message the logger receives.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure(pub String);

impl From<FmuError> for Failure {
    fn from(e: FmuError) -> Failure {
        Failure(e.to_string())
    }
}

/// What a call that succeeded returns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Success {
    Ok,
    Warning,
    /// A status the slave cannot give (FMI 2.0, 4.2.3): fmi2Discard, the instance unchanged.
    Discard,
}

impl From<Status> for Success {
    fn from(s: Status) -> Success {
        match s {
            Status::Ok => Success::Ok,
            Status::Warning => Success::Warning,
        }
    }
}

pub type Outcome = Result<Success, Failure>;

/// The master's logger and environment.
pub struct Callbacks {
    pub logger: fmi2CallbackLogger,
    pub environment: fmi2ComponentEnvironment,
}

fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', " ")).unwrap_or_default()
}

/// The logger as the model sees it: the instance's name, the master's callbacks and the debug
/// switches of its categories.
pub struct Sink<'a> {
    name: &'a CStr,
    callbacks: &'a Callbacks,
    debug: &'a [bool],
    categories: &'static [(&'static str, &'static str)],
}

impl Sink<'_> {
    /// Sends `message` to the master's logger if the category is on.
    fn emit(&self, status: fmi2Status, category: usize, message: &str) {
        let Some(logger) = self.callbacks.logger else {
            return;
        };
        if !self.is_on(category) {
            return;
        }
        let category = c_string(self.categories.get(category).map_or("", |c| c.0));
        let message = c_string(message);
        // SAFETY: the logger is the master's fmi2CallbackLogger, valid for the instance's life
        // (FMI 2.0, 2.1.5); every string is NUL-terminated and outlives the call; the format is
        // "%s" with exactly one string argument, so the message is never read as a format.
        unsafe {
            logger(
                self.callbacks.environment,
                self.name.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}

impl LogSink for Sink<'_> {
    fn is_on(&self, category: usize) -> bool {
        category == LOG_WARNING || category == LOG_ERROR || self.debug.get(category) == Some(&true)
    }

    fn log(&self, warning: bool, category: usize, message: &str) {
        let status = if warning {
            fmi2Status_fmi2Warning
        } else {
            fmi2Status_fmi2OK
        };
        self.emit(status, category, message);
    }
}

/// Logs a refusal of fmi2Instantiate, before there is an instance.
pub fn log_refusal<M: FmuModel>(name: &str, callbacks: &Callbacks, message: &str) {
    let name = c_string(name);
    let debug = vec![true; M::INFO.log_categories.len()];
    let sink = Sink {
        name: &name,
        callbacks,
        debug: &debug,
        categories: M::INFO.log_categories,
    };
    sink.emit(fmi2Status_fmi2Error, LOG_ERROR, message);
}

/// The largest communication step [s] fmi2DoStep takes: a little over a day of simulated time,
/// far beyond any passage, and well inside what the exact time (a double-double sum of the steps)
/// and the modal factors e^(w h) represent.
pub const MAX_STEP: f64 = 1e5;

/// How far currentCommunicationPoint may be from the instance's time, relative to the time (a
/// master that sums its steps carries their rounding).
pub const COMMUNICATION_POINT_TOLERANCE: f64 = 1e-9;

pub struct Instance<M: FmuModel> {
    name: CString,
    callbacks: Callbacks,
    /// Debug logging per category (warnings and errors are always reported).
    debug: Vec<bool>,
    pub state: FmiState,
    start_time: f64,
    stop_time: Option<f64>,
    model: M,
    /// The model's table (its definition's, the same over fmi2Reset), kept here because every
    /// get and set resolves value references in it.
    table: &'static Table<M::Access>,
    /// The last list of Real value references read and the accessor of each: masters read
    /// the same outputs every step.
    plan: ReadPlan<M::Access>,
    /// The accessors of the last fmi2SetRealInputDerivatives call, kept for the next (no
    /// allocation per step).
    derivative_rows: Vec<M::Access>,
    /// The values of the last fmi2GetString: the pointers it hands out stay valid until the
    /// next call (FMI 2.0 section 2.1.7).
    pub strings: Vec<CString>,
}

/// A resolved fmi2GetReal request.
struct ReadPlan<A> {
    vrs: Vec<u32>,
    rows: Vec<A>,
}

/// "fmi2GetReal", "fmi2SetInteger", ...
fn function(get: bool, ty: ScalarType) -> &'static str {
    match (get, ty) {
        (true, ScalarType::Real) => "fmi2GetReal",
        (true, ScalarType::Integer) => "fmi2GetInteger",
        (true, ScalarType::Boolean) => "fmi2GetBoolean",
        (false, ScalarType::Real) => "fmi2SetReal",
        (false, ScalarType::Integer) => "fmi2SetInteger",
        (false, ScalarType::Boolean) => "fmi2SetBoolean",
        (true, ScalarType::String) => "fmi2GetString",
        (false, ScalarType::String) => "fmi2SetString",
    }
}

/// The variable of type `ty` with value reference `vr` in `table`, or why there is none.
fn find<A: Copy>(table: &Table<A>, ty: ScalarType, vr: u32) -> Result<&Variable<A>, String> {
    table.get(ty, vr).ok_or_else(|| match table.count(ty) {
        0 => format!(
            "unknown value reference {vr}; this FMU has no {} variables",
            ty.as_str()
        ),
        n => format!(
            "unknown value reference {vr} of type {ty}; the {ty} variables have value references 0 to {}",
            n - 1,
            ty = ty.as_str()
        ),
    })
}

/// The accessors of `vrs` in `table` (every one checked before anything is read).
fn resolve<A: Copy>(table: &Table<A>, ty: ScalarType, vrs: &[u32]) -> Result<Vec<A>, Failure> {
    vrs.iter()
        .map(|&vr| match table.access(ty, vr) {
            Some(a) => Ok(*a),
            None => Err(Failure(format!(
                "{}: {}",
                function(true, ty),
                find(table, ty, vr).err().unwrap_or_default()
            ))),
        })
        .collect()
}

/// The accessors of the Real value references `vrs` in `table` into `rows`, each of which must
/// be of `causality`; else "{name}: <variable> (value reference <vr>) is <its causality><why>".
fn resolve_causal<A: Copy>(
    table: &Table<A>,
    name: &str,
    vrs: &[u32],
    causalities: &[Causality],
    why: &str,
    rows: &mut Vec<A>,
) -> Result<(), Failure> {
    for &vr in vrs {
        match table.get(ScalarType::Real, vr) {
            Some(v) if causalities.contains(&v.causality) => rows.push(v.access),
            Some(v) => {
                return Err(Failure(format!(
                    "{name}: {} (value reference {vr}) is {}{why}",
                    v.name,
                    v.causality.with_article()
                )))
            }
            None => {
                return Err(Failure(format!(
                    "{name}: {}",
                    find(table, ScalarType::Real, vr).err().unwrap_or_default()
                )))
            }
        }
    }
    Ok(())
}

impl<M: FmuModel> Instance<M> {
    /// An instance of `model` (built by [`FmuModel::instantiate`]) in state Instantiated.
    pub fn new(name: &str, callbacks: Callbacks, logging_on: bool, model: M) -> Instance<M> {
        Instance {
            name: c_string(name),
            callbacks,
            debug: vec![logging_on; M::INFO.log_categories.len()],
            state: FmiState::Instantiated,
            start_time: 0.0,
            stop_time: None,
            table: model.table(),
            model,
            plan: ReadPlan {
                vrs: Vec::new(),
                rows: Vec::new(),
            },
            derivative_rows: Vec::new(),
            strings: Vec::new(),
        }
    }

    /// The instance's model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// The instance's variable table (its definition's).
    pub fn table(&self) -> &'static Table<M::Access> {
        self.table
    }

    fn sink(&self) -> Sink<'_> {
        Sink {
            name: &self.name,
            callbacks: &self.callbacks,
            debug: &self.debug,
            categories: M::INFO.log_categories,
        }
    }

    pub fn log_error(&self, message: &str) {
        self.sink().emit(fmi2Status_fmi2Error, LOG_ERROR, message);
    }

    /// logAll: the name of a call.
    pub fn log_call(&self, name: &str) {
        if self.debug.get(LOG_ALL) == Some(&true) {
            self.sink().emit(fmi2Status_fmi2OK, LOG_ALL, name);
        }
    }

    /// A status the slave cannot give: logged, fmi2Discard (FMI 2.0, 4.2.3).
    pub fn discard(&self, why: &str) -> Outcome {
        self.sink().emit(fmi2Status_fmi2Discard, LOG_WARNING, why);
        Ok(Success::Discard)
    }

    /// fmi2SetDebugLogging: all categories when none is named, else the named ones.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&CStr]) -> Outcome {
        let known = M::INFO.log_categories;
        let mut chosen = Vec::with_capacity(categories.len());
        for c in categories {
            let name = c.to_string_lossy();
            match known.iter().position(|(n, _)| *n == name) {
                Some(i) => chosen.push(i),
                None => {
                    let allowed: Vec<&str> = known.iter().map(|c| c.0).collect();
                    return Err(Failure(format!(
                        "fmi2SetDebugLogging: unknown log category '{name}'; the categories are {}",
                        allowed.join(", ")
                    )));
                }
            }
        }
        if chosen.is_empty() {
            self.debug.iter_mut().for_each(|d| *d = on);
        } else {
            for i in chosen {
                self.debug[i] = on;
            }
        }
        Ok(Success::Ok)
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Outcome {
        if !start.is_finite() {
            return Err(Failure(format!(
                "fmi2SetupExperiment: startTime = {start} is not a finite number"
            )));
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return Err(Failure(format!(
                    "fmi2SetupExperiment: stopTime = {stop}; allowed is a finite number >= startTime = {start}"
                )));
            }
        }
        self.start_time = start;
        self.stop_time = stop;
        Ok(Success::Ok)
    }

    pub fn enter_initialization_mode(&mut self) -> Outcome {
        self.state = FmiState::InitializationMode;
        Ok(Success::Ok)
    }

    pub fn exit_initialization_mode(&mut self) -> Outcome {
        let sink = Sink {
            name: &self.name,
            callbacks: &self.callbacks,
            debug: &self.debug,
            categories: M::INFO.log_categories,
        };
        let status = self.model.exit_initialization(&sink)?;
        self.state = FmiState::StepComplete;
        Ok(status.into())
    }

    pub fn terminate(&mut self) -> Outcome {
        self.state = FmiState::Terminated;
        Ok(Success::Ok)
    }

    /// fmi2Reset: start values, state Instantiated; the definition (table, token) and the
    /// logging settings stay.
    pub fn reset(&mut self) -> Outcome {
        self.state = FmiState::Instantiated;
        self.model = self.model.reset();
        self.table = self.model.table();
        self.start_time = 0.0;
        self.stop_time = None;
        Ok(Success::Ok)
    }

    /// The instance's time: start time + the model's time since the start.
    pub fn time(&self) -> f64 {
        self.start_time + self.model.elapsed()
    }

    /// fmi2GetReal: `out[i]` for value reference `vrs[i]`.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Outcome {
        if self.plan.vrs != vrs {
            let rows = resolve(self.table, ScalarType::Real, vrs)?;
            self.plan = ReadPlan {
                vrs: vrs.to_vec(),
                rows,
            };
        }
        self.model.get_real(self.state, &self.plan.rows, out)?;
        Ok(Success::Ok)
    }

    /// fmi2GetInteger.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Outcome {
        let rows = resolve(self.table, ScalarType::Integer, vrs)?;
        self.model.get_integer(self.state, &rows, out)?;
        Ok(Success::Ok)
    }

    /// fmi2GetBoolean (the model's bools; the caller writes fmi2Boolean).
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Outcome {
        let rows = resolve(self.table, ScalarType::Boolean, vrs)?;
        self.model.get_boolean(self.state, &rows, out)?;
        Ok(Success::Ok)
    }

    /// fmi2GetString: the values, kept in [`Instance::strings`] (without interior NULs).
    pub fn get_string(&mut self, vrs: &[u32]) -> Outcome {
        let rows = resolve(self.table, ScalarType::String, vrs)?;
        let mut out = vec![String::new(); vrs.len()];
        self.model.get_string(self.state, &rows, &mut out)?;
        self.strings = out
            .into_iter()
            .map(|s| CString::new(s.replace('\0', "")).unwrap_or_default())
            .collect();
        Ok(Success::Ok)
    }

    /// Why `vr` of type `ty` cannot be set to `value` now, if it cannot.
    fn refusal(&self, ty: ScalarType, vr: u32, value: Value) -> Option<String> {
        let table = self.table;
        let settable = table.has_settable(ty);
        let v = match table.get(ty, vr) {
            Some(v) => v,
            None if !settable => {
                return Some(format!(
                    "unknown value reference {vr}; this FMU has no settable {} variables",
                    ty.as_str()
                ))
            }
            None => return find(table, ty, vr).err(),
        };
        if !v.settable() {
            let which = [Causality::Parameter, Causality::Input]
                .into_iter()
                .filter(|c| table.of_type(ty).any(|r| r.causality == *c))
                .map(|c| match c {
                    Causality::Input => "inputs",
                    _ => "parameters",
                })
                .collect::<Vec<_>>();
            let hint = if which.is_empty() {
                String::new()
            } else {
                format!("; settable are the {}", which.join(" and "))
            };
            return Some(format!(
                "{} (value reference {vr}) is {}, not settable{hint}",
                v.name,
                v.causality.with_article()
            ));
        }
        if !self.state.before_exit_initialization() && !v.settable_while_running() {
            return Some(format!(
                "{} is a fixed parameter; it can be set only before \
                 fmi2ExitInitializationMode (now in state {})",
                v.name,
                self.state.name()
            ));
        }
        if let Value::Real(x) = &value {
            if !x.is_finite() {
                return Some(format!(
                    "{} = {x}; allowed is a finite number [{}]",
                    v.name,
                    v.unit.unwrap_or("1")
                ));
            }
        }
        self.model
            .check(&v.access, value)
            .err()
            .map(|e| e.to_string())
    }

    /// fmi2SetReal / fmi2SetInteger / fmi2SetBoolean: parameters (fixed ones before the end of
    /// initialisation, tunable ones also later) and inputs, finite Reals; all or nothing.
    pub fn set(&mut self, vrs: &[u32], values: impl Fn(usize) -> Value) -> Outcome {
        let Some(first) = vrs.first() else {
            return Ok(Success::Ok);
        };
        let ty = values(0).ty();
        let name = function(false, ty);
        if !self.table.has_settable(ty) {
            // Nothing of this type is settable: the first value reference says why.
            let why = self.refusal(ty, *first, values(0)).unwrap_or_default();
            return Err(Failure(format!("{name}: {why}")));
        }
        for (i, &vr) in vrs.iter().enumerate() {
            if let Some(why) = self.refusal(ty, vr, values(i)) {
                return Err(Failure(format!("{name}: {why}")));
            }
        }
        let table = self.table;
        for (i, &vr) in vrs.iter().enumerate() {
            if let Some(access) = table.access(ty, vr) {
                self.model.set(access, values(i));
            }
        }
        Ok(Success::Ok)
    }

    /// fmi2DoStep.
    pub fn do_step(&mut self, communication_point: f64, h: f64) -> Outcome {
        if !(h.is_finite() && h > 0.0) {
            return Err(Failure(format!(
                "fmi2DoStep: communicationStepSize = {h:?}; allowed is a finite number > 0"
            )));
        }
        if h > MAX_STEP {
            return Err(Failure(format!(
                "fmi2DoStep: communicationStepSize = {h:?} s; allowed is at most {MAX_STEP:e} s (several \
                 steps for a longer time)"
            )));
        }
        let now = self.time();
        // Relative to the time (a master that sums its steps carries their rounding), never to
        // the step, and never more than half a step.
        let tolerance = (COMMUNICATION_POINT_TOLERANCE * now.abs() + 1e-15).min(0.5 * h);
        if !communication_point.is_finite() || (communication_point - now).abs() > tolerance {
            return Err(Failure(format!(
                "fmi2DoStep: currentCommunicationPoint = {communication_point:?} s but the FMU is at \
                 t = {now:?} s (relative tolerance {COMMUNICATION_POINT_TOLERANCE:e})"
            )));
        }
        if let Some(stop) = self.stop_time {
            if now + h > stop + 1e-9 * stop.abs().max(h) {
                return Err(Failure(format!(
                    "fmi2DoStep: a step to t = {:?} s passes the stop time {stop:?} s of fmi2SetupExperiment",
                    now + h
                )));
            }
        }
        let sink = Sink {
            name: &self.name,
            callbacks: &self.callbacks,
            debug: &self.debug,
            categories: M::INFO.log_categories,
        };
        let status = match self.model.do_step(h, &sink) {
            Ok(status) => status,
            Err(FmuError::StepFailed(why)) => {
                // FMI 2.0, 4.2.3: fmi2Discard, the slave in StepFailed; the state is the one
                // before the step.
                self.state = FmiState::StepFailed;
                return self.discard(&format!(
                    "fmi2DoStep: the step from t = {now:?} s by h = {h:?} s cannot be completed: {why}"
                ));
            }
            Err(e) => return Err(e.into()),
        };
        if self.debug.get(LOG_ALL) == Some(&true) {
            self.sink().emit(
                fmi2Status_fmi2OK,
                LOG_ALL,
                &format!("fmi2DoStep: t = {communication_point:?} s, h = {h:?} s"),
            );
        }
        Ok(status.into())
    }

    /// The values of every row of `causality`, in table order.
    fn values_of(&mut self, causality: Causality) -> Result<Vec<Value>, Failure> {
        let table = self.table;
        let mut values = Vec::new();
        for v in table.rows().iter().filter(|v| v.causality == causality) {
            let rows = [v.access];
            values.push(match v.ty {
                ScalarType::Real => {
                    let mut x = [0.0];
                    self.model.get_real(self.state, &rows, &mut x)?;
                    Value::Real(x[0])
                }
                ScalarType::Integer => {
                    let mut x = [0];
                    self.model.get_integer(self.state, &rows, &mut x)?;
                    Value::Integer(x[0])
                }
                ScalarType::Boolean => {
                    let mut x = [false];
                    self.model.get_boolean(self.state, &rows, &mut x)?;
                    Value::Boolean(x[0])
                }
                ScalarType::String => {
                    let mut x = [String::new()];
                    self.model.get_string(self.state, &rows, &mut x)?;
                    Value::String(std::mem::take(&mut x[0]))
                }
            });
        }
        Ok(values)
    }

    /// The state for fmi2GetFMUstate.
    pub fn snapshot(&mut self) -> Result<Snapshot<M>, Failure> {
        Ok(Snapshot {
            token: self.model.token(),
            state: self.state,
            parameters: self.values_of(Causality::Parameter)?,
            start_time: self.start_time,
            stop_time: self.stop_time,
            inputs: self.values_of(Causality::Input)?,
            saved: self.model.save(self.state),
        })
    }

    /// fmi2SetFMUstate: takes over the snapshot's parameters, inputs, times and the model's
    /// part of it; a snapshot of another definition is refused. If the model refuses its part, the instance goes to the Error state with the
    /// parameters and inputs of the snapshot; a later fmi2SetFMUstate or fmi2Reset recovers.
    pub fn restore(&mut self, snap: &Snapshot<M>) -> Outcome {
        // A state of another definition (the same binary, another configuration) has other
        // rows: refused before anything is set.
        let token = self.model.token();
        if snap.token != token {
            return Err(Failure(format!(
                "fmi2SetFMUstate: the state belongs to another model (token {}; this instance is {token})",
                snap.token
            )));
        }
        let table = self.table;
        let rows_of = |c| table.rows().iter().filter(move |v| v.causality == c);
        // The model's own checks of every value (a deserialised state passed only its
        // checksum and finiteness), before anything is set.
        for c in [Causality::Parameter, Causality::Input] {
            let values = if c == Causality::Parameter {
                &snap.parameters
            } else {
                &snap.inputs
            };
            for (v, value) in rows_of(c).zip(values) {
                self.model.check(&v.access, value.clone()).map_err(|e| {
                    Failure(format!(
                        "fmi2SetFMUstate: a value of the state is refused ({e})"
                    ))
                })?;
            }
        }
        for (v, value) in rows_of(Causality::Parameter).zip(&snap.parameters) {
            self.model.set(&v.access, value.clone());
        }
        for (v, value) in rows_of(Causality::Input).zip(&snap.inputs) {
            self.model.set(&v.access, value.clone());
        }
        self.model.restore(snap.state, &snap.saved)?;
        self.state = snap.state;
        self.start_time = snap.start_time;
        self.stop_time = snap.stop_time;
        Ok(Success::Ok)
    }

    /// fmi2SetRealInputDerivatives: for Real inputs, if the model interpolates its inputs.
    pub fn set_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Outcome {
        let Some(first) = vrs.first() else {
            return Ok(Success::Ok);
        };
        let table = self.table;
        let name = "fmi2SetRealInputDerivatives";
        if !M::INFO.can_interpolate_inputs {
            if table.rows().iter().all(|v| v.causality != Causality::Input) {
                return Err(Failure(format!(
                    "{name}: value reference {first} is not an input; this FMU has no inputs (canInterpolateInputs = false)"
                )));
            }
            return Err(self
                .model
                .set_input_derivatives(&[], &[], &[])
                .err()
                .map_or_else(
                    || Failure(format!("{name} is not supported")),
                    Failure::from,
                ));
        }
        let mut rows = std::mem::take(&mut self.derivative_rows);
        rows.clear();
        resolve_causal(
            self.table,
            name,
            vrs,
            &[Causality::Input],
            ", not an input",
            &mut rows,
        )?;
        if let Some((i, x)) = values.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(Failure(format!(
                "{name}: the derivative of order {} of value reference {} is {x}; allowed is a finite number",
                orders[i], vrs[i]
            )));
        }
        let outcome = self.model.set_input_derivatives(&rows, orders, values);
        self.derivative_rows = rows;
        outcome?;
        Ok(Success::Ok)
    }

    /// fmi2GetRealOutputDerivatives: for Real outputs, orders 1 to maxOutputDerivativeOrder.
    pub fn get_output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        out: &mut [f64],
    ) -> Outcome {
        if vrs.is_empty() {
            return Ok(Success::Ok);
        }
        let name = "fmi2GetRealOutputDerivatives";
        let max = M::INFO.max_output_derivative_order;
        if max == 0 {
            self.model
                .get_output_derivatives(self.state, &[], &[], &mut [])?;
            return Err(Failure(format!("{name} is not supported")));
        }
        let mut rows = Vec::with_capacity(vrs.len());
        resolve_causal(
            self.table,
            name,
            vrs,
            &[Causality::Output],
            ", not an output",
            &mut rows,
        )?;
        for (&vr, &order) in vrs.iter().zip(orders) {
            if !(1..=max as i32).contains(&order) {
                return Err(Failure(format!(
                    "{name}: order {order} for value reference {vr}; allowed is 1 to {max} (maxOutputDerivativeOrder)"
                )));
            }
        }
        self.model
            .get_output_derivatives(self.state, &rows, orders, out)?;
        Ok(Success::Ok)
    }

    /// fmi2GetDirectionalDerivative: unknowns are outputs, knowns are inputs (co-simulation).
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Outcome {
        let name = "fmi2GetDirectionalDerivative";
        if !M::INFO.provides_directional_derivative {
            self.model
                .directional_derivative(self.state, &[], &[], &[], &mut [])?;
            return Err(Failure(format!("{name} is not supported")));
        }
        // In Initialization Mode the initial unknowns depend on parameters as well (their
        // InitialUnknowns dependencies list them), so parameters are knowns there too.
        let init = self.state == FmiState::InitializationMode;
        let (knowns_may_be, why): (&[Causality], _) = if init {
            (
                &[Causality::Input, Causality::Parameter],
                "; the unknowns are outputs, the knowns inputs or (in Initialization Mode) parameters",
            )
        } else {
            (
                &[Causality::Input],
                "; the unknowns are outputs, the knowns inputs (parameters only in Initialization Mode)",
            )
        };
        let (mut u, mut k) = (
            Vec::with_capacity(unknowns.len()),
            Vec::with_capacity(knowns.len()),
        );
        resolve_causal(
            self.table,
            name,
            unknowns,
            &[Causality::Output],
            why,
            &mut u,
        )?;
        resolve_causal(self.table, name, knowns, knowns_may_be, why, &mut k)?;
        if let Some(x) = dv_known.iter().find(|x| !x.is_finite()) {
            return Err(Failure(format!(
                "{name}: a seed dvKnown is {x}; allowed is a finite number"
            )));
        }
        self.model
            .directional_derivative(self.state, &u, &k, dv_known, dv_unknown)?;
        Ok(Success::Ok)
    }

    /// The message for a call outside its states.
    pub fn illegal_call(&self, name: &str, func: Func) -> Failure {
        Failure(format!(
            "{name}: illegal call sequence: called in state {}, allowed in {}",
            self.state.name(),
            func.allowed_names()
        ))
    }
}
