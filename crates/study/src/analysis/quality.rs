//! Quality flags in plain words: what a clinician should know before
//! trusting a trial's numbers ("0.6 s of data missing at 1:23").

use super::clock;
use crate::model::Trial;
use jointlab_fusion::{AngleSeries, Caveat, Role, SensorSeries, TwoSensorInput};

/// Counts at or beyond this magnitude are taken as a saturated gyroscope.
pub const SATURATION_COUNTS: f64 = 32_700.0;
/// A stretch without samples longer than this is reported, ms.
pub const GAP_REPORTED_MS: i64 = 300;
/// Packet loss above this is reported, percent.
pub const LOSS_REPORTED_PERCENT: f64 = 5.0;
/// Deviation at rest moving by more than this between the first and last
/// rest suggests a sensor moved on the skin, deg.
pub const SLIP_DEG: f64 = 10.0;

/// What a flag is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FlagKind {
    Gap,
    Loss,
    Saturation,
    Slip,
    Short,
    Interrupted,
    /// Packets the sensor's firmware flagged as an IMU error, left out.
    ImuError,
    /// What the method could not tell from the recording.
    Caveat(Caveat),
}

impl FlagKind {
    pub fn label(self) -> &'static str {
        match self {
            FlagKind::Gap => "gap",
            FlagKind::Loss => "loss",
            FlagKind::Saturation => "saturation",
            FlagKind::Slip => "slip",
            FlagKind::Short => "short",
            FlagKind::Interrupted => "interrupted",
            FlagKind::ImuError => "imu-error",
            FlagKind::Caveat(Caveat::MountingNotIdentified) => "mounting",
            FlagKind::Caveat(Caveat::DeviationNotMeasured) => "hinge",
            FlagKind::Caveat(Caveat::FlexionOrDeviation) => "plane",
            FlagKind::Caveat(Caveat::SignUnknown) => "sign",
            FlagKind::Caveat(Caveat::ZeroUnknown) => "zero",
            FlagKind::Caveat(Caveat::HeadingUnobservable) => "heading",
        }
    }
}

/// One flag: its kind, where in the trial (s), and the sentence.
#[derive(Clone, Debug, PartialEq)]
pub struct Flag {
    pub kind: FlagKind,
    pub at_s: Option<f64>,
    pub text: String,
}

fn flag(kind: FlagKind, at_s: Option<f64>, text: String) -> Flag {
    Flag { kind, at_s, text }
}

/// Every flag of a trial, in time order (trial-wide ones first).
pub fn flags(trial: Option<&Trial>, input: &TwoSensorInput, series: &AngleSeries) -> Vec<Flag> {
    let mut out = Vec::new();
    let first_ms = input.hand.timestamp_ms.first().copied().unwrap_or(0);
    let duration_s = series.samples.last().map_or(0.0, |s| s.time_s);
    if duration_s < 5.0 {
        out.push(flag(
            FlagKind::Short,
            None,
            format!("only {duration_s:.1} s long: the methods settle over the first 4 s, so the angles may not be trustworthy"),
        ));
    }
    for caveat in series.caveats.iter() {
        out.push(flag(
            FlagKind::Caveat(caveat),
            None,
            caveat.sentence().to_owned(),
        ));
    }
    if let Some(t) = trial {
        if t.was_interrupted {
            out.push(flag(FlagKind::Interrupted, None, "the recording was interrupted (a closed tab or a crash) and resumed or closed afterwards".into()));
        }
        if t.loss_percent() > LOSS_REPORTED_PERCENT {
            out.push(flag(
                FlagKind::Loss,
                None,
                format!(
                    "{:.1} % of the packets were lost on the radio link",
                    t.loss_percent()
                ),
            ));
        }
        for g in &t.gaps {
            out.push(flag(
                FlagKind::Gap,
                Some(g.at_s),
                format!(
                    "{:.1} s with no data at all at {} (the receiver stopped)",
                    g.length_s,
                    clock(g.at_s)
                ),
            ));
        }
    }
    // A sample's place in the trial, s: the hand's own clock from its first
    // sample (the output's time base); the forearm's through the common time
    // base, since its own clock starts anywhere.
    let hand_first_aligned = input.hand.aligned().next();
    let trial_s = |s: &jointlab_fusion::SensorSeries, k: usize| -> f64 {
        if std::ptr::eq(s, &input.hand) {
            (s.timestamp_ms[k] - first_ms) as f64 / 1000.0
        } else {
            match ((k < s.len()).then(|| s.aligned_ms(k)), hand_first_aligned) {
                (Some(at), Some(first)) => (at - first) / 1000.0,
                _ => (s.timestamp_ms[k] - s.timestamp_ms[0]) as f64 / 1000.0,
            }
        }
    };
    for (role, s) in [(Role::Hand, &input.hand), (Role::Forearm, &input.forearm)] {
        for (k, pair) in s.timestamp_ms.windows(2).enumerate() {
            let gap = pair[1] - pair[0];
            if gap > GAP_REPORTED_MS {
                let at_s = trial_s(s, k);
                out.push(flag(
                    FlagKind::Gap,
                    Some(at_s),
                    format!(
                        "{:.1} s of {role} data missing at {}",
                        gap as f64 / 1000.0,
                        clock(at_s)
                    ),
                ));
            }
        }
        for (first, last, count) in imu_error_episodes(&s.imu_error_ms) {
            // On the hand's clock from its first kept sample; the forearm's
            // through its first sample's place on the common time base.
            let place = |own_ms: i64| match (s.timestamp_ms.first(), s.aligned().next()) {
                (Some(&own0), Some(aligned0)) => {
                    let aligned = aligned0 + (own_ms - own0) as f64;
                    if std::ptr::eq(s, &input.hand) {
                        (own_ms - first_ms) as f64 / 1000.0
                    } else {
                        hand_first_aligned.map_or(0.0, |h| (aligned - h) / 1000.0)
                    }
                }
                _ => 0.0,
            };
            let (at_s, until_s) = (place(first), place(last));
            out.push(flag(
                FlagKind::ImuError,
                Some(at_s),
                format!(
                    "the {role} sensor reported its motion sensor failing from {} to {} ({count} samples, values frozen): those samples were left out of the angles",
                    clock(at_s),
                    clock(until_s)
                ),
            ));
        }
        let limit = SATURATION_COUNTS / input.scale.gyro_lsb_per_dps;
        for episode in saturation_episodes(s, limit) {
            let at_s = trial_s(s, episode.first);
            let until_s = trial_s(s, episode.last);
            out.push(flag(
                FlagKind::Saturation,
                Some(at_s),
                format!(
                    "the {role} gyroscope saturated during fast movement from {} to {} ({} samples over {limit:.0} deg/s): angles there are less accurate",
                    clock(at_s),
                    clock(until_s),
                    episode.samples
                ),
            ));
        }
    }
    if let Some((before, after, at_s)) = deviation_shift_at_rest(input, series) {
        if (after - before).abs() > SLIP_DEG {
            out.push(flag(
                FlagKind::Slip,
                Some(at_s),
                format!("sensors may have slipped: at rest the deviation read {before:.0} deg at the start and {after:.0} deg by {}", clock(at_s)),
            ));
        }
    }
    out.sort_by(|a, b| a.at_s.unwrap_or(-1.0).total_cmp(&b.at_s.unwrap_or(-1.0)));
    out
}

