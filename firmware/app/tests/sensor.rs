//! The sensor's tick against register-level models of its two chips.

use app::sensor::{Sensor, Settings, IMU_RETRY_TICKS};
use device_models::hal::{CountingDelay, MpuBus, RadioCe, RadioSpi};
use device_models::mpu9150::{Mpu9150Model, Sample};
use device_models::nrf24::Nrf24Model;
use jointlab_protocol::packet::{SensorId, Status};
use jointlab_protocol::radio::RadioPacket;
use std::cell::RefCell;
use std::rc::Rc;

struct Rig {
    imu: Rc<RefCell<Mpu9150Model>>,
    radio: Rc<RefCell<Nrf24Model>>,
    sensor: Sensor<MpuBus, RadioSpi, RadioCe>,
    delay: CountingDelay,
}

fn rig() -> Rig {
    let imu = Rc::new(RefCell::new(Mpu9150Model::default()));
    let radio = Rc::new(RefCell::new(Nrf24Model::default()));
    let settings = Settings {
        id: SensorId::from_number(11).unwrap(),
        imu: mpu9150::Config::default(),
        radio: nrf24::RadioConfig::default(),
    };
    let sensor = Sensor::new(
        MpuBus(imu.clone()),
        RadioSpi(radio.clone()),
        RadioCe(radio.clone()),
        settings,
    );
    Rig {
        imu,
        radio,
        sensor,
        delay: CountingDelay::default(),
    }
}

fn sample(k: i16) -> Sample {
    Sample {
        accel: [k, -k, 16_384],
        temperature: 100,
        gyro: [3 * k, 0, -7],
        mag: [10, 20, k],
    }
}

#[test]
fn start_sets_up_the_imu_as_the_thesis_did_and_the_radio_at_2_mbps() {
    let mut r = rig();
    r.sensor.start(&mut r.delay);
    assert!(r.sensor.imu_ready());
    let writes = &r.imu.borrow().writes;
    for expected in [
        (0x6B, 0x80),
        (0x6B, 0x01),
        (0x19, 9),
        (0x1A, 3),
        (0x1B, 0),
        (0x1C, 0),
        (0x37, 0x02),
    ] {
        assert!(
            writes.contains(&expected),
            "missing {expected:x?} in {writes:x?}"
        );
    }
    let radio = r.radio.borrow();
    assert_eq!(radio.register(0x05), 76, "channel");
    assert_eq!(radio.register(0x06), 0x0E, "2 Mbps, 0 dBm");
    assert_eq!(radio.register(0x11), 28, "payload length");
    assert_eq!(&radio.tx_address(), b"JLab1");
}

#[test]
fn each_tick_sends_the_sample_numbered_and_stamped() {
    let mut r = rig();
    r.sensor.start(&mut r.delay);
    for k in 0..5i16 {
        r.imu.borrow_mut().set_sample(sample(k));
        r.sensor.tick(1_000 + 10 * k as u16, Some(80), &mut r.delay);
    }
    let sent = r.radio.borrow().sent.clone();
    assert_eq!(sent.len(), 5);
    for (k, payload) in sent.iter().enumerate() {
        let p = RadioPacket::decode(payload).unwrap();
        let s = sample(k as i16);
        assert_eq!((p.accel, p.gyro), (s.accel, s.gyro));
        assert_eq!(p.timestamp_ms, 1_000 + 10 * k as i16);
        let status = p.status.unwrap();
        assert_eq!(
            (status.sequence, status.battery_percent, status.flags),
            (k as u16, Some(80), 0)
        );
        // The magnetometer reading is the one started a tick earlier.
        assert_eq!(
            p.mag,
            if k == 0 {
                [0; 3]
            } else {
                sample(k as i16 - 1).mag
            }
        );
    }
}

