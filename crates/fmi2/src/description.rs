//! modelDescription.xml of any [`FmuModel`] instance, generated from its variable table, its
//! model name and description and the type's [`ModelInfo`](crate::fmu::ModelInfo) (serde +
//! quick-xml), the instantiation token (a 128-bit FNV-1a hash of the description itself with
//! the token left out, so it changes whenever anything in the interface does) and the variables
//! page of the documentation. Everything takes an instance, not a type: one model type can have
//! many definitions (configurations), each with its own description and token.

use serde::Serialize;

use crate::fmu::{Causality, FmiState, FmuModel, ScalarType, Table, Value};

#[derive(Serialize)]
#[serde(rename = "fmiModelDescription")]
struct Description {
    #[serde(rename = "@fmiVersion")]
    fmi_version: &'static str,
    #[serde(rename = "@modelName")]
    model_name: String,
    #[serde(rename = "@guid")]
    guid: String,
    #[serde(rename = "@description")]
    description: String,
    #[serde(rename = "@generationTool")]
    generation_tool: String,
    #[serde(rename = "@variableNamingConvention")]
    naming: &'static str,
    #[serde(rename = "@numberOfEventIndicators")]
    event_indicators: u32,
    #[serde(rename = "CoSimulation")]
    co_simulation: CoSimulation,
    #[serde(rename = "UnitDefinitions")]
    units: UnitDefinitions,
    #[serde(rename = "LogCategories")]
    log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: DefaultExperiment,
    #[serde(rename = "ModelVariables")]
    variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    structure: ModelStructure,
}

#[derive(Serialize)]
struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    model_identifier: &'static str,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    variable_step: bool,
    #[serde(rename = "@canInterpolateInputs")]
    interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    max_output_derivative_order: u32,
    #[serde(rename = "@canRunAsynchronuously")]
    asynchronous: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    no_memory_management: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    get_set_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    serialize_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    directional_derivative: bool,
}

#[derive(Serialize)]
struct UnitDefinitions {
    #[serde(rename = "Unit")]
    units: Vec<UnitXml>,
}

#[derive(Serialize)]
struct UnitXml {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "BaseUnit")]
    base: BaseUnit,
    #[serde(rename = "DisplayUnit")]
    display: Vec<DisplayUnit>,
}

#[derive(Serialize)]
struct BaseUnit {
    #[serde(rename = "@kg", skip_serializing_if = "is_zero")]
    kg: i32,
    #[serde(rename = "@m", skip_serializing_if = "is_zero")]
    m: i32,
    #[serde(rename = "@s", skip_serializing_if = "is_zero")]
    s: i32,
    #[serde(rename = "@rad", skip_serializing_if = "is_zero")]
    rad: i32,
}

fn is_zero(x: &i32) -> bool {
    *x == 0
}

#[derive(Serialize)]
struct DisplayUnit {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@factor")]
    factor: f64,
}

#[derive(Serialize)]
struct LogCategories {
    #[serde(rename = "Category")]
    categories: Vec<Category>,
}

#[derive(Serialize)]
struct Category {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@description")]
    description: &'static str,
}

#[derive(Serialize)]
struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    start: f64,
    #[serde(rename = "@stopTime")]
    stop: f64,
    #[serde(rename = "@stepSize")]
    step: f64,
}

#[derive(Serialize)]
struct ModelVariables {
    #[serde(rename = "ScalarVariable")]
    variables: Vec<ScalarVariable>,
}

#[derive(Serialize)]
struct ScalarVariable {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@valueReference")]
    value_reference: u32,
    #[serde(rename = "@description")]
    description: &'static str,
    #[serde(rename = "@causality")]
    causality: &'static str,
    #[serde(rename = "@variability")]
    variability: &'static str,
    /// Left out for inputs (FMI 2.0 allows no initial attribute there).
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none")]
    initial: Option<&'static str>,
    #[serde(rename = "Real", skip_serializing_if = "Option::is_none")]
    real: Option<RealXml>,
    #[serde(rename = "Integer", skip_serializing_if = "Option::is_none")]
    integer: Option<IntegerXml>,
    #[serde(rename = "Boolean", skip_serializing_if = "Option::is_none")]
    boolean: Option<BooleanXml>,
    #[serde(rename = "String", skip_serializing_if = "Option::is_none")]
    string: Option<StringXml>,
}

#[derive(Serialize)]
struct RealXml {
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none")]
    unit: Option<&'static str>,
    #[serde(rename = "@displayUnit", skip_serializing_if = "Option::is_none")]
    display_unit: Option<&'static str>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<f64>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<f64>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<f64>,
}

#[derive(Serialize)]
struct IntegerXml {
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none")]
    min: Option<i32>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none")]
    max: Option<i32>,
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<i32>,
}

#[derive(Serialize)]
struct BooleanXml {
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<bool>,
}

#[derive(Serialize)]
struct StringXml {
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none")]
    start: Option<String>,
}

