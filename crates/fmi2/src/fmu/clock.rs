//! The time since the start time as a double-double sum of the communication steps: no drift
//! over any number of steps, so every fmi2DoStep can check the master's communication point
//! against it. For models without a time of their own (TrackVehicle's modal state carries its
//! own, the same sum). The FMI layer knows no physics, so it keeps its own two-part sum
//! (Knuth's TwoSum) rather than the physics crate's double-double type.

/// The elapsed time as hi + lo, |lo| <= ulp(hi)/2.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Clock {
    hi: f64,
    lo: f64,
}

impl Clock {
    /// Time since the start [s].
    pub fn elapsed(&self) -> f64 {
        self.hi + self.lo
    }

    /// After a step of h: hi + h exactly as s + e (TwoSum, Knuth TAOCP 4.2.2), e added to lo
    /// and renormalised (Fast2Sum, |s| >= |lo| after a step of a positive h).
    pub fn advance(&mut self, h: f64) {
        let s = self.hi + h;
        let b = s - self.hi;
        let e = (self.hi - (s - b)) + (h - b);
        let lo = self.lo + e;
        self.hi = s + lo;
        self.lo = lo - (self.hi - s);
    }

    /// Refuses what no sum of steps gives (for a deserialised FMU state): a negative or
    /// non-finite time, or a low part beyond the high part's rounding.
    pub fn check(&self) -> Result<(), String> {
        let (hi, lo) = (self.hi, self.lo);
        if !(hi.is_finite() && lo.is_finite()) {
            return Err("the time since the start is not finite in the state".into());
        }
        if hi < 0.0 || lo.abs() > hi * f64::EPSILON {
            return Err(format!(
                "the time since the start ({hi} + {lo}) is not a sum of steps"
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_million_steps_of_a_millisecond_make_a_thousand_seconds() {
        let mut c = Clock::default();
        for _ in 0..1_000_000 {
            c.advance(1e-3);
        }
        // The f64 sum drifts by about 1e-10 s here; the double-double sum is 1000 to rounding
        // of its parts (1e-3 itself is not exact: 1e6 of it is 1000 + 2e-14).
        assert!((c.elapsed() - 1000.0).abs() < 1e-12, "{}", c.elapsed());
        assert_eq!(c.check(), Ok(()));
    }

    #[test]
    fn what_no_sum_of_steps_gives_is_refused() {
        for (hi, lo) in [
            (-1.0, 0.0),
            (1.0, 1e-10),
            (f64::NAN, 0.0),
            (1.0, f64::INFINITY),
        ] {
            assert!(Clock { hi, lo }.check().is_err(), "{hi} + {lo}");
        }
        assert_eq!(Clock { hi: 1.0, lo: 1e-17 }.check(), Ok(()));
    }
}
