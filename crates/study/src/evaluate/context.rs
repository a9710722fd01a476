//! [`PointContext`]: one design point's route through the models. It holds the point's design,
//! α and load, and builds what the metric groups share, lazily and once: the reluctance
//! network, the coupling law, the law's static metrics and the point's (checked) static
//! metrics, the propeller load. Data files come from the study's [`DataFiles`] (read once per
//! study).

use crate::error::{Error, Unavailable};
use crate::model::data_files::DataFiles;
use crate::model::fidelity::{row_level, static_metrics_at, Fidelity, MeshLaw, RowLevel};
use crate::model::metrics::{
    static_metrics, Group, KnownStatics, LawStatics, Metric, StaticMetrics,
};
use crate::model::models::{
    build_coupling_with, map_for_alpha, map_static, CouplingKind, DynamicKind, DynamicOptions,
    NetworkLaw,
};
use crate::spec::study::{PointInputs, Study, MAX_ALPHA_DEG};
use rmct_core::units::deg_to_rad;
use rmct_core::{CouplingLaw, Design, PropellerLoad};
use std::cell::{Cell, OnceCell};
use std::sync::Arc;

/// One design point of a study, with what its metrics share built at most once.
pub struct PointContext<'s> {
    study: &'s Study,
    inputs: PointInputs,
    design: Design,
    alpha_rad: f64,
    needs_dynamic: bool,
    level: RowLevel,
    network: OnceCell<Result<NetworkLaw, rmct_magnet::Error>>,
    coupling: OnceCell<Arc<dyn CouplingLaw>>,
    law_statics: OnceCell<StaticMetrics>,
    statics: OnceCell<StaticMetrics>,
    load: OnceCell<Option<Arc<dyn PropellerLoad>>>,
    run_slipped: Cell<Option<bool>>,
}

impl<'s> PointContext<'s> {
    /// The context of a point of `study` with `inputs`: its design (the base design with the
    /// point's overrides) and α checked.
    pub fn new(study: &'s Study, inputs: PointInputs) -> Result<Self, Error> {
        let design = study
            .point_design(&inputs.overrides)
            .map_err(Error::InvalidDesign)?;
        if !inputs.alpha_deg.is_finite() || inputs.alpha_deg.abs() > MAX_ALPHA_DEG {
            return Err(Error::argument(
                "operating.alpha_deg",
                format!(
                    "|alpha| must be at most {MAX_ALPHA_DEG} deg (twice the paper's reconfiguration range of 30 deg), got {}",
                    inputs.alpha_deg
                ),
            ));
        }
        let alpha_rad = deg_to_rad(inputs.alpha_deg);
        let dynamic_slips =
            study.metrics.contains(&Metric::Slips) && inputs.dynamic.model().is_some();
        let needs_dynamic = study.metrics.iter().any(|m| m.is_dynamic()) || dynamic_slips;
        // the level of the static metrics: the study's, or the mesh level for a design the fast
        // network cannot represent (then the mesh level is the row's coupling law)
        let level = row_level(
            study.models.fidelity,
            inputs.coupling,
            &design,
            study.models.mesh,
        );
        Ok(Self {
            study,
            inputs,
            design,
            alpha_rad,
            needs_dynamic,
            level,
            network: OnceCell::new(),
            coupling: OnceCell::new(),
            law_statics: OnceCell::new(),
            statics: OnceCell::new(),
            load: OnceCell::new(),
            run_slipped: Cell::new(None),
        })
    }

