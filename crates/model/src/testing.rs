//! What the unit tests share.

/// Uniform numbers in [0, 1) from a xorshift generator with seed `seed` (nonzero): the seeded
/// random cases of the unit tests, the same on every machine.
pub(crate) fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    }
}
