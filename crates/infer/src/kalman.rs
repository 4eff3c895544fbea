//! A constant-velocity Kalman filter per leg: position and velocity from the decoded centres.
//!
//! State `[x, y, vx, vy]` (m, m/s) in the walker frame; the motion model is constant velocity
//! with white-noise acceleration of standard deviation [`FilterConfig::accel_sigma`]; the
//! measurement is the decoded centre, trusted less (a larger standard deviation) when the leg is
//! occluded. All matrices are fixed-size and on the stack: an update allocates nothing.

use nalgebra::{Matrix2, Matrix2x4, Matrix4, Vector2, Vector4};

/// Filter tuning.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilterConfig {
    /// Standard deviation of the leg's acceleration, m/s² (a swinging shin accelerates at
    /// about 10-20 m/s²).
    pub accel_sigma: f64,
    /// Standard deviation of a visible leg's decoded centre, m.
    pub measurement_sigma: f64,
    /// Standard deviation of an occluded leg's decoded centre, m (the tracker's guess).
    pub occluded_sigma: f64,
    /// Standard deviation of the initial velocity, m/s.
    pub initial_speed_sigma: f64,
    /// A gap longer than this (s) between two scans restarts the filter.
    pub max_gap_s: f64,
}

impl Default for FilterConfig {
    fn default() -> Self {
        FilterConfig {
            accel_sigma: 12.0,
            measurement_sigma: 0.02,
            occluded_sigma: 0.08,
            initial_speed_sigma: 1.0,
            max_gap_s: 0.5,
        }
    }
}

/// One leg's filter.
#[derive(Debug, Clone, PartialEq)]
pub struct LegFilter {
    config: FilterConfig,
    /// `[x, y, vx, vy]`; meaningful once `started`.
    x: Vector4<f64>,
    p: Matrix4<f64>,
    last_ms: f64,
    started: bool,
}

impl LegFilter {
    /// A filter that starts at the first measurement.
    pub fn new(config: FilterConfig) -> LegFilter {
        LegFilter {
            config,
            x: Vector4::zeros(),
            p: Matrix4::identity(),
            last_ms: 0.0,
            started: false,
        }
    }

    /// Forgets the track: the next measurement starts it again at zero velocity.
    pub fn reset(&mut self) {
        self.started = false;
    }

    /// Predicts to `time_ms` and folds in the measured centre `z` (m). `occluded` selects the
    /// larger measurement noise. Non-finite measurements are skipped (prediction only).
    /// Returns `[x, y, vx, vy]`.
    pub fn update(&mut self, time_ms: f64, z: [f64; 2], occluded: bool) -> [f64; 4] {
        let finite = z[0].is_finite() && z[1].is_finite();
        let dt = (time_ms - self.last_ms) / 1000.0;
        if self.started && !(dt >= 0.0 && dt <= self.config.max_gap_s) {
            self.started = false;
        }
        let sigma = if occluded {
            self.config.occluded_sigma
        } else {
            self.config.measurement_sigma
        };
        if !self.started {
            if !finite {
                return [f64::NAN; 4];
            }
            let v0 = self.config.initial_speed_sigma.powi(2);
            self.x = Vector4::new(z[0], z[1], 0.0, 0.0);
            self.p = Matrix4::from_diagonal(&Vector4::new(sigma * sigma, sigma * sigma, v0, v0));
            self.last_ms = time_ms;
            self.started = true;
            return self.x.into();
        }
        self.predict(dt);
        self.last_ms = time_ms;
        if finite {
            self.correct(Vector2::new(z[0], z[1]), sigma);
        }
        self.x.into()
    }

    fn predict(&mut self, dt: f64) {
        let mut f = Matrix4::identity();
        f[(0, 2)] = dt;
        f[(1, 3)] = dt;
        let q = self.config.accel_sigma.powi(2);
        let (d2, d3, d4) = (dt * dt, dt * dt * dt / 2.0, dt.powi(4) / 4.0);
        let mut qm = Matrix4::zeros();
        for axis in 0..2 {
            qm[(axis, axis)] = d4 * q;
            qm[(axis, axis + 2)] = d3 * q;
            qm[(axis + 2, axis)] = d3 * q;
            qm[(axis + 2, axis + 2)] = d2 * q;
        }
        self.x = f * self.x;
        self.p = f * self.p * f.transpose() + qm;
    }

    fn correct(&mut self, z: Vector2<f64>, sigma: f64) {
        let h = Matrix2x4::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0);
        let r = Matrix2::identity() * (sigma * sigma);
        let s = h * self.p * h.transpose() + r;
        let Some(s_inv) = s.try_inverse() else {
            return;
        };
        let k = self.p * h.transpose() * s_inv;
        self.x += k * (z - h * self.x);
        // Joseph form keeps P symmetric and positive definite.
        let i_kh = Matrix4::identity() - k * h;
        self.p = i_kh * self.p * i_kh.transpose() + k * r * k.transpose();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic pseudo-random sequence in [-1, 1) (no dependency for a test).
    fn noise(i: u64) -> f64 {
        let mut z = i
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .wrapping_add(0x2545_F491_4F6C_DD1D);
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    #[test]
    fn constant_velocity_is_recovered_from_noisy_centres() {
        // 0.6 m/s along y, 0.2 m/s along x, 2 cm (uniform, sd 1.15 cm) noise, 28 ms period.
        let (vx, vy) = (0.2, 0.6);
        let mut f = LegFilter::new(FilterConfig::default());
        let mut est = Vec::new();
        for i in 0..200u64 {
            let t = i as f64 * 28.0;
            let z = [
                -0.1 + vx * t / 1000.0 + 0.02 * noise(2 * i),
                0.4 + vy * t / 1000.0 + 0.02 * noise(2 * i + 1),
            ];
            est.push(f.update(t, z, false));
        }
        let tail = &est[100..];
        let mean = |k: usize| tail.iter().map(|s| s[k]).sum::<f64>() / tail.len() as f64;
        assert!((mean(3) - vy).abs() < 0.05 * vy, "vy {} vs {vy}", mean(3));
        assert!((mean(2) - vx).abs() < 0.05 * vy, "vx {} vs {vx}", mean(2));
    }

    #[test]
    fn a_gap_restarts_at_zero_velocity_and_nan_only_predicts() {
        let mut f = LegFilter::new(FilterConfig::default());
        for i in 0..50 {
            f.update(i as f64 * 25.0, [0.0, 0.5 + 0.02 * i as f64], false);
        }
        let moving = f.update(50.0 * 25.0, [f64::NAN, f64::NAN], false);
        assert!(moving[3] > 0.5, "prediction keeps the velocity: {moving:?}");
        assert!((moving[1] - (0.5 + 0.02 * 50.0)).abs() < 0.01, "{moving:?}");
        let restarted = f.update(50.0 * 25.0 + 2000.0, [0.1, 0.6], false);
        assert_eq!(restarted, [0.1, 0.6, 0.0, 0.0]);
    }
}
