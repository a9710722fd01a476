//! `studies simulate DESIGN`: a time series of one scenario.

use crate::ensure_parent;
use crate::paths::Named;
use rmct_study::commands::csv_out;
use rmct_study::commands::simulate::{simulate_loaded_observed, SimulateRequest};
use rmct_study::model::models::{CouplingKind, DynamicKind};
use rmct_study::output::plot;
use rmct_study::spec::design_file::load_design;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `studies simulate`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub struct SimulateArgs {
    /// Design file (e.g. geometry/chocron2014.toml).
    design: PathBuf,
    /// Dynamic model: reduced (eq. 14) or rigid (Rapier).
    #[arg(long, default_value_t = DynamicKind::Reduced)]
    model: DynamicKind,
    /// Coupling law: fem-fit (eq. 15), reluctance (network of the design's [magnetics]) or
    /// table (the design's [coupling_table] CSV, interpolated).
    #[arg(long, default_value_t = CouplingKind::FemFit)]
    coupling: CouplingKind,
    /// Motor voltage step at t = 0 from rest [V].
    #[arg(long, default_value_t = 6.44)]
    voltage: f64,
    /// Reconfiguration angle α [deg] (start angle when --alpha-to-deg is given).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    alpha_deg: f64,
    /// Move α to this angle at the servo's speed limit [deg].
    #[arg(long, allow_hyphen_values = true)]
    alpha_to_deg: Option<f64>,
    /// Time at which the α move starts [s].
    #[arg(long, default_value_t = 1.0)]
    alpha_move_at: f64,
    /// Simulated time [s] (at most 1e4 s without --force).
    #[arg(long, default_value_t = 3.0, allow_hyphen_values = true)]
    duration: f64,
    /// Integrator / physics time step [s] (reduced: fixed-step RK4 instead of adaptive; at
    /// most 1e8 steps without --force).
    #[arg(long)]
    dt: Option<f64>,
    /// Output sampling interval [s] (at most 1e7 samples without --force).
    #[arg(long, default_value_t = 1e-3)]
    sample_interval: f64,
    /// Lift the size limits of --duration, --sample-interval and --dt (memory and time are
    /// then yours to watch).
    #[arg(long)]
    force: bool,
    /// Constant load torque on the propeller [N·m].
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    load_nm: f64,
    /// Rigid model: switch the bushing radial-load friction off.
    #[arg(long)]
    no_bushing_load_friction: bool,
    /// Reduced model: add the journal bushing's quasi-static friction (designs with
    /// `[bushing] length_m`).
    #[arg(long)]
    reduced_bushing_friction: bool,
    #[command(flatten)]
    set: crate::SetOptions,
    #[command(flatten)]
    files: crate::FileOutputs,
}