/// IMU-error times (ms) within a second of each other make one episode:
/// (first, last, count).
fn imu_error_episodes(times_ms: &[i64]) -> Vec<(i64, i64, usize)> {
    let mut out: Vec<(i64, i64, usize)> = Vec::new();
    for &t in times_ms {
        match out.last_mut() {
            Some((_, last, count)) if t - *last <= 1000 => {
                *last = t;
                *count += 1;
            }
            _ => out.push((t, t, 1)),
        }
    }
    out
}

/// Saturated samples close together (within [`EPISODE_GAP_SAMPLES`]) make one episode.
struct Episode {
    first: usize,
    last: usize,
    samples: usize,
}

/// Saturated samples this far apart still belong to one episode (1 s at 100 Hz).
const EPISODE_GAP_SAMPLES: usize = 100;

fn saturation_episodes(s: &SensorSeries, limit_dps: f64) -> Vec<Episode> {
    let mut episodes: Vec<Episode> = Vec::new();
    for (k, g) in s.gyros().enumerate() {
        if !g.iter().any(|v| v.abs() >= limit_dps) {
            continue;
        }
        match episodes.last_mut() {
            Some(e) if k - e.last <= EPISODE_GAP_SAMPLES => {
                e.last = k;
                e.samples += 1;
            }
            _ => episodes.push(Episode {
                first: k,
                last: k,
                samples: 1,
            }),
        }
    }
    episodes
}

/// The deviation during the first and the last rest (both gyroscopes
/// under 5 deg/s for a second), and when the last began; `None` with fewer than two rests.
fn deviation_shift_at_rest(
    input: &TwoSensorInput,
    series: &AngleSeries,
) -> Option<(f64, f64, f64)> {
    const STILL_DPS: f64 = 5.0;
    const REST_SAMPLES: usize = 100;
    let still = |g: &[f64; 3]| g.iter().map(|v| v * v).sum::<f64>().sqrt() < STILL_DPS;
    // The hand sensor's gyro decides (the series is on its samples).
    let n = series.samples.len().min(input.hand.len());
    let mut rests: Vec<(usize, usize)> = Vec::new();
    let mut run_start = None;
    for k in 0..n {
        match (still(&input.hand.gyro_dps(k)), run_start) {
            (true, None) => run_start = Some(k),
            (false, Some(a)) => {
                if k - a >= REST_SAMPLES {
                    rests.push((a, k));
                }
                run_start = None;
            }
            _ => {}
        }
    }
    if let Some(a) = run_start {
        if n - a >= REST_SAMPLES {
            rests.push((a, n));
        }
    }
    // Skip the methods' settling time at the start.
    rests.retain(|&(_, b)| series.samples[b - 1].time_s > 5.0);
    let (first, last) = (rests.first()?, rests.last()?);
    if first == last {
        return None;
    }
    let mean = |(a, b): (usize, usize)| {
        let a = a
            .max(series.samples.partition_point(|s| s.time_s <= 5.0))
            .min(b - 1);
        series.samples[a..b]
            .iter()
            .map(|s| s.deviation_deg)
            .sum::<f64>()
            / (b - a) as f64
    };
    Some((mean(*first), mean(*last), series.samples[last.0].time_s))
}
