//! What to change when the spectrum cannot be solved: for each parameter that differs from the
//! defaults, the value nearest to the one given (moved towards the default, the others as
//! given) for which it solves, found by bisection within a budget of time. The solver's own
//! error says where it stopped (a vehicle mode reaching the cut, a count that failed); this says
//! which parameter put the model there and how far it can go.

use std::time::{Duration, Instant};

use super::error::ModelError;
use super::params::Params;
use super::spectrum::Spectrum;

/// How long the search for remedies may take: it runs once, when initialisation fails.
pub const BUDGET: Duration = Duration::from_millis(400);

/// `e` with what to change appended, if it is a failure of the spectrum's solver (the vehicle
/// modes, the argument-principle count, a Newton iteration) and a parameter moved towards its
/// default makes `p` solvable; `e` itself otherwise.
pub fn explain(p: &Params, e: ModelError) -> ModelError {
    let solver = matches!(
        e,
        ModelError::TooFewVehicleModes { .. }
            | ModelError::RootCountMismatch { .. }
            | ModelError::CountFailed { .. }
            | ModelError::NoConvergence { .. }
            | ModelError::SingularModalMatrix
    );
    if !solver {
        return e;
    }
    let found = remedies(p, BUDGET);
    let remedy = if !found.is_empty() {
        describe(&found)
    } else if let Some(together) = jointly(p, BUDGET) {
        let parts: Vec<String> = together
            .iter()
            .map(|r| {
                format!(
                    "{} = {:.3e} {} (given {:e})",
                    r.name, r.works, r.unit, r.given
                )
            })
            .collect();
        format!(
            "; no single parameter moved towards its default makes it solvable, the changed \
             ones moved together do: it solves for {}",
            parts.join(", ")
        )
    } else {
        "; no parameter moved towards its default makes it solvable within the search's time: \
         start from the defaults of docs/model.md"
            .to_string()
    };
    ModelError::Diagnosed {
        error: Box::new(e),
        remedy,
    }
}

/// Bisection steps per parameter (the boundary to about 1/256 of the way in log scale).
const STEPS: usize = 8;

/// A parameter that, moved towards its default, makes the spectrum solvable.
#[derive(Debug, Clone, PartialEq)]
pub struct Remedy {
    pub name: &'static str,
    pub unit: &'static str,
    pub given: f64,
    /// The value nearest to `given` found to solve (the others as given).
    pub works: f64,
    pub default: f64,
}

/// The value a fraction t of the way from `from` to `to`: geometric between positive values of
/// one sign, linear otherwise.
fn between(from: f64, to: f64, t: f64) -> f64 {
    if from > 0.0 && to > 0.0 {
        from * (to / from).powf(t)
    } else {
        from + (to - from) * t
    }
}

/// The parameters of `p` (whose spectrum fails) that, alone moved towards their defaults, make
/// it solvable, most changed first, searched for at most `budget`.
pub fn remedies(p: &Params, budget: Duration) -> Vec<Remedy> {
    let start = Instant::now();
    let d = Params::default();
    let names = Params::names();
    let mut changed: Vec<(usize, f64)> = (0..names.len())
        .filter_map(|k| {
            let (g, _) = p.value(k);
            let (x, _) = d.value(k);
            let change = if g > 0.0 && x > 0.0 {
                (g / x).ln().abs()
            } else {
                (g - x).abs() / x.abs().max(1.0)
            };
            (change > 1e-12).then_some((k, change))
        })
        .collect();
    changed.sort_by(|a, b| b.1.total_cmp(&a.1));
    let solves = |q: &Params| q.validate_ranges().is_ok() && Spectrum::solve(q).is_ok();
    let mut out = Vec::new();
    for (k, _) in changed {
        if start.elapsed() > budget {
            break;
        }
        let (given, unit) = p.value(k);
        let (default, _) = d.value(k);
        // t = 0: the default (with the others as given), t = 1: as given (fails).
        if !solves(&p.with_value(k, default)) {
            continue;
        }
        let (mut ok, mut bad) = (0.0, 1.0);
        for _ in 0..STEPS {
            if start.elapsed() > budget {
                break;
            }
            let t = 0.5 * (ok + bad);
            if solves(&p.with_value(k, between(default, given, t))) {
                ok = t;
            } else {
                bad = t;
            }
        }
        out.push(Remedy {
            name: names[k],
            unit,
            given,
            works: between(default, given, ok),
            default,
        });
    }
    out
}

