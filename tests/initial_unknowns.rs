//! ModelStructure/InitialUnknowns against the models themselves (FMI 2.0 section 2.2.8): in
//! Initialization Mode each parameter and input is perturbed in turn, and every initial unknown
//! (output, calculated parameter) that moves must list it among its dependencies, for every FMU
//! of the crate. Black-box: the models are read through the FmuModel calls the glue makes, the
//! declarations are the tables' (what modelDescription.xml is generated from).

use trackvehicle::companions::irregularity::TrackIrregularity;
use trackvehicle::companions::skyhook::SkyhookController;
use trackvehicle::fmu::{Causality, FmiState, FmuModel, ScalarType, Value, Variable};
use trackvehicle::track_vehicle::TrackVehicle;

const INIT: FmiState = FmiState::InitializationMode;

/// Whether `row` depends on `known` at initialisation, as the table declares it.
fn declared<A>(row: &Variable<A>, known: &Variable<A>) -> bool {
    known.group.is_some_and(|g| row.initial.groups.contains(&g))
        || row.initial.names.contains(&known.name)
}

/// Every initial unknown of a model, read in Initialization Mode (as f64; Booleans 0 or 1).
fn unknowns<M: FmuModel>(m: &mut M) -> Vec<f64> {
    m.table()
        .rows()
        .iter()
        .filter(|v| {
            matches!(
                v.causality,
                Causality::Output | Causality::CalculatedParameter
            )
        })
        .map(|v| {
            let rows = [v.access];
            match v.ty {
                ScalarType::Real => {
                    let mut x = [0.0];
                    m.get_real(INIT, &rows, &mut x).expect("readable");
                    x[0]
                }
                ScalarType::Integer => {
                    let mut x = [0];
                    m.get_integer(INIT, &rows, &mut x).expect("readable");
                    f64::from(x[0])
                }
                ScalarType::Boolean => {
                    let mut x = [false];
                    m.get_boolean(INIT, &rows, &mut x).expect("readable");
                    f64::from(u8::from(x[0]))
                }
                ScalarType::String => unreachable!("no String output or calculated parameter"),
            }
        })
        .collect()
}

/// The known's start value changed a little: Reals by 1e-3 relative (1e-3 absolute from 0),
/// inputs by a small physical amount, Integers by one (down from above 1: the last of a list
/// of kinds stays valid), Booleans toggled, Strings (a profile file) to a profile of 0.1 mm
/// under every wheel at the release.
fn perturbed<M: FmuModel>(m: &mut M, known: &Variable<M::Access>) -> Value {
    let rows = [known.access];
    match known.ty {
        ScalarType::Real => {
            let mut x = [0.0];
            m.get_real(INIT, &rows, &mut x).expect("readable");
            let step = if x[0] == 0.0 { 1e-3 } else { 1e-3 * x[0] };
            Value::Real(within(m, known, x[0], x[0] + step))
        }
        ScalarType::Integer => {
            let mut x = [0];
            m.get_integer(INIT, &rows, &mut x).expect("readable");
            Value::Integer(if x[0] > 1 { x[0] - 1 } else { x[0] + 1 })
        }
        ScalarType::Boolean => {
            let mut x = [false];
            m.get_boolean(INIT, &rows, &mut x).expect("readable");
            Value::Boolean(!x[0])
        }
        ScalarType::String => {
            let path = std::env::temp_dir().join(format!(
                "trackvehicle-initial-unknowns-{}.csv",
                std::process::id()
            ));
            std::fs::write(&path, "x,r\n-50,0\n-49,1e-4\n49,1e-4\n50,0\n").expect("a temp file");
            Value::String(path.display().to_string())
        }
    }
}

/// `to`, or where the known's documented range (its min and max) ends before it, a step as
/// large within the range: from `x` the other way, or to the bound.
fn within<M: FmuModel>(m: &M, known: &Variable<M::Access>, x: f64, to: f64) -> f64 {
    match m.range(&known.access) {
        Some((lo, hi)) if !(lo..=hi).contains(&to) => {
            let back = x - (to - x);
            if (lo..=hi).contains(&back) {
                back
            } else if to > hi {
                hi
            } else {
                lo
            }
        }
        _ => to,
    }
}

