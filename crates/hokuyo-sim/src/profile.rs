//! What each simulated model says about itself (`VV`, `PP`, `II`) and which commands it supports.

use scip::{Model, Parameters};

/// How a model's `II` reply writes the current timer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeFormat {
    /// Six hexadecimal digits, e.g. `00E0C5` (URG, UBG, UTM).
    Hex6,
    /// Four SCIP characters, e.g. `<Sfk` (UST).
    Scip4,
}

/// The identity and capabilities of one simulated model.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Profile {
    /// The model.
    pub model: Model,
    /// `PP` values; `parameters.model` is the `MODL` text.
    pub parameters: Parameters,
    /// `VV` `VEND`.
    pub vendor: &'static str,
    /// `VV` `PROD`.
    pub product: &'static str,
    /// `VV` `FIRM`.
    pub firmware: &'static str,
    /// `VV` `SERI` unless the configuration names another serial number.
    pub serial: &'static str,
    /// `II` `STAT` while the sensor works.
    pub status_text: &'static str,
    /// How `II` `TIME` is written.
    pub time_format: TimeFormat,
    /// Ethernet sensor: `SS` is answered with `0F`.
    pub ethernet: bool,
    /// `ME`/`GE` (intensities) supported; otherwise they are unknown commands (`0E`).
    pub intensity: bool,
    /// `CR` (motor speed) supported; otherwise status `04`.
    pub motor_speed: bool,
    /// `HS` (high sensitivity) supported; otherwise status `03`.
    pub high_sensitivity: bool,
    /// The range reported by a step without a return in 3-character encodings.
    pub no_return: u32,
}

/// The range reported by a step without a return, or out of range, in 2-character encodings
/// (`MS`, `GS`): an error code below every model's `DMIN`.
pub const NO_RETURN_12BIT: u32 = 0;

impl Profile {
    /// The profile of `model`.
    pub fn of(model: Model) -> Profile {
        let mut parameters = model.parameters();
        let vendor = "Hokuyo Automatic Co.,Ltd.";
        match model {
            Model::Urg04lx | Model::Ubg04lxF01 => {
                parameters.model = format!("{}({vendor})", model.name());
                let urg = model == Model::Urg04lx;
                Profile {
                    model,
                    parameters,
                    vendor,
                    product: if urg {
                        "SOKUIKI Sensor URG-04LX"
                    } else {
                        "SOKUIKI Sensor UBG-04LX-F01[Rapid-URG]"
                    },
                    firmware: if urg {
                        "3.4.03(17/Dec./2012)"
                    } else {
                        "3.3.05(13/Feb./2012)"
                    },
                    serial: if urg { "H0904101" } else { "H1006327" },
                    status_text: "Sensor works well.",
                    time_format: TimeFormat::Hex6,
                    ethernet: false,
                    intensity: false,
                    motor_speed: true,
                    high_sensitivity: false,
                    no_return: 0,
                }
            }
            Model::Utm30lx => Profile {
                model,
                parameters,
                vendor,
                product: "SOKUIKI Sensor TOP-URG UTM-30LX",
                firmware: "1.1.3(19/Jan./2010)",
                serial: "H0807228",
                status_text: "Stable 000 no error.",
                time_format: TimeFormat::Hex6,
                ethernet: false,
                intensity: true,
                motor_speed: false,
                high_sensitivity: true,
                no_return: 65533,
            },
            Model::Ust10lx => Profile {
                model,
                parameters,
                vendor,
                product: "SOKUIKI Sensor UST-10LX",
                firmware: "1.6.2(08/Jun./2016)",
                serial: "H1609521",
                status_text: "sensor is working normally",
                time_format: TimeFormat::Scip4,
                ethernet: true,
                intensity: true,
                motor_speed: false,
                high_sensitivity: true,
                no_return: 65533,
            },
        }
    }

