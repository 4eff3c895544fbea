//! The commands a host can send: names, parameters and the value encodings of scan commands.
//!
//! [`crate::request`] turns them into request lines and back.

/// The range a scan command covers: first and last step and the cluster size (`00` means 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ScanRange {
    /// First step (4 digits).
    pub start: u16,
    /// Last step (4 digits), inclusive.
    pub end: u16,
    /// Steps merged into one value (2 digits; 0 is treated as 1).
    pub cluster: u8,
}

impl ScanRange {
    /// Number of values a scan over this range carries: `ceil((end - start + 1) / cluster)`.
    pub fn value_count(&self) -> usize {
        let steps = usize::from(self.end.saturating_sub(self.start)) + 1;
        let cluster = usize::from(self.cluster.max(1));
        steps.div_ceil(cluster)
    }
}

/// How a scan command encodes its values.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ScanEncoding {
    /// `GS`/`MS`: 2-character ranges (12 bit).
    Short,
    /// `GD`/`MD`: 3-character ranges (18 bit).
    Range,
    /// `GE`/`ME`: 3-character range followed by 3-character intensity per value.
    RangeIntensity,
}

impl ScanEncoding {
    /// Characters of one range value.
    pub fn width(self) -> usize {
        match self {
            ScanEncoding::Short => 2,
            ScanEncoding::Range | ScanEncoding::RangeIntensity => 3,
        }
    }

    /// Whether each range is followed by an intensity.
    pub fn has_intensity(self) -> bool {
        self == ScanEncoding::RangeIntensity
    }

    /// Characters per value in the data lines (range plus intensity).
    pub fn chars_per_value(self) -> usize {
        if self.has_intensity() {
            2 * self.width()
        } else {
            self.width()
        }
    }
}

/// One SCIP 2.0 command with its parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Command {
    /// `VV`: version information.
    Version,
    /// `PP`: sensor parameters.
    Parameters,
    /// `II`: sensor state.
    Info,
    /// `BM`: laser on.
    LaserOn,
    /// `QT`: laser off, stop streaming.
    Quit,
    /// `RS`: reset (laser off, timer to 0).
    Reset,
    /// `TM0`: enter time-adjust mode.
    TimeEnter,
    /// `TM1`: read the sensor time.
    TimeRead,
    /// `TM2`: leave time-adjust mode.
    TimeLeave,
    /// `SS` + 6 digits: serial bit rate.
    BitRate(u32),
    /// `CR` + 2 digits: motor speed ratio (`00` default, `99` reset).
    MotorSpeed(u8),
    /// `HS` + 1 digit: high-sensitivity mode off (0) or on (1).
    HighSensitivity(bool),
    /// `GS`/`GD`/`GE`: one scan.
    Single {
        /// Value encoding (chooses GS, GD or GE).
        encoding: ScanEncoding,
        /// Steps covered.
        range: ScanRange,
    },
    /// `MS`/`MD`/`ME`: continuous scans.
    Stream {
        /// Value encoding (chooses MS, MD or ME).
        encoding: ScanEncoding,
        /// Steps covered.
        range: ScanRange,
        /// Scans skipped between two sent ones (1 digit).
        skip: u8,
        /// Scans requested (2 digits, 0 = unlimited); in scan echoes the remaining count.
        count: u8,
    },
    /// `SCIP2.0`: switch a sensor that booted in SCIP 1.1 to SCIP 2.0.
    Scip20,
}

impl Command {
    /// The command name as it appears on the wire (`"MD"`, `"TM"`, `"SCIP2.0"`, …).
    pub fn name(&self) -> &'static str {
        use Command::*;
        use ScanEncoding::*;
        match *self {
            Version => "VV",
            Parameters => "PP",
            Info => "II",
            LaserOn => "BM",
            Quit => "QT",
            Reset => "RS",
            TimeEnter | TimeRead | TimeLeave => "TM",
            BitRate(_) => "SS",
            MotorSpeed(_) => "CR",
            HighSensitivity(_) => "HS",
            Single { encoding, .. } => match encoding {
                Short => "GS",
                Range => "GD",
                RangeIntensity => "GE",
            },
            Stream { encoding, .. } => match encoding {
                Short => "MS",
                Range => "MD",
                RangeIntensity => "ME",
            },
            Scip20 => "SCIP2.0",
        }
    }

    /// Parameter values in field order (widths in `request::COMMANDS`).
    pub(crate) fn values(&self) -> ([u32; 5], usize) {
        use Command::*;
        match *self {
            TimeEnter => ([0, 0, 0, 0, 0], 1),
            TimeRead => ([1, 0, 0, 0, 0], 1),
            TimeLeave => ([2, 0, 0, 0, 0], 1),
            BitRate(b) => ([b, 0, 0, 0, 0], 1),
            MotorSpeed(s) => ([s.into(), 0, 0, 0, 0], 1),
            HighSensitivity(on) => ([on.into(), 0, 0, 0, 0], 1),
            Single { range: r, .. } => ([r.start.into(), r.end.into(), r.cluster.into(), 0, 0], 3),
            Stream {
                range: r,
                skip,
                count,
                ..
            } => (
                [
                    r.start.into(),
                    r.end.into(),
                    r.cluster.into(),
                    skip.into(),
                    count.into(),
                ],
                5,
            ),
            _ => ([0; 5], 0),
        }
    }
}