/// The initial unknowns (outputs, calculated parameters) and the knowns (parameters, inputs)
/// of a model's table.
#[allow(clippy::type_complexity)]
fn unknown_and_known_rows<M: FmuModel>() -> (
    Vec<&'static Variable<M::Access>>,
    Vec<&'static Variable<M::Access>>,
) {
    let rows = M::instantiate(None).unwrap().table().rows();
    let of = |kinds: [Causality; 2]| {
        rows.iter()
            .filter(|v| kinds.contains(&v.causality))
            .collect::<Vec<_>>()
    };
    (
        of([Causality::Output, Causality::CalculatedParameter]),
        of([Causality::Parameter, Causality::Input]),
    )
}

/// The undeclared dependencies found: (unknown, known) names with the values before and
/// after. An unknown moves with a known if its change exceeds 1e-9 of its value and 1e-9 of its
/// largest change over all the knowns (rounding: the forced part's modal sum reproduces the
/// physical release to a few ulps of its terms, which the damper's impulse B_1 u makes large
/// next to a velocity that is zero).
fn undeclared<M: FmuModel>() -> Vec<(String, String)> {
    let (targets, knowns) = unknown_and_known_rows::<M>();
    let base = unknowns(&mut M::instantiate(None).unwrap());
    let moved: Vec<Vec<f64>> = knowns
        .iter()
        .map(|known| {
            let mut m = M::instantiate(None).unwrap();
            let value = perturbed(&mut m, known);
            m.set(&known.access, value);
            unknowns(&mut m)
        })
        .collect();
    let largest: Vec<f64> = (0..targets.len())
        .map(|t| {
            moved
                .iter()
                .map(|now| (now[t] - base[t]).abs())
                .fold(0.0, f64::max)
        })
        .collect();
    let mut found = Vec::new();
    for (known, now) in knowns.iter().zip(&moved) {
        for (t, target) in targets.iter().enumerate() {
            let (a, b) = (base[t], now[t]);
            let change = (b - a).abs();
            let moves = change > 1e-9 * a.abs().max(b.abs()) && change > 1e-9 * largest[t];
            if moves && !declared(target, known) {
                found.push((
                    target.name.to_string(),
                    format!("{} ({a:e} -> {b:e})", known.name),
                ));
            }
        }
    }
    found
}

fn check<M: FmuModel>() {
    let found = undeclared::<M>();
    assert!(
        found.is_empty(),
        "{}: initial unknowns that move with a known they do not declare: {found:?}",
        M::INFO.identifier
    );
}

#[test]
fn track_vehicle_initial_unknowns_declare_every_known_they_move_with() {
    check::<TrackVehicle>();
}

#[test]
fn track_irregularity_initial_unknowns_declare_every_known_they_move_with() {
    check::<TrackIrregularity>();
}

#[test]
fn skyhook_controller_initial_unknowns_declare_every_known_they_move_with() {
    check::<SkyhookController>();
}

struct Quiet;

impl trackvehicle::fmu::LogSink for Quiet {
    fn is_on(&self, _category: usize) -> bool {
        false
    }
    fn log(&self, _warning: bool, _category: usize, _message: &str) {}
}

/// Every Real output of TrackVehicle in `state`.
fn real_outputs(m: &mut TrackVehicle, state: FmiState) -> Vec<(&'static str, f64)> {
    TrackVehicle::default()
        .table()
        .rows()
        .iter()
        .filter(|v| v.causality == Causality::Output && v.ty == ScalarType::Real)
        .map(|v| {
            let mut x = [0.0];
            m.get_real(state, &[v.access], &mut x).expect("readable");
            (v.name, x[0])
        })
        .collect()
}

