//! A model whose variables come from its resources: the case the per-instance table, model name
//! and token exist for (one binary, a definition per FMU). `Channels` reads `channels.txt` from
//! the directory of fmuResourceLocation: its model name, then one channel per line with the
//! start of its gain; each channel `c` has a tunable parameter `c.k` and an output `c.y = k t`.
//!
//! Two definitions live in one process through the exported functions (this test binary
//! expands `fmi2_exports!` as an FMU's cdylib does): each instance answers its own value
//! references and has its own modelDescription and token, a GUID of the other definition is
//! refused, and so are the FMU states of the other definition.

use std::collections::BTreeMap;
use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use trackvehicle_fmi2::c_api::bindings::{
    fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Status_fmi2Error as ERROR,
    fmi2Status_fmi2OK as OK,
};
use trackvehicle_fmi2::c_api::instance::{Callbacks, Instance};
use trackvehicle_fmi2::c_api::snapshot::Snapshot;
use trackvehicle_fmi2::description::{model_description, variables_markdown};
use trackvehicle_fmi2::fmu::{
    Causality, Clock, Dependencies, DependencyKind, DocsInfo, FmiState, FmuError, FmuModel,
    LogSink, ModelInfo, ScalarType, Status, Table, Value, Variability, Variable,
};

#[derive(Debug, Clone, Copy)]
enum Access {
    Gain(usize),
    Output(usize),
}

/// One definition: what `channels.txt` says, and the table built from it.
struct Definition {
    name: String,
    starts: Vec<f64>,
    table: Table<Access>,
}

/// Every definition read so far, by the text of its file: instances of one definition share a
/// table (and so a token), and a table lives as long as the process (`FmuModel::table`).
static DEFINITIONS: Mutex<BTreeMap<String, &'static Definition>> = Mutex::new(BTreeMap::new());

fn leak(s: String) -> &'static str {
    Box::leak(s.into_boxed_str())
}

impl Definition {
    fn parse(text: &str) -> Result<Definition, FmuError> {
        let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
        let name = lines
            .next()
            .ok_or_else(|| {
                FmuError::Model("channels.txt is empty; the first line is the model name".into())
            })?
            .to_string();
        let (mut rows, mut starts) = (Vec::new(), Vec::new());
        for (i, line) in lines.enumerate() {
            let (channel, start) = line
                .split_once(' ')
                .and_then(|(c, k)| Some((c, k.trim().parse::<f64>().ok()?)))
                .ok_or_else(|| {
                    FmuError::Model(format!(
                        "channels.txt: {line:?} is not \"<channel> <gain>\""
                    ))
                })?;
            let k = leak(format!("{channel}.k"));
            let row = |name, causality, variability, access, initial| Variable {
                name,
                description: "",
                causality,
                variability,
                ty: ScalarType::Real,
                unit: None,
                display_unit: None,
                access,
                group: None,
                initial,
                step: Dependencies::NONE,
            };
            rows.push(row(
                k,
                Causality::Parameter,
                Variability::Tunable,
                Access::Gain(i),
                Dependencies::NONE,
            ));
            rows.push(row(
                leak(format!("{channel}.y")),
                Causality::Output,
                Variability::Continuous,
                Access::Output(i),
                Dependencies::on(Box::leak(Box::new([k])), DependencyKind::Dependent),
            ));
            starts.push(start);
        }
        Ok(Definition {
            name,
            starts,
            table: Table::new(rows),
        })
    }

    /// The definition in `text`, read once per distinct text.
    fn interned(text: String) -> Result<&'static Definition, FmuError> {
        let mut known = DEFINITIONS.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(d) = known.get(&text) {
            return Ok(d);
        }
        let d: &'static Definition = Box::leak(Box::new(Definition::parse(&text)?));
        known.insert(text, d);
        Ok(d)
    }
}

struct Channels {
    definition: &'static Definition,
    gains: Vec<f64>,
    clock: Clock,
}

impl Channels {
    fn of(definition: &'static Definition) -> Channels {
        Channels {
            definition,
            gains: definition.starts.clone(),
            clock: Clock::default(),
        }
    }
}

impl FmuModel for Channels {
    type Access = Access;
    type Saved = Clock;

