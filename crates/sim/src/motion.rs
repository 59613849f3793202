//! Two rigid bodies posed over time: the forearm and the hand (or, on a rig,
//! the two arms or the table and the moving arm). A pose is the body frame's
//! orientation in the world (world z up) and its origin's position.
//!
//! Body frames follow the contract's mounting (section 3): x points
//! proximally along the segment, z out of the dorsal skin, y = z × x. The
//! forearm's origin is the wrist centre, as is the hand's, so the wrist is
//! a pure rotation between them.

use glam::{DQuat, DVec3};

/// One body's pose at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Body frame to world frame.
    pub rotation: DQuat,
    /// Body origin in the world, metres.
    pub position_m: DVec3,
}

impl Pose {
    pub const IDENTITY: Pose = Pose {
        rotation: DQuat::IDENTITY,
        position_m: DVec3::ZERO,
    };

    /// A world point of a point given in body coordinates (metres).
    pub fn point(&self, body_point_m: DVec3) -> DVec3 {
        self.position_m + self.rotation * body_point_m
    }
}

/// Both bodies at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyPoses {
    pub forearm: Pose,
    pub hand: Pose,
}

/// A motion: both bodies as smooth functions of time (seconds). The
/// kinematics differentiates it numerically, so it must be at least twice
/// differentiable (use [`smooth_step`] and friends, not jumps).
pub trait Motion: Send + Sync {
    fn poses(&self, t_s: f64) -> BodyPoses;
    /// How long the motion lasts, seconds.
    fn duration_s(&self) -> f64;
}

/// 0 at `x <= 0`, 1 at `x >= 1`, with zero first and second derivatives at
/// both ends (quintic smootherstep): motors and people start and stop gently.
pub fn smooth_step(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * x * (x * (x * 6.0 - 15.0) + 10.0)
}

/// A piecewise-smooth trajectory through waypoints: hold, then move to the
/// next value in the given time with a smootherstep profile.
#[derive(Clone, Debug, Default)]
pub struct Trajectory {
    /// (start time s, end time s, from value, to value), in time order.
    segments: Vec<(f64, f64, f64, f64)>,
    start_value: f64,
    end_s: f64,
}

impl Trajectory {
    pub fn starting_at(value: f64) -> Self {
        Self {
            segments: Vec::new(),
            start_value: value,
            end_s: 0.0,
        }
    }

    /// The value at the end so far.
    pub fn last_value(&self) -> f64 {
        self.segments.last().map_or(self.start_value, |s| s.3)
    }

    /// Stays still for `duration_s`.
    pub fn hold(mut self, duration_s: f64) -> Self {
        self.end_s += duration_s;
        self
    }

    /// Moves to `target` at a peak speed of `peak_rate` units/s (a
    /// smootherstep's peak speed is 1.875 times its mean).
    pub fn move_to(mut self, target: f64, peak_rate: f64) -> Self {
        let from = self.last_value();
        let duration = ((target - from).abs() * 1.875 / peak_rate).max(1e-3);
        self.segments
            .push((self.end_s, self.end_s + duration, from, target));
        self.end_s += duration;
        self
    }

    /// Moves to `target` in exactly `duration_s`.
    pub fn move_in(mut self, target: f64, duration_s: f64) -> Self {
        let from = self.last_value();
        self.segments
            .push((self.end_s, self.end_s + duration_s, from, target));
        self.end_s += duration_s;
        self
    }

    pub fn duration_s(&self) -> f64 {
        self.end_s
    }

    pub fn at(&self, t_s: f64) -> f64 {
        // Binary search for the last segment starting at or before t.
        let index = self.segments.partition_point(|s| s.0 <= t_s);
        if index == 0 {
            return self.start_value;
        }
        let (start, end, from, to) = self.segments[index - 1];
        if t_s >= end {
            return to;
        }
        from + (to - from) * smooth_step((t_s - start) / (end - start))
    }
}

/// A sum of sinusoids: a smooth, non-repeating signal for human motion.
#[derive(Clone, Debug, Default)]
pub struct Wobble {
    /// (amplitude, frequency Hz, phase rad).
    pub terms: Vec<(f64, f64, f64)>,
}

impl Wobble {
    pub fn at(&self, t_s: f64) -> f64 {
        self.terms
            .iter()
            .map(|&(a, f, p)| a * (std::f64::consts::TAU * f * t_s + p).sin())
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trajectories_hold_and_move_smoothly() {
        let t = Trajectory::starting_at(0.0)
            .hold(1.0)
            .move_in(90.0, 1.0)
            .hold(0.5);
        assert_eq!(t.at(0.5), 0.0);
        assert_eq!(t.at(1.0), 0.0);
        assert!((t.at(1.5) - 45.0).abs() < 1e-9);
        assert_eq!(t.at(2.2), 90.0);
        assert_eq!(t.duration_s(), 2.5);
    }

    #[test]
    fn move_to_respects_the_peak_rate() {
        let t = Trajectory::starting_at(0.0).move_to(90.0, 90.0);
        let h = 1e-4;
        let peak = (0..1000)
            .map(|k| k as f64 * t.duration_s() / 1000.0)
            .map(|s| (t.at(s + h) - t.at(s)) / h)
            .fold(0.0, f64::max);
        assert!((peak - 90.0).abs() < 0.5, "{peak}");
    }
}
