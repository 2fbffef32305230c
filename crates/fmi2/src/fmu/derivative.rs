//! Directional derivatives by parameters, numerically: what a model whose outputs are a
//! closed-form solution of its parameters (spectrum, static part, modal constants) offers in
//! Initialization Mode, where fmi2GetDirectionalDerivative may take parameters as knowns.

use super::FmuError;

/// The derivative at t = 0 of `y(t)`, the unknowns with the parameters moved along the seed by
/// t: central differences with one Richardson step, D = (4 D(t/2) - D(t)) / 3 (error O(t^4)),
/// from `t` (which should move each parameter by about 1e-4 of its value), halved until the four
/// points are `valid` (within the parameters' ranges); at the end of a range the one-sided
/// second-order difference f'(0) = (-3 f(0) + 4 f(h/2) - f(h)) / h instead.
pub fn along_seed(
    mut t: f64,
    valid: impl Fn(f64) -> bool,
    y: impl Fn(f64) -> Result<Vec<f64>, FmuError>,
) -> Result<Vec<f64>, FmuError> {
    let mut halvings = 0;
    while !(valid(t) && valid(-t)) && halvings < 8 {
        t *= 0.5;
        halvings += 1;
    }
    let central = valid(t) && valid(-t);
    let direction = if central || valid(t) { 1.0 } else { -1.0 };
    let one_sided = valid(direction * t) && valid(direction * 0.5 * t);
    if !(central || one_sided) {
        return Err(FmuError::InvalidArgument {
            function: "fmi2GetDirectionalDerivative",
            what: "a seed that leaves the parameters' ranges both ways".into(),
            allowed: "a seed along which the parameters stay in their ranges".into(),
        });
    }
    if central {
        let (a, b, c, e) = (y(t)?, y(-t)?, y(0.5 * t)?, y(-0.5 * t)?);
        Ok((0..a.len())
            .map(|j| {
                let d_t = (a[j] - b[j]) / (2.0 * t);
                let d_half = (c[j] - e[j]) / t;
                (4.0 * d_half - d_t) / 3.0
            })
            .collect())
    } else {
        let h = direction * t;
        let (a, b, c) = (y(h)?, y(0.5 * h)?, y(0.0)?);
        Ok((0..a.len())
            .map(|j| (-3.0 * c[j] + 4.0 * b[j] - a[j]) / h)
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// exp(t) and a function that only exists for t >= 0: the central and the one-sided
    /// differences give their derivatives to the formulas' orders.
    #[test]
    fn central_and_one_sided_differences_are_right() {
        let d = along_seed(1e-3, |_| true, |t| Ok(vec![t.exp(), (2.0 * t).sin()])).unwrap();
        assert!(
            (d[0] - 1.0).abs() < 1e-12 && (d[1] - 2.0).abs() < 1e-11,
            "{d:?}"
        );
        let d = along_seed(1e-4, |t| t >= 0.0, |t| Ok(vec![(1.0 + t).sqrt()])).unwrap();
        assert!((d[0] - 0.5).abs() < 1e-7, "{d:?}");
        assert!(along_seed(1e-4, |t| t == 0.0, |t| Ok(vec![t])).is_err());
    }
}
