//! The sampling schedule: due every `period_ms` on a wrapping 16-bit
//! millisecond clock, without drifting (deadlines advance by the period,
//! not from when the tick ran).

#[derive(Clone, Copy, Debug)]
pub struct Schedule {
    next_ms: u16,
    period_ms: u16,
}

impl Schedule {
    /// First due at `now_ms`.
    pub fn new(now_ms: u16, period_ms: u16) -> Self {
        Self {
            next_ms: now_ms,
            period_ms,
        }
    }

    /// Whether a tick is due at `now_ms`; if so, the next deadline is set.
    /// After a stall of more than one period (a slow IMU restart), ticks
    /// resume from now instead of bursting to catch up.
    pub fn due(&mut self, now_ms: u16) -> bool {
        let late_ms = now_ms.wrapping_sub(self.next_ms) as i16;
        if late_ms < 0 {
            return false;
        }
        self.next_ms = if late_ms as u16 >= self.period_ms {
            now_ms.wrapping_add(self.period_ms)
        } else {
            self.next_ms.wrapping_add(self.period_ms)
        };
        true
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::vec::Vec;

    fn ticks(schedule: &mut Schedule, from: u16, to: u32) -> u32 {
        (u32::from(from)..to)
            .filter(|&t| schedule.due(t as u16))
            .count() as u32
    }

    #[test]
    fn ticks_every_period_across_the_clock_wrap() {
        let mut s = Schedule::new(65_000, 10);
        let mut due = Vec::new();
        for t in 65_000u32..65_000 + 1_000 {
            if s.due(t as u16) {
                due.push(t);
            }
        }
        assert_eq!(due.len(), 100);
        assert!(due.windows(2).all(|w| w[1] - w[0] == 10), "{due:?}");
    }

    #[test]
    fn a_stall_resumes_without_a_burst() {
        let mut s = Schedule::new(0, 10);
        assert!(s.due(0));
        // Nothing polled for 115 ms (an IMU restart), then every ms again.
        assert!(s.due(115));
        assert!(!s.due(116));
        assert_eq!(ticks(&mut s, 117, 1_125), 100);
    }
}
