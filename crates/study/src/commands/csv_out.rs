//! CSV writers for time series and torque curves: one header line, units in the column names,
//! numbers in Rust's shortest round-trip form (deterministic, full precision).

use crate::commands::torque::TorqueRow;
use rmct_core::units::{rad_per_s_to_rpm, rad_to_deg};
use rmct_core::TimeSeries;
use std::io::{self, Write};

pub use crate::number::{fmt_f64, push_f64};

/// Columns of `studies simulate` output.
pub const TIMESERIES_COLUMNS: &[&str] = &[
    "t_s",
    "omega_m_rpm",
    "omega_h_rpm",
    "current_a",
    "alpha_deg",
    "twist_deg",
    "coupling_torque_nm",
    "propeller_torque_nm",
    "servo_torque_nm",
    "servo_torque_eq11_nm",
    "bushing_radial_load_n",
    "bushing_friction_nm",
    "thrust_n",
    "thrust_axial_n",
    "thrust_lateral_n",
    "hydro_torque_nm",
];

/// Writes a time series. `coupling_torque_nm` is the torque the coupling transmits from the motor
/// (−T_m: positive when driving the propeller); `propeller_torque_nm` the torque on the propeller
/// about z3; `servo_torque_nm` what the servo must deliver (holding torque included) and
/// `servo_torque_eq11_nm` eq. 11 as printed on the same trajectory. Bushing columns are empty
/// for models without a bushing.
///
/// The formatting (most of the time of a long series) runs on two threads, block by block:
/// each block of [`BLOCK_LINES`] lines is formatted into its own buffer and the buffers are
/// written in order, so the bytes are those of a single-threaded writer.
pub fn write_timeseries<W: Write>(mut w: W, ts: &TimeSeries) -> io::Result<()> {
    writeln!(w, "{}", TIMESERIES_COLUMNS.join(","))?;
    let mut a = String::new();
    let mut b = String::new();
    for pair in ts.samples.chunks(2 * BLOCK_LINES) {
        let (first, second) = pair.split_at(pair.len().min(BLOCK_LINES));
        a.clear();
        b.clear();
        if second.is_empty() {
            format_block(&mut a, first);
        } else {
            std::thread::scope(|scope| {
                let other = scope.spawn(|| {
                    format_block(&mut b, second);
                });
                format_block(&mut a, first);
                // a panic in the formatter is a bug: re-raise it here
                if let Err(panic) = other.join() {
                    std::panic::resume_unwind(panic);
                }
            });
        }
        w.write_all(a.as_bytes())?;
        w.write_all(b.as_bytes())?;
    }
    w.flush()
}

/// Lines per formatting block of [`write_timeseries`] (≈ 1.4 MB of text).
pub const BLOCK_LINES: usize = 8192;

/// Samples per block of a [`CsvStream`]: the blocks the dynamic runs hand over.
pub use crate::model::models::PIPELINE_BLOCK;

/// The CSV of [`write_timeseries`], formatted and written block by block as the series is
/// computed: [`CsvStream::push`] takes each block of new samples as the model hands it over
/// (`rmct_reduced::ReducedModel::run_observed` calls it on its sampling thread, so the text is
/// made and written while the integration goes on), and the bytes are those of
/// [`write_timeseries`] on the whole series (tested), whatever the block sizes. The writer is
/// opened (`open`) at the first block: a run refused before its first sample creates no
/// output; one that fails later keeps the samples computed so far. After an I/O error the
/// rest is dropped and [`CsvStream::finish`] returns the error.
pub struct CsvStream<W: Write> {
    open: Option<Box<dyn FnOnce() -> io::Result<W> + Send>>,
    out: Option<W>,
    text: String,
    error: Option<io::Error>,
}

impl<W: Write> std::fmt::Debug for CsvStream<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CsvStream")
            .field("opened", &self.out.is_some())
            .field("error", &self.error)
            .finish()
    }
}

impl<W: Write> CsvStream<W> {
    /// A stream whose writer `open` makes at the first block (or at [`CsvStream::finish`]).
    pub fn new(open: impl FnOnce() -> io::Result<W> + Send + 'static) -> Self {
        Self {
            open: Some(Box::new(open)),
            out: None,
            text: String::new(),
            error: None,
        }
    }