#[derive(Serialize)]
struct ModelStructure {
    #[serde(rename = "Outputs")]
    outputs: Unknowns,
    #[serde(rename = "InitialUnknowns")]
    initial_unknowns: Unknowns,
}

#[derive(Serialize)]
struct Unknowns {
    #[serde(rename = "Unknown")]
    unknowns: Vec<Unknown>,
}

#[derive(Serialize)]
struct Unknown {
    #[serde(rename = "@index")]
    index: usize,
    #[serde(rename = "@dependencies")]
    dependencies: String,
    #[serde(rename = "@dependenciesKind", skip_serializing_if = "Option::is_none")]
    kinds: Option<String>,
}

/// The start value of every parameter and input (`None` for the others): what a freshly
/// instantiated model of `model`'s definition reads (its [`FmuModel::reset`], whatever was set
/// on `model`), so the description cannot disagree with the instance.
fn start_values<M: FmuModel>(model: &M) -> Vec<Option<Value>> {
    let mut model = model.reset();
    let state = FmiState::Instantiated;
    model
        .table()
        .rows()
        .iter()
        .map(|v| {
            if !v.settable() {
                return None;
            }
            let rows = [v.access];
            match v.ty {
                ScalarType::Real => {
                    let mut x = [0.0];
                    model.get_real(state, &rows, &mut x).ok()?;
                    Some(Value::Real(x[0]))
                }
                ScalarType::Integer => {
                    let mut x = [0];
                    model.get_integer(state, &rows, &mut x).ok()?;
                    Some(Value::Integer(x[0]))
                }
                ScalarType::Boolean => {
                    let mut x = [false];
                    model.get_boolean(state, &rows, &mut x).ok()?;
                    Some(Value::Boolean(x[0]))
                }
                ScalarType::String => {
                    let mut x = [String::new()];
                    model.get_string(state, &rows, &mut x).ok()?;
                    Some(Value::String(std::mem::take(&mut x[0])))
                }
            }
        })
        .collect()
}

/// ScalarVariable indices (1-based, ascending) of what `deps` names, and their kinds.
fn resolve<A: Copy>(table: &Table<A>, deps: &crate::fmu::Dependencies) -> Unknown {
    let indices: Vec<String> = table
        .rows()
        .iter()
        .enumerate()
        .filter(|(_, p)| {
            p.group.is_some_and(|g| deps.groups.contains(&g)) || deps.names.contains(&p.name)
        })
        .map(|(i, _)| (i + 1).to_string())
        .collect();
    let kinds = deps
        .kind
        .filter(|_| !indices.is_empty())
        .map(|k| vec![k.as_str(); indices.len()].join(" "));
    Unknown {
        index: 0,
        dependencies: indices.join(" "),
        kinds,
    }
}

fn build<M: FmuModel>(model: &M, guid: String) -> Description {
    let info = &M::INFO;
    let table = model.table();
    let starts = start_values(model);
    let mut scalars = Vec::with_capacity(table.rows().len());
    for (i, v) in table.rows().iter().enumerate() {
        let start = starts[i].clone();
        let (mut real, mut integer, mut boolean, mut string) = (None, None, None, None);
        match v.ty {
            ScalarType::Real => {
                let range = match v.causality {
                    Causality::Parameter => model.range(&v.access),
                    _ => None,
                };
                real = Some(RealXml {
                    unit: v.unit,
                    display_unit: v.display_unit,
                    min: range.map(|r| r.0),
                    max: range.map(|r| r.1),
                    start: match start {
                        Some(Value::Real(x)) => Some(x),
                        _ => None,
                    },
                })
            }
            ScalarType::Integer => {
                let range = match v.causality {
                    Causality::Parameter => model.range(&v.access),
                    _ => None,
                };
                integer = Some(IntegerXml {
                    min: range.map(|r| r.0 as i32),
                    max: range.map(|r| r.1 as i32),
                    start: match start {
                        Some(Value::Integer(x)) => Some(x),
                        _ => None,
                    },
                })
            }
            ScalarType::Boolean => {
                boolean = Some(BooleanXml {
                    start: match start {
                        Some(Value::Boolean(x)) => Some(x),
                        _ => None,
                    },
                })
            }
            ScalarType::String => {
                string = Some(StringXml {
                    start: match start {
                        Some(Value::String(x)) => Some(x),
                        _ => None,
                    },
                })
            }
        }
        let initial = match v.causality {
            Causality::Parameter => Some("exact"),
            Causality::CalculatedParameter | Causality::Output => Some("calculated"),
            Causality::Input => None,
        };
        scalars.push(ScalarVariable {
            name: v.name,
            value_reference: table.vr_of(i),
            description: v.description,
            causality: v.causality.as_str(),
            variability: v.variability.as_str(),
            initial,
            real,
            integer,
            boolean,
            string,
        });
    }
    let mut outputs = Vec::new();
    let mut initial_unknowns = Vec::new();
    for (i, v) in table.rows().iter().enumerate() {
        let at = |mut u: Unknown| {
            u.index = i + 1;
            u
        };
        match v.causality {
            Causality::Output => {
                outputs.push(at(resolve(table, &v.step)));
                initial_unknowns.push(at(resolve(table, &v.initial)));
            }
            Causality::CalculatedParameter => initial_unknowns.push(at(resolve(table, &v.initial))),
            Causality::Parameter | Causality::Input => {}
        }
    }
    Description {
        fmi_version: "2.0",
        model_name: model.model_name(),
        guid,
        description: model.description(),
        generation_tool: format!("trackvehicle {} (Rust)", env!("CARGO_PKG_VERSION")),
        naming: "structured",
        event_indicators: 0,
        co_simulation: CoSimulation {
            model_identifier: info.identifier,
            needs_execution_tool: false,
            variable_step: true,
            interpolate_inputs: info.can_interpolate_inputs,
            max_output_derivative_order: info.max_output_derivative_order,
            asynchronous: false,
            once_per_process: false,
            no_memory_management: true,
            get_set_state: true,
            serialize_state: true,
            directional_derivative: info.provides_directional_derivative,
        },
        units: UnitDefinitions {
            units: info
                .units
                .iter()
                .map(|u| UnitXml {
                    name: u.name,
                    base: BaseUnit {
                        kg: u.base[0],
                        m: u.base[1],
                        s: u.base[2],
                        rad: u.base[3],
                    },
                    display: u
                        .display
                        .iter()
                        .map(|(name, factor)| DisplayUnit {
                            name,
                            factor: *factor,
                        })
                        .collect(),
                })
                .collect(),
        },
        log_categories: LogCategories {
            categories: info
                .log_categories
                .iter()
                .map(|(name, description)| Category { name, description })
                .collect(),
        },
        default_experiment: DefaultExperiment {
            start: info.default_experiment.0,
            stop: info.default_experiment.1,
            step: info.default_experiment.2,
        },
        variables: ModelVariables { variables: scalars },
        structure: ModelStructure {
            outputs: Unknowns { unknowns: outputs },
            initial_unknowns: Unknowns {
                unknowns: initial_unknowns,
            },
        },
    }
}