    const INFO: ModelInfo = ModelInfo {
        identifier: "Channels",
        description: "gains times time, one channel per line of resources/channels.txt",
        log_categories: &[
            ("logStatusWarning", "warnings"),
            ("logStatusError", "errors"),
            ("logAll", "every call"),
        ],
        default_experiment: (0.0, 1.0, 0.1),
        units: &[],
        can_interpolate_inputs: false,
        max_output_derivative_order: 0,
        provides_directional_derivative: false,
        state_magic: b"CHFMUSTA",
        state_version: 1,
        docs: DocsInfo {
            table_source: "crates/fmi2/tests/configured.rs",
            page: "-",
            command: "-",
            conventions: "",
        },
    };

    fn instantiate(resources: Option<&Path>) -> Result<Channels, FmuError> {
        let dir = resources.ok_or_else(|| {
            FmuError::Model(
                "no resources directory (fmuResourceLocation is not a file: URI)".into(),
            )
        })?;
        let file = dir.join("channels.txt");
        let text = std::fs::read_to_string(&file)
            .map_err(|e| FmuError::Model(format!("cannot read {}: {e}", file.display())))?;
        Ok(Channels::of(Definition::interned(text)?))
    }

    fn reset(&self) -> Channels {
        Channels::of(self.definition)
    }

    fn table(&self) -> &'static Table<Access> {
        &self.definition.table
    }

    fn model_name(&self) -> String {
        self.definition.name.clone()
    }

    fn exit_initialization(&mut self, _log: &dyn LogSink) -> Result<Status, FmuError> {
        Ok(Status::Ok)
    }

    fn elapsed(&self) -> f64 {
        self.clock.elapsed()
    }

    fn do_step(&mut self, h: f64, _log: &dyn LogSink) -> Result<Status, FmuError> {
        self.clock.advance(h);
        Ok(Status::Ok)
    }

    fn get_real(
        &mut self,
        _state: FmiState,
        rows: &[Access],
        out: &mut [f64],
    ) -> Result<(), FmuError> {
        for (row, o) in rows.iter().zip(out) {
            *o = match *row {
                Access::Gain(i) => self.gains[i],
                Access::Output(i) => self.gains[i] * self.clock.elapsed(),
            };
        }
        Ok(())
    }

    fn set(&mut self, row: &Access, value: Value) {
        if let (Access::Gain(i), Value::Real(x)) = (*row, value) {
            self.gains[i] = x;
        }
    }

    fn save(&self, _state: FmiState) -> Clock {
        self.clock
    }

    fn restore(&mut self, _state: FmiState, saved: &Clock) -> Result<(), FmuError> {
        self.clock = *saved;
        Ok(())
    }
}

trackvehicle_fmi2::fmi2_exports!(Channels);
use exports::*;

/// An unzipped FMU's resources directory with `channels.txt` = `text` (a space in the path,
/// so that its URI needs a percent escape), removed with the value.
struct Resources(PathBuf);

impl std::ops::Deref for Resources {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Resources {
    fn drop(&mut self) {
        if let Some(fmu) = self.0.parent() {
            let _ = std::fs::remove_dir_all(fmu);
        }
    }
}

fn resources(tag: &str, text: &str) -> Resources {
    let dir = std::env::temp_dir()
        .join(format!("fmi2 configured {}-{tag}", std::process::id()))
        .join("resources");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("channels.txt"), text).unwrap();
    Resources(dir)
}

/// fmpy's form: pathlib's as_uri, file:///... without a trailing slash, spaces as %20.
fn uri(dir: &Path) -> String {
    format!("file://{}", dir.display().to_string().replace(' ', "%20"))
}

fn callbacks() -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    }
}

/// fmi2Instantiate with `guid` and `location` (NULL for `None`).
fn instantiate(guid: &str, location: Option<&str>, cb: &fmi2CallbackFunctions) -> fmi2Component {
    let name = CString::new("test").unwrap();
    let guid = CString::new(guid).unwrap();
    let location = location.map(|l| CString::new(l).unwrap());
    let location = location.as_ref().map_or(null(), |l| l.as_ptr());
    // SAFETY: valid strings and callbacks that outlive the instance.
    unsafe { fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), location, cb, 0, 0) }
}

fn vr(model: &Channels, name: &str) -> u32 {
    match model.table().lookup(name) {
        Some((ScalarType::Real, vr)) => vr,
        other => panic!("{name}: {other:?}"),
    }
}

fn get(c: fmi2Component, vr: u32) -> (u32, f64) {
    let mut x = f64::NAN;
    // SAFETY: one value reference and room for one value.
    let status = unsafe { fmi2GetReal(c, &vr, 1, &mut x) };
    (status, x)
}

