//! Replies checked against the verified byte strings of the protocol notes, and decoded with the
//! driver's own framer and scan decoder.

use super::*;
use crate::config::Faults;
use crate::source::RangeSource;
use scip::codec::checksum;
use scip::{Framer, Limits, Model, Scan, ScanReply};

fn sensor(model: Model) -> SimSensor {
    SimSensor::new(SimConfig::for_model(model)).unwrap()
}

fn ask(s: &mut SimSensor, now_ms: u64, request: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    s.receive(Duration::from_millis(now_ms), request, &mut out);
    out
}

fn status_reply(echo: &str, status: &str) -> Vec<u8> {
    let sum = checksum(status.as_bytes()) as char;
    format!("{echo}\n{status}{sum}\n\n").into_bytes()
}

/// Every block in `bytes`, as lines.
fn blocks(bytes: &[u8]) -> Vec<Vec<Vec<u8>>> {
    let mut framer = Framer::new(Limits::default());
    let mut all = Vec::new();
    framer.feed(bytes, |b| all.push(b.unwrap().to_lines()));
    all
}

/// Decodes every scan block in `bytes` (acks skipped).
fn scans(bytes: &[u8]) -> Vec<Scan> {
    let mut framer = Framer::new(Limits::default());
    let mut all = Vec::new();
    framer.feed(bytes, |b| {
        let mut scan = Scan::new();
        if scan.decode(&b.unwrap()).unwrap() == ScanReply::Scan {
            all.push(scan);
        }
    });
    all
}

#[test]
fn urg_pp_reply_is_byte_exact() {
    let mut s = sensor(Model::Urg04lx);
    let want = b"PP\n00P\nMODL:URG-04LX(Hokuyo Automatic Co.,Ltd.);N\nDMIN:20;4\nDMAX:5600;_\n\
ARES:1024;\\\nAMIN:44;7\nAMAX:725;o\nAFRT:384;6\nSCAN:600;e\n\n";
    assert_eq!(ask(&mut s, 0, b"PP\n"), want);
    let utm = ask(&mut sensor(Model::Utm30lx), 0, b"PP\n");
    let text = String::from_utf8(utm).unwrap();
    for line in [
        "DMIN:23;7",
        "DMAX:60000;J",
        "ARES:1440;^",
        "AMIN:0;?",
        "AMAX:1080;Z",
        "AFRT:540;0",
    ] {
        assert!(
            text.contains(&format!("\n{line}\n")),
            "{line} missing from {text}"
        );
    }
    assert!(text.contains("\nSCAN:2400;U\n"));
}

#[test]
fn laser_and_motor_statuses_match_real_sessions() {
    let mut s = sensor(Model::Urg04lx);
    assert_eq!(ask(&mut s, 0, b"BM\n"), b"BM\n00P\n\n");
    assert_eq!(ask(&mut s, 0, b"BM\n"), b"BM\n02R\n\n");
    assert_eq!(ask(&mut s, 0, b"CR00\n"), b"CR00\n03S\n\n");
    assert_eq!(ask(&mut s, 0, b"CR05\n"), b"CR05\n00P\n\n");
    assert_eq!(ask(&mut s, 0, b"CR99\n"), b"CR99\n00P\n\n");
    assert_eq!(ask(&mut s, 0, b"CR11\n"), status_reply("CR11", "01"));
    assert_eq!(
        ask(&mut sensor(Model::Utm30lx), 0, b"CR00\n"),
        b"CR00\n04T\n\n"
    );
    assert_eq!(ask(&mut s, 0, b"QT;end\n"), b"QT;end\n00P\n\n");
    assert!(!s.laser_on());
}

#[test]
fn malformed_and_unknown_requests_get_their_statuses() {
    let mut s = sensor(Model::Ubg04lxF01);
    for (line, status) in [
        ("XX", "0E"),
        ("vv", "0E"),
        ("VVX", "0C"),
        ("MD0044", "0C"),
        ("BM;abcdefghijklmnopq", "0G"),
        ("BM;ab#", "0H"),
        ("GD00x40725000", "0C"),
        ("GD00x4072500", "01"),
        ("MD004407250001x", "07"),
        ("MD0044072500x01", "06"),
        ("GD0044072600", "04"),
        ("MD0100005000000", "05"),
        ("ME0044072500000", "0E"),
        ("TM1", "04"),
        ("TM2", "03"),
        ("TM5", "01"),
        ("GD0044072500", "10"),
        ("SCIP2.0", "0E"),
        ("SS012345", "02"),
        ("SS019200", "03"),
        ("HS1", "03"),
    ] {
        let want = status_reply(line, status);
        assert_eq!(
            ask(&mut s, 0, format!("{line}\n").as_bytes()),
            want,
            "{line}"
        );
    }
    assert_eq!(s.stats().error_replies, 21);
    assert_eq!(ask(&mut s, 0, b"SS115200\n"), b"SS115200\n00P\n\n");
    assert_eq!(
        ask(&mut sensor(Model::Ust10lx), 0, b"SS115200\n"),
        b"SS115200\n0Ff\n\n"
    );
    let long = vec![b'V'; 5000];
    let reply = ask(&mut s, 0, &[&long[..], b"\n"].concat());
    assert_eq!(
        reply.len(),
        256 + "\n0Ee\n\n".len(),
        "kept part of an over-long line echoed"
    );
}