    /// The study.
    pub fn study(&self) -> &'s Study {
        self.study
    }

    /// The point's inputs.
    pub fn inputs(&self) -> &PointInputs {
        &self.inputs
    }

    /// The point's design.
    pub fn design(&self) -> &Design {
        &self.design
    }

    /// α [rad].
    pub fn alpha_rad(&self) -> f64 {
        self.alpha_rad
    }

    /// Why the row's static metrics come from another level than the study's (`None`: as
    /// asked): a design the fast network cannot represent, evaluated at the mesh level.
    pub fn note(&self) -> Option<&str> {
        self.level.note.as_deref()
    }

    /// The row is evaluated at the mesh level only (its coupling law is [`MeshLaw`]).
    pub fn mesh_only(&self) -> bool {
        self.level.note.is_some()
    }

    /// The study's data files.
    pub fn data(&self) -> &DataFiles {
        &self.study.data
    }

    /// Whether the study computes `m`.
    pub fn wants(&self, m: Metric) -> bool {
        self.study.metrics.contains(&m)
    }

    /// Whether the study computes a metric of group `g`.
    pub fn wants_group(&self, g: Group) -> bool {
        self.study.metrics.iter().any(|m| m.group() == g)
    }

    /// The row runs a dynamic model (a dynamic or servo metric, or `slips` with a model).
    pub fn needs_dynamic(&self) -> bool {
        self.needs_dynamic
    }

    /// The row needs the static metrics: a static metric, the torque density or a hydro metric
    /// (their pull-out torque).
    pub fn needs_statics(&self) -> bool {
        self.wants_group(Group::Statics)
            || self.wants_group(Group::Hydro)
            || self.wants(Metric::TorqueDensityNmPerKg)
    }

    /// The dynamic model of the row (an error without one).
    pub fn dynamic_kind(&self) -> Result<DynamicKind, Error> {
        self.inputs
            .dynamic
            .model()
            .ok_or(Error::Unavailable(Unavailable::NoDynamicModel))
    }

    /// The design's reluctance network, solved directly (built once).
    pub fn network(&self) -> Result<&NetworkLaw, Error> {
        self.network
            .get_or_init(|| {
                rmct_magnet::ReluctanceNetwork::from_design(&self.design)
                    .map(NetworkLaw::from_network)
            })
            .as_ref()
            .map_err(|e| Error::Magnet(e.clone()))
    }

    /// The coupling law of the row (built once): for the reluctance network a torque map on
    /// [`PointContext::network`], one α slice without a dynamic run
    /// ([`crate::model::models::build_coupling_static`]), the 3-α map with one
    /// ([`crate::model::models::build_coupling_for_alpha`]).
    pub fn coupling(&self) -> Result<&dyn CouplingLaw, Error> {
        if let Some(c) = self.coupling.get() {
            return Ok(c.as_ref());
        }
        if self.mesh_only() {
            if self.needs_dynamic {
                return Err(Error::Unavailable(Unavailable::MeshOnlyDynamic {
                    note: self.note().unwrap_or_default().to_string(),
                }));
            }
            let law: Arc<dyn CouplingLaw> =
                Arc::new(MeshLaw::new(&self.design, self.study.models.mesh)?);
            return Ok(self.coupling.get_or_init(|| law).as_ref());
        }
        let kind = self.inputs.coupling;
        let net = match kind {
            CouplingKind::Reluctance => self.network().ok(),
            CouplingKind::FemFit | CouplingKind::Table => None,
        };
        let law: Arc<dyn CouplingLaw> = match net {
            Some(net) => Arc::new(if self.needs_dynamic {
                map_for_alpha(net.network(), self.alpha_rad)?
            } else {
                map_static(net.network(), self.alpha_rad)?
            }),
            // other laws, and a design whose network cannot be built (the full map's errors)
            None => build_coupling_with(&self.design, kind, self.data())?,
        };
        Ok(self.coupling.get_or_init(|| law).as_ref())
    }

    /// The law of the row's static metrics, for curves at the row's α: [`PointContext::coupling`]
    /// without a dynamic run; with one, the one-α slice of the reluctance network on
    /// [`PointContext::network`] (other laws do not depend on it).
    pub fn static_coupling(&self) -> Result<Arc<dyn CouplingLaw>, Error> {
        if self.needs_dynamic {
            if let (CouplingKind::Reluctance, Ok(net)) = (self.inputs.coupling, self.network()) {
                return Ok(Arc::new(map_static(net.network(), self.alpha_rad)?));
            }
        }
        self.coupling()?;
        Ok(self.coupling.get().expect("built above").clone())
    }

    /// [`static_metrics`] of the coupling law at the row's α with the study's sampling (once).
    pub fn law_statics(&self) -> Result<StaticMetrics, Error> {
        if let Some(s) = self.law_statics.get() {
            return Ok(*s);
        }
        let s = static_metrics(self.coupling()?, self.alpha_rad, &self.study.static_options);
        Ok(*self.law_statics.get_or_init(|| s))
    }

    /// The point's static metrics (once): the one place they are computed, at the row's level
    /// ([`static_metrics_at`]: the network's, refined on the direct network for the reluctance
    /// network without a dynamic run, or the mesh level's), cleaned of noise and physically
    /// checked: a failed check is [`Error::Unphysical`].
    pub fn statics(&self) -> Result<StaticMetrics, Error> {
        if let Some(s) = self.statics.get() {
            return Ok(*s);
        }
        let coupling = self.coupling()?;
        let fidelity = self.level.fidelity;
        // the map only finds the peaks; stiffness and pull-out come from the network
        let refine = fidelity == Fidelity::Network
            && self.inputs.coupling == CouplingKind::Reluctance
            && !self.needs_dynamic;
        let direct = if refine { Some(self.network()?) } else { None };
        let s = static_metrics_at(
            fidelity,
            &self.design,
            coupling,
            direct,
            self.alpha_rad,
            &self.study.static_options,
            self.study.models.mesh,
        )
        .map_err(|e| match e {
            Error::Unphysical { reason, .. } => Error::Unphysical {
                alpha_deg: self.inputs.alpha_deg,
                reason,
            },
            e => e,
        })?;
        Ok(*self.statics.get_or_init(|| s))
    }

    /// The propeller's hydrodynamic load (`None` without `[propeller.hydro]`; once).
    pub fn load(&self) -> Result<Option<Arc<dyn PropellerLoad>>, Error> {
        if let Some(l) = self.load.get() {
            return Ok(l.clone());
        }
        let l = crate::model::hydro::propeller_load_with(
            &self.design,
            Some(&self.study.base_design_path),
            self.data(),
        )?;
        Ok(self.load.get_or_init(|| l).clone())
    }

    /// The options of the row's dynamic runs: the study's static sampling for their slip check
    /// and slip margin, and the law's static metrics at the row's α when they are known already.
    pub fn dynamic_options(&self) -> DynamicOptions {
        DynamicOptions {
            statics: LawStatics {
                options: self.study.static_options,
                known: self.law_statics.get().map(|&metrics| KnownStatics {
                    alpha_rad: self.alpha_rad,
                    metrics,
                }),
            },
            ..Default::default()
        }
    }

    /// Whether the row's voltage-step run lost synchronism (`None`: no such run).
    pub fn run_slipped(&self) -> Option<bool> {
        self.run_slipped.get()
    }

    /// Records the voltage-step run's loss of synchronism.
    pub fn set_run_slipped(&self, slipped: bool) {
        self.run_slipped.set(Some(slipped));
    }
}
