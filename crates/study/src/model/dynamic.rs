//! Dynamic metrics from a time series of a voltage step from rest at constant α.
//!
//! The 30–33 Hz coupling mode rings for seconds after the step (docs/references.md §1), so speed and
//! ripple are measured over the **end window** [T − w, T] (T = `duration_s`, w = `window_s`,
//! defaults 6 s and 1 s), well after the ring-down:
//! - `speed_rpm` = mean of ω_h over the window, in r/min;
//! - `speed_ripple_rpm` = max − min of ω_h over the window, in r/min;
//! - `speed_loss_rpm` = `speed_rpm`(α = 0) − `speed_rpm`(α), same design, voltage and load.
//!
//! The servo metrics come from a separate α-move run (`servo` module).

use rmct_core::units::rad_per_s_to_rpm;
use rmct_core::TimeSeries;

/// Speed measurements of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedMetrics {
    /// Mean propeller speed over the window [r/min].
    pub speed_rpm: f64,
    /// Peak-to-peak propeller speed over the window [r/min].
    pub speed_ripple_rpm: f64,
}

/// Measures `ts` over the end window [T − `window_s`, T], T = time of the last sample.
/// `None` if the series is empty or the window holds no sample.
pub fn speed_metrics(ts: &TimeSeries, window_s: f64) -> Option<SpeedMetrics> {
    let end = ts.last()?.t_s;
    let t0 = end - window_s;
    let speed = ts.mean(t0, end, |s| s.omega_h_rad_per_s);
    let ripple = ts.peak_to_peak(t0, end, |s| s.omega_h_rad_per_s);
    if !speed.is_finite() || !ripple.is_finite() {
        return None;
    }
    Some(SpeedMetrics {
        speed_rpm: rad_per_s_to_rpm(speed),
        speed_ripple_rpm: rad_per_s_to_rpm(ripple),
    })
}

#[cfg(test)]
mod tests {
    //! Known signal: ω_h = ω0 + a·sin(2π f t) after a decaying start-up transient; the window
    //! mean is ω0 and the peak-to-peak 2a when the window holds whole periods.
    use super::*;
    use rmct_core::units::rpm_to_rad_per_s;
    use rmct_core::Sample;

    #[test]
    fn window_mean_and_ripple_of_a_sine_after_ring_down() {
        let (w0, a, f) = (rpm_to_rad_per_s(885.0), rpm_to_rad_per_s(3.0), 14.75);
        let ts = TimeSeries {
            samples: (0..=6000)
                .map(|i| {
                    let t = i as f64 * 1e-3;
                    let ring =
                        40.0 * (-t / 0.5).exp() * (2.0 * std::f64::consts::PI * 32.9 * t).sin();
                    Sample {
                        t_s: t,
                        omega_h_rad_per_s: w0
                            + a * (2.0 * std::f64::consts::PI * f * t).sin()
                            + ring,
                        ..Default::default()
                    }
                })
                .collect(),
        };
        let m = speed_metrics(&ts, 1.0).unwrap();
        // 14.75 periods in 1 s: the mean of a sine over a non-whole number of periods is off by
        // at most a/(π·f·w) ≈ 0.065 r/min; the ring-down term is e^-10 ≈ 5e-5 of 40 rad/s.
        assert!((m.speed_rpm - 885.0).abs() < 0.07, "{}", m.speed_rpm);
        assert!(
            (m.speed_ripple_rpm - 6.0).abs() < 0.05,
            "{}",
            m.speed_ripple_rpm
        );
        // the same series measured over its first 2 s reads the start-up transient
        let early = speed_metrics(
            &TimeSeries {
                samples: ts.samples[..2000].to_vec(),
            },
            1.5,
        )
        .unwrap();
        assert!(early.speed_ripple_rpm > 3.0 * m.speed_ripple_rpm);
    }

    #[test]
    fn empty_series_has_no_metrics() {
        assert!(speed_metrics(&TimeSeries::default(), 1.0).is_none());
    }
}
