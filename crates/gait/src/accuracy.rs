//! How accurate the gait parameters from the shipped models are on patients they never saw: the
//! summary lines of [`ACCURACY.md`](../ACCURACY.md) (written by `scripts/gait-accuracy` from the
//! leave-one-subject-out folds), read here so that a report states, next to each parameter, what
//! was measured — and warns where the parameter misses its target.
//!
//! ```
//! let all = gait::accuracy::measured();
//! let ds = all.iter().find(|a| a.parameter == "double support").unwrap();
//! assert!(ds.of >= 1 && ds.met <= ds.of);
//! ```

use serde::Serialize;

/// The measurement, as `scripts/gait-accuracy` writes it.
pub const ACCURACY_MD: &str = include_str!("../ACCURACY.md");

/// A parameter is trusted when it is within its target on at least this share of the held-out
/// recordings (five of six).
pub const TRUSTED_SHARE: f64 = 5.0 / 6.0;

/// One parameter's measured accuracy against annotated phases, on held-out patients.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ParameterAccuracy {
    /// The parameter (`cadence`, `double support`, `stride time`).
    pub parameter: String,
    /// Its target (e.g. `2 steps/min`).
    pub target: String,
    /// Held-out recordings within the target.
    pub met: usize,
    /// Held-out recordings measured.
    pub of: usize,
}

impl ParameterAccuracy {
    /// Within its target on at least [`TRUSTED_SHARE`] of the recordings.
    pub fn meets_target(&self) -> bool {
        self.of > 0 && self.met as f64 >= TRUSTED_SHARE * self.of as f64 - 1e-9
    }

    /// The caveat a reader needs when the parameter misses its target, in plain words.
    pub fn caveat(&self) -> Option<String> {
        (!self.meets_target()).then(|| {
            format!(
                "{} from this system was within {} of the annotated value on only {} of {} \
                 patients' recordings it had not been trained on: read it with caution",
                capitalised(&self.parameter),
                self.target,
                self.met,
                self.of
            )
        })
    }
}

fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map_or_else(String::new, |f| f.to_uppercase().chain(c).collect())
}

/// Parses one summary line: `- PARAMETER within TARGET: met on K of N recordings`.
pub fn parse_line(line: &str) -> Option<ParameterAccuracy> {
    let rest = line.strip_prefix("- ")?;
    let (label, counts) = rest.split_once(": met on ")?;
    let (parameter, target) = label.split_once(" within ")?;
    let (met, rest) = counts.split_once(" of ")?;
    let of = rest.split_once(" recordings")?.0;
    Some(ParameterAccuracy {
        parameter: parameter.trim().to_string(),
        target: target.trim().to_string(),
        met: met.trim().parse().ok()?,
        of: of.trim().parse().ok()?,
    })
}

/// Every parameter's measured accuracy, from [`ACCURACY_MD`].
pub fn measured() -> Vec<ParameterAccuracy> {
    ACCURACY_MD.lines().filter_map(parse_line).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_lines_are_read() {
        let a = parse_line("- double support within 3 percentage points: met on 0 of 6 recordings")
            .unwrap();
        assert_eq!(a.parameter, "double support");
        assert_eq!(a.target, "3 percentage points");
        assert_eq!((a.met, a.of), (0, 6));
        assert!(!a.meets_target());
        assert!(a
            .caveat()
            .unwrap()
            .starts_with("Double support from this system"));
        let c = parse_line("- cadence within 2 steps/min: met on 5 of 6 recordings").unwrap();
        assert!(c.meets_target() && c.caveat().is_none());
        let four = ParameterAccuracy {
            met: 4,
            ..c.clone()
        };
        assert!(!four.meets_target());
        assert!(parse_line("- cadence: 5 of 6").is_none());
        assert!(parse_line("| s1 | p1_2.a | met |").is_none());
    }

    #[test]
    fn the_shipped_measurement_names_the_three_parameters_once() {
        let names: Vec<String> = measured().into_iter().map(|a| a.parameter).collect();
        assert_eq!(names, ["cadence", "double support", "stride time"]);
    }
}