    /// Opens the writer and writes the header, once.
    fn opened(&mut self) -> io::Result<&mut W> {
        if let Some(open) = self.open.take() {
            let mut w = open()?;
            writeln!(w, "{}", TIMESERIES_COLUMNS.join(","))?;
            self.out = Some(w);
        }
        self.out
            .as_mut()
            .ok_or_else(|| io::Error::other("CSV output not opened"))
    }

    /// Formats and writes the next samples of the series (into a reused buffer).
    pub fn push(&mut self, samples: &[rmct_core::Sample]) {
        if self.error.is_some() {
            return;
        }
        let mut text = std::mem::take(&mut self.text);
        text.clear();
        format_block(&mut text, samples);
        let written = self.opened().and_then(|w| w.write_all(text.as_bytes()));
        self.text = text;
        if let Err(e) = written {
            self.error = Some(e);
        }
    }

    /// Flushes and returns the writer, or the first I/O error.
    pub fn finish(mut self) -> io::Result<W> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.opened()?.flush()?;
        self.out
            .take()
            .ok_or_else(|| io::Error::other("CSV output not opened"))
    }
}

/// The values of one sample in the units and order of [`TIMESERIES_COLUMNS`] (`None`: an
/// empty cell, a bushing column of a model without a bushing). The one conversion from a
/// sample to its output columns: the CSV writers and [`timeseries_columns`] use it.
#[inline]
pub fn sample_values(s: &rmct_core::Sample) -> [Option<f64>; 16] {
    [
        Some(s.t_s),
        Some(rad_per_s_to_rpm(s.omega_m_rad_per_s)),
        Some(rad_per_s_to_rpm(s.omega_h_rad_per_s)),
        Some(s.current_a),
        // α is set in degrees: rounded to 1e-9° it reads back as given (30, not
        // 29.999999999999996)
        Some((rad_to_deg(s.alpha_rad) * 1e9).round() / 1e9),
        Some(rad_to_deg(s.twist_rad())),
        Some(-s.motor_coupling_torque_nm),
        Some(s.propeller_coupling_torque_nm),
        Some(s.servo_torque_nm),
        Some(s.servo_torque_eq11_nm),
        s.bushing_radial_load_n,
        s.bushing_friction_nm,
        Some(s.thrust_n),
        Some(s.thrust_axial_n),
        Some(s.thrust_lateral_n),
        Some(s.hydro_torque_nm),
    ]
}

/// A time series as whole columns, named and ordered as [`TIMESERIES_COLUMNS`], with the
/// values of the CSV ([`sample_values`]); an empty cell is NaN.
pub fn timeseries_columns(samples: &[rmct_core::Sample]) -> Vec<(&'static str, Vec<f64>)> {
    let mut cols: Vec<(&'static str, Vec<f64>)> = TIMESERIES_COLUMNS
        .iter()
        .map(|&n| (n, Vec::with_capacity(samples.len())))
        .collect();
    for s in samples {
        for (c, v) in cols.iter_mut().zip(sample_values(s)) {
            c.1.push(v.unwrap_or(f64::NAN));
        }
    }
    cols
}

/// Appends the CSV lines of `samples` to `out` (no allocation beyond `out`'s growth).
fn format_block(out: &mut String, samples: &[rmct_core::Sample]) {
    out.reserve(samples.len() * 180);
    for s in samples {
        let values = sample_values(s);
        debug_assert_eq!(values.len(), TIMESERIES_COLUMNS.len());
        for (i, v) in values.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            if let Some(v) = v {
                push_f64(out, *v);
            }
        }
        out.push('\n');
    }
}

/// Columns of `studies torque` output.
pub const TORQUE_COLUMNS: &[&str] = &[
    "alpha_deg",
    "theta_h_deg",
    "twist_deg",
    "motor_torque_nm",
    "propeller_torque_nm",
    "fork_torque_nm",
];

/// Writes torque–twist rows.
pub fn write_torque<W: Write>(mut w: W, rows: &[TorqueRow]) -> io::Result<()> {
    writeln!(w, "{}", TORQUE_COLUMNS.join(","))?;
    for r in rows {
        let v = r.values().map(fmt_f64);
        writeln!(w, "{}", v.join(","))?;
    }
    w.flush()
}