#[test]
fn lf_cr_and_crlf_all_end_lines() {
    let mut s = sensor(Model::Urg04lx);
    let out = ask(&mut s, 0, b"BM\r\nQT\rRS\n\n\r\nBM");
    assert_eq!(out, b"BM\n00P\n\nQT\n00P\n\nRS\n00P\n\n");
    // The line is completed by a later read; a split CRLF does not make an empty request.
    let out = ask(&mut s, 0, b";t\r");
    assert_eq!(out, b"BM;t\n00P\n\n");
    assert_eq!(ask(&mut s, 0, b"\n"), b"");
    assert_eq!(s.stats().requests, 4);
}

#[test]
fn version_and_status_fields_carry_valid_sums() {
    let mut s = sensor(Model::Ust10lx);
    let out = ask(&mut s, 3_292_603, b"II\n");
    let block = &blocks(&out)[0];
    let keys: Vec<String> = block[2..]
        .iter()
        .map(|l| String::from_utf8_lossy(&l[..4]).into())
        .collect();
    assert_eq!(
        keys,
        ["MODL", "LASR", "SCSP", "MESM", "SBPS", "TIME", "STAT"]
    );
    assert_eq!(
        block[7],
        b"TIME:<Sfk;"
            .iter()
            .chain(&[checksum(b"TIME:<Sfk")])
            .copied()
            .collect::<Vec<u8>>()
    );
    let out = ask(&mut s, 0, b"VV\n");
    let block = &blocks(&out)[0];
    assert_eq!(block.len(), 7);
    for line in &block[2..] {
        let (payload, sum) = line.split_at(line.len() - 2);
        assert_eq!(sum, [b';', checksum(payload)]);
    }
    assert!(block[5].starts_with(b"PROT:SCIP 2.0;"));
}

#[test]
fn single_scan_reports_the_room_with_the_scan_time() {
    let mut s = sensor(Model::Utm30lx);
    ask(&mut s, 0, b"BM\n");
    let out = ask(&mut s, 1_000, b"GD0000108000\n");
    let got = scans(&out);
    assert_eq!(got.len(), 1);
    let mut room = vec![0; 1081];
    crate::StaticRoom::default().ranges(1_000, &s.profile().parameters, &mut room);
    assert_eq!(got[0].ranges, room);
    assert_eq!(got[0].timestamp, 1_000); // 2400 rpm: scan 40 completes at exactly 1 s
    let out = ask(&mut s, 1_010, b"GE0540054100;x\n");
    let got = scans(&out);
    assert_eq!(got[0].ranges, [3200, room[541]]);
    assert_eq!(
        got[0].intensities,
        [625, crate::intensity_for_range(room[541])]
    );
    let out = ask(&mut s, 1_010, b"GS0540054102\n");
    assert_eq!(scans(&out)[0].ranges, [3200]);
}

#[test]
fn stream_sends_counted_blocks_then_turns_the_laser_off() {
    let mut s = sensor(Model::Ubg04lxF01);
    let ack = ask(&mut s, 5, b"MD0044072500003;w\n");
    assert_eq!(ack, b"MD0044072500003;w\n00P\n\n");
    assert!(s.laser_on());
    let mut out = Vec::new();
    s.poll(Duration::from_millis(27), &mut out);
    assert!(out.is_empty(), "first scan completes at 27.998 ms");
    s.poll(Duration::from_millis(200), &mut out);
    let got = scans(&out);
    assert_eq!(
        got.iter().map(|g| g.remaining).collect::<Vec<_>>(),
        [2, 1, 0]
    );
    assert_eq!(
        got.iter().map(|g| g.timestamp).collect::<Vec<_>>(),
        [27, 55, 83]
    );
    assert!(got.iter().all(|g| g.ranges.len() == 682));
    let lines = blocks(&out);
    assert_eq!(lines[0][0], b"MD0044072500002;w");
    assert_eq!(lines[0][1], b"99b");
    // 682 × 3 = 2046 characters: 31 full lines of 64 and one of 62, values straddling lines.
    assert_eq!(lines[0].len(), 3 + 32);
    assert!(lines[0][3..34].iter().all(|l| l.len() == 65));
    assert_eq!(lines[0][34].len(), 63);
    assert!(!s.laser_on() && !s.is_streaming());
    assert_eq!(s.stats().scans_sent, 3);
}