fn serialize(d: &Description) -> String {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    // Serialising plain structs of strings and numbers into a String cannot fail.
    let _ = d.serialize(ser);
    format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n")
}

/// 128-bit FNV-1a of `text`, formatted as a GUID in braces.
fn token_of(text: &str) -> String {
    let mut h: u128 = 0x6c62272e07bb014262b821756295c58d;
    for b in text.bytes() {
        h ^= b as u128;
        h = h.wrapping_mul(0x0000000001000000000000000000013B);
    }
    let x = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &x[0..8],
        &x[8..12],
        &x[12..16],
        &x[16..20],
        &x[20..32]
    )
}

/// The instantiation token of `model`'s definition (the `guid` attribute), computed from its
/// description with the token left out; cached by [`FmuModel::token`].
pub fn token_of_model<M: FmuModel>(model: &M) -> String {
    token_of(&serialize(&build(model, String::new())))
}

/// The instantiation token of `model` (what fmi2Instantiate expects as fmuGUID).
pub fn instantiation_token<M: FmuModel>(model: &M) -> &'static str {
    model.token()
}

/// modelDescription.xml of `model`'s definition (start values are its definition's, not what
/// was set on `model`).
pub fn model_description<M: FmuModel>(model: &M) -> String {
    serialize(&build(model, model.token().to_string()))
}

/// The variable table of `model`'s definition for readers (docs/variables.md for
/// TrackVehicle).
pub fn variables_markdown<M: FmuModel>(model: &M) -> String {
    let info = &M::INFO;
    let docs = &info.docs;
    let mut s = format!(
        "# Variables of {}.fmu\n\n\
         Generated from the variable table in `{}` \
         (`cargo run --bin trackvehicle -- {} > {}`); a test fails when this \
         file is out of date. {} Value references \
         are numbered per type in table order.\n\n\
         | name | type, value reference | causality | unit (display) | start | description |\n\
         |---|---|---|---|---|---|\n",
        model.model_name(),
        docs.table_source,
        docs.command,
        docs.page,
        docs.conventions
    );
    let table = model.table();
    let starts = start_values(model);
    for (i, v) in table.rows().iter().enumerate() {
        let unit = match (v.unit, v.display_unit) {
            (Some(u), Some(d)) => format!("{u} ({d})"),
            (Some(u), None) => u.to_string(),
            _ => String::new(),
        };
        let start = match &starts[i] {
            Some(Value::Real(x)) => format!("{x}"),
            Some(Value::Integer(n)) => format!("{n}"),
            Some(Value::Boolean(b)) => format!("{b}"),
            Some(Value::String(s)) => format!("\"{s}\""),
            None => String::new(),
        };
        s += &format!(
            "| `{}` | {} {} | {} | {unit} | {start} | {} |\n",
            v.name,
            v.ty.as_str(),
            table.vr_of(i),
            v.causality.as_str(),
            v.description
        );
    }
    s += &format!(
        "\nInstantiation token: `{}` (derived from the description; it changes whenever the \
         interface does).\n",
        model.token()
    );
    s
}
