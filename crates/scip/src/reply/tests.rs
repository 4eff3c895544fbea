//! Tests of [`reply`](super).

use super::*;

fn split(block: &[u8]) -> Vec<&[u8]> {
    block
        .split(|&b| b == b'\n')
        .filter(|l| !l.is_empty())
        .collect()
}

#[test]
fn urg04lx_pp_reply_from_the_spec() {
    let block = b"PP\n00P\nMODL:URG-04LX(Hokuyo Automatic Co.,Ltd.);N\nDMIN:20;4\nDMAX:5600;_\n\
ARES:1024;\\\nAMIN:44;7\nAMAX:725;o\nAFRT:384;6\nSCAN:600;e\n\n";
    let lines = split(block);
    assert_eq!(parse_status(lines[0], lines[1]).unwrap(), Status::OK);
    let p = parse_parameters(&lines).unwrap();
    assert_eq!(p.model, "URG-04LX(Hokuyo Automatic Co.,Ltd.)");
    let mut want = crate::Model::Urg04lx.parameters();
    want.model = p.model.clone();
    assert_eq!(p, want);
}

#[test]
fn utm_pp_lines_and_extra_keys() {
    let modl = format!(
        "PP\n00P\nMODL:UTM-30LX;{}\n",
        char::from(checksum(b"MODL:UTM-30LX"))
    );
    let mut block = modl.into_bytes();
    for l in
        "DMIN:23;7 DMAX:60000;J ARES:1440;^ AMIN:0;? AMAX:1080;Z AFRT:540;0 SCAN:2400;U".split(' ')
    {
        block.extend_from_slice(l.as_bytes());
        block.push(b'\n');
    }
    let extra = format!("XTRA:a;b:c;{}\n", char::from(checksum(b"XTRA:a;b:c")));
    block.extend_from_slice(extra.as_bytes());
    let lines = split(&block);
    let p = parse_parameters(&lines).unwrap();
    assert_eq!(p, crate::Model::Utm30lx.parameters());
    let kv = parse_key_values(&lines, false).unwrap();
    assert_eq!(
        kv.last().unwrap(),
        &("XTRA".to_string(), "a;b:c".to_string())
    );
}

#[test]
fn sums_are_enforced_in_pp_and_tolerated_in_vv() {
    let bad = [&b"PP"[..], b"00P", b"DMIN:20;5"];
    let err = parse_parameters(&bad).unwrap_err();
    assert_eq!(
        err,
        ReplyError::Checksum {
            echo: "PP".into(),
            line: 2,
            found: '5',
            expected: '4'
        }
    );
    let vv = [&b"VV"[..], b"00P", b"VEND:Hokuyo;X", b"PROT:SCIP 2.0;N"];
    let v = Version::parse(&vv).unwrap();
    assert_eq!(
        (v.vendor.as_str(), v.protocol.as_str()),
        ("Hokuyo", "SCIP 2.0")
    );
    let ii = [&b"II"[..], b"00P", b"TIME:0f3c4a;?"];
    assert_eq!(Info::parse(&ii).unwrap().get("TIME"), Some("0f3c4a"));
    assert!(matches!(
        Version::parse(&[b"VV", b"00P", b"VEND Hokuyo"]),
        Err(ReplyError::BadParameterLine { line: 2, .. })
    ));
}

#[test]
fn session_fragments_from_the_spec() {
    let mut framer = crate::Framer::default();
    let mut got = Vec::new();
    let bytes = b"BM\n02R\n\nCR00\n03S\n\nCR00\n04T\n\nTM0\n00P\n\nTM1\n00P\n<SfkP\n\nTM2\n00P\n\n";
    framer.feed(bytes, |b| {
        let b = b.unwrap();
        let lines: Vec<&[u8]> = b.lines().collect();
        let status = parse_status(lines[0], lines[1]).unwrap();
        let time = (lines[0] == b"TM1").then(|| parse_time(&lines).unwrap());
        got.push((
            String::from_utf8(lines[0].to_vec()).unwrap(),
            status.to_string(),
            time,
        ));
    });
    let want = [
        ("BM", "02", None),
        ("CR00", "03", None),
        ("CR00", "04", None),
        ("TM0", "00", None),
        ("TM1", "00", Some(3_292_603)),
        ("TM2", "00", None),
    ];
    let want: Vec<_> = want
        .iter()
        .map(|(e, s, t)| (e.to_string(), s.to_string(), *t))
        .collect();
    assert_eq!(got, want);
    let bad = parse_time(&[b"TM1", b"00P", b"<SfkQ"]).unwrap_err();
    assert!(matches!(
        bad,
        ReplyError::Checksum {
            line: 2,
            found: 'Q',
            expected: 'P',
            ..
        }
    ));
}

#[test]
fn statuses_compare_both_characters() {
    for (line, status) in [
        ("00P", "00"),
        ("02R", "02"),
        ("0Ee", "0E"),
        ("99b", "99"),
        ("10Q", "10"),
    ] {
        let s = parse_status(b"X", line.as_bytes()).unwrap();
        assert_eq!(s.as_str(), status);
    }
    assert!(!parse_status(b"X", b"0Ee").unwrap().is_ok());
    assert_ne!(Status(*b"0E"), Status(*b"00"));
    assert!(matches!(
        parse_status(b"X", b"0EP"),
        Err(ReplyError::Checksum { .. })
    ));
    assert!(matches!(
        parse_status(b"X", b"0"),
        Err(ReplyError::BadStatusLine { .. })
    ));
}