#[test]
fn skip_and_unlimited_streams() {
    let mut s = sensor(Model::Urg04lx);
    ask(&mut s, 0, b"MS0384038502200\n");
    let mut out = Vec::new();
    for t in (0..=1000).step_by(10) {
        s.poll(Duration::from_millis(t), &mut out);
    }
    let got = scans(&out);
    // Scans complete every 100 ms; skip 2 sends scans 1, 4, 7, 10.
    assert_eq!(
        got.iter().map(|g| g.timestamp).collect::<Vec<_>>(),
        [100, 400, 700, 1000]
    );
    assert!(got.iter().all(|g| g.remaining == 0 && g.ranges == [3200]));
    assert!(s.is_streaming());
    assert_eq!(ask(&mut s, 1000, b"TM0\n"), b"TM0\n10Q\n\n");
    assert_eq!(ask(&mut s, 1000, b"QT\n"), b"QT\n00P\n\n");
    let mut out = Vec::new();
    s.poll(Duration::from_millis(2000), &mut out);
    assert!(out.is_empty());
}

#[test]
fn me_interleaves_ranges_and_intensities() {
    let mut s = sensor(Model::Utm30lx);
    ask(&mut s, 0, b"ME0539054103001\n");
    let mut out = Vec::new();
    s.poll(Duration::from_millis(25), &mut out);
    let got = scans(&out);
    assert_eq!(got[0].ranges, [3200]);
    assert_eq!(got[0].intensities, [625]);
}

#[test]
fn time_adjust_mode_accepts_only_tm() {
    let mut s = SimSensor::new(SimConfig {
        boot_time_adjust: true,
        ..SimConfig::default()
    })
    .unwrap();
    assert_eq!(s.mode(), Mode::TimeAdjust);
    assert_eq!(ask(&mut s, 0, b"QT\n"), b"QT\n0Ee\n\n");
    assert_eq!(ask(&mut s, 0, b"TM0\n"), status_reply("TM0", "02"));
    let out = ask(&mut s, 3_292_603, b"TM1\n");
    assert_eq!(out, b"TM1\n00P\n<SfkP\n\n");
    assert_eq!(ask(&mut s, 0, b"TM2\n"), b"TM2\n00P\n\n");
    assert_eq!(ask(&mut s, 0, b"TM0\n"), b"TM0\n00P\n\n");
    assert_eq!(s.mode(), Mode::TimeAdjust);
}

#[test]
fn scip11_boot_until_scip20() {
    let mut s = SimSensor::new(SimConfig {
        boot_scip11: true,
        ..SimConfig::default()
    })
    .unwrap();
    assert_eq!(ask(&mut s, 0, b"\nQT\n"), b"QT\nE\n\n");
    assert_eq!(ask(&mut s, 0, b"SCIP2.0\n"), b"SCIP2.0\n0\n\n");
    assert_eq!(ask(&mut s, 0, b"QT\n"), b"QT\n00P\n\n");
}

#[test]
fn reset_restarts_the_timer_and_timestamps_cross_the_wrap() {
    let start = crate::TIMER_MODULUS - 60;
    let mut s = SimSensor::new(SimConfig {
        timer_start_ms: start,
        ..SimConfig::for_model(Model::Utm30lx)
    })
    .unwrap();
    ask(&mut s, 0, b"MD0000108000004\n");
    let mut out = Vec::new();
    s.poll(Duration::from_millis(100), &mut out);
    let stamps: Vec<u32> = scans(&out).iter().map(|g| g.timestamp).collect();
    assert_eq!(stamps, [start + 25, start + 50, 15, 40]);
    ask(&mut s, 1_000, b"RS\n");
    ask(&mut s, 1_000, b"TM0\n");
    let mut want = b"TM1\n00P\n".to_vec();
    want.extend(encode(234, 4));
    want.push(checksum(&encode(234, 4)));
    want.extend(b"\n\n");
    assert_eq!(ask(&mut s, 1_234, b"TM1\n"), want);
}

