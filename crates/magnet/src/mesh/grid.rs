//! The structured spherical grid (r, colatitude θ, azimuth φ) centred on the rotor centre, fixed
//! in the world frame R0.
//!
//! The core sphere (r < r_c), the limb-tip sphere R_s and the bore R_i are concentric with the
//! grid at every pose, so the gap shell R_s < r < R_i is a whole number of cell layers and is all
//! air; only the limbs, the pole pieces and the magnets cut cells. Radial faces: the core in
//! cells of about r_c/4, the limb flanks and the carrier in cells of `radial_step` (graded, see
//! below), the gap in `gap_cells` equal layers, then air in layers growing by [`FAR_GROWTH`] out to the far boundary
//! R_far = [`FAR_FACTOR`]·R_max (R_max the carrier's outermost point), where ψ = 0. Polar faces:
//! equal cells of `polar_step` in the band of latitudes that the pole pieces, the magnets and the
//! limbs (tilted by up to [`ALPHA_MAX_RAD`]) occupy, plus [`POLAR_MARGIN_RAD`], and cells growing
//! by [`FAR_GROWTH`] from there to the poles; the grid is symmetric about the equator. Azimuth:
//! equal cells starting at φ = 0 (symmetric about the x–z plane), at least `azimuth_cells`, at
//! least `cells_per_pitch` per pitch and at most `azimuth_cell_of_gap` gaps long at the bore
//! ([`MeshResolution::azimuth_cells_for`]).
//!
//! Grading (`graded`, the default of every preset): the fringe field at the gap's edges varies
//! over the gap's length, so the cells there are as small as a gap layer t_g = (R_i − R_s)/
//! `gap_cells`: radially on both sides of the gap (the limb tips under R_s, the pole pieces and
//! magnets over R_i), and in latitude at the carrier's ends on the bore (asin(h/(2·R_i)), the
//! pole pieces' and magnets' top and bottom edges, fixed in R0: polar size t_g/R_i). From there
//! the cells grow by at most [`EDGE_GROWTH`] per cell to `radial_step` and `polar_step`.

use crate::geometry::Geometry;

/// Growth ratio of the cell sizes outside the refined regions (far air, polar caps).
pub const FAR_GROWTH: f64 = 1.35;
/// Far boundary radius over the carrier's outermost radius (ψ = 0 there).
pub const FAR_FACTOR: f64 = 3.0;
/// Largest tilt the refined polar band is built for [rad] (the prototype's ±30°).
pub const ALPHA_MAX_RAD: f64 = 30.0 * std::f64::consts::PI / 180.0;
/// Margin of the refined polar band beyond the parts it covers [rad].
pub const POLAR_MARGIN_RAD: f64 = 5.0 * std::f64::consts::PI / 180.0;

/// Largest ratio of two neighbouring cell sizes in a graded region.
pub const EDGE_GROWTH: f64 = 1.25;

/// Resolution of the mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshResolution {
    /// Equal radial layers in the air gap (≥ 2: the Maxwell-stress spheres are the gap's interior
    /// layer faces).
    pub gap_cells: usize,
    /// Radial cell size over the limb flanks and the carrier [m].
    pub radial_step_m: f64,
    /// Polar cell size in the refined band [rad].
    pub polar_step_rad: f64,
    /// Azimuthal cells over 2π, at least (the grid takes more where the pitch or the gap asks
    /// for them: [`MeshResolution::azimuth_cells_for`]).
    pub azimuth_cells: usize,
    /// Azimuthal cells per pitch 2π/N, at least.
    pub cells_per_pitch: usize,
    /// Largest azimuthal cell at the bore, in air gaps: R_i·Δφ ≤ this·g.
    pub azimuth_cell_of_gap: f64,
    /// Sample lines per cell along r and along θ for the material fractions (each line is cut
    /// exactly along φ).
    pub samples: usize,
    /// Grading at the gap's edges: the cells next to the gap (radially, on both sides of it) and
    /// at the latitudes of the carrier's ends on the bore ([`edge_latitudes`]) are as small as
    /// a gap layer, t_g = (R_i − R_s)/`gap_cells` (polar size t_g/R_i), and grow by at most
    /// [`EDGE_GROWTH`] per cell to `radial_step_m` and `polar_step_rad`. `false`: uniform.
    pub graded: bool,
    /// Scale of the sizes that no field above sets, relative to the presets (1 for them): the
    /// graded cells grow by 1 + (`EDGE_GROWTH` − 1)·`scale` per cell, the far air and the polar
    /// caps by 1 + (`FAR_GROWTH` − 1)·`scale`, and the core has cells of r_c/4·`scale`. A family
    /// [`MeshResolution::refined`] by one ratio in every direction keeps the grid's shape, so
    /// its error follows one power of the ratio ([`crate::mesh::richardson`]).
    pub scale: f64,
}

