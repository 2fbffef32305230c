//! The time since the start time as a double-double sum of the communication steps: no drift
//! over any number of steps, so every fmi2DoStep can check the master's communication point
//! against it. For models without a time of their own (TrackVehicle's modal state carries its
//! own, the same sum). The FMI layer knows no physics, so it keeps its own two-part sum
//! (Knuth's TwoSum) rather than the physics crate's double-double type.

use super::bytes::{StateError, StateReader, StateWriter};

/// The elapsed time as hi + lo, |lo| <= ulp(hi)/2.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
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

    /// hi, lo f64.
    pub fn write(&self, w: &mut StateWriter) {
        w.f64(self.hi);
        w.f64(self.lo);
    }

    /// As [`Clock::write`] wrote it; refuses a negative or non-finite time.
    pub fn read(r: &mut StateReader) -> Result<Clock, StateError> {
        let hi = r.finite("the time since the start")?;
        let lo = r.finite("the time since the start")?;
        if hi < 0.0 || lo.abs() > hi * f64::EPSILON {
            return Err(StateError::Invalid(format!(
                "the time since the start ({hi} + {lo}) is not a sum of steps"
            )));
        }
        Ok(Clock { hi, lo })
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
        let mut w = StateWriter::new();
        c.write(&mut w);
        let bytes = w.into_bytes();
        let back = Clock::read(&mut StateReader::new(&bytes, 0, bytes.len()));
        assert_eq!(back, Ok(c));
    }
}
