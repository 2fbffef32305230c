//! The model side of the FMI 2.0 co-simulation glue, safe Rust: the [`FmuModel`] trait that
//! every model of this crate implements, and what it uses.
//!
//! - [`table`]: the variable table (rows, causality, types, value references, dependencies);
//! - [`state`]: the FMI states a model is told about;
//! - [`bytes`]: the fields of serialised FMU states;
//! - [`clock`]: an exact time since the start, for models without a time of their own.
//!
//! `src/c_api/` turns one `FmuModel` into the `fmi2*` functions of a shared library (state
//! machine, guards, registries, snapshot framing, logger, time and communication-point checks,
//! value-reference checks); `crates/fmi2/src/description.rs` turns an instance's table into
//! modelDescription.xml and the instantiation token. A model writes none of that: it says what
//! its variables are and how they are read, written, initialised, stepped and saved.
//!
//! **Per instance.** The table, the model name and the token belong to an instance, not to the
//! model type: one binary can serve many definitions (a vehicle configuration shipped in the
//! FMU's resources, read by [`FmuModel::instantiate`]), each with its own variables. What stays
//! per type is [`FmuModel::INFO`]: the binary's identifier, log categories, capabilities and
//! the FMU-state format.

pub mod clock;
pub mod derivative;
pub mod state;
pub mod table;

pub use clock::Clock;
pub use state::FmiState;
pub use table::{
    Causality, Dependencies, DependencyKind, Group, ScalarType, Table, Unit, Value, Variability,
    Variable,
};

/// What a model is, for modelDescription.xml, the logger and FMU states.
pub struct ModelInfo {
    /// modelIdentifier (the binary's name), and the modelName of a model that does not name
    /// each definition ([`FmuModel::model_name`]).
    pub identifier: &'static str,
    /// The description attribute, unless the model says one per definition
    /// ([`FmuModel::description`]).
    pub description: &'static str,
    /// Log categories (name, description). The first three are the glue's: logStatusWarning,
    /// logStatusError, logAll, in that order; the model's own follow.
    pub log_categories: &'static [(&'static str, &'static str)],
    /// Default experiment: start, stop, step [s].
    pub default_experiment: (f64, f64, f64),
    /// Every unit the variables use.
    pub units: &'static [Unit],
    /// canInterpolateInputs: the model takes input derivatives (fmi2SetRealInputDerivatives).
    pub can_interpolate_inputs: bool,
    /// maxOutputDerivativeOrder (fmi2GetRealOutputDerivatives).
    pub max_output_derivative_order: u32,
    /// providesDirectionalDerivative (fmi2GetDirectionalDerivative).
    pub provides_directional_derivative: bool,
    /// The first eight bytes of the model's serialised FMU states.
    pub state_magic: &'static [u8; 8],
    /// The version of the model's serialised FMU states.
    pub state_version: u32,
    /// For the generated variables page: where the table is, the page and the command that
    /// writes it, and the conventions of the values.
    pub docs: DocsInfo,
}

/// Where a model's generated variables page comes from.
pub struct DocsInfo {
    pub table_source: &'static str,
    pub page: &'static str,
    pub command: &'static str,
    pub conventions: &'static str,
}

/// Log category of warnings (always on).
pub const LOG_WARNING: usize = 0;
/// Log category of errors (always on).
pub const LOG_ERROR: usize = 1;
/// Log category of every call.
pub const LOG_ALL: usize = 2;

/// What a model operation that succeeded reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Ok,
    /// Succeeded, and a warning was logged (fmi2Warning).
    Warning,
}

/// What a model operation refused or failed at; the glue logs the message (prefixed by the
/// function where it says "in fmi2...") and returns fmi2Error.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FmuError {
    /// A parameter outside its admissible range.
    #[error("invalid parameter {name} = {value}: allowed is {allowed}")]
    InvalidParameter {
        name: &'static str,
        value: String,
        allowed: String,
    },
    /// An optional function this model does not provide.
    #[error("{function} is not supported: {why}")]
    Unsupported { function: &'static str, why: String },
    /// An argument outside what the function accepts.
    #[error("{function}: {what}; allowed is {allowed}")]
    InvalidArgument {
        function: &'static str,
        what: String,
        allowed: String,
    },
    /// Anything else the model refuses, with its own message.
    #[error("{0}")]
    Model(String),
    /// fmi2DoStep cannot complete the step (a response beyond the floating-point range): the
    /// model's state is the one before the step. The glue returns fmi2Discard and enters
    /// StepFailed, where fmi2GetRealStatus(fmi2LastSuccessfulTime) is that state's time.
    #[error("{0}")]
    StepFailed(String),
}