/// Torque–twist rows as whole columns, named and ordered as [`TORQUE_COLUMNS`] (the values of
/// [`write_torque`]'s CSV).
pub fn torque_columns(rows: &[TorqueRow]) -> Vec<(&'static str, Vec<f64>)> {
    let mut cols: Vec<(&'static str, Vec<f64>)> = TORQUE_COLUMNS
        .iter()
        .map(|&n| (n, Vec::with_capacity(rows.len())))
        .collect();
    for r in rows {
        for (c, v) in cols.iter_mut().zip(r.values()) {
            c.1.push(v);
        }
    }
    cols
}

#[cfg(test)]
mod tests {
    //! The block-parallel time-series writer gives the bytes of a one-pass writer, in order,
    //! for every length around the block boundaries.
    use super::*;
    use rmct_core::Sample;

    /// Sample k of a made-up run at 1 kHz: smooth, with every digit count.
    fn run_sample(k: usize) -> Sample {
        let t = k as f64 * 1e-3;
        Sample {
            t_s: t,
            omega_m_rad_per_s: 90.0 * (1.0 - (-t).exp()),
            omega_h_rad_per_s: 90.0 * (1.0 - (-t).exp()) + (t * 200.0).sin(),
            current_a: 0.6 + 3.0 * (-t * 10.0).exp(),
            alpha_rad: 0.5,
            theta_m_rad: 90.0 * t,
            theta_h_rad: 90.0 * t - 0.01 * (t * 7.0).cos(),
            ..Sample::default()
        }
    }

    #[test]
    fn block_writer_equals_one_pass_formatting() {
        let sample = |k: usize| Sample {
            bushing_radial_load_n: k.is_multiple_of(3).then_some(k as f64),
            ..run_sample(k)
        };
        for n in [
            0,
            1,
            BLOCK_LINES - 1,
            BLOCK_LINES,
            BLOCK_LINES + 1,
            2 * BLOCK_LINES,
            2 * BLOCK_LINES + 7,
            5 * BLOCK_LINES + 3,
        ] {
            let ts = TimeSeries {
                samples: (0..n).map(sample).collect(),
            };
            let mut got = Vec::new();
            write_timeseries(&mut got, &ts).unwrap();
            let mut expected = TIMESERIES_COLUMNS.join(",");
            expected.push('\n');
            format_block(&mut expected, &ts.samples);
            assert!(got == expected.as_bytes(), "{n} samples");
            assert_eq!(got.iter().filter(|&&c| c == b'\n').count(), n + 1);
        }
    }

    #[test]
    fn stream_writes_the_bytes_of_write_timeseries() {
        let sample = |k: usize| Sample {
            bushing_friction_nm: k.is_multiple_of(5).then_some(k as f64 * 1e-3),
            ..run_sample(k)
        };
        for (n, block) in [
            (0, 7),
            (1, 1),
            (5000, 1),
            (5000, 1024),
            (20001, 1024),
            (3000, 9999),
        ] {
            let ts = TimeSeries {
                samples: (0..n).map(sample).collect(),
            };
            let mut expected = Vec::new();
            write_timeseries(&mut expected, &ts).unwrap();
            let mut stream = CsvStream::new(|| Ok(Vec::<u8>::new()));
            for chunk in ts.samples.chunks(block) {
                stream.push(chunk);
            }
            let got = stream.finish().unwrap();
            assert!(got == expected, "{n} samples in blocks of {block}");
        }
    }

    /// A writer that fails, or cannot be opened: `finish` reports the error; a stream that
    /// never got a sample and is dropped (a refused run) never opens its output.
    #[test]
    fn stream_reports_the_write_error_and_opens_lazily() {
        struct Full;
        impl Write for Full {
            fn write(&mut self, _: &[u8]) -> io::Result<usize> {
                Err(io::Error::other("disk full"))
            }
            fn flush(&mut self) -> io::Result<()> {
                Ok(())
            }
        }
        let mut stream = CsvStream::new(|| Ok(Full));
        for _ in 0..100 {
            stream.push(&[Sample::default(); 10]);
        }
        let Err(err) = stream.finish() else {
            panic!("the write fails")
        };
        assert_eq!(err.to_string(), "disk full");
        let stream = CsvStream::<Vec<u8>>::new(|| Err(io::Error::other("no such dir")));
        let Err(err) = stream.finish() else {
            panic!("open fails")
        };
        assert_eq!(err.to_string(), "no such dir");
        let opened = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let flag = opened.clone();
        let stream = CsvStream::new(move || {
            flag.store(true, std::sync::atomic::Ordering::SeqCst);
            Ok(Vec::<u8>::new())
        });
        drop(stream);
        assert!(!opened.load(std::sync::atomic::Ordering::SeqCst));
    }
}
