//! One sensor's clock mapped onto the host's time base.
//!
//! Each sensor counts milliseconds from its own origin, at its own slightly
//! wrong rate (crystal drift, up to ~100 ppm). The host stamps each line on
//! arrival (`host_ms`), late by a variable USB and OS delay that is never
//! negative. So the *earliest* arrivals trace the true clock relation: the
//! fit takes the minimum of `host - sensor` in each window of sensor time
//! (the lower envelope), then a least-squares line through those minima,
//! refitted once without the windows that sit far above it (a window where
//! every line was delayed). Before that, a window further than a second
//! from a robust line (the median slope and intercept) is left out: an
//! arrival that early or that late is a corrupted host time (a value typed
//! in, a clock reset), not a delay, and one such row must not move the fit. Offset and drift come out together, so an hour
//! with 100 ppm of drift (0.36 s) stays aligned to the arrival-jitter floor.
//!
//! Without host times, [`ClockFit::first_sample`] takes the first sample as
//! time zero: two sensors are then aligned on their first samples.

use alloc::vec::Vec;

/// Width of one lower-envelope window, in sensor ms.
const WINDOW_MS: f64 = 2_000.0;
/// Window minima kept at most; past it, neighbours merge (memory stays bounded).
const MAX_WINDOWS: usize = 4096;
/// A window minimum further than this from the robust line is not an
/// arrival, ms (and further than [`CORRUPT_SPREADS`] times the spread).
const CORRUPT_MS: f64 = 1_000.0;
/// The same bound in spreads of the minima about the robust line.
const CORRUPT_SPREADS: f64 = 20.0;

/// `host_ms = offset_ms + (1 + drift) * (sensor_ms - origin_ms)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClockFit {
    /// Sensor time (ms) the fit is anchored at.
    pub origin_ms: f64,
    /// Host time (ms) of `origin_ms`.
    pub offset_ms: f64,
    /// Rate error of the sensor clock against the host, dimensionless (1e-6 = 1 ppm).
    pub drift: f64,
}

impl ClockFit {
    /// No host times: the first sample is time zero, the rate is nominal.
    pub fn first_sample(first_sensor_ms: f64) -> Self {
        Self {
            origin_ms: first_sensor_ms,
            offset_ms: 0.0,
            drift: 0.0,
        }
    }

    /// Host time (ms) of a sensor time (ms).
    pub fn to_host_ms(&self, sensor_ms: f64) -> f64 {
        self.offset_ms + (1.0 + self.drift) * (sensor_ms - self.origin_ms)
    }

    /// Fits from all (sensor ms, host ms) pairs of one sensor; `None` without pairs.
    pub fn fit(pairs: impl IntoIterator<Item = (f64, f64)>) -> Option<Self> {
        let mut fitter = ClockFitter::default();
        for (sensor, host) in pairs {
            fitter.push(sensor, host);
        }
        fitter.fit()
    }
}

/// Accumulates arrivals for a [`ClockFit`], in bounded memory, so the live
/// view can refit while the stream runs.
#[derive(Clone, Debug, Default)]
pub struct ClockFitter {
    origin_ms: Option<f64>,
    window_ms: f64,
    /// Per window: (sensor ms of the minimum, minimum of host - sensor).
    minima: Vec<(f64, f64)>,
}

impl ClockFitter {
    pub fn push(&mut self, sensor_ms: f64, host_ms: f64) {
        if !sensor_ms.is_finite() || !host_ms.is_finite() {
            return;
        }
        let origin = *self.origin_ms.get_or_insert(sensor_ms);
        if self.window_ms == 0.0 {
            self.window_ms = WINDOW_MS;
        }
        let x = sensor_ms - origin;
        let lag = host_ms - sensor_ms;
        let window = libm::floor(x / self.window_ms);
        match self.minima.last_mut() {
            Some(last) if libm::floor(last.0 / self.window_ms) == window => {
                if lag < last.1 {
                    *last = (x, lag);
                }
            }
            _ => {
                if self.minima.len() == MAX_WINDOWS {
                    self.merge_pairs();
                }
                self.minima.push((x, lag));
            }
        }
    }

    /// The current fit; `None` before the first arrival.
    pub fn fit(&self) -> Option<ClockFit> {
        let origin = self.origin_ms?;
        let first = self.minima.first()?;
        let (mut intercept, mut slope) = (first.1, 0.0);
        if self.minima.len() >= 2 {
            // Corrupted host times out: far from a line they cannot move.
            let (a, b) = robust_line(&self.minima);
            let off: Vec<f64> = self.minima.iter().map(|&(x, y)| y - (a + b * x)).collect();
            let bound = CORRUPT_MS.max(CORRUPT_SPREADS * median_abs(&off));
            let plausible = |i: usize| off[i].abs() <= bound;
            (intercept, slope) = least_squares(&self.minima, plausible)?;
            // Drop windows far above the line (every line in them delayed), refit.
            let residuals: Vec<f64> = self
                .minima
                .iter()
                .map(|&(x, y)| y - (intercept + slope * x))
                .collect();
            let spread = median_abs(&residuals).max(0.05);
            let keep = |i: usize| plausible(i) && residuals[i] <= 3.0 * spread;
            if let Some(refit) = least_squares(&self.minima, keep) {
                (intercept, slope) = refit;
            }
        }
        // lag(x) = intercept + slope * x, and host = sensor + lag.
        Some(ClockFit {
            origin_ms: origin,
            offset_ms: origin + intercept,
            drift: slope,
        })
    }