fn faulty(faults: Faults) -> SimSensor {
    SimSensor::new(SimConfig {
        faults,
        ..SimConfig::for_model(Model::Utm30lx)
    })
    .unwrap()
}

/// Polls `s` every 25 ms up to `until_ms`, returning the output.
fn run(s: &mut SimSensor, from_ms: u64, until_ms: u64) -> Vec<u8> {
    let mut out = Vec::new();
    for t in (from_ms..=until_ms).step_by(25) {
        s.poll(Duration::from_millis(t), &mut out);
    }
    out
}

#[test]
fn corrupted_sums_are_seeded_and_counted() {
    let count_bad = |bytes: &[u8]| {
        let mut bad = 0;
        for block in blocks(bytes).iter().filter(|b| b[1] == b"99b") {
            let wrong = block[2..]
                .iter()
                .filter(|l| checksum(&l[..l.len() - 1]) != l[l.len() - 1]);
            assert!(wrong.clone().count() <= 1);
            bad += wrong.count();
        }
        bad
    };
    let faults = Faults {
        checksum_error_rate: 0.3,
        seed: 7,
        ..Faults::default()
    };
    let mut s = faulty(faults.clone());
    ask(&mut s, 0, b"MD0000108000000\n");
    let out = run(&mut s, 0, 5_000);
    assert_eq!(s.stats().scans_sent, 200);
    let bad = count_bad(&out);
    assert_eq!(bad as u64, s.stats().corrupted_scans);
    assert!((40..=80).contains(&bad), "{bad} of 200 at rate 0.3");
    let mut again = faulty(faults);
    ask(&mut again, 0, b"MD0000108000000\n");
    assert_eq!(run(&mut again, 0, 5_000), out, "same seed, same bytes");
}

#[test]
fn drop_fault_fires_after_n_scans() {
    let mut s = faulty(Faults {
        drop_after_scans: Some(3),
        drop_repeatedly: true,
        ..Faults::default()
    });
    ask(&mut s, 0, b"MD0000108000000\n");
    let out = run(&mut s, 0, 1_000);
    assert_eq!(scans(&out).len(), 3, "poll stops at the drop");
    assert!(s.take_disconnect() && !s.take_disconnect());
    assert!(!s.is_streaming() && !s.laser_on());
    ask(&mut s, 1_000, b"MD0000108000000\n");
    let out = run(&mut s, 1_000, 2_000);
    assert_eq!(scans(&out).len(), 3);
    assert!(s.take_disconnect());
    assert_eq!(s.stats().drops, 2);
}

#[test]
fn stall_fault_goes_silent_then_resumes() {
    let stall = Faults {
        stall_after_scans: Some(2),
        stall_for: Duration::from_millis(500),
        ..Faults::default()
    };
    let mut s = faulty(stall);
    ask(&mut s, 0, b"MD0000108000000\n");
    let out = run(&mut s, 0, 50);
    assert_eq!(scans(&out).len(), 2);
    assert!(s.is_stalled(Duration::from_millis(60)));
    assert_eq!(ask(&mut s, 100, b"VV\n"), b"");
    assert!(run(&mut s, 75, 525).is_empty());
    let out = run(&mut s, 550, 600);
    assert_eq!(
        scans(&out).iter().map(|g| g.timestamp).collect::<Vec<_>>(),
        [575, 600]
    );
    assert_eq!(s.stats().stalls, 1);
    assert_eq!(s.stats().discarded_bytes, 3);
    assert_eq!(ask(&mut s, 600, b"QT\n"), b"QT\n00P\n\n");
}

#[test]
fn replies_use_the_configured_line_end_and_requests_are_logged() {
    let mut s = SimSensor::new(SimConfig {
        line_end: crate::LineEnd::CrLf,
        log_requests: true,
        ..SimConfig::for_model(Model::Utm30lx)
    })
    .unwrap();
    assert_eq!(ask(&mut s, 0, b"\nBM\n"), b"BM\r\n00P\r\n\r\n");
    ask(&mut s, 0, b"MD0000108000001\r\n");
    let mut out = Vec::new();
    s.poll(Duration::from_millis(25), &mut out);
    // Every LF comes after a CR.
    assert!(out.windows(2).all(|w| w[1] != b'\n' || w[0] == b'\r') && out[0] != b'\n');
    assert_eq!(scans(&out)[0].ranges.len(), 1081);
    assert_eq!(s.requests(), ["", "BM", "MD0000108000001"]);
    let mut quiet = sensor(Model::Utm30lx);
    ask(&mut quiet, 0, b"BM\n");
    assert!(quiet.requests().is_empty());
}