#[test]
fn two_definitions_in_one_process_each_have_their_variables_description_and_token() {
    let (dir_a, dir_b) = (
        resources("a", "Wagon\nfront 2\nrear 3\n"),
        resources("b", "Coach\nbogie1 5\n"),
    );
    let a = Channels::instantiate(Some(&dir_a)).unwrap();
    let b = Channels::instantiate(Some(&dir_b)).unwrap();
    let (xml_a, xml_b) = (model_description(&a), model_description(&b));
    assert!(xml_a.contains("modelName=\"Wagon\""), "{xml_a}");
    assert!(xml_b.contains("modelName=\"Coach\""), "{xml_b}");
    // One binary: the identifier is the type's.
    assert!(xml_a.contains("modelIdentifier=\"Channels\""));
    assert!(xml_b.contains("modelIdentifier=\"Channels\""));
    assert!(xml_a.contains("name=\"rear.y\"") && !xml_b.contains("name=\"rear.y\""));
    assert!(xml_b.contains("name=\"bogie1.k\""));
    assert!(xml_a.contains(&format!("guid=\"{}\"", a.token())));
    assert!(xml_b.contains(&format!("guid=\"{}\"", b.token())));
    assert_ne!(a.token(), b.token());
    // The same definition read again is the same table and token.
    let again = Channels::instantiate(Some(&dir_a)).unwrap();
    assert!(std::ptr::eq(again.table(), a.table()));
    assert_eq!(again.token(), a.token());
    assert!(variables_markdown(&b).contains("| `bogie1.k` | Real 0 | parameter |  | 5 |  |"));
    // The start value in the description is the definition's, whatever was set on the model.
    let mut changed = Channels::instantiate(Some(&dir_b)).unwrap();
    changed.set(&Access::Gain(0), Value::Real(9.0));
    assert_eq!(model_description(&changed), xml_b);

    let cb = callbacks();
    let ca = instantiate(a.token(), Some(&uri(&dir_a)), &cb);
    let location_b = format!("file://localhost{}/", dir_b.display()).replace(' ', "%20");
    let cb_ = instantiate(b.token(), Some(&location_b), &cb);
    assert!(!ca.is_null() && !cb_.is_null());
    let enter = |c| {
        // SAFETY: a live instance.
        unsafe {
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
            assert_eq!(fmi2EnterInitializationMode(c), OK);
        }
    };
    enter(ca);
    enter(cb_);
    // Each answers its own value references: vr 0 is front.k in one, bogie1.k in the other.
    assert_eq!(vr(&a, "front.k"), 0);
    assert_eq!(vr(&b, "bogie1.k"), 0);
    assert_eq!(get(ca, 0), (OK, 2.0));
    assert_eq!(get(cb_, 0), (OK, 5.0));
    assert_eq!(get(ca, vr(&a, "rear.k")), (OK, 3.0));
    // SAFETY: live instances.
    unsafe {
        for c in [ca, cb_] {
            assert_eq!(fmi2ExitInitializationMode(c), OK);
            assert_eq!(fmi2DoStep(c, 0.0, 0.5, 1), OK);
        }
    }
    assert_eq!(get(ca, vr(&a, "rear.y")), (OK, 1.5));
    assert_eq!(get(cb_, vr(&b, "bogie1.y")), (OK, 2.5));

    // fmi2Reset keeps the definition: the start values of this one, its value references.
    let k = vr(&a, "front.k");
    // SAFETY: a live instance, one value reference and one value.
    unsafe {
        assert_eq!(fmi2SetReal(ca, &k, 1, &7.0), OK);
        assert_eq!(get(ca, k), (OK, 7.0));
        assert_eq!(fmi2Reset(ca), OK);
    }
    enter(ca);
    assert_eq!(get(ca, k), (OK, 2.0));
    assert_eq!(get(ca, vr(&a, "rear.y")), (OK, 0.0));

    // The last: an unknown value reference puts the instance in the Error state.
    assert_eq!(get(cb_, 2).0, ERROR);
    // SAFETY: live instances, freed once.
    unsafe {
        fmi2FreeInstance(ca);
        fmi2FreeInstance(cb_);
    }
}

