//! The driver's supervisor against the simulator: unplug, stall, refused connections and bad
//! scans, each followed by a reconnect or a gap and a resumed stream.

mod common;

use common::{changing_scene, expected_ranges, pty_sim, ranges_at, serial, tcp, tcp_serve};
use common::{tcp_sim, UTM_FULL};
use hokuyo_sim::{Faults, Mode, SimConfig};
use scip::Supervisor;
use scip::SupervisorConfig;
use scip::{ConnectOptions, Device, Error, Event, Model, Scan, ScanEncoding, StreamSpec};
use std::time::Duration;

/// What a consumer saw, in order, with scans reduced to their sensor time.
#[derive(Debug, PartialEq, Eq)]
enum Seen {
    Connected { reconnected: bool, amax: u32 },
    Scan(u64),
    Gap { link_lost: bool },
    Retry { attempt: u32, delay_ms: u128 },
}

/// The next `n` events; every scan must pass `check`.
fn watch<T, F>(sup: &mut Supervisor<T, F>, n: usize, check: impl Fn(&Scan)) -> Vec<Seen>
where
    T: std::io::Read + std::io::Write,
    F: FnMut() -> std::io::Result<T>,
{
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
                check(scan);
                Seen::Scan(scan.sensor_time_ms)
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

/// A check that a scan shows the changing scene at its own time.
fn scene_at_its_time(scan: &Scan) {
    assert_eq!(scan.ranges, ranges_at(scan.sensor_time_ms, UTM_FULL));
}

fn config(reply_ms: u64) -> SupervisorConfig {
    SupervisorConfig {
        reply_timeout: Duration::from_millis(reply_ms),
        ..SupervisorConfig::default()
    }
}

const CONNECTED: Seen = Seen::Connected {
    reconnected: false,
    amax: 1080,
};
const RECONNECTED: Seen = Seen::Connected {
    reconnected: true,
    amax: 1080,
};

#[test]
fn tcp_unplug_reconnects_and_resumes_with_a_discontinuity() {
    // The sensor boots in time-adjust mode and boots again when unplugged: both handshakes
    // must leave that mode.
    let sim_config = SimConfig {
        boot_time_adjust: true,
        log_requests: true,
        faults: Faults {
            drop_after_scans: Some(3),
            reboot_on_drop: true,
            ..Faults::default()
        },
        ..SimConfig::for_model(Model::Ust10lx)
    };
    let (addr, sim) = tcp_sim(sim_config);
    let mut sup = Supervisor::new(|| tcp(addr), config(300));
    let room = expected_ranges(Model::Ust10lx);
    let seen = watch(&mut sup, 8, |scan| assert_eq!(scan.ranges, room));
    let t: Vec<u64> = seen
        .iter()
        .filter_map(|s| match s {
            Seen::Scan(t) => Some(*t),
            _ => None,
        })
        .collect();
    assert_eq!(
        seen,
        [
            CONNECTED,
            Seen::Scan(t[0]),
            Seen::Scan(t[0] + 25),
            Seen::Scan(t[0] + 50),
            Seen::Gap { link_lost: true },
            RECONNECTED,
            Seen::Scan(t[3]),
            Seen::Scan(t[3] + 25),
        ]
    );
    let stats = sup.stats();
    assert_eq!(
        (stats.disconnects, stats.reconnects, stats.discontinuities),
        (1, 1, 1)
    );
    assert_eq!(stats.scans, 5);
    let dev = sup.stop().unwrap().expect("connected");
    assert!(dev.stream().is_none());
    drop(dev);
    let sensor = sim.stop().unwrap();
    let sim_stats = sensor.stats();
    assert_eq!((sim_stats.drops, sim_stats.connections), (1, 2));
    assert_eq!(sensor.mode(), Mode::Scip20);
    let left_time_adjust = sensor.requests().iter().filter(|r| *r == "TM2").count();
    assert_eq!(left_time_adjust, 2, "{:?}", sensor.requests());
}

#[test]
fn pty_unplug_is_a_dead_link_then_survived_by_reopening_the_link() {
    let faults = Faults {
        drop_after_scans: Some(2),
        drop_repeatedly: true,
        ..Faults::default()
    };
    let (_dir, link, sim) = pty_sim(SimConfig {
        faults,
        ..SimConfig::default()
    });
    // One connection: the vanished peer is an error that says the link is dead, not a hang.
    let named = ConnectOptions {
        endpoint: link.display().to_string(),
        ..ConnectOptions::default()
    };
    let mut dev = Device::connect_with(serial(&link).unwrap(), &named).unwrap();
    dev.start_stream(StreamSpec::full(
        &dev.parameters().clone(),
        ScanEncoding::Range,
    ))
    .unwrap();
    dev.next_scan().unwrap();
    dev.next_scan().unwrap();
    let err = dev.next_scan().unwrap_err();
    assert!(!err.link_is_alive(), "{err}");
    assert!(
        matches!(
            err,
            Error::Io { .. } | Error::Disconnected | Error::Timeout { .. }
        ),
        "{err}"
    );
    if let Error::Io { .. } = err {
        let named = format!("transport error on {}: ", link.display());
        assert!(err.to_string().starts_with(&named), "{err}");
    }
    drop(dev);
    // A supervisor reopens the re-created link after every unplug.
    let path = link.clone();
    let quick = SupervisorConfig {
        initial_backoff: Duration::from_millis(20),
        ..config(1000)
    };
    let mut sup = Supervisor::new(move || serial(&path), quick);
    let room = expected_ranges(Model::Ubg04lxF01);
    // The simulator re-creates the link after each unplug; an open that comes before it is a retry
    // (seen once in a CI run, before the first connection). Retries are left out; every other
    // event keeps its order, and the retries stay few.
    let mut seen = Vec::new();
    let mut retries = 0;
    while seen.len() < 12 {
        match watch(&mut sup, 1, |scan| assert_eq!(scan.ranges, room)).remove(0) {
            Seen::Retry { .. } => retries += 1,
            event => seen.push(event),
        }
        assert!(retries <= 20, "{retries} retries: {seen:?}");
    }
    let short: Vec<&str> = seen
        .iter()
        .map(|s| match s {
            Seen::Connected { reconnected, .. } if *reconnected => "reconnected",
            Seen::Connected { .. } => "connected",
            Seen::Scan(_) => "scan",
            Seen::Gap { link_lost: true } => "lost",
            _ => "other",
        })
        .collect();
    assert_eq!(
        short[..4],
        ["connected", "scan", "scan", "lost"],
        "{short:?}"
    );
    assert_eq!(
        short[4..8],
        ["reconnected", "scan", "scan", "lost"],
        "{short:?}"
    );
    drop(sup);
    assert!(sim.stop().unwrap().stats().drops >= 3);
}

#[test]
fn stall_times_out_and_reconnects() {
    let faults = Faults {
        stall_after_scans: Some(2),
        stall_for: Duration::from_secs(3600),
        stall_ends_with_connection: true,
        ..Faults::default()
    };
    let sim_config = SimConfig {
        faults,
        ..SimConfig::for_model(Model::Utm30lx)
    };
    let (addr, sim) = tcp_serve(changing_scene(sim_config));
    let mut sup = Supervisor::new(|| tcp(addr), config(400));
    let seen = watch(&mut sup, 6, scene_at_its_time);
    let Seen::Scan(t0) = seen[1] else {
        panic!("{seen:?}")
    };
    assert_eq!(
        seen[..4],
        [
            CONNECTED,
            Seen::Scan(t0),
            Seen::Scan(t0 + 25),
            Seen::Gap { link_lost: true }
        ]
    );
    assert_eq!(seen[4], RECONNECTED);
    assert!(matches!(seen[5], Seen::Scan(t) if t > t0 + 400), "{seen:?}");
    let stats = sup.stats();
    assert_eq!((stats.timeouts, stats.reconnects), (1, 1));
    drop(sup);
    assert_eq!(sim.stop().unwrap().stats().stalls, 1);
}

#[test]
fn a_hung_sensor_is_retried_until_it_answers_again() {
    // The stall outlasts the connection: reconnect handshakes time out until it ends.
    let faults = Faults {
        stall_after_scans: Some(3),
        stall_for: Duration::from_millis(1500),
        ..Faults::default()
    };
    let sim_config = SimConfig {
        faults,
        ..SimConfig::for_model(Model::Utm30lx)
    };
    let (addr, sim) = tcp_serve(changing_scene(sim_config));
    let quick = SupervisorConfig {
        initial_backoff: Duration::from_millis(20),
        ..config(400)
    };
    let mut sup = Supervisor::new(|| tcp(addr), quick);
    let mut seen = Vec::new();
    while seen.iter().filter(|s| matches!(s, Seen::Scan(_))).count() < 6 {
        seen.extend(watch(&mut sup, 1, scene_at_its_time));
        assert!(seen.len() < 40, "{seen:?}");
    }
    assert_eq!(seen[0], CONNECTED);
    assert!(matches!(
        seen[1..4],
        [Seen::Scan(_), Seen::Scan(_), Seen::Scan(_)]
    ));
    assert_eq!(seen[4], Seen::Gap { link_lost: true });
    let retries = seen
        .iter()
        .filter(|s| matches!(s, Seen::Retry { .. }))
        .count();
    assert!(retries >= 1, "{seen:?}");
    assert_eq!(seen.iter().filter(|s| **s == RECONNECTED).count(), 1);
    assert!(matches!(seen.last(), Some(Seen::Scan(_))));
    let stats = sup.stats();
    assert_eq!(stats.timeouts, 1 + retries as u64, "{stats:?}");
    drop(sup);
    assert_eq!(sim.stop().unwrap().stats().stalls, 1);
}

#[test]
fn refused_connections_back_off_then_connect() {
    let (addr, _sim) = tcp_serve(changing_scene(SimConfig::for_model(Model::Ust10lx)));
    let mut refusals = 3;
    let connect = || {
        if refusals > 0 {
            refusals -= 1;
            return Err(std::io::Error::new(
                std::io::ErrorKind::ConnectionRefused,
                "unplugged",
            ));
        }
        tcp(addr)
    };
    let named = SupervisorConfig {
        endpoint: addr.to_string(),
        ..config(300)
    };
    let mut sup = Supervisor::new(connect, named);
    // The failure names where the sensor is.
    match sup.next_event() {
        Event::Retrying {
            attempt: 1,
            delay,
            error,
        } => {
            assert_eq!(delay, Duration::from_millis(200));
            assert_eq!(
                error.to_string(),
                format!("transport error on {addr}: unplugged")
            );
        }
        other => panic!("{other:?}"),
    }
    let seen = watch(&mut sup, 4, scene_at_its_time);
    let retry = |attempt, delay_ms| Seen::Retry { attempt, delay_ms };
    assert_eq!(seen[..3], [retry(2, 400), retry(3, 800), CONNECTED]);
    assert!(matches!(seen[3], Seen::Scan(_)), "{seen:?}");
}

#[test]
fn bad_scans_are_gaps_without_reconnecting() {
    let faults = Faults {
        corrupt_data_of: vec![1, 2],
        ..Faults::default()
    };
    let sim_config = SimConfig {
        faults,
        ..SimConfig::for_model(Model::Ust10lx)
    };
    let (addr, _sim) = tcp_serve(changing_scene(sim_config));
    let mut sup = Supervisor::new(|| tcp(addr), config(300));
    let seen = watch(&mut sup, 5, scene_at_its_time);
    let Seen::Scan(t0) = seen[1] else {
        panic!("{seen:?}")
    };
    let gap = Seen::Gap { link_lost: false };
    assert_eq!(
        seen,
        [
            CONNECTED,
            Seen::Scan(t0),
            gap,
            Seen::Gap { link_lost: false },
            Seen::Scan(t0 + 75)
        ]
    );
    let stats = sup.stats();
    assert_eq!(
        (stats.checksum_errors, stats.reconnects, stats.disconnects),
        (2, 0, 0)
    );
}

#[test]
fn supervisor_rides_through_corruption_and_repeated_drops() {
    let faults = Faults {
        checksum_error_rate: 0.2,
        seed: 7,
        drop_after_scans: Some(15),
        drop_repeatedly: true,
        ..Faults::default()
    };
    let (addr, sim) = tcp_sim(SimConfig {
        faults,
        ..SimConfig::for_model(Model::Ust10lx)
    });
    let mut sup = Supervisor::new(|| tcp(addr), config(500));
    let (mut scans, mut gaps, mut connects) = (0, 0, 0);
    let mut last_time: Option<u64> = None;
    while scans < 60 {
        match sup.next_event() {
            Event::Scan(scan) => {
                assert_eq!(scan.ranges.len(), 1081);
                if let Some(prev) = last_time {
                    assert!(scan.sensor_time_ms > prev);
                }
                last_time = Some(scan.sensor_time_ms);
                scans += 1;
            }
            Event::Discontinuity(gap) => {
                gaps += 1;
                if gap.link_lost {
                    last_time = None;
                }
            }
            Event::Connected { reconnected, .. } => {
                assert_eq!(reconnected, connects > 0);
                connects += 1;
            }
            Event::Retrying { error, .. } => panic!("simulator refused a connection: {error}"),
        }
    }
    let stats = sup.stats();
    drop(sup);
    let sim_stats = sim.stop().unwrap().stats();
    assert!(connects >= 4, "{stats:?}");
    assert_eq!(stats.reconnects, connects - 1);
    assert_eq!(sim_stats.connections, connects);
    assert!(
        stats.checksum_errors > 0 && stats.checksum_errors <= sim_stats.corrupted_scans,
        "{stats:?} {sim_stats:?}"
    );
    assert_eq!(gaps, stats.discontinuities);
    assert_eq!(stats.scans, 60);
}
