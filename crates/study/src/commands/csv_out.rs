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

/// Samples per block of a [`CsvPipeline`] (≈ 190 kB of samples and of text: blocks stay in the
/// caches and their buffers are reused).
pub const PIPELINE_BLOCK: usize = 1024;

/// The CSV of [`write_timeseries`], formatted and written on a second thread while the series
/// is being computed: [`CsvPipeline::push`] hands over each block of new samples as the model
/// produces it (`rmct_reduced::ReducedModel::run_observed`); one formatter thread formats the
/// blocks in the order received into a reused buffer and writes them, so the bytes are those
/// of [`write_timeseries`] on the whole series (tested), whatever the block sizes, and neither
/// the text nor the file write waits for the end of the run. The writer is opened (`open`) on
/// the first block: a run that fails before its first sample creates no output; one that
/// fails later keeps the samples computed so far. [`CsvPipeline::finish`] flushes and returns
/// the writer, or the first I/O error.
#[derive(Debug)]
pub struct CsvPipeline<W: Write + Send + 'static> {
    to_formatter: Option<std::sync::mpsc::Sender<Message>>,
    recycled: std::sync::mpsc::Receiver<Vec<rmct_core::Sample>>,
    formatter: Option<std::thread::JoinHandle<io::Result<Option<W>>>>,
}

/// What the formatter thread of a [`CsvPipeline`] receives.
#[derive(Debug)]
enum Message {
    Block(Vec<rmct_core::Sample>),
    Finish,
}

impl<W: Write + Send + 'static> CsvPipeline<W> {
    /// Starts the formatter thread; `open` makes the writer when the first block arrives (or
    /// at [`CsvPipeline::finish`] if no sample ever came).
    pub fn new(open: impl FnOnce() -> io::Result<W> + Send + 'static) -> io::Result<Self> {
        let (tx, rx) = std::sync::mpsc::channel::<Message>();
        let (back_tx, back_rx) = std::sync::mpsc::channel();
        let formatter = std::thread::Builder::new()
            .name("csv-format".into())
            .spawn(move || -> io::Result<Option<W>> {
                let mut open = Some(open);
                let mut w: Option<W> = None;
                let mut text = String::new();
                let mut opened = |w: &mut Option<W>| -> io::Result<()> {
                    if let Some(open) = open.take() {
                        let mut out = open()?;
                        writeln!(out, "{}", TIMESERIES_COLUMNS.join(","))?;
                        *w = Some(out);
                    }
                    Ok(())
                };
                // a closed channel without `Finish`: the run failed, keep what was written
                while let Ok(message) = rx.recv() {
                    match message {
                        Message::Block(mut block) => {
                            opened(&mut w)?;
                            text.clear();
                            format_block(&mut text, &block);
                            if let Some(out) = w.as_mut() {
                                out.write_all(text.as_bytes())?;
                            }
                            block.clear();
                            // the producer may have finished: then the buffer is simply dropped
                            let _ = back_tx.send(block);
                        }
                        Message::Finish => {
                            opened(&mut w)?;
                            break;
                        }
                    }
                }
                if let Some(out) = w.as_mut() {
                    out.flush()?;
                }
                Ok(w)
            })?;
        Ok(Self {
            to_formatter: Some(tx),
            recycled: back_rx,
            formatter: Some(formatter),
        })
    }

    /// Hands the next samples of the series over to the formatter (copied into a reused
    /// buffer). After an I/O error of the formatter the samples are dropped; `finish` reports
    /// the error.
    pub fn push(&mut self, samples: &[rmct_core::Sample]) {
        if let Some(tx) = &self.to_formatter {
            let mut block = self.recycled.try_recv().unwrap_or_default();
            block.extend_from_slice(samples);
            if tx.send(Message::Block(block)).is_err() {
                // the formatter stopped on an I/O error
                self.to_formatter = None;
            }
        }
    }

    /// Waits for the formatter to write everything and returns the flushed writer.
    pub fn finish(mut self) -> io::Result<W> {
        if let Some(tx) = self.to_formatter.take() {
            // a formatter stopped on an error reports it below
            let _ = tx.send(Message::Finish);
        }
        match self.formatter.take().map(std::thread::JoinHandle::join) {
            Some(Ok(Ok(Some(w)))) => Ok(w),
            Some(Ok(Ok(None))) => Err(io::Error::other("CSV pipeline: no output opened")),
            Some(Ok(Err(e))) => Err(e),
            // a panic in the formatter is a bug: re-raise it here
            Some(Err(panic)) => std::panic::resume_unwind(panic),
            None => Err(io::Error::other("CSV pipeline already finished")),
        }
    }
}