/// Outputs read in Initialization Mode, then an input set, then read again: they are what the
/// same t = 0 gives after fmi2ExitInitializationMode (the inputs act from the release, with no
/// impulse of the contact damper: no wheelset velocity), and contact1.lost follows the sign of
/// the contact force there too.
#[test]
fn outputs_read_in_initialization_mode_follow_an_input_set_there() {
    for rail_static in [false, true] {
        let name = |v: &str| {
            TrackVehicle::default()
                .table()
                .rows()
                .iter()
                .find(|r| r.name == v)
                .expect("a variable")
                .access
        };
        let mut m = TrackVehicle::default();
        m.set(&name("initial.rail_static"), Value::Boolean(rail_static));
        let before = real_outputs(&mut m, INIT);
        m.set(&name("irregularity1.r"), Value::Real(1e-3));
        m.set(&name("carbody.F"), Value::Real(1e4));
        let during = real_outputs(&mut m, INIT);
        let mut lost = [false];
        m.get_boolean(INIT, &[name("contact1.lost")], &mut lost)
            .expect("readable");
        m.exit_initialization(&Quiet).expect("initialised");
        let after = real_outputs(&mut m, FmiState::StepComplete);
        let mut lost_after = [false];
        m.get_boolean(
            FmiState::StepComplete,
            &[name("contact1.lost")],
            &mut lost_after,
        )
        .expect("readable");
        for ((n, d), (_, a)) in during.iter().zip(&after) {
            let scale = before
                .iter()
                .find(|(b, _)| b == n)
                .map_or(0.0, |(_, b)| b.abs())
                .max(a.abs());
            assert!(
                (d - a).abs() <= 1e-12 * scale + 1e-15,
                "rail_static {rail_static}: {n} reads {d:e} in Initialization Mode, {a:e} after"
            );
        }
        for v in ["wheelset1.Z_dot", "wheelset2.Z_dot", "carbody.z_dot"] {
            let (_, x) = during.iter().find(|(n, _)| *n == v).expect("an output");
            assert!(
                x.abs() < 1e-12,
                "rail_static {rail_static}: {v} = {x:e} at the release"
            );
        }
        assert!(
            lost[0] && lost_after[0],
            "contact1.F < 0 at the release: lost"
        );
    }
}

/// TrackVehicle's Real outputs and their accessors.
#[allow(clippy::type_complexity)]
fn real_outputs_of_the_table() -> (
    Vec<&'static Variable<<TrackVehicle as FmuModel>::Access>>,
    Vec<<TrackVehicle as FmuModel>::Access>,
) {
    let outputs: Vec<_> = TrackVehicle::default()
        .table()
        .rows()
        .iter()
        .filter(|v| v.causality == Causality::Output && v.ty == ScalarType::Real)
        .collect();
    let accesses = outputs.iter().map(|v| v.access).collect();
    (outputs, accesses)
}

/// fmi2GetDirectionalDerivative in Initialization Mode: the derivative of every output at the
/// release with respect to each input equals the change of the output read there when the input
/// is set (linear in the inputs: one difference is exact to rounding). It used the stepping
/// feed-through before, which holds the contact damper's impulse (a wheelset velocity per unit
/// irregularity that the release does not have).
#[test]
fn directional_derivatives_in_initialization_mode_are_those_of_the_release() {
    let rows = TrackVehicle::default().table().rows();
    let (outputs, accesses) = real_outputs_of_the_table();
    for input in rows.iter().filter(|v| v.causality == Causality::Input) {
        let mut m = TrackVehicle::default();
        let base = real_outputs(&mut m, INIT);
        let mut derivative = vec![0.0; accesses.len()];
        m.directional_derivative(INIT, &accesses, &[input.access], &[1.0], &mut derivative)
            .expect("directional derivatives");
        let delta = if input.name.contains("irregularity") {
            1e-4
        } else {
            1e3
        };
        m.set(&input.access, Value::Real(delta));
        let moved = real_outputs(&mut m, INIT);
        for (k, v) in outputs.iter().enumerate() {
            let difference = (moved[k].1 - base[k].1) / delta;
            let scale = difference.abs().max(derivative[k].abs());
            // Rounding: of the outputs (up to 1e6 N) over the difference, and of the modal
            // form's reconstruction of the release (1e-16 m/s per m of irregularity where the
            // derivative is zero); the smallest true entry is 2e-6 (1 / Theta).
            let floor = 1e-12 * base[k].1.abs().max(moved[k].1.abs()) / delta + 1e-10;
            assert!(
                (difference - derivative[k]).abs() <= 1e-9 * scale + floor,
                "d {} / d {}: {:e}, the outputs moved by {difference:e}",
                v.name,
                input.name,
                derivative[k]
            );
        }
    }
}