impl MeshResolution {
    /// Coarse mesh for the fast physics tests: 3 gap layers, 2 mm, 4°, 60 azimuthal cells (at
    /// least 15 per pitch, at most 1.6 gaps long at the bore), graded to 0.5 mm at the gap's
    /// edges.
    pub fn coarse() -> Self {
        Self {
            gap_cells: 3,
            radial_step_m: 2.0e-3,
            polar_step_rad: 4f64.to_radians(),
            azimuth_cells: 60,
            cells_per_pitch: 15,
            azimuth_cell_of_gap: 1.6,
            samples: 3,
            graded: true,
            scale: 1.0,
        }
    }
    /// Medium mesh: 4 gap layers, 1.2 mm, 2.5°, 120 azimuthal cells (at least 30 per pitch, and
    /// at most 0.8 gaps long at the bore), graded to 0.375 mm at the gap's edges.
    pub fn medium() -> Self {
        Self {
            gap_cells: 4,
            radial_step_m: 1.2e-3,
            polar_step_rad: 2.5f64.to_radians(),
            azimuth_cells: 120,
            cells_per_pitch: 30,
            azimuth_cell_of_gap: 0.8,
            samples: 3,
            graded: true,
            scale: 1.0,
        }
    }
    /// This resolution with every cell size multiplied by `s` (< 1 refines): the gap layers,
    /// the radial, polar and azimuthal steps, the edge cells and the growth rates of the grading
    /// (through `scale`), so every direction is refined by the one ratio 1/s. The gap layers are
    /// rounded to a whole number: choose `s` with `gap_cells`/s whole (from the medium mesh's
    /// 4 layers, s = 2/3 and 4/9 give 6 and 9) for an exact family.
    pub fn refined(&self, s: f64) -> Self {
        let n = |c: usize| ((c as f64 / s).round() as usize).max(1);
        Self {
            gap_cells: n(self.gap_cells).max(2),
            radial_step_m: self.radial_step_m * s,
            polar_step_rad: self.polar_step_rad * s,
            azimuth_cells: n(self.azimuth_cells),
            cells_per_pitch: n(self.cells_per_pitch),
            azimuth_cell_of_gap: self.azimuth_cell_of_gap * s,
            samples: self.samples,
            graded: self.graded,
            scale: self.scale * s,
        }
    }
    /// Azimuthal cells of the grid of a geometry: the largest of `azimuth_cells`,
    /// `cells_per_pitch`·N and 2π·R_i/(`azimuth_cell_of_gap`·g), rounded up to a multiple of N
    /// (every pitch gets the same cells, so the grid keeps the coupling's N-fold symmetry).
    /// The fringe field at the edges that bound the gap varies over the gap's length, and the
    /// torque between two edges over the pitch: a grid fixed over 2π resolves neither at high N
    /// or small gaps. The presets' three values agree at the FEM table's geometry (N = 4,
    /// g = 1.5 mm, R_i = 21.5 mm), which keeps its `azimuth_cells`.
    pub fn azimuth_cells_for(&self, geo: &Geometry) -> usize {
        let n = geo.pole_count.max(1);
        let by_gap = 2.0 * std::f64::consts::PI * geo.pole_face_radius_m
            / (self.azimuth_cell_of_gap * geo.air_gap_m);
        let by_gap = if by_gap.is_finite() && by_gap > 0.0 {
            by_gap.ceil().min(1e6) as usize
        } else {
            0
        };
        let cells = self.azimuth_cells.max(self.cells_per_pitch * n).max(by_gap);
        cells.div_ceil(n) * n
    }
    /// The default resolution of the mesh level (`studies compare`), chosen from the convergence
    /// study of docs/models.md: [`MeshResolution::medium`].
    pub fn default_level() -> Self {
        Self::medium()
    }
    /// Fine mesh: 5 gap layers, 0.8 mm, 1.6°, 180 azimuthal cells (at least 45 per pitch, at most
    /// 0.53 gaps long at the bore), graded to 0.3 mm at the gap's edges.
    pub fn fine() -> Self {
        Self {
            gap_cells: 5,
            radial_step_m: 0.8e-3,
            polar_step_rad: 1.6f64.to_radians(),
            azimuth_cells: 180,
            cells_per_pitch: 45,
            azimuth_cell_of_gap: 0.53,
            samples: 3,
            graded: true,
            scale: 1.0,
        }
    }
}

