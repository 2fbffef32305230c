//! One input of TrackIrregularity: the track position of a contact point, its history and the
//! derivatives the master set, from which the rate of the irregularity under the wheel follows
//! (module docs of `irregularity`, "Rates").

/// One input: the track position of a contact point, its history and its derivatives (module
/// docs, "Rates"). Times are the model's time since the start.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Contact {
    /// The position now [m]: as set, or extrapolated over the last step.
    pub(super) x: f64,
    /// When `x` was set or extrapolated to.
    pub(super) at: f64,
    /// The latest earlier value (time, x).
    pub(super) before: Option<(f64, f64)>,
    /// x', x'' as set by fmi2SetRealInputDerivatives at `derivatives_at`.
    derivatives: [f64; 2],
    derivatives_at: Option<f64>,
    /// x', x'' at the end of a step over which x was extrapolated.
    carried: Option<[f64; 2]>,
}

impl Contact {
    pub fn new(x: f64) -> Contact {
        Contact {
            x,
            at: 0.0,
            before: None,
            derivatives: [0.0; 2],
            derivatives_at: None,
            carried: None,
        }
    }

    /// The master set the position to `x` at time `now`.
    pub fn set(&mut self, now: f64, x: f64) {
        if now > self.at {
            self.before = Some((self.at, self.x));
            self.at = now;
        }
        self.x = x;
        self.carried = None;
    }

    /// The master set the derivative of `order` (1 or 2) to `d` at time `now`.
    pub fn set_derivative(&mut self, now: f64, order: usize, d: f64) {
        if self.derivatives_at != Some(now) {
            self.derivatives = [0.0; 2];
            self.derivatives_at = Some(now);
        }
        self.derivatives[order - 1] = d;
    }

    /// A step from t0 by h to t1: the input is extrapolated if derivatives were set at t0,
    /// else held.
    pub fn step(&mut self, t0: f64, h: f64, t1: f64) {
        if self.derivatives_at == Some(t0) {
            let [d1, d2] = self.derivatives;
            self.before = Some((self.at, self.x));
            self.x += d1 * h + 0.5 * d2 * h * h;
            self.at = t1;
            self.carried = Some([d1 + d2 * h, d2]);
        }
    }

    /// x', x'' at `now`.
    pub fn rates(&self, now: f64) -> [f64; 2] {
        if self.derivatives_at == Some(now) {
            return self.derivatives;
        }
        if let (Some(c), true) = (self.carried, self.at == now) {
            return c;
        }
        match self.before {
            Some((t, x)) if self.at > t => [(self.x - x) / (self.at - t), 0.0],
            _ => [0.0; 2],
        }
    }

    /// Refuses what no instance can have (for a deserialised FMU state): a value that is not
    /// finite, an earlier position that is not earlier.
    pub fn check(&self) -> Result<(), String> {
        let (t, x) = self.before.unwrap_or((0.0, 0.0));
        let values = [
            self.x,
            self.at,
            t,
            x,
            self.derivatives[0],
            self.derivatives[1],
        ]
        .into_iter()
        .chain(self.derivatives_at)
        .chain(self.carried.into_iter().flatten());
        if values.into_iter().any(|v| !v.is_finite()) {
            return Err("a contact position, time or rate is not finite in the state".into());
        }
        if self.before.is_some_and(|(t, _)| t >= self.at) {
            return Err("the earlier contact position is not earlier".into());
        }
        Ok(())
    }
}