/// fmi2GetDirectionalDerivative in Initialization Mode with a parameter as known: for every
/// Real parameter of TrackVehicle, the derivative of every output at the release equals a
/// central difference of the outputs read there (step 1e-5 of the value, without the model's
/// Richardson step: a scheme of its own), and d/dg of the static contact forces is the mass
/// each carries by the lever rule (an analytic check).
#[test]
fn directional_derivatives_by_parameters_in_initialization_mode() {
    let rows = TrackVehicle::default().table().rows();
    let (outputs, accesses) = real_outputs_of_the_table();
    // A release from offsets, so that velocities and accelerations move with the parameters.
    let start = |m: &mut TrackVehicle| {
        for (name, x) in [
            ("initial.z1", 2e-3),
            ("initial.z2", 1e-3),
            ("initial.Z1_dot", 0.01),
        ] {
            let v = rows.iter().find(|r| r.name == name).expect("a parameter");
            m.set(&v.access, Value::Real(x));
        }
    };
    let mut checked = 0;
    for p in rows
        .iter()
        .filter(|v| v.causality == Causality::Parameter && v.ty == ScalarType::Real)
    {
        let mut m = TrackVehicle::default();
        start(&mut m);
        let mut x = [0.0];
        m.get_real(INIT, &[p.access], &mut x).expect("readable");
        let mut derivative = vec![0.0; accesses.len()];
        m.directional_derivative(INIT, &accesses, &[p.access], &[1.0], &mut derivative)
            .unwrap_or_else(|e| panic!("d / d {}: {e}", p.name));
        let h = if x[0] == 0.0 { 1e-5 } else { 1e-5 * x[0].abs() };
        let at = |value: f64| {
            let mut m = TrackVehicle::default();
            start(&mut m);
            m.set(&p.access, Value::Real(value));
            let mut y = vec![0.0; accesses.len()];
            m.get_real(INIT, &accesses, &mut y).ok().map(|()| y)
        };
        let (Some(up), Some(down)) = (at(x[0] + h), at(x[0] - h)) else {
            // At the end of its range (forced.band = 500 Hz): the model's one-sided
            // difference, not checked here.
            continue;
        };
        for (k, v) in outputs.iter().enumerate() {
            let difference = (up[k] - down[k]) / (2.0 * h);
            let size = up[k].abs().max(down[k].abs());
            // The solution is smooth in the parameters to about 2e-11 of its size (measured:
            // wheelset1.Z_ddot = 2.07 m/s2 against vehicle.l1; root refinement and modal
            // constants), which over the step is the difference's noise (1e-10, five times
            // that); outputs that are zero at the release (a velocity of the offsets') carry
            // the modal sums' rounding of the released motion (1e-16 of its 0.01 m/s), below
            // 1e-10 of 1e-4. The step's own truncation, O(h^2) = 1e-10 relative, is far below
            // the 1e-6.
            let floor = 1e-10 * size.max(1e-4) / h;
            assert!(
                (difference - derivative[k]).abs() <= 1e-6 * difference.abs() + floor,
                "d {} / d {}: {:e}, the difference {difference:e} (output {size:e})",
                v.name,
                p.name,
                derivative[k]
            );
        }
        if p.name == "g" {
            // The static force balance: each contact carries its wheelset and the carbody's
            // share by the lever rule, plus g-independent terms (the drag/traction moment), so
            // d F_i / d g = m_i + m l_j / (l1 + l2), j the other wheel.
            let q = trackvehicle::model::Params::default().vehicle;
            for (name, exact) in [
                ("contact1.F", q.m1 + q.m * q.l2 / (q.l1 + q.l2)),
                ("contact2.F", q.m2 + q.m * q.l1 / (q.l1 + q.l2)),
            ] {
                let mut m = TrackVehicle::default();
                let mut d = vec![0.0; accesses.len()];
                m.directional_derivative(INIT, &accesses, &[p.access], &[1.0], &mut d)
                    .expect("derivative");
                let k = outputs.iter().position(|v| v.name == name).expect(name);
                assert!(
                    (d[k] - exact).abs() <= 1e-9 * exact,
                    "d {name} / d g = {:e}, the lever rule {exact:e}",
                    d[k]
                );
            }
        }
        checked += 1;
    }
    assert!(checked >= 30, "{checked} parameters checked");
}

