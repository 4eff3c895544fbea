//! Real sensor captures from the protocol notes, reproduced byte for byte by the simulator fed
//! the same ranges, intensities and clock.

use hokuyo_sim::{RangeSource, SimConfig, SimSensor};
use scip::codec::decode;
use scip::{Model, Parameters};
use std::time::Duration;

/// Reports fixed values at a few steps and 0 (no return) elsewhere.
struct Fixed {
    /// `(step, range, intensity)`.
    values: Vec<(usize, u32, u32)>,
}

impl RangeSource for Fixed {
    fn ranges(&mut self, _t_ms: u64, _p: &Parameters, out: &mut [u32]) {
        out.fill(0);
        for &(step, range, _) in &self.values {
            out[step] = range;
        }
    }

    fn intensities(&mut self, _t_ms: u64, _p: &Parameters, _r: &[u32], out: &mut [u32]) {
        out.fill(0);
        for &(step, _, intensity) in &self.values {
            out[step] = intensity;
        }
    }
}

/// A UTM-class simulator showing `values` from step `first` on, whose timer reads `stamp` when
/// scan number `scan` completes (25 ms per scan).
fn utm(first: usize, values: &[(u32, u32)], stamp: &[u8], scan: u32) -> SimSensor {
    let values = values
        .iter()
        .enumerate()
        .map(|(i, &(r, n))| (first + i, r, n))
        .collect();
    let config = SimConfig {
        timer_start_ms: decode(stamp).unwrap() - 25 * scan,
        ..SimConfig::for_model(Model::Utm30lx)
    };
    SimSensor::with_source(config, Box::new(Fixed { values })).unwrap()
}

#[test]
fn gd_capture() {
    let ranges = [387, 410, 431, 452, 454, 449, 441, 441, 441, 453, 448];
    let mut sensor = utm(0, &ranges.map(|r| (r, 0)), b"G]\\V", 2);
    let mut out = Vec::new();
    sensor.receive(Duration::ZERO, b"BM\n", &mut out);
    out.clear();
    sensor.receive(
        Duration::from_millis(60),
        b"GD0000001000;GD00000999\n",
        &mut out,
    );
    let want = b"GD0000001000;GD00000999\n00P\nG]\\VF\n06306J06_07407607106i06i06i075070n\n\n";
    assert_eq!(String::from_utf8_lossy(&out), String::from_utf8_lossy(want));
}

#[test]
fn me_capture() {
    let values = [
        (1652, 443),
        (1674, 444),
        (1641, 388),
        (65533, 0),
        (65533, 0),
        (1729, 391),
        (1780, 407),
        (1872, 411),
        (1911, 438),
        (1902, 424),
        (1912, 408),
    ];
    let mut sensor = utm(100, &values, b"iSH[", 2);
    let mut out = Vec::new();
    sensor.receive(Duration::ZERO, b"ME0100011000003;ME00000222\n", &mut out);
    assert_eq!(out, b"ME0100011000003;ME00000222\n00P\n\n");
    out.clear();
    sensor.poll(Duration::from_millis(25), &mut out);
    out.clear();
    sensor.poll(Duration::from_millis(50), &mut out);
    let want = b"ME0100011000001;ME00000222\n99b\niSH[O\n\
0Id06k0J:06l0IY064?om000?om0000K10670Kd06G0M@06K0Mg06f0M^06X0Mh0G\n6Hn\n\n";
    assert_eq!(String::from_utf8_lossy(&out), String::from_utf8_lossy(want));
}

#[test]
fn md_capture() {
    let mut values = vec![(65533, 0); 9];
    values.extend([(1688, 0), (1690, 0)]);
    let mut sensor = utm(100, &values, b"Cl21", 2);
    let mut out = Vec::new();
    sensor.receive(Duration::ZERO, b"MD0100011000003;MD00000222\n", &mut out);
    out.clear();
    sensor.poll(Duration::from_millis(25), &mut out);
    out.clear();
    sensor.poll(Duration::from_millis(50), &mut out);
    let want = b"MD0100011000001;MD00000222\n99b\nCl21B\n?om?om?om?om?om?om?om?om?om0JH0JJi\n\n";
    assert_eq!(String::from_utf8_lossy(&out), String::from_utf8_lossy(want));
}
