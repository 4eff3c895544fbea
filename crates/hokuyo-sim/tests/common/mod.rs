//! Helpers shared by the integration tests: simulators on real loopback TCP and real
//! pseudo-terminals, and driver connections to them.

#![allow(dead_code)]

use hokuyo_sim::TcpServer;
use hokuyo_sim::{Profile, PtyServer, RangeSource, SimConfig, SimSensor, SimThread, StaticRoom};
use scip::transport::{connect_tcp, open_serial};
use scip::{Model, ScanRange};
use std::net::{SocketAddr, TcpStream};
use std::path::PathBuf;
use std::time::Duration;

/// Read timeout of driver transports (the driver retries reads until its reply timeout).
pub const IO_TIMEOUT: Duration = Duration::from_millis(50);

/// Every step of a UTM-30LX or UST-10LX.
pub const UTM_FULL: ScanRange = ScanRange {
    start: 0,
    end: 1080,
    cluster: 0,
};

/// What the simulator reports for steps `AMIN..=AMAX` of `model` looking at the default room.
pub fn expected_ranges(model: Model) -> Vec<u32> {
    let profile = Profile::of(model);
    let p = &profile.parameters;
    let geometry = geom::ScanGeometry::from(p);
    let mut raw = vec![0; p.amax as usize + 1];
    StaticRoom::default().ranges(0, p, &mut raw);
    raw[p.amin as usize..]
        .iter()
        .map(|&r| {
            if geometry.is_valid_range(r) {
                r
            } else {
                profile.no_return
            }
        })
        .collect()
}

/// A simulator serving TCP on an ephemeral loopback port.
pub fn tcp_sim(config: SimConfig) -> (SocketAddr, SimThread) {
    tcp_serve(SimSensor::new(config).unwrap())
}

/// `sensor` serving TCP on an ephemeral loopback port.
pub fn tcp_serve(sensor: SimSensor) -> (SocketAddr, SimThread) {
    let server = TcpServer::bind("127.0.0.1:0").unwrap();
    let addr = server.local_addr();
    (addr, server.spawn(sensor))
}

/// A driver-side TCP connection to `addr`.
pub fn tcp(addr: SocketAddr) -> std::io::Result<TcpStream> {
    connect_tcp(&addr.ip().to_string(), addr.port(), IO_TIMEOUT)
}

/// A simulator serving a pseudo-terminal linked in a fresh temporary directory. Keep the
/// directory alive as long as the link is used.
pub fn pty_sim(config: SimConfig) -> (tempfile::TempDir, PathBuf, SimThread) {
    pty_serve(SimSensor::new(config).unwrap())
}

/// `sensor` serving a pseudo-terminal linked in a fresh temporary directory.
pub fn pty_serve(sensor: SimSensor) -> (tempfile::TempDir, PathBuf, SimThread) {
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("ttyACM-sim");
    let server = PtyServer::create(&link).unwrap();
    (dir, link, server.spawn(sensor))
}

/// The range of step `step` in the scan completed `t_ms` after the simulator started, in a
/// scene that changes with every scan (inside every model's `[DMIN, DMAX]`).
pub fn range_at(t_ms: u64, step: usize) -> u32 {
    ((300 + 7 * step as u64 + 13 * t_ms) % 4000 + 100) as u32
}

/// A simulator whose scene is [`range_at`]: with the timer starting at 0, a scan's time stamp
/// is the `t_ms` of its ranges, so a test knows every value of every scan.
pub fn changing_scene(config: SimConfig) -> SimSensor {
    assert_eq!(
        config.timer_start_ms, 0,
        "time stamps must equal scene times"
    );
    let scene = |t_ms: u64, _: &scip::Parameters, out: &mut [u32]| {
        for (step, range) in out.iter_mut().enumerate() {
            *range = range_at(t_ms, step);
        }
    };
    SimSensor::with_source(config, Box::new(scene)).unwrap()
}

/// The ranges of steps `range.start..=range.end` (cluster 1) of the scan stamped `t_ms` in
/// [`changing_scene`].
pub fn ranges_at(t_ms: u64, range: ScanRange) -> Vec<u32> {
    (range.start..=range.end)
        .map(|step| range_at(t_ms, usize::from(step)))
        .collect()
}

/// A driver-side serial connection to the pseudo-terminal at `link`.
pub fn serial(link: &std::path::Path) -> std::io::Result<Box<dyn serialport::SerialPort>> {
    open_serial(link.to_str().unwrap(), 115_200, IO_TIMEOUT)
}
