//! The device and the supervisor over real loopback TCP against the scripted sensor: unplug,
//! stall and refused connections, each followed by a reconnect and a resumed stream.

mod common;

use common::{range_of, tcp_sensor, Script};
use scip::transport::connect_tcp;
use scip::{Device, Event, ScanEncoding, Supervisor, SupervisorConfig};
use std::net::TcpStream;
use std::time::Duration;

/// What a consumer saw, in order, with scans reduced to (time stamp, first range).
#[derive(Debug, PartialEq, Eq)]
enum Seen {
    Connected { reconnected: bool, amax: u32 },
    Scan(u32, u32),
    Gap { link_lost: bool },
    Retry { attempt: u32, delay_ms: u128 },
}

fn watch<F: FnMut() -> std::io::Result<TcpStream>>(
    sup: &mut Supervisor<TcpStream, F>,
    n: usize,
) -> Vec<Seen> {
    (0..n)
        .map(|_| match sup.next_event() {
            Event::Connected {
                parameters,
                reconnected,
                ..
            } => Seen::Connected {
                reconnected,
                amax: parameters.amax,
            },
            Event::Scan(scan) => {
                assert_eq!(scan.ranges.len(), 1081);
                Seen::Scan(scan.timestamp, scan.ranges[0])
            }
            Event::Discontinuity(gap) => Seen::Gap {
                link_lost: gap.link_lost,
            },
            Event::Retrying { attempt, delay, .. } => Seen::Retry {
                attempt,
                delay_ms: delay.as_millis(),
            },
        })
        .collect()
}

fn utm(script: Script) -> Script {
    Script {
        params: scip::Model::Ust10lx.parameters(),
        stamp_step: 25,
        ..script
    }
}

fn config() -> SupervisorConfig {
    SupervisorConfig {
        reply_timeout: Duration::from_millis(300),
        ..SupervisorConfig::default()
    }
}

#[test]
fn device_over_tcp_with_crlf_line_ends() {
    let (port, _log) = tcp_sensor(vec![utm(Script {
        line_end: b"\r\n",
        ..Script::default()
    })]);
    let io = connect_tcp("127.0.0.1", port, Duration::from_millis(100)).unwrap();
    let mut dev = Device::connect(io).unwrap();
    assert_eq!(dev.parameters().dmax, 30_000);
    let range = scip::ScanRange {
        start: 0,
        end: 1080,
        cluster: 0,
    };
    let scan = dev.single_scan(ScanEncoding::Range, range).unwrap();
    let want: Vec<u32> = (0..1081).map(|i| range_of(0, i)).collect();
    assert_eq!(scan.ranges, want);
}

#[test]
fn unplug_reconnects_and_resumes_with_a_discontinuity() {
    let first = utm(Script {
        hang_up_after: Some(3),
        ..Script::default()
    });
    let second = utm(Script {
        first_stamp: 0,
        time_adjust: true,
        ..Script::default()
    });
    let (port, log) = tcp_sensor(vec![first, second]);
    let mut sup = Supervisor::new(
        || connect_tcp("127.0.0.1", port, Duration::from_millis(100)),
        config(),
    );
    let seen = watch(&mut sup, 8);
    let scan = |n: usize, stamp: u32| Seen::Scan(stamp, range_of(n, 0));
    assert_eq!(
        seen,
        [
            Seen::Connected {
                reconnected: false,
                amax: 1080
            },
            scan(0, 1000),
            scan(1, 1025),
            scan(2, 1050),
            Seen::Gap { link_lost: true },
            Seen::Connected {
                reconnected: true,
                amax: 1080
            },
            scan(0, 0),
            scan(1, 25),
        ]
    );
    let stats = sup.stats();
    assert_eq!(
        (stats.disconnects, stats.reconnects, stats.discontinuities),
        (1, 1, 1)
    );
    assert_eq!(stats.scans, 5);
    assert_eq!(log.lock().unwrap().connections, 2);
    let dev = sup.stop().unwrap().expect("connected");
    assert!(dev.stream().is_none());
}

#[test]
fn stall_times_out_and_reconnects() {
    let first = utm(Script {
        stall_after: Some(2),
        ..Script::default()
    });
    let (port, _log) = tcp_sensor(vec![first, utm(Script::default())]);
    let config = SupervisorConfig {
        reply_timeout: Duration::from_millis(400),
        ..config()
    };
    let mut sup = Supervisor::new(
        || connect_tcp("127.0.0.1", port, Duration::from_millis(100)),
        config,
    );
    let seen = watch(&mut sup, 6);
    assert_eq!(seen[3], Seen::Gap { link_lost: true });
    assert_eq!(
        seen[4],
        Seen::Connected {
            reconnected: true,
            amax: 1080
        }
    );
    assert_eq!(seen[5], Seen::Scan(1000, range_of(0, 0)));
    let stats = sup.stats();
    assert_eq!((stats.timeouts, stats.reconnects), (1, 1));
}

#[test]
fn refused_connections_back_off_then_connect() {
    let (port, _log) = tcp_sensor(vec![utm(Script::default())]);
    let mut refusals = 3;
    let connect = || {
        if refusals > 0 {
            refusals -= 1;
            return Err(std::io::Error::new(
                std::io::ErrorKind::ConnectionRefused,
                "unplugged",
            ));
        }
        connect_tcp("127.0.0.1", port, Duration::from_millis(100))
    };
    let mut sup = Supervisor::new(connect, config());
    let seen = watch(&mut sup, 5);
    assert_eq!(
        seen,
        [
            Seen::Retry {
                attempt: 1,
                delay_ms: 200
            },
            Seen::Retry {
                attempt: 2,
                delay_ms: 400
            },
            Seen::Retry {
                attempt: 3,
                delay_ms: 800
            },
            Seen::Connected {
                reconnected: false,
                amax: 1080
            },
            Seen::Scan(1000, range_of(0, 0)),
        ]
    );
}

#[test]
fn bad_scans_are_gaps_without_reconnecting() {
    let script = utm(Script {
        corrupt_data: vec![1, 2],
        ..Script::default()
    });
    let (port, _log) = tcp_sensor(vec![script]);
    let mut sup = Supervisor::new(
        || connect_tcp("127.0.0.1", port, Duration::from_millis(100)),
        config(),
    );
    let seen = watch(&mut sup, 5);
    assert_eq!(
        seen[1..],
        [
            Seen::Scan(1000, range_of(0, 0)),
            Seen::Gap { link_lost: false },
            Seen::Gap { link_lost: false },
            Seen::Scan(1075, range_of(3, 0)),
        ]
    );
    let stats = sup.stats();
    assert_eq!(
        (stats.checksum_errors, stats.reconnects, stats.disconnects),
        (2, 0, 0)
    );
}