/// Cell faces of the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Radial faces, from 0 to R_far [m].
    pub r: Vec<f64>,
    /// Polar faces (colatitude), from 0 to π [rad].
    pub theta: Vec<f64>,
    /// Azimuthal cells over 2π.
    pub n_phi: usize,
    /// Index of the radial face at the limb tips R_s (the gap layers are
    /// `gap_first..gap_first + gap_cells`).
    pub gap_first: usize,
    /// Gap layers.
    pub gap_cells: usize,
}

/// Faces from the last of `v` to `to` with the local size `h(x)`: the cell count is the
/// integral of dx/h rounded up, and the faces are equally spaced in that integral (a smooth
/// grading).
fn push_graded(v: &mut Vec<f64>, to: f64, h: impl Fn(f64) -> f64) {
    const SUB: usize = 4000;
    let from = *v.last().expect("start");
    let dx = (to - from) / SUB as f64;
    let mut s = vec![0.0; SUB + 1];
    for k in 0..SUB {
        let xm = from + (k as f64 + 0.5) * dx;
        s[k + 1] = s[k] + dx / h(xm);
    }
    let n = (s[SUB] - 1e-9).ceil().max(1.0) as usize;
    let mut k = 0;
    for i in 1..n {
        let target = s[SUB] * i as f64 / n as f64;
        while s[k + 1] < target {
            k += 1;
        }
        let w = (target - s[k]) / (s[k + 1] - s[k]);
        v.push(from + (k as f64 + w) * dx);
    }
    v.push(to);
}

/// Local size: `fine` at the distance 0 from the nearest of `keys`, growing by `EDGE_GROWTH`
/// per cell (linearly in the distance; at a family's `scale`, by 1 + (`EDGE_GROWTH` − 1)·`scale`),
/// at most `coarse`.
fn edge_size(x: f64, keys: &[f64], fine: f64, coarse: f64, scale: f64) -> f64 {
    let d = keys
        .iter()
        .map(|k| (x - k).abs())
        .fold(f64::INFINITY, f64::min);
    (fine + (EDGE_GROWTH - 1.0) * scale * d).min(coarse)
}

fn push_uniform(v: &mut Vec<f64>, to: f64, step: f64) {
    let from = *v.last().expect("start");
    let n = ((to - from) / step).ceil().max(1.0) as usize;
    for i in 1..=n {
        v.push(from + (to - from) * i as f64 / n as f64);
    }
}

/// Sizes growing by `growth` from `first` until they span `length`, rescaled to fit exactly.
fn growing(length: f64, first: f64, growth: f64) -> Vec<f64> {
    let mut sizes = Vec::new();
    let (mut s, mut total) = (first, 0.0);
    while total + s < length {
        sizes.push(s);
        total += s;
        s *= growth;
    }
    if sizes.is_empty() || length - total > 0.5 * s {
        sizes.push(s);
        total += s;
    }
    sizes.iter().map(|x| x * length / total).collect()
}