#[test]
fn scans_in_flight_are_sent_before_the_quit_reply() {
    let mut s = faulty(Faults {
        blocks_in_flight_at_quit: 3,
        ..Faults::default()
    });
    ask(&mut s, 0, b"MD0000108000000\n");
    let out = ask(&mut s, 30, b"QT\n");
    let lines = blocks(&out);
    assert_eq!(lines.len(), 4);
    assert!(lines[..3].iter().all(|b| b[1] == b"99b"));
    assert_eq!(lines[3], [b"QT".to_vec(), b"00P".to_vec()]);
    assert!(!s.is_streaming());
    assert_eq!(s.stats().scans_sent, 3);
    // Without a stream nothing is in flight.
    assert_eq!(ask(&mut s, 40, b"QT\n"), b"QT\n00P\n\n");
}

#[test]
fn targeted_lines_get_wrong_sums() {
    let mut s = faulty(Faults {
        corrupt_data_of: vec![1, 2],
        corrupt_time_stamp_of: vec![2, 4],
        ..Faults::default()
    });
    ask(&mut s, 0, b"MD0000108000005\n");
    let out = run(&mut s, 0, 200);
    let wrong: Vec<Vec<usize>> = blocks(&out)
        .iter()
        .filter(|b| b[1] == b"99b")
        .map(|b| {
            (2..b.len())
                .filter(|&i| checksum(&b[i][..b[i].len() - 1]) != b[i][b[i].len() - 1])
                .collect()
        })
        .collect();
    assert_eq!(wrong, [vec![], vec![3], vec![2, 3], vec![], vec![2]]);
    assert_eq!(s.stats().corrupted_scans, 3);
}

#[test]
fn ignored_requests_leave_the_stream_running() {
    let mut s = faulty(Faults {
        ignored_while_streaming: vec!["QT".into()],
        ..Faults::default()
    });
    assert_eq!(ask(&mut s, 0, b"QT\n"), b"QT\n00P\n\n");
    ask(&mut s, 0, b"MD0000108000000\n");
    assert_eq!(ask(&mut s, 10, b"QT\n"), b"");
    assert!(s.is_streaming());
    assert_eq!(scans(&run(&mut s, 25, 50)).len(), 2);
    assert_eq!(ask(&mut s, 60, b"QT;x\n"), b"QT;x\n00P\n\n");
    assert_eq!(s.stats().ignored_requests, 1);
}

#[test]
fn a_drop_reboots_the_sensor_when_asked() {
    let config = |reboot_on_drop| SimConfig {
        boot_time_adjust: true,
        timer_start_ms: 5_000,
        faults: Faults {
            drop_after_scans: Some(2),
            reboot_on_drop,
            ..Faults::default()
        },
        ..SimConfig::for_model(Model::Utm30lx)
    };
    for reboot in [true, false] {
        let mut s = SimSensor::new(config(reboot)).unwrap();
        ask(&mut s, 0, b"TM2\n");
        ask(&mut s, 0, b"MD0000108000000\n");
        run(&mut s, 0, 100);
        assert!(s.take_disconnect());
        assert!(!s.is_streaming());
        if reboot {
            assert_eq!(s.mode(), Mode::TimeAdjust);
            // Dropped after the scan of 50 ms: the timer shows 5000 then, 5250 at 300 ms.
            assert_eq!(s.timer_ms(Duration::from_millis(300)), 5_250);
        } else {
            assert_eq!(s.mode(), Mode::Scip20);
            assert_eq!(s.timer_ms(Duration::from_millis(300)), 5_300);
        }
    }
}

#[test]
fn a_stall_can_end_with_the_connection() {
    for ends in [true, false] {
        let mut s = faulty(Faults {
            stall_after_scans: Some(1),
            stall_for: Duration::from_secs(3600),
            stall_ends_with_connection: ends,
            ..Faults::default()
        });
        ask(&mut s, 0, b"MD0000108000000\n");
        run(&mut s, 0, 25);
        assert!(s.is_stalled(Duration::from_millis(30)));
        s.connection_closed();
        assert_eq!(s.is_stalled(Duration::from_millis(30)), !ends);
        let reply = ask(&mut s, 30, b"BM\n");
        assert_eq!(reply.is_empty(), !ends);
    }
}
