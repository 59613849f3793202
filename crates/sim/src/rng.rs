//! The simulator's random source: a seeded PCG, split into independent
//! streams per component so that changing one component's draws does not
//! shift every other component's.

use rand::{Rng, SeedableRng};
use rand_distr::{Distribution, StandardNormal};
use rand_pcg::Pcg64Mcg;

#[derive(Clone, Debug)]
pub struct SimRng(Pcg64Mcg);

impl SimRng {
    /// A stream for one component: `seed` is the scenario seed, `stream` names the component.
    pub fn new(seed: u64, stream: u64) -> Self {
        let mixed = seed
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .wrapping_add(stream.wrapping_mul(0xD1B5_4A32_D192_ED03));
        Self(Pcg64Mcg::seed_from_u64(mixed))
    }

    /// Standard normal.
    pub fn normal(&mut self) -> f64 {
        StandardNormal.sample(&mut self.0)
    }

    /// Uniform in `[low, high)`.
    pub fn uniform(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.0.random::<f64>()
    }

    /// `true` with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.0.random::<f64>() < p
    }

    /// A vector of three independent normals scaled by `sigma`.
    pub fn normal3(&mut self, sigma: f64) -> glam::DVec3 {
        glam::DVec3::new(self.normal(), self.normal(), self.normal()) * sigma
    }

    pub fn below(&mut self, n: u32) -> u32 {
        self.0.random_range(0..n.max(1))
    }
}