impl Grid {
    /// Grid of a geometry at a resolution.
    pub fn new(g: &Geometry, res: &MeshResolution) -> Self {
        let rc = g.core_radius_m;
        let rs = g.sphere_radius_m;
        let ri = g.pole_face_radius_m;
        let r_max = carrier_max_radius(g);
        let mut r = vec![0.0];
        push_uniform(&mut r, rc, 0.25 * rc * res.scale);
        let far_growth = 1.0 + (FAR_GROWTH - 1.0) * res.scale;
        let gap_cells = res.gap_cells.max(2);
        let edge_r = (ri - rs) / gap_cells as f64;
        if res.graded {
            push_graded(&mut r, rs, |x| {
                edge_size(x, &[rs], edge_r, res.radial_step_m, res.scale)
            });
        } else {
            push_uniform(&mut r, rs, res.radial_step_m);
        }
        let gap_first = r.len() - 1;
        for i in 1..gap_cells {
            r.push(rs + (ri - rs) * i as f64 / gap_cells as f64);
        }
        r.push(ri);
        if res.graded {
            push_graded(&mut r, r_max, |x| {
                edge_size(x, &[ri], edge_r, res.radial_step_m, res.scale)
            });
        } else {
            push_uniform(&mut r, r_max, res.radial_step_m);
        }
        let far = FAR_FACTOR * r_max;
        let first = r[r.len() - 1] - r[r.len() - 2];
        for s in growing(far - r_max, first * far_growth, far_growth) {
            let last = *r.last().expect("r");
            r.push(last + s);
        }
        *r.last_mut().expect("far") = far;
        // polar band: latitudes of the pole pieces and magnets at the bore, of the tilted limbs
        let half_pi = 0.5 * std::f64::consts::PI;
        let lat_carrier = (0.5 * g.pole_height_m.max(g.magnet_height_m) / ri)
            .min(1.0)
            .asin();
        let lat_limb = (0.5 * g.limb_height_m / rs).min(1.0).asin() + ALPHA_MAX_RAD;
        let band = (lat_carrier.max(lat_limb) + POLAR_MARGIN_RAD).min(half_pi);
        let mut lat = vec![0.0];
        if res.graded {
            let keys = edge_latitudes(g);
            let fine = (edge_r / ri).min(res.polar_step_rad);
            push_graded(&mut lat, band, |x| {
                edge_size(x, &keys, fine, res.polar_step_rad, res.scale)
            });
        } else {
            let n_band = (band / res.polar_step_rad).ceil().max(1.0) as usize;
            for i in 1..=n_band {
                lat.push(band * i as f64 / n_band as f64);
            }
        }
        let step = lat[lat.len() - 1] - lat[lat.len() - 2];
        if band < half_pi - 1e-12 {
            for s in growing(half_pi - band, step * far_growth, far_growth) {
                let last = *lat.last().expect("lat");
                lat.push(last + s);
            }
            *lat.last_mut().expect("lat") = half_pi;
        }
        // colatitudes, symmetric about the equator
        let mut theta: Vec<f64> = lat.iter().rev().map(|l| half_pi - l).collect();
        theta.extend(lat.iter().skip(1).map(|l| half_pi + l));
        theta[0] = 0.0;
        *theta.last_mut().expect("theta") = std::f64::consts::PI;
        Self {
            r,
            theta,
            n_phi: res.azimuth_cells_for(g),
            gap_first,
            gap_cells,
        }
    }

    /// Radial cells.
    pub fn n_r(&self) -> usize {
        self.r.len() - 1
    }
    /// Polar cells.
    pub fn n_theta(&self) -> usize {
        self.theta.len() - 1
    }
    /// Number of cells (unknowns).
    pub fn cells(&self) -> usize {
        self.n_r() * self.n_theta() * self.n_phi
    }
    /// Azimuthal cell size [rad].
    pub fn dphi(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.n_phi as f64
    }
    /// Linear index of cell (ir, iθ, iφ): φ fastest.
    pub fn index(&self, ir: usize, it: usize, ip: usize) -> usize {
        (ir * self.n_theta() + it) * self.n_phi + ip
    }
    /// Centre radius of radial cell `ir` [m].
    pub fn rc(&self, ir: usize) -> f64 {
        0.5 * (self.r[ir] + self.r[ir + 1])
    }
    /// Centre colatitude of polar cell `it` [rad].
    pub fn tc(&self, it: usize) -> f64 {
        0.5 * (self.theta[it] + self.theta[it + 1])
    }
}

/// Latitudes (≥ 0) of the edges the polar grading refines: the pole pieces' and the magnets'
/// ends on the bore, asin(h/(2·R_i)) [rad].
pub fn edge_latitudes(g: &Geometry) -> Vec<f64> {
    let ri = g.pole_face_radius_m;
    let mut keys = vec![
        (0.5 * g.pole_height_m / ri).min(1.0).asin(),
        (0.5 * g.magnet_height_m / ri).min(1.0).asin(),
    ];
    keys.retain(|k| k.is_finite());
    keys
}

/// Outermost radius of the carrier: the pole pieces' outer cylinder at their top and bottom, or
/// a magnet's outer corner [m].
pub fn carrier_max_radius(g: &Geometry) -> f64 {
    let ro = g.pole_face_radius_m + g.pole_radial_length_m;
    let poles = ro.hypot(0.5 * g.pole_height_m);
    let xo = g.pole_face_radius_m + g.magnet_radial_length_m;
    let magnets = (xo.hypot(0.5 * g.magnet_thickness_m)).hypot(0.5 * g.magnet_height_m);
    poles.max(magnets)
}
