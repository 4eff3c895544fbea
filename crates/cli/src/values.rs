//! Value parsers for the command line and the config file: every number and address is checked
//! before anything starts (a bad one is a usage error, exit 2), with what was expected.

use scip::Endpoint;

/// A duration in seconds: finite and positive (`inf`, `NaN`, `-1`, `1e20` refused).
pub fn seconds(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("{s:?} is not a number of seconds"))?;
    // A year: anything longer is a typo, and `Duration` overflows near 1.8e19.
    if !(v.is_finite() && v > 0.0 && v <= 366.0 * 86_400.0) {
        return Err(format!(
            "{s:?}: expected seconds greater than 0, at most a year"
        ));
    }
    Ok(v)
}

/// A count of at least 1.
pub fn count(s: &str) -> Result<u64, String> {
    match s.trim().parse::<u64>() {
        Ok(0) => Err("0: expected a count of at least 1".into()),
        Ok(n) => Ok(n),
        Err(_) => Err(format!("{s:?} is not a whole number ≥ 1")),
    }
}

/// Minutes per recording file: finite, from 0.1 (6 s) to a week.
pub fn split_minutes(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("{s:?} is not a number of minutes"))?;
    if !(v.is_finite() && (0.1..=7.0 * 1440.0).contains(&v)) {
        return Err(format!(
            "{s:?}: expected minutes from 0.1 to 10080 (a week)"
        ));
    }
    Ok(v)
}

/// The laser's yaw in degrees: finite, within ±180.
pub fn yaw_deg(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("{s:?} is not a number of degrees"))?;
    if !(v.is_finite() && (-180.0..=180.0).contains(&v)) {
        return Err(format!("{s:?}: expected degrees from -180 to 180"));
    }
    Ok(v)
}

/// A probability from 0 to 1.
pub fn probability(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("{s:?} is not a number"))?;
    if !(0.0..=1.0).contains(&v) {
        return Err(format!("{s:?}: expected a probability from 0 to 1"));
    }
    Ok(v)
}

/// A patient identifier or session description: one line of printable text, 1-200 characters
/// (it goes into recordings and onto the report's first line).
pub fn label(s: &str) -> Result<String, String> {
    let t = s.trim();
    if t.is_empty() || t.chars().count() > 200 || t.chars().any(char::is_control) {
        return Err(format!(
            "{s:?}: expected one line of text, 1 to 200 characters"
        ));
    }
    Ok(t.to_string())
}

/// A sensor on TCP: `HOST[:PORT]` with a port 1-65535 (10940 when omitted).
pub fn tcp_sensor(s: &str) -> Result<String, String> {
    if s.trim().is_empty() {
        return Err("empty: expected HOST[:PORT]".into());
    }
    match format!("tcp://{s}").parse::<Endpoint>() {
        Ok(Endpoint::Tcp { port: 0, .. }) => Err(format!("{s:?}: port 0 is not a sensor's port")),
        Ok(_) => Ok(s.to_string()),
        Err(e) => Err(e.to_string()),
    }
}

/// A listening address `HOST:PORT` (an IP address; port 0 = any free port).
pub fn listen_addr(s: &str) -> Result<String, String> {
    s.parse::<std::net::SocketAddr>()
        .map(|_| s.to_string())
        .map_err(|_| format!("{s:?}: expected IP:PORT, e.g. 127.0.0.1:8765 or 0.0.0.0:8765"))
}

/// Ends the process as clap does for a bad value (exit 2): for rules that span two options.
pub fn usage_error(message: impl std::fmt::Display) -> ! {
    clap::Error::raw(
        clap::error::ErrorKind::ValueValidation,
        format!("{message}\n"),
    )
    .exit()
}

/// The one rule for a serial sensor: `PATH` or `PATH@BAUD`, and `baud` (`--baud`, the config
/// file's `baud`) when given. Both saying different rates is an error; neither gives 115200.
pub fn serial_endpoint(spec: &str, baud: Option<u32>) -> Result<Endpoint, String> {
    let parsed: Endpoint = spec
        .parse()
        .map_err(|e: std::io::Error| format!("serial sensor {spec:?}: {e}"))?;
    let Endpoint::Serial {
        path,
        baud: in_path,
    } = parsed
    else {
        return Err(format!("serial sensor {spec:?}: expected a device path"));
    };
    let explicit = spec.rsplit_once('@').is_some();
    let baud = match (explicit, baud) {
        (true, Some(b)) if b != in_path => {
            return Err(format!(
                "serial sensor {spec:?} says {in_path} baud and --baud says {b}: give one"
            ))
        }
        (false, Some(b)) => b,
        _ => in_path,
    };
    if baud == 0 {
        return Err(format!("serial sensor {spec:?}: baud 0"));
    }
    Ok(Endpoint::Serial { path, baud })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_numbers_are_refused_with_what_was_expected() {
        for bad in ["inf", "1e20", "-1", "NaN", "0", "x"] {
            assert!(seconds(bad).is_err(), "{bad}");
        }
        assert_eq!(seconds("2.5"), Ok(2.5));
        assert!(count("0").is_err() && count("-3").is_err());
        assert_eq!(count("7"), Ok(7));
        for bad in ["0", "inf", "nan", "-5"] {
            assert!(split_minutes(bad).is_err(), "{bad}");
        }
        assert_eq!(split_minutes("5"), Ok(5.0));
        for bad in ["nan", "400", "-181"] {
            assert!(yaw_deg(bad).is_err(), "{bad}");
        }
        assert_eq!(yaw_deg("-90"), Ok(-90.0));
        assert!(probability("2").is_err() && probability("-0.1").is_err());
        assert_eq!(probability("0.2"), Ok(0.2));
        for bad in ["", "  ", "a\nb", "tab\there"] {
            assert!(label(bad).is_err(), "{bad:?}");
        }
        assert!(label(&"x".repeat(201)).is_err());
        assert_eq!(label(" P-017 "), Ok("P-017".into()));
    }

    #[test]
    fn addresses_are_checked() {
        for bad in ["127.0.0.1:abc", ":70000", "", "127.0.0.1:0"] {
            assert!(tcp_sensor(bad).is_err(), "{bad:?}");
        }
        assert!(tcp_sensor("192.168.0.10").is_ok());
        assert!(tcp_sensor("sensor.local:10940").is_ok());
        assert!(listen_addr("999.1.1.1:99999").is_err());
        assert!(listen_addr("0.0.0.0:8765").is_ok());
    }

    #[test]
    fn one_rule_for_the_serial_rate() {
        let at = |path: &str, baud| {
            Ok(Endpoint::Serial {
                path: path.into(),
                baud,
            })
        };
        assert_eq!(
            serial_endpoint("/dev/ttyACM0", None),
            at("/dev/ttyACM0", 115_200)
        );
        assert_eq!(
            serial_endpoint("/dev/ttyUSB0@19200", None),
            at("/dev/ttyUSB0", 19_200)
        );
        assert_eq!(
            serial_endpoint("/dev/ttyUSB0", Some(38_400)),
            at("/dev/ttyUSB0", 38_400)
        );
        assert_eq!(
            serial_endpoint("/dev/ttyUSB0@19200", Some(19_200)),
            at("/dev/ttyUSB0", 19_200)
        );
        assert!(serial_endpoint("/dev/ttyUSB0@19200", Some(38_400)).is_err());
        assert!(serial_endpoint("/dev/ttyUSB0@fast", None).is_err());
        assert!(serial_endpoint("", None).is_err());
    }
}
