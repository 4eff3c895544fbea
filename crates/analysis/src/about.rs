//! Who and what a walk is: the patient and session, whether the scans came from the built-in
//! simulator, the source and sensor, when it was recorded — from an MCAP recording's run and
//! sensor records, overridden by what the report is told (`ltgad report --patient --session`).

use serde::Serialize;
use std::collections::BTreeMap;

/// What is known of a walk beyond its scans.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize)]
pub struct About {
    /// The patient, as the clinic identifies them.
    pub patient: Option<String>,
    /// What the session was.
    pub session: Option<String>,
    /// The scans came from the built-in simulated walker, not a patient (`Some(false)`: a sensor;
    /// `None`: the recording does not say, as LTGAD recordings and recordings made before the key
    /// existed).
    pub simulated: Option<bool>,
    /// Where the scans came from (a sensor address, the simulator, an import or a replay).
    pub source: Option<String>,
    /// The sensor's model and serial number.
    pub sensor: Option<String>,
    /// When the recording (its first file) was started, UTC.
    pub started_utc: Option<String>,
}

impl About {
    /// Takes what the `ltgad` run record says (the first one read wins, as files of one
    /// recording repeat it).
    pub fn read_run_record(&mut self, fields: &BTreeMap<String, String>) {
        let get = |key: &str| fields.get(key).filter(|v| !v.is_empty()).cloned();
        use record::metadata::{PATIENT, SESSION, SIMULATED};
        self.patient = self.patient.take().or_else(|| get(PATIENT));
        self.session = self.session.take().or_else(|| get(SESSION));
        self.simulated = self
            .simulated
            .or_else(|| get(SIMULATED).map(|v| v == "true"));
        self.source = self.source.take().or_else(|| get("source"));
        self.started_utc = self.started_utc.take().or_else(|| get("started_utc"));
    }

    /// Takes the sensor's model and serial number from a `sensor` record (the first one).
    pub fn read_sensor_record(&mut self, fields: &BTreeMap<String, String>) {
        if self.sensor.is_none() {
            self.sensor = Some(record::metadata::sensor_name(fields));
        }
    }

    /// The patient and session the report was told, in place of the recording's.
    pub fn told(&mut self, patient: Option<&str>, session: Option<&str>) {
        if let Some(p) = patient {
            self.patient = Some(p.to_string());
        }
        if let Some(s) = session {
            self.session = Some(s.to_string());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_run_record_names_the_patient_and_the_report_may_rename_them() {
        let fields: BTreeMap<String, String> = [
            ("patient", "P-017"),
            ("simulated", "false"),
            ("source", "serial:///dev/hokuyo"),
            ("started_utc", "2026-12-21T10:00:00.000Z"),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
        let mut about = About::default();
        about.read_run_record(&fields);
        let mut again = fields.clone();
        again.insert("patient".into(), "other".into());
        about.read_run_record(&again);
        assert_eq!(about.patient.as_deref(), Some("P-017"));
        assert_eq!(about.session, None);
        assert_eq!(about.simulated, Some(false));
        about.told(None, Some("week 3"));
        assert_eq!(about.patient.as_deref(), Some("P-017"));
        assert_eq!(about.session.as_deref(), Some("week 3"));
        about.told(Some("P-018"), None);
        assert_eq!(about.patient.as_deref(), Some("P-018"));
        let mut simulated = About::default();
        simulated.read_run_record(&[("simulated".to_string(), "true".to_string())].into());
        assert_eq!(simulated.simulated, Some(true));
    }
}
