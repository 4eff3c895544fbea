//! The frame period of every source, decided in one place: an LTGAD recording's own period.txt
//! (written by `ltgad dataset generate` and `ltgad export`), an MCAP recording's sensor scan
//! period, a period the user gives, and 25 ms (the LTGAD database's 40 Hz) only when a recording
//! says nothing, in which case [`FramePeriod::note`] says so.

use dataset::Recording;
use serde::Serialize;

/// The period assumed for an LTGAD recording without period.txt: the LTGAD database is 40 Hz.
pub const LTGAD_DEFAULT_MS: f64 = 25.0;

/// Where a frame period comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PeriodSource {
    /// The recording's period.txt.
    Recording,
    /// The sensor's scan period (MCAP recordings, the sensor record).
    Sensor,
    /// Given by the user (`--period-ms`).
    Given,
    /// Not said anywhere: [`LTGAD_DEFAULT_MS`].
    Assumed,
}

/// The time between two frames of a recording, and where it was found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FramePeriod {
    /// Milliseconds, positive and finite.
    pub ms: f64,
    /// Where it comes from.
    pub source: PeriodSource,
}

impl FramePeriod {
    /// The period of an LTGAD recording: its period.txt, else [`LTGAD_DEFAULT_MS`] (assumed).
    pub fn of_recording(recording: &Recording) -> FramePeriod {
        match recording.period_ms() {
            Some(ms) => FramePeriod {
                ms,
                source: PeriodSource::Recording,
            },
            None => FramePeriod {
                ms: LTGAD_DEFAULT_MS,
                source: PeriodSource::Assumed,
            },
        }
    }

    /// A period given by the user; refused unless positive and finite (`what` names the option).
    pub fn given(ms: f64, what: &str) -> anyhow::Result<FramePeriod> {
        if !dataset::files::is_plausible_period(ms) {
            anyhow::bail!("{what} {ms:e}: expected milliseconds from 1 to 10000");
        }
        Ok(FramePeriod {
            ms,
            source: PeriodSource::Given,
        })
    }

    /// A sensor's scan period.
    pub fn sensor(ms: f64) -> FramePeriod {
        FramePeriod {
            ms,
            source: PeriodSource::Sensor,
        }
    }

    /// `given` when there is one, else the recording's own.
    pub fn for_recording(recording: &Recording, given: Option<FramePeriod>) -> FramePeriod {
        given.unwrap_or_else(|| FramePeriod::of_recording(recording))
    }

    /// Seconds.
    pub fn seconds(&self) -> f64 {
        self.ms / 1000.0
    }

    /// What a reader must be told about the period: `Some` only when it was assumed.
    pub fn note(&self) -> Option<String> {
        (self.source == PeriodSource::Assumed).then(|| {
            format!(
                "frames {} ms apart (assumed: the recording has no {}; the LTGAD database is 40 Hz)",
                self.ms,
                dataset::files::PERIOD
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_recording_says_its_period_or_it_is_assumed_and_said() {
        let mut rec = Recording::new("r");
        let p = FramePeriod::of_recording(&rec);
        assert_eq!((p.ms, p.source), (25.0, PeriodSource::Assumed));
        assert!(p.note().unwrap().contains("assumed"));
        rec.set_period_ms(Some(28.0)).unwrap();
        let p = FramePeriod::of_recording(&rec);
        assert_eq!(
            (p.ms, p.source, p.note()),
            (28.0, PeriodSource::Recording, None)
        );
        let given = FramePeriod::given(30.0, "--period-ms").unwrap();
        assert_eq!(FramePeriod::for_recording(&rec, Some(given)).ms, 30.0);
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(FramePeriod::given(bad, "--period-ms").is_err(), "{bad}");
        }
    }
}
