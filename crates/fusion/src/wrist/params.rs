//! The wrist method's settings. Every one is a time, an angle or a rate,
//! so none depends on the sampling rate.

use super::lever::LeverParams;
use crate::vqf::VqfParams;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WristParams {
    /// Each sensor's VQF. The MPU-9150's gyroscope offsets reach 20 deg/s
    /// (its data sheet's zero-rate tolerance), far beyond the reference's
    /// 2 deg/s bias clip, which would also keep rest from ever being
    /// detected; and with no still start the bias must be learnt in motion,
    /// so its initial uncertainty is 3 deg/s rather than 0.5.
    pub vqf: VqfParams,
    /// The causal form's inclination time constant, s (the offline form
    /// keeps `vqf.tau_acc_s`). A gyroscope's scale error makes a filter lag
    /// by about rate × error × tau; the offline form cancels that lag by
    /// pairing a forward and a backward pass, the causal form cannot, so it
    /// leans on the accelerometer sooner. Its errors then show more (3 s
    /// read the thesis's synchronised steppers 1.56 times the offline
    /// error; 1.5 s, 1.43 times).
    pub streaming_tau_acc_s: f64,
    /// The bias's initial uncertainty when a pass starts from a bias an
    /// earlier pass learnt (the offline form), deg/s.
    pub seeded_bias_sigma_dps: f64,
    /// The inclination correction's time constant while the accelerometer
    /// can be trusted more than usual (at rest, where it reads gravity
    /// alone; in the first seconds; after a saturation), s.
    pub fast_tau_acc_s: f64,
    /// The start's fast correction waits while the sensor turns faster
    /// than this, deg/s: then the accelerometer also feels the motion's own
    /// accelerations.
    pub fast_max_rate_dps: f64,
    /// Nearly still: turning slower than this, deg/s, with the
    /// accelerometer within `still_g` of 1 g. The accelerometer then reads
    /// gravity alone, so the fast correction applies (VQF's own rest
    /// detection needs 1.5 s, longer than a rig's holds).
    pub still_rate_dps: f64,
    /// See `still_rate_dps`, g.
    pub still_g: f64,
    /// How long after the first sample the fast correction lasts, s.
    pub warmup_s: f64,
    /// How long after a saturation the fast correction lasts, s.
    pub recovery_s: f64,
    /// A sensor is disturbed when its accelerometer's magnitude is this far from 1 g.
    pub disturbance_g: f64,
    /// Largest sample interval that is not a gap, in nominal intervals.
    pub gap_intervals: f64,
    /// A gap at least this long is integrated blind (the rate over it is
    /// unknown), so the fast correction follows it, s.
    pub blind_gap_s: f64,
    /// How fast the relative heading follows the 2-DoF constraint, s.
    pub heading_tau_s: f64,
    /// How long a hand sample waits for the forearm sample after it before
    /// the forearm is extrapolated from its rate, s.
    pub forearm_wait_s: f64,
    /// The longest clipped stretch the gyroscope reconstruction bridges, s;
    /// it is also the streaming form's longest added delay.
    pub declip_max_s: f64,
    /// The time over which confidence returns after the start, a gap or a
    /// saturation, s.
    pub settle_s: f64,
    /// The causal form's fit of each accelerometer's lever arm
    /// ([`super::lever`]), on a unit whose history showed its gyroscope.
    pub lever: LeverParams,
}

impl Default for WristParams {
    fn default() -> Self {
        Self {
            vqf: VqfParams {
                bias_clip_dps: 20.0,
                bias_sigma_init_dps: 3.0,
                ..VqfParams::default()
            },
            streaming_tau_acc_s: 1.5,
            seeded_bias_sigma_dps: 0.5,
            fast_tau_acc_s: 0.2,
            fast_max_rate_dps: 30.0,
            still_rate_dps: 5.0,
            still_g: 0.03,
            warmup_s: 3.0,
            recovery_s: 2.0,
            disturbance_g: 0.15,
            gap_intervals: 1.5,
            blind_gap_s: 0.1,
            heading_tau_s: 1.0,
            forearm_wait_s: 0.1,
            declip_max_s: 0.12,
            settle_s: 2.0,
            lever: LeverParams::default(),
        }
    }
}

impl WristParams {
    /// The settings of each sensor's estimator in the causal form: VQF at
    /// `streaming_tau_acc_s`.
    pub fn causal(self) -> Self {
        Self {
            vqf: VqfParams {
                tau_acc_s: self.streaming_tau_acc_s,
                ..self.vqf
            },
            ..self
        }
    }
}
