//! The battery's charge from its voltage, read on ADC0 through a 1:2
//! divider against the 3.3 V supply.

/// The ADC's reference (the sensor's regulated supply), mV.
pub const REFERENCE_MV: u32 = 3_300;
/// A single-cell LiPo: empty and full, mV.
pub const EMPTY_MV: u32 = 3_300;
pub const FULL_MV: u32 = 4_200;
/// Below this the divider is not fitted (or the wire is off): unknown.
pub const ABSENT_MV: u32 = 2_500;

/// The battery voltage in mV for a 10-bit reading of the divided voltage.
pub fn battery_mv(adc: u16) -> u32 {
    2 * u32::from(adc.min(1023)) * REFERENCE_MV / 1023
}

/// Charge in percent (linear between empty and full), `None` when unknown.
pub fn percent(adc: u16) -> Option<u8> {
    let mv = battery_mv(adc);
    if mv < ABSENT_MV {
        return None;
    }
    let above_empty = mv.saturating_sub(EMPTY_MV).min(FULL_MV - EMPTY_MV);
    Some((above_empty * 100 / (FULL_MV - EMPTY_MV)) as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_the_lipo_range_and_tells_an_absent_divider() {
        // 3.75 V at the cell is 1.875 V at ADC0: 581 counts.
        assert_eq!(percent(581), Some(49));
        assert_eq!(percent(1023), Some(100)); // 6.6 V: clipped to full
        assert_eq!(percent(500), Some(0)); // 3.23 V: empty
        assert_eq!(percent(0), None);
        assert_eq!(percent(300), None); // 1.9 V: no cell there
    }
}