/// A base point of a model's initialisation where no dependency vanishes by the start values'
/// symmetry (a velocity of zero whatever the masses, s1 = s2 and l1 = l2 hiding the pitch):
/// every nonzero Real parameter scaled by a seeded factor between 1 and 1.25 of its own,
/// every Real parameter or input that starts at 0 set to a seeded value of its own between
/// 1e-3 and 2e-3, then `choice` (values selecting alternatives: a profile's kind, a saturated
/// controller), whose rows are left out of the scaling.
fn generic<M: FmuModel>(choice: &[(&str, Value)]) -> M {
    let mut m = M::instantiate(None).unwrap();
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut uniform = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for v in m.table().rows() {
        let chosen = choice.iter().find(|(n, _)| *n == v.name);
        if let Some((_, value)) = chosen {
            m.set(&v.access, value.clone());
            continue;
        }
        if matches!(v.causality, Causality::Parameter | Causality::Input)
            && v.ty == ScalarType::Real
        {
            let mut x = [0.0];
            m.get_real(INIT, &[v.access], &mut x).expect("readable");
            let u = uniform();
            let value = if x[0] == 0.0 {
                1e-3 * (1.0 + u)
            } else {
                x[0] * 1.25f64.powf(u)
            };
            // Within the documented range where there is one (the wheel defects' amplitudes
            // end at 1 mm).
            let value = match m.range(&v.access) {
                Some((lo, hi)) => value.clamp(lo, hi),
                None => value,
            };
            m.set(&v.access, Value::Real(value));
        }
    }
    m
}

fn current_real<M: FmuModel>(m: &mut M, v: &Variable<M::Access>) -> f64 {
    let mut x = [0.0];
    m.get_real(INIT, &[v.access], &mut x).expect("readable");
    x[0]
}

/// The converse of [`undeclared`]: the declared dependencies (unknown, known) of Real
/// unknowns along which the unknown moves (by more than `threshold` of its value, for a known
/// a tenth larger) at none of the base points `choices` (each a [`generic`] point). Integer
/// and Boolean unknowns (a count, a flag) are left out: they change in steps, not along every
/// small perturbation.
fn declared_but_still<M: FmuModel>(
    choices: &[&[(&str, Value)]],
    threshold: f64,
) -> Vec<(String, String)> {
    let (targets, knowns) = unknown_and_known_rows::<M>();
    let mut moves = vec![vec![false; targets.len()]; knowns.len()];
    for choice in choices {
        let base = unknowns(&mut generic::<M>(choice));
        for (k, known) in knowns.iter().enumerate() {
            let mut m = generic::<M>(choice);
            let value = match perturbed(&mut m, known) {
                // A tenth, so that weak dependencies (the contact damper on the carbody's
                // modes) show above rounding.
                Value::Real(x) => {
                    let now = current_real(&mut m, known);
                    Value::Real(within(&m, known, now, x + 99.0 * (x - now)))
                }
                other => other,
            };
            m.set(&known.access, value);
            let now = unknowns(&mut m);
            for t in 0..targets.len() {
                let (a, b) = (base[t], now[t]);
                moves[k][t] |= (b - a).abs() > threshold * a.abs().max(b.abs());
            }
        }
    }
    let mut found = Vec::new();
    for (k, known) in knowns.iter().enumerate() {
        for (t, target) in targets.iter().enumerate() {
            if target.ty == ScalarType::Real && declared(target, known) && !moves[k][t] {
                found.push((target.name.to_string(), known.name.to_string()));
            }
        }
    }
    found
}

