//! VQF's filters: a second-order Butterworth low-pass given by a time
//! constant, started from the mean of its first `tau` seconds so the
//! output never depends on one early sample.

/// Coefficients of a second-order Butterworth low-pass, `a0 = 1` implied.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Butterworth {
    pub b: [f64; 3],
    pub a: [f64; 2],
}

impl Butterworth {
    /// For time constant `tau_s` (of the step response's non-oscillating
    /// part; cut-off `sqrt(2) / (2 pi tau)`) at sampling time `ts_s`, by the
    /// bilinear transform.
    pub fn new(tau_s: f64, ts_s: f64) -> Self {
        let fc = core::f64::consts::SQRT_2 / (2.0 * core::f64::consts::PI * tau_s);
        let c = libm::tan(core::f64::consts::PI * fc * ts_s);
        let d = c * c + core::f64::consts::SQRT_2 * c + 1.0;
        let b0 = c * c / d;
        Self {
            b: [b0, 2.0 * b0, b0],
            a: [
                2.0 * (c * c - 1.0) / d,
                (1.0 - core::f64::consts::SQRT_2 * c + c * c) / d,
            ],
        }
    }

    /// The state that makes a constant input `x0` a steady output.
    fn steady_state(&self, x0: f64) -> [f64; 2] {
        [x0 * (1.0 - self.b[0]), x0 * (self.b[2] - self.a[1])]
    }
}

/// A filter over `N` channels; `Copy`, so it is saved with the estimator's state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LowPass<const N: usize> {
    /// The first `tau` seconds: the output is the running mean.
    Averaging { count: f64, sum: [f64; N] },
    /// Then the direct form II transposed difference equations.
    Running { state: [[f64; 2]; N] },
}

impl<const N: usize> Default for LowPass<N> {
    fn default() -> Self {
        LowPass::Averaging {
            count: 0.0,
            sum: [0.0; N],
        }
    }
}

impl<const N: usize> LowPass<N> {
    /// Moves a running filter to new coefficients, holding `output` as its
    /// steady value, so the output goes on from there without a jump.
    pub fn retune(&mut self, output: [f64; N], filter: &Butterworth) {
        if let LowPass::Running { state } = self {
            *state = core::array::from_fn(|i| filter.steady_state(output[i]));
        }
    }

    /// One sample through `filter`, whose time constant and sampling time
    /// decide when the averaging ends.
    pub fn step(&mut self, x: [f64; N], filter: &Butterworth, tau_s: f64, ts_s: f64) -> [f64; N] {
        match self {
            LowPass::Averaging { count, sum } => {
                *count += 1.0;
                for (s, v) in sum.iter_mut().zip(x) {
                    *s += v;
                }
                let n = *count;
                let mean: [f64; N] = core::array::from_fn(|i| sum[i] / n);
                if n * ts_s >= tau_s {
                    *self = LowPass::Running {
                        state: core::array::from_fn(|i| filter.steady_state(mean[i])),
                    };
                }
                mean
            }
            LowPass::Running { state } => core::array::from_fn(|i| {
                let [s0, s1] = state[i];
                let y = filter.b[0] * x[i] + s0;
                state[i] = [
                    filter.b[1] * x[i] - filter.a[0] * y + s1,
                    filter.b[2] * x[i] - filter.a[1] * y,
                ];
                y
            }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn averages_first_then_settles_on_a_constant_without_a_jump() {
        let ts = 0.01;
        let f = Butterworth::new(0.5, ts);
        // Unity gain at DC.
        assert!((f.b.iter().sum::<f64>() / (1.0 + f.a[0] + f.a[1]) - 1.0).abs() < 1e-12);
        let mut lp = LowPass::<1>::default();
        assert_eq!(lp.step([2.0], &f, 0.5, ts), [2.0]);
        assert_eq!(lp.step([4.0], &f, 0.5, ts), [3.0]);
        for _ in 0..48 {
            lp.step([3.0], &f, 0.5, ts);
        }
        assert!(matches!(lp, LowPass::Running { .. }));
        let y = lp.step([3.0], &f, 0.5, ts)[0];
        assert!((y - 3.0).abs() < 1e-12, "{y}");
    }
}
