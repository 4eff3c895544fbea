//! The Hokuyo sensors this project knows: their parameters (the values of a `PP` reply), the
//! model table, and the scan geometry ([`geom::ScanGeometry`]) the parameters define.
//!
//! No I/O and no protocol: the driver (`ltgad-scip`) reads [`Parameters`] from a sensor, the
//! simulators and the conventions take them from here, so neither needs the other.
//!
//! ```
//! use hokuyo::Model;
//! let geometry = geom::ScanGeometry::from(&Model::Ubg04lxF01.parameters());
//! assert_eq!((geometry.afrt, geometry.ares), (384, 1024));
//! ```
#![deny(missing_docs)]

use geom::ScanGeometry;

/// The sensor's parameters as reported by `PP`: range limits, angular layout and rotation speed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Parameters {
    /// `MODL`: model string.
    pub model: String,
    /// `DMIN`: smallest valid range in mm; smaller values are error codes.
    pub dmin: u32,
    /// `DMAX`: largest valid range in mm.
    pub dmax: u32,
    /// `ARES`: steps per full revolution.
    pub ares: u32,
    /// `AMIN`: first measurable step.
    pub amin: u32,
    /// `AMAX`: last measurable step.
    pub amax: u32,
    /// `AFRT`: the step that points straight ahead.
    pub afrt: u32,
    /// `SCAN`: rotation speed in revolutions per minute.
    pub scan_rpm: u32,
}

impl Parameters {
    /// Time between two scans in milliseconds (`60000 / SCAN`).
    pub fn scan_period_ms(&self) -> f64 {
        60_000.0 / f64::from(self.scan_rpm.max(1))
    }

    /// The `PP` reply's `KEY:VALUE` fields in the order sensors send them.
    pub fn fields(&self) -> Vec<(&'static str, String)> {
        vec![
            ("MODL", self.model.clone()),
            ("DMIN", self.dmin.to_string()),
            ("DMAX", self.dmax.to_string()),
            ("ARES", self.ares.to_string()),
            ("AMIN", self.amin.to_string()),
            ("AMAX", self.amax.to_string()),
            ("AFRT", self.afrt.to_string()),
            ("SCAN", self.scan_rpm.to_string()),
        ]
    }

    /// Number of measurable steps (`AMAX - AMIN + 1`).
    pub fn step_count(&self) -> usize {
        (self.amax.saturating_sub(self.amin) + 1) as usize
    }
}

impl From<&Parameters> for ScanGeometry {
    /// The angular layout and valid range interval of a sensor with these parameters.
    fn from(p: &Parameters) -> Self {
        ScanGeometry {
            ares: p.ares,
            afrt: p.afrt,
            amin: p.amin,
            amax: p.amax,
            dmin_mm: p.dmin,
            dmax_mm: p.dmax,
        }
    }
}

/// A Hokuyo model this project can simulate and has verified parameters for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Model {
    /// URG-04LX: 240° field, 0.35° steps, 100 ms scans, USB or RS-232.
    Urg04lx,
    /// UBG-04LX-F01: the URG layout at 28 ms scans (the thesis's walker).
    Ubg04lxF01,
    /// UTM-30LX: 270° field, 0.25° steps, 25 ms scans, USB.
    Utm30lx,
    /// UST-10LX: the UTM layout on Ethernet (TCP 10940).
    Ust10lx,
}

impl Model {
    /// Every known model.
    pub const ALL: [Model; 4] = [
        Model::Urg04lx,
        Model::Ubg04lxF01,
        Model::Utm30lx,
        Model::Ust10lx,
    ];

    /// The model's name as printed in `PP` (`MODL`) and accepted on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Model::Urg04lx => "URG-04LX",
            Model::Ubg04lxF01 => "UBG-04LX-F01",
            Model::Utm30lx => "UTM-30LX",
            Model::Ust10lx => "UST-10LX",
        }
    }

    /// Looks a model up by name, ignoring ASCII case.
    pub fn from_name(name: &str) -> Option<Model> {
        Model::ALL
            .into_iter()
            .find(|m| m.name().eq_ignore_ascii_case(name))
    }

    /// Looks a model up by name (any case), or says which names exist.
    pub fn parse(name: &str) -> Result<Model, UnknownModel> {
        Model::from_name(name).ok_or_else(|| UnknownModel(name.to_string()))
    }

    /// The `PP` values of this model.
    pub fn parameters(self) -> Parameters {
        let (dmin, dmax, ares, amin, amax, afrt, scan_rpm) = match self {
            Model::Urg04lx => (20, 5600, 1024, 44, 725, 384, 600),
            Model::Ubg04lxF01 => (20, 5600, 1024, 44, 725, 384, 2143),
            Model::Utm30lx => (23, 60000, 1440, 0, 1080, 540, 2400),
            Model::Ust10lx => (20, 30000, 1440, 0, 1080, 540, 2400),
        };
        Parameters {
            model: self.name().to_string(),
            dmin,
            dmax,
            ares,
            amin,
            amax,
            afrt,
            scan_rpm,
        }
    }
}

impl std::str::FromStr for Model {
    type Err = UnknownModel;

    fn from_str(name: &str) -> Result<Model, UnknownModel> {
        Model::parse(name)
    }
}

/// A model name this project does not know.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownModel(pub String);

impl std::fmt::Display for UnknownModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let names: Vec<&str> = Model::ALL.iter().map(|m| m.name()).collect();
        write!(
            f,
            "unknown sensor model {:?}; expected one of {}",
            self.0,
            names.join(", ")
        )
    }
}

impl std::error::Error for UnknownModel {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_periods_match_the_spec() {
        for m in Model::ALL {
            assert_eq!(Model::from_name(&m.name().to_lowercase()), Some(m));
        }
        assert_eq!(Model::from_name("UXM"), None);
        let err = "UXM".parse::<Model>().unwrap_err().to_string();
        assert!(err.contains("\"UXM\"") && err.contains("UST-10LX"), "{err}");
        assert!((Model::Ubg04lxF01.parameters().scan_period_ms() - 28.0).abs() < 0.01);
        assert_eq!(Model::Urg04lx.parameters().scan_period_ms(), 100.0);
        assert_eq!(Model::Utm30lx.parameters().step_count(), 1081);
        assert_eq!(Model::Ubg04lxF01.parameters().step_count(), 682);
    }

    #[test]
    fn geometry_takes_every_value_from_its_own_field() {
        let p = Parameters {
            model: "X".into(),
            dmin: 1,
            dmax: 2,
            ares: 3,
            amin: 4,
            amax: 5,
            afrt: 6,
            scan_rpm: 7,
        };
        let g = ScanGeometry::from(&p);
        assert_eq!(
            (g.dmin_mm, g.dmax_mm, g.ares, g.amin, g.amax, g.afrt),
            (1, 2, 3, 4, 5, 6)
        );
    }
}