/// Every declared dependency of the unknowns `which` moves them at one of the base points.
fn check_declared_move<M: FmuModel>(
    choices: &[&[(&str, Value)]],
    threshold: f64,
    which: impl Fn(&str) -> bool,
) {
    let found: Vec<_> = declared_but_still::<M>(choices, threshold)
        .into_iter()
        .filter(|(unknown, _)| which(unknown))
        .collect();
    assert!(
        found.is_empty(),
        "{}: {} declared dependencies along which the unknown does not move: {found:?}",
        M::INFO.identifier,
        found.len()
    );
}

/// The converse for TrackVehicle's spectrum (v_critical, every mode's frequency and damping):
/// exactly the parameters that move them are declared (the constant load g, vehicle.h,
/// vehicle.a and the vehicle's parameters are not v_critical's; before, every parameter was
/// declared for each). Its channel outputs (positions, velocities, forces at the release) are
/// left to the first direction: at the release their dependencies are structurally a subset of
/// the declared ones (the offsets are reproduced exactly by the modal sum, the static part does
/// not feel the dampers), but that subset shows only as changes at the modal sum's rounding,
/// 1e-12 to 1e-9 of a value, where a threshold cannot tell a weak dependency (the contact
/// damper on the carbody's modes, 1e-9 for a tenth more k_H) from none; over-declaring is what
/// FMI allows (a master then recomputes more than it needs, nothing is wrong).
#[test]
fn track_vehicle_spectrum_declares_exactly_the_parameters_it_moves_with() {
    use Value::{Boolean, Integer};
    check_declared_move::<TrackVehicle>(
        &[
            &[("initial.rail_static", Boolean(false))],
            &[("initial.rail_static", Boolean(true))],
            // The layers' parameters move the spectrum on the three-layer foundation.
            &[("track.foundation", Integer(2))],
        ],
        // (The roots converge to rounding; the contact damper moves the carbody's frequencies
        // by 1e-10 for a tenth more k_H.)
        1e-12,
        |name| name == "v_critical" || name.starts_with("mode["),
    );
}

/// The converse for TrackIrregularity, at one base point per profile kind with the contact
/// points inside the defect: every declared dependency moves its unknown at one of them;
/// random.rms declared on the random profile's parameters alone (before: on every profile
/// parameter). The rates are left out: at initialisation they follow the input derivatives set
/// there, which are not variables a perturbation can reach.
#[test]
fn track_irregularity_declares_only_what_moves_its_unknowns() {
    use Value::{Integer, Real};
    let kind = |k: i32| {
        [
            ("profile.kind", Integer(k)),
            ("profile.x0", Real(20.0)),
            ("contact1.x", Real(21.0)),
            ("contact2.x", Real(23.0)),
        ]
    };
    let (a, b, c, d) = (kind(1), kind(2), kind(3), kind(4));
    check_declared_move::<TrackIrregularity>(&[&a, &b, &c, &d], 1e-9, |name| {
        !name.ends_with("_dot")
    });
}

/// The converse for SkyhookController, unsaturated and saturated, with a groundhook gain:
/// actuator i's force declares its own lever L_i only (before: both).
#[test]
fn skyhook_controller_declares_only_what_moves_its_unknowns() {
    use Value::Real;
    check_declared_move::<SkyhookController>(
        &[
            &[("c_ground", Real(2e4))],
            &[("c_ground", Real(2e4)), ("F_max", Real(1.0))],
        ],
        1e-9,
        |_| true,
    );
}
