//! A model's variable table: every variable is one [`Variable`] row (name, causality,
//! variability, type, unit, description, dependencies and the model's own accessor). Value
//! references, get/set dispatch, modelDescription.xml, the documentation table and the
//! instantiation token all come from it; no value reference is written by hand anywhere.
//!
//! Value references are the position of the row among the rows of the same type (FMI 2.0
//! numbers each type separately): the Real variables are 0, 1, 2, ... in table order, the
//! Integer and the Boolean variables likewise.

use std::sync::OnceLock;

/// FMI causality.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    /// Set by the master in initialisation and step mode.
    Input,
    Output,
}

impl Causality {
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }

    /// "an output", "a calculated parameter", ... for messages.
    pub fn with_article(self) -> &'static str {
        match self {
            Causality::Parameter => "a parameter",
            Causality::CalculatedParameter => "a calculated parameter",
            Causality::Input => "an input",
            Causality::Output => "an output",
        }
    }
}

/// FMI variability.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    /// Set before the end of initialisation, constant afterwards.
    Fixed,
    /// A parameter the master may also change between steps.
    Tunable,
    /// Changes only at communication points (the only variability of non-Real inputs and
    /// outputs).
    Discrete,
    Continuous,
}

impl Variability {
    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// FMI scalar type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ScalarType {
    Real,
    Integer,
    Boolean,
    String,
}

impl ScalarType {
    pub const ALL: [ScalarType; 4] = [
        ScalarType::Real,
        ScalarType::Integer,
        ScalarType::Boolean,
        ScalarType::String,
    ];

    pub fn as_str(self) -> &'static str {
        match self {
            ScalarType::Real => "Real",
            ScalarType::Integer => "Integer",
            ScalarType::Boolean => "Boolean",
            ScalarType::String => "String",
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

/// One value of any scalar type.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl Value {
    pub fn ty(&self) -> ScalarType {
        match self {
            Value::Real(_) => ScalarType::Real,
            Value::Integer(_) => ScalarType::Integer,
            Value::Boolean(_) => ScalarType::Boolean,
            Value::String(_) => ScalarType::String,
        }
    }
}

/// A named group of parameters that outputs can depend on as a whole (a model's parameter
/// set, its initial offsets, ...), for the dependencies of ModelStructure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Group(pub &'static str);

/// FMI 2.0 dependenciesKind (section 2.2.8).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DependencyKind {
    /// No particular structure: the unknown depends on the known in any way.
    Dependent,
    /// Linearly, with a constant factor.
    Constant,
    /// Linearly, with a factor fixed after initialisation.
    Fixed,
    /// Linearly, with a factor that changes only when tunable parameters do.
    Tunable,
    /// Linearly, with a factor that changes only at events.
    Discrete,
}

impl DependencyKind {
    pub fn as_str(self) -> &'static str {
        match self {
            DependencyKind::Dependent => "dependent",
            DependencyKind::Constant => "constant",
            DependencyKind::Fixed => "fixed",
            DependencyKind::Tunable => "tunable",
            DependencyKind::Discrete => "discrete",
        }
    }
}

/// What an output or calculated parameter depends on: every parameter of the named groups and
/// the single variables named (parameters or inputs), all of one kind if a kind is declared.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dependencies {
    pub groups: &'static [Group],
    pub names: &'static [&'static str],
    /// dependenciesKind of every dependency; `None` leaves the attribute out ("dependent").
    pub kind: Option<DependencyKind>,
}

impl Dependencies {
    pub const NONE: Dependencies = Dependencies {
        groups: &[],
        names: &[],
        kind: None,
    };

    /// On the named variables, of one kind.
    pub const fn on(names: &'static [&'static str], kind: DependencyKind) -> Dependencies {
        Dependencies {
            groups: &[],
            names,
            kind: Some(kind),
        }
    }
}

/// One variable: the columns every model shares and the model's accessor `A`.
#[derive(Clone, Copy)]
pub struct Variable<A> {
    pub name: &'static str,
    pub description: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    pub ty: ScalarType,
    /// SI unit (a name in the model's units).
    pub unit: Option<&'static str>,
    /// Display unit engineers expect (a display unit of `unit`).
    pub display_unit: Option<&'static str>,
    /// How the model reads and writes it.
    pub access: A,
    /// For parameters: the group their dependants may name.
    pub group: Option<Group>,
    /// What it depends on at initialisation (ModelStructure/InitialUnknowns).
    pub initial: Dependencies,
    /// What an output depends on during stepping (ModelStructure/Outputs): inputs only.
    pub step: Dependencies,
}

impl<A> Variable<A> {
    /// Whether the master may set it at all (in some state).
    pub fn settable(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input)
    }

    /// Whether it may be set in a state after fmi2ExitInitializationMode.
    pub fn settable_while_running(&self) -> bool {
        self.causality == Causality::Input || self.variability == Variability::Tunable
    }
}