pub fn execute(a: &SimulateArgs) -> anyhow::Result<ExitCode> {
    rmct_study::Limits { force: a.force }
        .simulation(a.duration, a.sample_interval, a.dt)
        .map_err(|(flag, m)| rmct_study::Error::argument(flag, m))?;
    let loaded = load_design(&a.design, &a.set.overrides)?;
    refuse_clashes(
        &loaded.design,
        &a.design,
        a.files.out.as_deref(),
        a.files.plot.as_deref(),
    )?;
    let request = SimulateRequest {
        model: a.model,
        coupling: a.coupling,
        voltage_v: a.voltage,
        alpha_deg: a.alpha_deg,
        alpha_to_deg: a.alpha_to_deg,
        alpha_move_at_s: a.alpha_move_at,
        duration_s: a.duration,
        dt_s: a.dt,
        sample_interval_s: a.sample_interval,
        load_torque_nm: a.load_nm,
        bushing_load_friction: !a.no_bushing_load_friction,
        reduced_bushing_friction: a.reduced_bushing_friction,
    };
    // the CSV is formatted and written block by block while the model integrates (on the
    // reduced model's sampling thread; same bytes as csv_out::write_timeseries); the output is
    // opened at the first sample
    let out = a.files.out.clone();
    // thousands of lines are no use on a terminal: there only the summary is printed
    let to_terminal = out.is_none() && std::io::stdout().is_terminal();
    let open = move || -> std::io::Result<Box<dyn std::io::Write + Send>> {
        Ok(match out {
            Some(path) => Box::new(PathWriter::create(path)?),
            None if to_terminal => Box::new(std::io::sink()),
            None => Box::new(std::io::BufWriter::new(std::io::stdout())),
        })
    };
    let mut csv = csv_out::CsvStream::new(open);
    let run = simulate_loaded_observed(&loaded, &request, &mut |block| csv.push(block))?;
    if let Some(m) = run.slip_margin {
        eprintln!("slip margin (closed form, worst alpha of the scenario): {m:.3}");
    }
    if let Some(e) = &run.slip {
        eprintln!("event: {}", e.line());
    }
    let ts = run.series;
    csv.finish()?;
    if let Some(path) = &a.files.plot {
        ensure_parent(path)?;
        let title = format!(
            "{} ({} model, {})",
            loaded.design.name,
            a.model.as_str(),
            a.coupling.as_str()
        );
        plot::plot_timeseries(path, &title, &ts)?;
    }
    if to_terminal {
        eprintln!(
            "note: the time series ({} samples) is not printed on a terminal: give --out FILE.csv, or redirect the output",
            ts.samples.len()
        );
    }
    if let Some(last) = ts.last() {
        eprintln!(
            "final: omega_m = {:.1} r/min, omega_h = {:.1} r/min, I = {:.1} mA at t = {} s",
            rmct_core::units::rad_per_s_to_rpm(last.omega_m_rad_per_s),
            rmct_core::units::rad_per_s_to_rpm(last.omega_h_rad_per_s),
            last.current_a * 1e3,
            last.t_s
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// A buffered output file whose errors name it (`PATH: error`), as `crate::write_output`'s.
struct PathWriter {
    file: std::io::BufWriter<std::fs::File>,
    path: PathBuf,
}

impl PathWriter {
    /// Creates the file (and its parent directory).
    fn create(path: PathBuf) -> std::io::Result<Self> {
        let named = |e: std::io::Error, p: &std::path::Path| {
            std::io::Error::new(e.kind(), format!("{}: {e}", p.display()))
        };
        if let Some(p) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(p).map_err(|e| named(e, p))?;
        }
        let file = std::fs::File::create(&path).map_err(|e| named(e, &path))?;
        Ok(Self {
            file: std::io::BufWriter::new(file),
            path,
        })
    }

    fn named(&self, e: std::io::Error) -> std::io::Error {
        std::io::Error::new(e.kind(), format!("{}: {e}", self.path.display()))
    }
}

impl std::io::Write for PathWriter {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.file.write(buf).map_err(|e| self.named(e))
    }
    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        self.file.write_all(buf).map_err(|e| self.named(e))
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.file.flush().map_err(|e| self.named(e))
    }
}

/// Refuses a `--out` or `--plot` that is the design file, its torque table, or the other one.
pub(crate) fn refuse_clashes(
    design: &rmct_core::Design,
    design_path: &std::path::Path,
    out: Option<&std::path::Path>,
    plot: Option<&std::path::Path>,
) -> anyhow::Result<()> {
    let table = design
        .coupling_table
        .as_ref()
        .map(|t| PathBuf::from(&t.file));
    let mut inputs = vec![Named::new("DESIGN", design_path)];
    if let Some(t) = &table {
        inputs.push(Named::new("the design's coupling_table.file", t));
    }
    let outputs: Vec<Named> = [("--out", out), ("--plot", plot)]
        .into_iter()
        .filter_map(|(n, p)| p.map(|p| Named::new(n, p)))
        .collect();
    crate::paths::refuse_clashes(&inputs, &outputs)
}