#[test]
fn an_imu_that_stops_answering_is_flagged_then_restarted() {
    let mut r = rig();
    r.sensor.start(&mut r.delay);
    r.imu.borrow_mut().set_sample(sample(5));
    r.sensor.tick(0, None, &mut r.delay);
    r.imu.borrow_mut().answering = false;
    let mut t = 10;
    for _ in 0..50 {
        let p = r.sensor.tick(t, None, &mut r.delay);
        t += 10;
        let status = p.status.unwrap();
        assert_ne!(status.flags & Status::IMU_ERROR, 0);
        assert_eq!(p.accel, sample(5).accel, "the last good values repeat");
    }
    r.imu.borrow_mut().answering = true;
    r.imu.borrow_mut().set_sample(sample(9));
    let mut recovered_after = None;
    for tick in 0..2 * u32::from(IMU_RETRY_TICKS) {
        let p = r.sensor.tick(t, None, &mut r.delay);
        t += 10;
        if p.status.unwrap().flags & Status::IMU_ERROR == 0 {
            assert_eq!(p.accel, sample(9).accel);
            recovered_after = Some(tick);
            break;
        }
    }
    let recovered_after = recovered_after.expect("the IMU was never restarted");
    assert!(
        recovered_after <= u32::from(IMU_RETRY_TICKS),
        "{recovered_after}"
    );
    let c = r.sensor.counters();
    assert_eq!((c.imu_errors, c.imu_restarts), (1, 1));
    // Every tick still went out, numbered without a hole.
    let sent = r.radio.borrow().sent.clone();
    let sequences: Vec<u16> = sent
        .iter()
        .map(|b| RadioPacket::decode(b).unwrap().status.unwrap().sequence)
        .collect();
    assert_eq!(sequences, (0..sequences.len() as u16).collect::<Vec<_>>());
}

#[test]
fn an_imu_missing_at_start_is_found_later() {
    let mut r = rig();
    r.imu.borrow_mut().answering = false;
    r.sensor.start(&mut r.delay);
    assert!(!r.sensor.imu_ready());
    r.imu.borrow_mut().answering = true;
    for k in 0..=u16::from(IMU_RETRY_TICKS) {
        r.sensor.tick(10 * k, None, &mut r.delay);
    }
    assert!(r.sensor.imu_ready());
    assert!(r.imu.borrow().writes.contains(&(0x19, 9)));
}

#[test]
fn saturation_is_flagged_per_sensor_kind() {
    let mut r = rig();
    r.sensor.start(&mut r.delay);
    r.imu.borrow_mut().set_sample(Sample {
        gyro: [i16::MAX, 0, 0],
        accel: [0, i16::MIN, 0],
        ..Sample::default()
    });
    let p = r.sensor.tick(0, None, &mut r.delay);
    assert_eq!(
        p.status.unwrap().flags,
        Status::GYRO_SATURATED | Status::ACCEL_SATURATED
    );
}

#[test]
fn with_no_dongle_in_range_the_ticks_go_on() {
    let mut r = rig();
    r.sensor.start(&mut r.delay);
    r.radio.borrow_mut().receiver_in_range = false;
    for k in 0..10 {
        r.sensor.tick(10 * k, None, &mut r.delay);
    }
    assert_eq!(r.sensor.counters().unacknowledged, 10);
    r.radio.borrow_mut().receiver_in_range = true;
    let p = r.sensor.tick(100, None, &mut r.delay);
    let last = r.radio.borrow().sent.last().cloned().unwrap();
    assert_eq!(RadioPacket::decode(&last).unwrap(), p);
    assert_eq!(p.status.unwrap().sequence, 10);
}

#[test]
fn a_radio_that_fails_is_set_up_again_and_the_ticks_go_on() {
    let mut r = rig();
    r.sensor.start(&mut r.delay);
    r.sensor.tick(0, None, &mut r.delay);
    r.radio.borrow_mut().connected = false;
    for k in 1..=5 {
        r.sensor.tick(10 * k, None, &mut r.delay);
    }
    assert!(
        r.sensor.counters().radio_errors >= 5,
        "{:?}",
        r.sensor.counters()
    );
    // Plugged back in with its power-on registers: configured again, sending again.
    r.radio.borrow_mut().reconnect();
    let p = r.sensor.tick(60, None, &mut r.delay);
    let radio = r.radio.borrow();
    assert_eq!(radio.register(0x05), 76, "the channel was set again");
    let last = radio.sent.last().cloned().expect("sending again");
    assert_eq!(RadioPacket::decode(&last).unwrap(), p);
    assert_eq!(
        p.status.unwrap().sequence,
        6,
        "the numbering went on through the fault"
    );
}