/// Where a model logs: the master's logger, for the categories of [`ModelInfo::log_categories`].
pub trait LogSink {
    /// Whether messages of `category` reach the logger (warnings and errors always do).
    fn is_on(&self, category: usize) -> bool;
    /// Sends `message` with fmi2OK (`warning` false) or fmi2Warning, if the category is on.
    fn log(&self, warning: bool, category: usize, message: &str);
}

/// A model of an FMI 2.0 co-simulation unit. The glue calls these only in the states the FMI
/// state machine allows, with value references already checked and resolved to the rows'
/// accessors, and values already checked to be finite (Reals) and settable in the state.
pub trait FmuModel: Sized + Send + 'static {
    /// How one row of the table is read and written (the table's `access` column).
    type Access: Copy + Send + Sync + 'static;
    /// The model's part of an FMU state: what besides the parameters, inputs, FMI state and
    /// start and stop times determines its future. Serialised with serde into the snapshot's
    /// envelope (`c_api/snapshot.rs`); [`FmuModel::check_saved`] refuses what no instance can
    /// have.
    type Saved: Clone + Send + serde::Serialize + serde::de::DeserializeOwned + 'static;

    /// What the model is.
    const INFO: ModelInfo;

    /// fmi2Instantiate: a model with every start value, built from what the FMU ships in
    /// `resources` (the directory of fmuResourceLocation; `None` when the master passed no
    /// usable `file:` URI). A model that needs nothing from there ignores it; one that reads
    /// its definition (a vehicle configuration) refuses a missing or invalid one with what is
    /// wrong, which the glue logs before returning NULL.
    fn instantiate(resources: Option<&std::path::Path>) -> Result<Self, FmuError>;

    /// fmi2Reset: a model with every start value and the same definition as `self` (the same
    /// table, name and token), without reading the resources again.
    fn reset(&self) -> Self;

    /// The variable table of this instance. Each definition's table lives for the rest of the
    /// process (a model without a definition keeps its one table in a static; a configured one
    /// interns one leaked table per distinct definition), so that the glue can hold rows while
    /// it calls the model.
    fn table(&self) -> &'static Table<Self::Access>;

    /// The modelName attribute of modelDescription.xml. The modelIdentifier stays
    /// [`ModelInfo::identifier`] (the binary's name, the same for every definition); a
    /// configured model names its configuration here.
    fn model_name(&self) -> String {
        Self::INFO.identifier.to_string()
    }

    /// The description attribute of modelDescription.xml.
    fn description(&self) -> String {
        Self::INFO.description.to_string()
    }

    /// The instantiation token (the guid attribute): derived from this instance's model
    /// description, so two definitions have two tokens, and computed once per table (the
    /// description of an instance is a function of its definition, and a definition has one
    /// table). fmi2Instantiate compares the master's GUID with it, and an FMU state carries it,
    /// so that a state of one definition is refused by an instance of another.
    fn token(&self) -> &'static str {
        self.table()
            .token(|| crate::description::token_of_model(self))
    }

    /// fmi2ExitInitializationMode: check the parameters and prepare stepping (solve).
    fn exit_initialization(&mut self, log: &dyn LogSink) -> Result<Status, FmuError>;

    /// The time since the start time of fmi2SetupExperiment [s], exact over any number of
    /// steps (the instance's time is start + this).
    fn elapsed(&self) -> f64;

    /// fmi2DoStep by h > 0 (already checked, as are the communication point and stop time).
    fn do_step(&mut self, h: f64, log: &dyn LogSink) -> Result<Status, FmuError>;

    /// fmi2GetReal of the rows `rows` into `out` (of the same length).
    fn get_real(
        &mut self,
        state: FmiState,
        rows: &[Self::Access],
        out: &mut [f64],
    ) -> Result<(), FmuError>;

    /// fmi2GetInteger; a model with Integer rows implements it.
    fn get_integer(
        &mut self,
        _state: FmiState,
        rows: &[Self::Access],
        _out: &mut [i32],
    ) -> Result<(), FmuError> {
        no_rows("Integer", rows.len())
    }

    /// fmi2GetBoolean; a model with Boolean rows implements it.
    fn get_boolean(
        &mut self,
        _state: FmiState,
        rows: &[Self::Access],
        _out: &mut [bool],
    ) -> Result<(), FmuError> {
        no_rows("Boolean", rows.len())
    }

    /// fmi2GetString; a model with String rows implements it.
    fn get_string(
        &mut self,
        _state: FmiState,
        rows: &[Self::Access],
        _out: &mut [String],
    ) -> Result<(), FmuError> {
        no_rows("String", rows.len())
    }

    /// The documented range [min, max] of a Real or Integer parameter, written as its `min`
    /// and `max` attributes in modelDescription.xml (masters show it and check start values
    /// against it). Default: none written.
    fn range(&self, _row: &Self::Access) -> Option<(f64, f64)> {
        None
    }

    /// The model's own check of a value before it is set, after the glue's (known, settable
    /// now, finite): every value of a call is checked before any is set. Default: none, the
    /// ranges are checked at initialisation.
    fn check(&self, _row: &Self::Access, _value: Value) -> Result<(), FmuError> {
        Ok(())
    }

    /// Sets a parameter or input (the glue has checked that the row is settable now and, for
    /// Reals, that the value is finite, and [`FmuModel::check`] has accepted it).
    fn set(&mut self, row: &Self::Access, value: Value);

    /// The model's part of an FMU state in `state`.
    fn save(&self, state: FmiState) -> Self::Saved;
    /// A deserialised saved part, refused (with what is wrong) if no instance in `state` can
    /// have it: values out of their ranges, parts that do not fit the state. Default: none.
    fn check_saved(_state: FmiState, _saved: &Self::Saved) -> Result<(), String> {
        Ok(())
    }
    /// fmi2SetFMUstate: takes the saved part over (parameters and inputs are already set).
    fn restore(&mut self, state: FmiState, saved: &Self::Saved) -> Result<(), FmuError>;

    /// fmi2SetRealInputDerivatives for input rows. Without canInterpolateInputs the glue calls
    /// it with empty slices only for the message of its error (the default says why).
    fn set_input_derivatives(
        &mut self,
        _rows: &[Self::Access],
        _orders: &[i32],
        _values: &[f64],
    ) -> Result<(), FmuError> {
        Err(FmuError::Unsupported {
            function: "fmi2SetRealInputDerivatives",
            why: "canInterpolateInputs = false (the inputs are held constant over a step)".into(),
        })
    }

    /// fmi2GetRealOutputDerivatives for output rows, orders 1 to maxOutputDerivativeOrder.
    /// With maxOutputDerivativeOrder = 0 the glue calls it with empty slices only for the
    /// message of its error (the default says why).
    fn get_output_derivatives(
        &mut self,
        _state: FmiState,
        _rows: &[Self::Access],
        _orders: &[i32],
        _out: &mut [f64],
    ) -> Result<(), FmuError> {
        Err(FmuError::Unsupported {
            function: "fmi2GetRealOutputDerivatives",
            why: "maxOutputDerivativeOrder = 0".into(),
        })
    }

    /// fmi2GetDirectionalDerivative: dv_unknown = (d unknowns / d knowns) dv_known, unknowns
    /// outputs, knowns inputs, and in Initialization Mode also parameters (Real; the model
    /// refuses what it cannot differentiate). Without providesDirectionalDerivative the glue calls it with
    /// empty slices only for the message of its error (the default says why).
    fn directional_derivative(
        &mut self,
        _state: FmiState,
        _unknowns: &[Self::Access],
        _knowns: &[Self::Access],
        _dv_known: &[f64],
        _dv_unknown: &mut [f64],
    ) -> Result<(), FmuError> {
        Err(FmuError::Unsupported {
            function: "fmi2GetDirectionalDerivative",
            why: "providesDirectionalDerivative = false".into(),
        })
    }
}

