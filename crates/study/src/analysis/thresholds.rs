//! Time spent beyond thresholds the user sets: how long the wrist was
//! flexed past one angle, or extended past another.

use jointlab_fusion::AngleSeries;

/// Seconds spent beyond each threshold.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeBeyond {
    /// Flexion above this, deg.
    pub flexion_threshold_deg: f64,
    /// Extension beyond this (flexion below its negative), deg.
    pub extension_threshold_deg: f64,
    pub flexed_s: f64,
    pub extended_s: f64,
    /// The trial's span, s.
    pub total_s: f64,
}

/// Each sample counts for the time to the next one (gaps longer than
/// `max_step_s` count for nothing: no data, no claim).
pub fn time_beyond(
    series: &AngleSeries,
    flexion_threshold_deg: f64,
    extension_threshold_deg: f64,
) -> TimeBeyond {
    const MAX_STEP_S: f64 = 0.1;
    let mut out = TimeBeyond {
        flexion_threshold_deg,
        extension_threshold_deg,
        flexed_s: 0.0,
        extended_s: 0.0,
        total_s: 0.0,
    };
    for pair in series.samples.windows(2) {
        let dt = pair[1].time_s - pair[0].time_s;
        if !(0.0..=MAX_STEP_S).contains(&dt) {
            continue;
        }
        out.total_s += dt;
        let f = pair[0].flexion_deg;
        if f > flexion_threshold_deg {
            out.flexed_s += dt;
        } else if f < -extension_threshold_deg {
            out.extended_s += dt;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use jointlab_fusion::AngleSample;

    #[test]
    fn a_known_square_wave() {
        // 10 s: 3 s at 50 deg, 2 s at -40 deg, 5 s at 0.
        let samples = (0..1000)
            .map(|k| {
                let t = k as f64 / 100.0;
                let f = if t < 3.0 {
                    50.0
                } else if t < 5.0 {
                    -40.0
                } else {
                    0.0
                };
                AngleSample {
                    time_s: t,
                    flexion_deg: f,
                    deviation_deg: 0.0,
                }
            })
            .collect();
        let b = time_beyond(
            &AngleSeries {
                samples,
                ..Default::default()
            },
            30.0,
            30.0,
        );
        assert!(
            (b.flexed_s - 3.0).abs() < 0.02 && (b.extended_s - 2.0).abs() < 0.02,
            "{b:?}"
        );
        assert!((b.total_s - 9.99).abs() < 0.02);
    }
}
