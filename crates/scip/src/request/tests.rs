//! Tests of [`request`](super).

use super::*;

fn range(start: u16, end: u16, cluster: u8) -> ScanRange {
    ScanRange {
        start,
        end,
        cluster,
    }
}

#[test]
fn spec_lines_parse_and_round_trip() {
    let gd = Request::parse(b"GD0000001000;GD00000999\n").unwrap();
    let want = Command::Single {
        encoding: ScanEncoding::Range,
        range: range(0, 10, 0),
    };
    assert_eq!(gd, Request::new(want).with_tag("GD00000999"));
    assert_eq!(gd.encode().unwrap(), b"GD0000001000;GD00000999\n");
    let me = Request::parse(b"ME0100011000003;ME00000222").unwrap();
    let want = Command::Stream {
        encoding: ScanEncoding::RangeIntensity,
        range: range(100, 110, 0),
        skip: 0,
        count: 3,
    };
    assert_eq!(me.command, want);
    assert_eq!(me.encode().unwrap(), b"ME0100011000003;ME00000222\n");
    for (line, cmd) in [
        (&b"VV"[..], Command::Version),
        (b"PP\r\n", Command::Parameters),
        (b"II\r", Command::Info),
        (b"BM", Command::LaserOn),
        (b"QT", Command::Quit),
        (b"RS", Command::Reset),
        (b"TM0", Command::TimeEnter),
        (b"TM1", Command::TimeRead),
        (b"TM2", Command::TimeLeave),
        (b"SS115200", Command::BitRate(115_200)),
        (b"CR00", Command::MotorSpeed(0)),
        (b"HS1", Command::HighSensitivity(true)),
        (b"SCIP2.0", Command::Scip20),
    ] {
        let r = Request::parse(line).unwrap();
        assert_eq!(r, Request::new(cmd), "{line:?}");
        assert!(line.starts_with(&r.encode().unwrap()[..line.len().min(2)]));
    }
    assert_eq!(
        ScanRange {
            start: 44,
            end: 725,
            cluster: 0
        }
        .value_count(),
        682
    );
    assert_eq!(
        ScanRange {
            start: 0,
            end: 1080,
            cluster: 3
        }
        .value_count(),
        361
    );
}

#[test]
fn errors_map_to_the_sensor_statuses() {
    let status = |line: &[u8]| Request::parse(line).unwrap_err().status();
    assert_eq!(Request::parse(b"\n"), Err(RequestError::Empty));
    assert_eq!(status(b"\r\n"), None);
    assert_eq!(status(b"XX"), Some(*b"0E"));
    assert_eq!(status(b"vv"), Some(*b"0E"));
    assert_eq!(status(b"S"), Some(*b"0E"));
    assert_eq!(
        Request::parse(b"MD004407250"),
        Err(RequestError::TooFewParameters {
            command: "MD",
            expected: 13,
            found: 9
        })
    );
    assert_eq!(status(b"GD00440725000"), Some(*b"0C"));
    assert_eq!(status(b"GD0044072A00"), Some(*b"02"));
    assert_eq!(status(b"MD004407250000X"), Some(*b"07"));
    assert_eq!(status(b"MD0044072500X00"), Some(*b"06"));
    assert_eq!(status(b"GD00440725X0"), Some(*b"03"));
    assert_eq!(status(b"TM3"), Some(*b"01"));
    assert_eq!(status(b"BM;abcdefghijklmnopq"), Some(*b"0G"));
    assert_eq!(
        Request::parse(b"BM;ab#"),
        Err(RequestError::BadTagCharacter {
            offset: 2,
            byte: b'#'
        })
    );
    assert!(Request::parse(b"BM;a b.c_d+e@f0123").is_ok());
    assert!(Request::parse(b"BM;").unwrap().tag.unwrap().is_empty());
}

#[test]
fn encoding_rejects_what_does_not_fit() {
    let big = Command::Single {
        encoding: ScanEncoding::Short,
        range: range(10_000, 1, 1),
    };
    let err = Request::new(big).encode().unwrap_err();
    assert_eq!(
        err,
        RequestError::OutOfRange {
            command: "GS",
            name: "start",
            value: 10_000,
            max: 9999
        }
    );
    let tagged = Request::new(Command::Quit).with_tag("x".repeat(17));
    assert_eq!(tagged.encode(), Err(RequestError::TagTooLong { len: 17 }));
}