/// A unit with its SI base-unit exponents [kg, m, s, rad] and display units (name, factor).
pub struct Unit {
    pub name: &'static str,
    pub base: [i32; 4],
    pub display: &'static [(&'static str, f64)],
}

/// The table of one model: its rows in ScalarVariable order and the value-reference index.
pub struct Table<A: 'static> {
    rows: Vec<Variable<A>>,
    /// Value reference of each row.
    vrs: Vec<u32>,
    /// Per type: the row of each value reference.
    by_vr: [Vec<usize>; 4],
    /// Per type: the accessor of each value reference (a dense copy for the get/set hot path).
    accesses: [Vec<A>; 4],
    /// Per type: whether any variable can be set (asked on every set call).
    settable: [bool; 4],
    /// The instantiation token, computed once from the description.
    token: OnceLock<String>,
}

impl<A: Copy + 'static> Table<A> {
    /// The table of `rows`, in ScalarVariable order.
    pub fn new(rows: Vec<Variable<A>>) -> Table<A> {
        let mut vrs = Vec::with_capacity(rows.len());
        let mut by_vr: [Vec<usize>; 4] = Default::default();
        let mut accesses: [Vec<A>; 4] = Default::default();
        for (i, v) in rows.iter().enumerate() {
            let t = v.ty.index();
            vrs.push(by_vr[t].len() as u32);
            by_vr[t].push(i);
            accesses[t].push(v.access);
        }
        let settable = [0, 1, 2, 3].map(|t| by_vr[t].iter().any(|&i| rows[i].settable()));
        Table {
            rows,
            vrs,
            by_vr,
            accesses,
            settable,
            token: OnceLock::new(),
        }
    }

    /// Every row in ScalarVariable order (index i is ScalarVariable index i + 1).
    pub fn rows(&self) -> &[Variable<A>] {
        &self.rows
    }

    /// The value reference of row `i`.
    pub fn vr_of(&self, i: usize) -> u32 {
        self.vrs[i]
    }

    /// Number of variables of type `ty`.
    pub fn count(&self, ty: ScalarType) -> usize {
        self.by_vr[ty.index()].len()
    }

    /// The variable of type `ty` with value reference `vr`.
    pub fn get(&self, ty: ScalarType, vr: u32) -> Option<&Variable<A>> {
        self.by_vr[ty.index()]
            .get(vr as usize)
            .map(|&i| &self.rows[i])
    }

    /// The accessor of the variable of type `ty` with value reference `vr`.
    pub fn access(&self, ty: ScalarType, vr: u32) -> Option<&A> {
        self.accesses[ty.index()].get(vr as usize)
    }

    /// The variables of type `ty`, by value reference.
    pub fn of_type(&self, ty: ScalarType) -> impl Iterator<Item = &Variable<A>> {
        self.by_vr[ty.index()].iter().map(|&i| &self.rows[i])
    }

    /// The type and value reference of the variable named `name`.
    pub fn lookup(&self, name: &str) -> Option<(ScalarType, u32)> {
        self.rows
            .iter()
            .position(|v| v.name == name)
            .map(|i| (self.rows[i].ty, self.vrs[i]))
    }

    /// Whether any variable of type `ty` can be set.
    pub fn has_settable(&self, ty: ScalarType) -> bool {
        self.settable[ty.index()]
    }

    /// The instantiation token, computed by `make` the first time.
    pub fn token(&self, make: impl FnOnce() -> String) -> &str {
        self.token.get_or_init(make)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(name: &'static str, ty: ScalarType, access: u8) -> Variable<u8> {
        Variable {
            name,
            description: "",
            causality: Causality::Output,
            variability: Variability::Continuous,
            ty,
            unit: None,
            display_unit: None,
            access,
            group: None,
            initial: Dependencies::NONE,
            step: Dependencies::NONE,
        }
    }

    #[test]
    fn value_references_count_per_type_in_table_order() {
        let t = Table::new(vec![
            row("a", ScalarType::Real, 1),
            row("n", ScalarType::Integer, 2),
            row("b", ScalarType::Real, 3),
            row("f", ScalarType::Boolean, 4),
            row("m", ScalarType::Integer, 5),
        ]);
        assert_eq!(t.lookup("b"), Some((ScalarType::Real, 1)));
        assert_eq!(t.lookup("m"), Some((ScalarType::Integer, 1)));
        assert_eq!(t.lookup("f"), Some((ScalarType::Boolean, 0)));
        assert_eq!(t.lookup("zz"), None);
        assert_eq!(t.access(ScalarType::Real, 1), Some(&3));
        assert_eq!(t.get(ScalarType::Integer, 0).map(|v| v.name), Some("n"));
        assert!(t.get(ScalarType::Real, 2).is_none());
        assert_eq!(
            (0..t.rows().len()).map(|i| t.vr_of(i)).collect::<Vec<_>>(),
            [0, 0, 1, 0, 1]
        );
        assert_eq!(t.count(ScalarType::Boolean), 1);
    }
}
