//! What to change when the spectrum cannot be solved: for each parameter that differs from the
//! defaults, the value nearest to the one given (moved towards the default, the others as
//! given) for which it solves, found by bisection within a budget of time. The solver's own
//! error says where it stopped (a vehicle mode reaching the cut, a count that failed); this says
//! which parameter put the model there and how far it can go.

use std::time::{Duration, Instant};

use super::error::ModelError;
use super::foundation::{FoundationChoice, Layers, LAYER_PARAMETERS};
use super::params::{Params, Track};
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

/// One number the search may move: a parameter of [`Params`] or, on a layered foundation, a
/// layer value, whose default is the typical track's with as many layers
/// ([`Layers::typical_two_layer`], [`Layers::typical_three_layer`]).
struct Knob {
    name: &'static str,
    unit: &'static str,
    given: f64,
    default: f64,
    what: Setter,
}

enum Setter {
    /// The k-th of [`Params::names`].
    Param(usize),
    /// The k-th of [`LAYER_PARAMETERS`].
    Layer(usize),
}

impl Knob {
    /// `p` with this number set to `x`.
    fn set(&self, p: &Params, x: f64) -> Params {
        match self.what {
            Setter::Param(k) => p.with_value(k, x),
            Setter::Layer(k) => {
                let mut choice = FoundationChoice::of(p.track.layers);
                choice.values[k] = x;
                Params {
                    track: Track {
                        layers: choice.layers(),
                        ..p.track
                    },
                    ..*p
                }
            }
        }
    }

    /// How far the given value is from the default (log scale where both are positive).
    fn change(&self) -> f64 {
        let (g, x) = (self.given, self.default);
        if g > 0.0 && x > 0.0 {
            (g / x).ln().abs()
        } else {
            (g - x).abs() / x.abs().max(1.0)
        }
    }
}

/// Every number of `p` the search may move, with its default.
fn knobs(p: &Params) -> Vec<Knob> {
    let d = Params::default();
    let names = Params::names();
    let mut out: Vec<Knob> = (0..names.len())
        .map(|k| Knob {
            name: names[k],
            unit: p.value(k).1,
            given: p.value(k).0,
            default: d.value(k).0,
            what: Setter::Param(k),
        })
        .collect();
    if let Some(layers) = p.track.layers {
        let typical = match layers.subgrade {
            None => Layers::typical_two_layer(),
            Some(_) => Layers::typical_three_layer(),
        };
        let (given, default) = (layers.values(), typical.values());
        for (k, (g, x)) in given.iter().zip(&default).enumerate() {
            out.push(Knob {
                name: LAYER_PARAMETERS[k].name,
                unit: LAYER_PARAMETERS[k].unit,
                given: *g,
                default: *x,
                what: Setter::Layer(k),
            });
        }
    }
    out
}

/// The parameters of `p` (whose spectrum fails) that, alone moved towards their defaults, make
/// it solvable, most changed first, searched for at most `budget`. On a layered foundation its
/// layer values are among them, their defaults the typical track's with as many layers.
pub fn remedies(p: &Params, budget: Duration) -> Vec<Remedy> {
    let start = Instant::now();
    let mut changed: Vec<(Knob, f64)> = knobs(p)
        .into_iter()
        .map(|k| {
            let c = k.change();
            (k, c)
        })
        .filter(|(_, c)| *c > 1e-12)
        .collect();
    changed.sort_by(|a, b| b.1.total_cmp(&a.1));
    let solves = |q: &Params| q.validate_ranges().is_ok() && Spectrum::solve(q).is_ok();
    let mut out = Vec::new();
    for (knob, _) in changed {
        if start.elapsed() > budget {
            break;
        }
        let (given, default) = (knob.given, knob.default);
        // t = 0: the default (with the others as given), t = 1: as given (fails).
        if !solves(&knob.set(p, default)) {
            continue;
        }
        let (mut ok, mut bad) = (0.0, 1.0);
        for _ in 0..STEPS {
            if start.elapsed() > budget {
                break;
            }
            let t = 0.5 * (ok + bad);
            if solves(&knob.set(p, between(default, given, t))) {
                ok = t;
            } else {
                bad = t;
            }
        }
        out.push(Remedy {
            name: knob.name,
            unit: knob.unit,
            given,
            works: between(default, given, ok),
            default,
        });
    }
    out
}

/// Every number that differs from its default moved the same fraction of the way towards it
/// (log scale), the largest fraction of the given values that solves: the values, or `None` if
/// even the defaults fail or the budget ran out first.
pub fn jointly(p: &Params, budget: Duration) -> Option<Vec<Remedy>> {
    let start = Instant::now();
    let all = knobs(p);
    let at = |t: f64| {
        all.iter()
            .fold(*p, |q, k| k.set(&q, between(k.default, k.given, t)))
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
    Some(
        all.iter()
            .filter(|k| k.given != k.default)
            .map(|k| Remedy {
                name: k.name,
                unit: k.unit,
                given: k.given,
                works: between(k.default, k.given, ok),
                default: k.default,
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