    fn merge_pairs(&mut self) {
        self.window_ms *= 2.0;
        let merged: Vec<(f64, f64)> = self
            .minima
            .chunks(2)
            .map(|pair| {
                pair.iter().copied().fold(
                    (0.0, f64::INFINITY),
                    |best, p| if p.1 < best.1 { p } else { best },
                )
            })
            .collect();
        self.minima = merged;
    }
}

/// Least squares line `y = a + b x` over the points `keep` selects.
fn least_squares(points: &[(f64, f64)], keep: impl Fn(usize) -> bool) -> Option<(f64, f64)> {
    let (mut n, mut sx, mut sy) = (0.0, 0.0, 0.0);
    for (i, &(x, y)) in points.iter().enumerate() {
        if keep(i) {
            n += 1.0;
            sx += x;
            sy += y;
        }
    }
    if n < 1.0 {
        return None;
    }
    let (mx, my) = (sx / n, sy / n);
    let (mut sxx, mut sxy) = (0.0, 0.0);
    for (i, &(x, y)) in points.iter().enumerate() {
        if keep(i) {
            sxx += (x - mx) * (x - mx);
            sxy += (x - mx) * (y - my);
        }
    }
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    Some((my - slope * mx, slope))
}

/// A line `y = a + b x` that a minority of wild points cannot move: the
/// median slope between points half the list apart, then the median
/// intercept under it. `points` are in increasing `x`.
fn robust_line(points: &[(f64, f64)]) -> (f64, f64) {
    let half = points.len() / 2;
    let mut slopes: Vec<f64> = points
        .iter()
        .zip(&points[half..])
        .filter(|(p, q)| q.0 > p.0)
        .map(|(p, q)| (q.1 - p.1) / (q.0 - p.0))
        .collect();
    let slope = median(&mut slopes).unwrap_or(0.0);
    let mut intercepts: Vec<f64> = points.iter().map(|&(x, y)| y - slope * x).collect();
    (median(&mut intercepts).unwrap_or(0.0), slope)
}

/// The median (the upper one of an even count); `None` when empty.
fn median(values: &mut [f64]) -> Option<f64> {
    values.sort_by(f64::total_cmp);
    values.get(values.len() / 2).copied()
}

fn median_abs(values: &[f64]) -> f64 {
    let mut v: Vec<f64> = values.iter().map(|r| r.abs()).collect();
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic arrival delay: 0.5 to 6 ms, with a 40 ms stall now and then.
    fn delay(k: u64) -> f64 {
        let h = k.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 40;
        let base = 0.5 + (h % 5500) as f64 / 1000.0;
        if k % 997 == 0 {
            base + 40.0
        } else {
            base
        }
    }

    #[test]
    fn recovers_offset_and_100_ppm_drift_over_an_hour() {
        let drift = 100e-6;
        let pairs = (0..360_000u64).map(|k| {
            let sensor = 5_000.0 + k as f64 * 10.0;
            let truth = 1_234_567.0 + (1.0 + drift) * (sensor - 5_000.0);
            (sensor, truth + delay(k))
        });
        let fit = ClockFit::fit(pairs).unwrap();
        assert!((fit.drift - drift).abs() < 1e-7, "drift {}", fit.drift);
        for sensor in [5_000.0, 1_805_000.0, 3_604_990.0] {
            let truth = 1_234_567.0 + (1.0 + drift) * (sensor - 5_000.0);
            let err = fit.to_host_ms(sensor) - truth;
            // The earliest arrivals are 0.5 ms late: that is the floor.
            assert!((0.0..1.5).contains(&err), "error {err} ms at {sensor}");
        }
    }

    #[test]
    fn a_few_corrupted_host_times_do_not_move_the_fit() {
        let drift = 100e-6;
        let clean: Vec<(f64, f64)> = (0..60_000u64)
            .map(|k| {
                let sensor = 5_000.0 + k as f64 * 10.0;
                (
                    sensor,
                    181_751.0 + (1.0 + drift) * (sensor - 5_000.0) + delay(k),
                )
            })
            .collect();
        let expected = ClockFit::fit(clean.iter().copied()).unwrap();
        // A host time typed as 0, one as -1e300, one a day late.
        let mut corrupted = clean.clone();
        corrupted[100].1 = 0.0;
        corrupted[30_000].1 = -1e300;
        corrupted[45_000].1 += 86_400_000.0;
        let fit = ClockFit::fit(corrupted).unwrap();
        for sensor in [5_000.0, 300_000.0, 604_990.0] {
            let err = fit.to_host_ms(sensor) - expected.to_host_ms(sensor);
            assert!(err.abs() < 0.01, "{err} ms off at {sensor}");
        }
    }

    #[test]
    fn first_sample_alignment_starts_at_zero() {
        let fit = ClockFit::first_sample(21_283.0);
        assert_eq!(fit.to_host_ms(21_283.0), 0.0);
        assert_eq!(fit.to_host_ms(21_293.0), 10.0);
    }

    #[test]
    fn a_single_arrival_gives_a_pure_offset() {
        let fit = ClockFit::fit([(100.0, 600.0)]).unwrap();
        assert_eq!(fit.to_host_ms(110.0), 610.0);
        assert_eq!(ClockFit::fit(core::iter::empty()), None);
    }
}
