//! Linear interpolation of the forearm's angle onto the hand's sample times
//! (section 5.3.6), with the "closest next point" rule.
//!
//! Eq. 5.7 pairs samples by index, which only works with no loss at all;
//! the thesis's fix is to interpolate towards the closest *next* point so
//! the result always lies inside the data. We take that literally on the
//! common time base: between the last forearm sample at or before the hand
//! time and the first one at or after it. Before the first forearm sample
//! and after the last, the nearest end value holds (no extrapolation).

use alloc::vec::Vec;

/// `y2` (at increasing times `x2`) read at each of the increasing times `x1`.
pub fn interpolate_next_point(x2: &[f64], y2: &[f64], x1: &[f64]) -> Vec<f64> {
    let n = x2.len().min(y2.len());
    if n == 0 {
        return x1.iter().map(|_| 0.0).collect();
    }
    let mut next = 0usize;
    x1.iter()
        .map(|&x| {
            // The first forearm sample at or after x (the "closest next point").
            while next < n && x2[next] < x {
                next += 1;
            }
            if next == 0 {
                y2[0]
            } else if next == n {
                y2[n - 1]
            } else {
                let (xa, xb, ya, yb) = (x2[next - 1], x2[next], y2[next - 1], y2[next]);
                if xb > xa {
                    ya + (yb - ya) * (x - xa) / (xb - xa)
                } else {
                    yb
                }
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_between_the_neighbours_and_holds_the_ends() {
        let x2 = [0.0, 10.0, 20.0, 40.0];
        let y2 = [0.0, 5.0, 10.0, 30.0];
        let out = interpolate_next_point(&x2, &y2, &[-5.0, 3.0, 10.0, 30.0, 50.0]);
        assert_eq!(out, [0.0, 1.5, 5.0, 20.0, 30.0]);
    }

    #[test]
    fn a_gap_in_the_forearm_stream_is_bridged_by_the_next_point() {
        // Forearm samples 10 and 20 lost: hand time 15 lies between 0 and 30.
        let out = interpolate_next_point(&[0.0, 30.0], &[0.0, 3.0], &[15.0]);
        assert_eq!(out, [1.5]);
    }
}