#[test]
fn a_guid_of_another_definition_or_no_resources_is_refused() {
    let (dir_a, dir_b) = (
        resources("c", "Wagon\nfront 2\nrear 3\n"),
        resources("d", "Coach\nbogie1 5\n"),
    );
    let a = Channels::instantiate(Some(&dir_a)).unwrap();
    let b = Channels::instantiate(Some(&dir_b)).unwrap();
    let cb = callbacks();
    // B's description (GUID) with A's resources, and the other way round.
    assert!(instantiate(b.token(), Some(&uri(&dir_a)), &cb).is_null());
    assert!(instantiate(a.token(), Some(&uri(&dir_b)), &cb).is_null());
    // The model refuses to be built without its definition: no URI, another scheme, a
    // directory without channels.txt, a malformed file.
    assert!(instantiate(a.token(), None, &cb).is_null());
    assert!(instantiate(a.token(), Some(""), &cb).is_null());
    let http = format!("http://localhost{}", dir_a.display());
    assert!(instantiate(a.token(), Some(&http), &cb).is_null());
    let empty = dir_a.parent().unwrap().join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    assert!(instantiate(a.token(), Some(&uri(&empty)), &cb).is_null());
    let bad = resources("e", "Bad\nfront two\n");
    assert!(matches!(
        Channels::instantiate(Some(&bad)),
        Err(FmuError::Model(m)) if m.contains("\"front two\" is not")
    ));
    // The right pair works.
    let c = instantiate(a.token(), Some(&uri(&dir_a)), &cb);
    assert!(!c.is_null());
    // SAFETY: a live instance, freed once.
    unsafe { fmi2FreeInstance(c) };
}

#[test]
fn a_state_of_another_definition_is_refused() {
    let (dir_a, dir_b) = (
        resources("f", "Wagon\nfront 2\nrear 3\n"),
        // The same number of parameters and inputs as A would not tell them apart: the token
        // does.
        resources("g", "Coach\nbogie1 5\nbogie2 6\n"),
    );
    let a = Channels::instantiate(Some(&dir_a)).unwrap();
    let b = Channels::instantiate(Some(&dir_b)).unwrap();
    let cb = callbacks();
    let ca = instantiate(a.token(), Some(&uri(&dir_a)), &cb);
    let cb_ = instantiate(b.token(), Some(&uri(&dir_b)), &cb);
    let cb2 = instantiate(b.token(), Some(&uri(&dir_b)), &cb);
    assert!(!ca.is_null() && !cb_.is_null() && !cb2.is_null());
    let mut state: fmi2FMUstate = null_mut();
    // SAFETY: live instances and the master's state variables and buffers.
    unsafe {
        assert_eq!(fmi2GetFMUstate(ca, &mut state), OK);
        let mut size = 0;
        assert_eq!(fmi2SerializedFMUstateSize(ca, state, &mut size), OK);
        let mut bytes = vec![0u8; size];
        assert_eq!(
            fmi2SerializeFMUstate(ca, state, bytes.as_mut_ptr() as *mut _, size),
            OK
        );
        // Its own definition takes it; another instance of the same definition as well.
        assert_eq!(fmi2SetFMUstate(ca, state), OK);
        let mut mine: fmi2FMUstate = null_mut();
        assert_eq!(fmi2GetFMUstate(cb_, &mut mine), OK);
        assert_eq!(fmi2SetFMUstate(cb2, mine), OK);
        // Another definition refuses it, in memory and serialised.
        let mut copy: fmi2FMUstate = null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(cb2, bytes.as_ptr() as *const _, size, &mut copy),
            ERROR
        );
        assert_eq!(fmi2SetFMUstate(cb_, state), ERROR);
        fmi2FreeInstance(ca);
        fmi2FreeInstance(cb_);
        fmi2FreeInstance(cb2);
    }
    // What the logger is told, below the C boundary.
    let instance = |m| {
        Instance::new(
            "test",
            Callbacks {
                logger: None,
                environment: null_mut(),
            },
            false,
            m,
        )
    };
    let mut ia = instance(Channels::instantiate(Some(&dir_a)).unwrap());
    let mut ib = instance(Channels::instantiate(Some(&dir_b)).unwrap());
    let snapshot = ia.snapshot().unwrap();
    let e = ib.restore(&snapshot).unwrap_err().0;
    assert!(
        e.contains("fmi2SetFMUstate: the state belongs to another model"),
        "{e}"
    );
    assert!(e.contains(a.token()) && e.contains(b.token()), "{e}");
    let e = Snapshot::deserialize(&snapshot.serialize(), ib.model())
        .err()
        .unwrap();
    assert!(e.contains("the state belongs to another model"), "{e}");
    assert!(Snapshot::deserialize(&snapshot.serialize(), ia.model()).is_ok());
}