/// Checks an fmi2SetRealInputDerivatives call of a model whose inputs are linear over a step:
/// every row an input (`is_input`; `inputs` names them in the refusal), every order 1.
pub fn check_input_derivatives<A>(
    rows: &[A],
    orders: &[i32],
    is_input: impl Fn(&A) -> bool,
    inputs: &str,
) -> Result<(), FmuError> {
    for (k, (row, order)) in rows.iter().zip(orders).enumerate() {
        if !is_input(row) {
            return Err(FmuError::InvalidArgument {
                function: "fmi2SetRealInputDerivatives",
                what: format!("value reference {k} of the call is not an input"),
                allowed: inputs.into(),
            });
        }
        if *order != 1 {
            return Err(FmuError::InvalidArgument {
                function: "fmi2SetRealInputDerivatives",
                what: format!("order {order}"),
                allowed: "order 1 (inputs linear over a step)".into(),
            });
        }
    }
    Ok(())
}

/// Refuses fmi2GetRealOutputDerivatives orders outside 1..=`max` (the model's
/// maxOutputDerivativeOrder), naming the first.
pub fn check_derivative_orders(orders: &[i32], max: u32) -> Result<(), FmuError> {
    match orders.iter().position(|o| !(1..=max as i32).contains(o)) {
        Some(k) => Err(FmuError::InvalidArgument {
            function: "fmi2GetRealOutputDerivatives",
            what: format!("order {} (entry {k})", orders[k]),
            allowed: format!("orders 1 to {max} (maxOutputDerivativeOrder = {max})"),
        }),
        None => Ok(()),
    }
}

fn no_rows(ty: &str, n: usize) -> Result<(), FmuError> {
    if n == 0 {
        Ok(())
    } else {
        Err(FmuError::Model(format!(
            "this model reads no {ty} variables"
        )))
    }
}