    /// The `PP` reply fields in order.
    pub fn parameter_fields(&self) -> Vec<(&'static str, String)> {
        self.parameters.fields()
    }

    /// The `VV` reply fields in order, with serial number `serial`.
    pub fn version_fields(&self, serial: &str) -> Vec<(&'static str, String)> {
        vec![
            ("VEND", self.vendor.to_string()),
            ("PROD", self.product.to_string()),
            ("FIRM", self.firmware.to_string()),
            ("PROT", "SCIP 2.0".to_string()),
            ("SERI", serial.to_string()),
        ]
    }

    /// The `II` reply fields in order for the given state.
    pub fn status_fields(&self, state: &StatusState) -> Vec<(&'static str, String)> {
        let rpm = self.parameters.scan_rpm;
        let speed = match (self.model, state.motor_level) {
            (Model::Urg04lx | Model::Ubg04lxF01, 0) => format!("Initial({rpm}[rpm])"),
            (Model::Urg04lx | Model::Ubg04lxF01, level) => format!("Level {level:02}({rpm}[rpm])"),
            (Model::Utm30lx, _) => "Standard motor speed".to_string(),
            (Model::Ust10lx, _) => format!("{rpm}[rpm]"),
        };
        let mode = if state.high_sensitivity {
            "Measuring by High Sensitive Mode"
        } else {
            "Measuring by Normal Mode"
        };
        let link = if self.ethernet {
            "Ethernet 100 [Mbps]".to_string()
        } else if self.model == Model::Utm30lx {
            "USB only".to_string()
        } else {
            format!("{}[bps]", state.baud)
        };
        let time = match self.time_format {
            TimeFormat::Hex6 => format!("{:06X}", state.timer_ms),
            TimeFormat::Scip4 => scip::codec::encode(state.timer_ms, 4)
                .into_iter()
                .map(char::from)
                .collect(),
        };
        vec![
            ("MODL", self.parameters.model.clone()),
            (
                "LASR",
                if state.laser_on { "ON" } else { "OFF" }.to_string(),
            ),
            ("SCSP", speed),
            ("MESM", mode.to_string()),
            ("SBPS", link),
            ("TIME", time),
            ("STAT", self.status_text.to_string()),
        ]
    }
}

/// The part of the sensor state that `II` reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StatusState {
    /// Laser on.
    pub laser_on: bool,
    /// Motor speed level set by `CR` (0 = initial speed).
    pub motor_level: u8,
    /// High-sensitivity mode set by `HS1`.
    pub high_sensitivity: bool,
    /// Serial bit rate set by `SS`.
    pub baud: u32,
    /// The current timer value.
    pub timer_ms: u32,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn urg_modl_is_the_real_text() {
        let p = Profile::of(Model::Urg04lx);
        assert_eq!(
            p.parameter_fields()[0].1,
            "URG-04LX(Hokuyo Automatic Co.,Ltd.)"
        );
        assert_eq!(p.parameter_fields()[7], ("SCAN", "600".to_string()));
        assert_eq!(Profile::of(Model::Utm30lx).parameters.model, "UTM-30LX");
    }

    #[test]
    fn time_is_hex_on_urg_and_scip_on_ust() {
        let state = StatusState {
            laser_on: true,
            motor_level: 0,
            high_sensitivity: false,
            baud: 19200,
            timer_ms: 3_292_603,
        };
        let urg = Profile::of(Model::Urg04lx).status_fields(&state);
        assert_eq!(urg[5], ("TIME", "323DBB".to_string()));
        assert_eq!(urg[1], ("LASR", "ON".to_string()));
        assert_eq!(urg[2], ("SCSP", "Initial(600[rpm])".to_string()));
        let ust = Profile::of(Model::Ust10lx).status_fields(&state);
        assert_eq!(ust[5], ("TIME", "<Sfk".to_string()));
        assert_eq!(ust[4], ("SBPS", "Ethernet 100 [Mbps]".to_string()));
    }
}