/// Every parameter that differs from the defaults moved the same fraction of the way towards
/// its default (log scale), the largest fraction of the given values that solves: the values,
/// or `None` if even the defaults fail or the budget ran out first.
pub fn jointly(p: &Params, budget: Duration) -> Option<Vec<Remedy>> {
    let start = Instant::now();
    let d = Params::default();
    let names = Params::names();
    let at = |t: f64| {
        (0..names.len()).fold(*p, |q, k| {
            q.with_value(k, between(d.value(k).0, p.value(k).0, t))
        })
    };
    let solves = |q: &Params| q.validate_ranges().is_ok() && Spectrum::solve(q).is_ok();
    if !solves(&at(0.0)) {
        return None;
    }
    let (mut ok, mut bad) = (0.0, 1.0);
    for _ in 0..STEPS {
        if start.elapsed() > budget {
            return None;
        }
        let t = 0.5 * (ok + bad);
        if solves(&at(t)) {
            ok = t;
        } else {
            bad = t;
        }
    }
    let q = at(ok);
    Some(
        (0..names.len())
            .filter(|&k| p.value(k).0 != d.value(k).0)
            .map(|k| Remedy {
                name: names[k],
                unit: p.value(k).1,
                given: p.value(k).0,
                works: q.value(k).0,
                default: d.value(k).0,
            })
            .collect(),
    )
}

/// The remedies as a sentence for an error message ("" when none was found).
pub fn describe(remedies: &[Remedy]) -> String {
    if remedies.is_empty() {
        return String::new();
    }
    let parts: Vec<String> = remedies
        .iter()
        .map(|r| {
            format!(
                "{} up to {:.3e} {} (given {:e}, default {:e})",
                r.name, r.works, r.unit, r.given, r.default
            )
        })
        .collect();
    format!(
        "; with the other parameters as given, it solves for {}",
        parts.join(", or for ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A heavily damped foundation (track.k ten times the default) loses vehicle modes beyond
    /// the cut; the diagnosis names track.k and a value that solves, between the default and the
    /// given one, and a value a little beyond it does not solve.
    #[test]
    fn a_too_heavily_damped_foundation_is_named_with_a_value_that_works() {
        let mut p = Params::default();
        p.track.k = 6e5;
        assert!(Spectrum::solve(&p).is_err());
        let r = remedies(&p, Duration::from_secs(5));
        let k = r
            .iter()
            .find(|r| r.name == "track.k")
            .expect("track.k named");
        assert!(k.works > 6e4 && k.works < 6e5, "{k:?}");
        let mut q = p;
        q.track.k = k.works;
        assert!(Spectrum::solve(&q).is_ok());
        q.track.k = k.works * (6e5 / 6e4f64).powf(1.0 / 128.0);
        assert!(
            Spectrum::solve(&q).is_err(),
            "the boundary is found to 1/256 in log scale"
        );
        assert!(describe(&r).contains("track.k up to"));
    }

    /// Both wheelsets 130 times too light (10 kg, the end of their range): neither alone moved
    /// back helps, both together do; the message then names both with values that solve.
    #[test]
    fn parameters_that_fail_only_together_are_moved_together() {
        let mut p = Params::default();
        p.vehicle.m1 = 10.0;
        p.vehicle.m2 = 10.0;
        let e = Spectrum::solve(&p).expect_err("too light wheelsets fail");
        let together = jointly(&p, Duration::from_secs(5)).expect("the defaults solve");
        let mut q = p;
        for r in &together {
            assert!(r.works > 10.0 && r.works < 1300.0, "{r:?}");
            q = q.with_value(
                Params::names().iter().position(|n| *n == r.name).unwrap(),
                r.works,
            );
        }
        assert!(Spectrum::solve(&q).is_ok());
        let message = explain(&p, e).to_string();
        assert!(
            message.contains("vehicle.m1 =") && message.contains("vehicle.m2 ="),
            "{message}"
        );
    }
}