impl<W: Write + Send + 'static> Drop for CsvPipeline<W> {
    /// An abandoned pipeline (the run failed) writes what it was given, then stops its thread.
    fn drop(&mut self) {
        self.to_formatter = None;
        if let Some(h) = self.formatter.take() {
            let _ = h.join();
        }
    }
}

/// Appends the CSV lines of `samples` to `out` (no allocation beyond `out`'s growth).
fn format_block(out: &mut String, samples: &[rmct_core::Sample]) {
    out.reserve(samples.len() * 180);
    for s in samples {
        let values = [
            Some(s.t_s),
            Some(rad_per_s_to_rpm(s.omega_m_rad_per_s)),
            Some(rad_per_s_to_rpm(s.omega_h_rad_per_s)),
            Some(s.current_a),
            Some(rad_to_deg(s.alpha_rad)),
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
        ];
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
        writeln!(
            w,
            "{},{},{},{},{},{}",
            fmt_f64(r.alpha_deg),
            fmt_f64(r.theta_h_deg),
            fmt_f64(r.twist_deg),
            fmt_f64(r.motor_torque_nm),
            fmt_f64(r.propeller_torque_nm),
            fmt_f64(r.fork_torque_nm)
        )?;
    }
    w.flush()
}

#[cfg(test)]
mod tests {
    //! The block-parallel time-series writer gives the bytes of a one-pass writer, in order,
    //! for every length around the block boundaries.
    use super::*;
    use rmct_core::Sample;

    #[test]
    fn block_writer_equals_one_pass_formatting() {
        let sample = |k: usize| {
            let t = k as f64 * 1e-3;
            Sample {
                t_s: t,
                omega_m_rad_per_s: 90.0 * (1.0 - (-t).exp()),
                omega_h_rad_per_s: 90.0 * (1.0 - (-t).exp()) + (t * 200.0).sin(),
                current_a: 0.6 + 3.0 * (-t * 10.0).exp(),
                alpha_rad: 0.5,
                theta_m_rad: 90.0 * t,
                theta_h_rad: 90.0 * t - 0.01 * (t * 7.0).cos(),
                bushing_radial_load_n: k.is_multiple_of(3).then_some(k as f64),
                ..Sample::default()
            }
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
    fn pipeline_writes_the_bytes_of_write_timeseries() {
        let sample = |k: usize| {
            let t = k as f64 * 1e-3;
            Sample {
                t_s: t,
                omega_m_rad_per_s: 90.0 * (1.0 - (-t).exp()),
                omega_h_rad_per_s: 90.0 * (1.0 - (-t).exp()) + (t * 200.0).sin(),
                current_a: 0.6 + 3.0 * (-t * 10.0).exp(),
                alpha_rad: 0.5,
                theta_m_rad: 90.0 * t,
                theta_h_rad: 90.0 * t - 0.01 * (t * 7.0).cos(),
                bushing_friction_nm: k.is_multiple_of(5).then_some(t),
                ..Sample::default()
            }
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
            let mut pipeline = CsvPipeline::new(|| Ok(Vec::<u8>::new())).unwrap();
            for chunk in ts.samples.chunks(block) {
                pipeline.push(chunk);
            }
            let got = pipeline.finish().unwrap();
            assert!(got == expected, "{n} samples in blocks of {block}");
        }
    }

    /// A writer that fails: `finish` reports the error (no panic, no hang), and the samples
    /// pushed after it are dropped.
    #[test]
    fn pipeline_reports_the_write_error() {
        struct Full;
        impl Write for Full {
            fn write(&mut self, _: &[u8]) -> io::Result<usize> {
                Err(io::Error::other("disk full"))
            }
            fn flush(&mut self) -> io::Result<()> {
                Ok(())
            }
        }
        let mut pipeline = CsvPipeline::new(|| Ok(Full)).unwrap();
        for _ in 0..100 {
            pipeline.push(&[Sample::default(); 10]);
        }
        let err = pipeline.finish().err().expect("the write fails");
        assert_eq!(err.to_string(), "disk full");
        let failing_open = CsvPipeline::<Vec<u8>>::new(|| Err(io::Error::other("no such dir")));
        let err = failing_open.unwrap().finish().err().expect("open fails");
        assert_eq!(err.to_string(), "no such dir");
        // dropped before finishing (a failed run): the thread ends; before any sample, the
        // output is never opened
        let mut pipeline = CsvPipeline::new(|| Ok(Vec::<u8>::new())).unwrap();
        pipeline.push(&[Sample::default()]);
        drop(pipeline);
        let opened = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let flag = opened.clone();
        let pipeline = CsvPipeline::new(move || {
            flag.store(true, std::sync::atomic::Ordering::SeqCst);
            Ok(Vec::<u8>::new())
        })
        .unwrap();
        drop(pipeline);
        assert!(!opened.load(std::sync::atomic::Ordering::SeqCst));
    }
}
