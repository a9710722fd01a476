//! Materials: the steel's μr(B) (constant or Roschke fit) and its co-energy density.

use rmct_core::design::magnetics::{SteelDesign, SteelModel};

/// Vacuum permeability μ0 [H/m].
pub const MU0: f64 = 4.0e-7 * std::f64::consts::PI;

/// Steel permeability law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Steel {
    /// Linear steel with constant relative permeability.
    Constant {
        /// μr.
        mu_r: f64,
    },
    /// Roschke fit μr = 1 + (μi − 1 + c_a·b)/(1 + c_b·b + bⁿ), b = |B|/B_μmax (docs/references.md §2).
    Roschke {
        /// Initial permeability μi.
        mu_i: f64,
        /// B_μmax [T].
        b_mu_max_t: f64,
        /// c_a.
        c_a: f64,
        /// c_b.
        c_b: f64,
        /// Exponent n.
        n: f64,
    },
}

/// 8-point Gauss–Legendre nodes and weights on [−1, 1].
pub(crate) const GAUSS8: [(f64, f64); 8] = [
    (-0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
    (-0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (-0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (-0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_47),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_26),
];

impl Steel {
    /// The law of a design's `[magnetics.steel]`.
    pub fn from_design(d: &SteelDesign) -> Self {
        match d.model {
            SteelModel::Constant => Steel::Constant {
                mu_r: d.relative_permeability.value,
            },
            SteelModel::Roschke => Steel::Roschke {
                mu_i: d.initial_permeability.value,
                b_mu_max_t: d.b_mu_max_t.value,
                c_a: d.c_a.value,
                c_b: d.c_b.value,
                n: d.n.value,
            },
        }
    }

    /// AISI 430 (X6Cr17, 1.4016) Roschke fit: μi = 274, B_μmax = 1.1 T, c_a = 970, c_b = 1.2,
    /// n = 8.3.
    pub fn aisi_430() -> Self {
        Steel::Roschke {
            mu_i: 274.0,
            b_mu_max_t: 1.1,
            c_a: 970.0,
            c_b: 1.2,
            n: 8.3,
        }
    }

    /// Whether μr does not depend on B.
    pub fn is_linear(&self) -> bool {
        matches!(self, Steel::Constant { .. })
    }

    /// Relative permeability at flux density `b_t` [T] (the Roschke form tends to 1, slope μ0,
    /// in deep saturation).
    /// μr = 1 + (μi − 1 + c_a·b)/(1 + c_b·b + bⁿ), b = |B|/B_μmax (computed with its slope by
    /// [`Self::mu_r_and_dln_mu_r_d_abs_b`], the one place of the formula).
    pub fn relative_permeability(&self, b_t: f64) -> f64 {
        self.mu_r_and_dln_mu_r_d_abs_b(b_t).0
    }

    /// d ln μr / d|B| [1/T] at flux density `b_t` (0 for linear steel): with b = |B|/B_μmax,
    /// N = μi − 1 + c_a·b, D = 1 + c_b·b + bⁿ, dμr/db = (c_a·D − N·(c_b + n·bⁿ⁻¹))/D².
    pub fn dln_mu_r_d_abs_b(&self, b_t: f64) -> f64 {
        self.mu_r_and_dln_mu_r_d_abs_b(b_t).1
    }

    /// μr(B) and d ln μr / d|B| [1/T] at flux density `b_t` together
    /// ([`Self::relative_permeability`] and [`Self::dln_mu_r_d_abs_b`], the same formulas), with
    /// one power bⁿ for both: bⁿ⁻¹ = bⁿ/b for b > 0; the saturation iteration needs both at every
    /// steel branch.
    pub fn mu_r_and_dln_mu_r_d_abs_b(&self, b_t: f64) -> (f64, f64) {
        match *self {
            Steel::Constant { mu_r } => (mu_r, 0.0),
            Steel::Roschke {
                mu_i,
                b_mu_max_t,
                c_a,
                c_b,
                n,
            } => {
                let b = b_t.abs() / b_mu_max_t;
                let bn = b.powf(n);
                let num = mu_i - 1.0 + c_a * b;
                let den = 1.0 + c_b * b + bn;
                let mu = 1.0 + num / den;
                let bn1 = if b > 0.0 && b.is_finite() {
                    bn / b
                } else {
                    b.powf(n - 1.0)
                };
                let dmu = (c_a * den - num * (c_b + n * bn1)) / (den * den);
                (mu, dmu / (mu * b_mu_max_t))
            }
        }
    }

    /// Field strength H(B) = B/(μ0·μr(B)) [A/m].
    pub fn field_a_per_m(&self, b_t: f64) -> f64 {
        b_t / (MU0 * self.relative_permeability(b_t))
    }

    /// Co-energy density w'(B) = ∫₀ᴴ B dH = B·H − ∫₀ᴮ H db [J/m³] (8-point Gauss–Legendre for
    /// the Roschke law; B²/(2μ0μr) for linear steel). The Gauss points sit at fixed fractions
    /// t_i = (1 + x_i)/2 of |B|, so their bⁿ are bⁿ·exp(n·ln t_i) (`GAUSS8_LN_T`): one power
    /// per evaluation instead of nine.
    pub fn coenergy_density_j_per_m3(&self, b_t: f64) -> f64 {
        match *self {
            Steel::Constant { mu_r } => b_t * b_t / (2.0 * MU0 * mu_r),
            Steel::Roschke {
                mu_i,
                b_mu_max_t,
                c_a,
                c_b,
                n,
            } => {
                let b = b_t.abs();
                let half = 0.5 * b;
                let beta = b / b_mu_max_t;
                let beta_n = beta.powf(n);
                // H(b') = b'/(μ0·μr(b')) with b'ⁿ given
                let field = |bt: f64, bn: f64| {
                    let x = bt / b_mu_max_t;
                    bt / (MU0 * (1.0 + (mu_i - 1.0 + c_a * x) / (1.0 + c_b * x + bn)))
                };
                let energy: f64 = GAUSS8
                    .iter()
                    .zip(GAUSS8_LN_T)
                    .map(|(&(x, w), ln_t)| {
                        w * half * field(half * (1.0 + x), beta_n * (n * ln_t).exp())
                    })
                    .sum();
                b * field(b, beta_n) - energy
            }
        }
    }
}

/// ln((1 + x_i)/2) of the [`GAUSS8`] nodes x_i (40-digit arithmetic, rounded).
pub(crate) const GAUSS8_LN_T: [f64; 8] = [
    -3.919_295_800_644_089_2,
    -2.286_054_860_290_613,
    -1.438_709_147_125_886,
    -0.895_795_504_401_999_1,
    -0.524_726_256_028_741_1,
    -0.270_803_710_172_606_5,
    -0.107_214_189_642_798_51,
    -0.020_054_832_283_440_49,
];

#[cfg(test)]
mod tests {
    //! The AISI 430 fit reproduces the docs/references.md §2 table; co-energy density is ∫B dH.
    use super::*;

    #[test]
    fn aisi_430_matches_reference_table() {
        let s = Steel::aisi_430();
        for (b, mu) in [(0.5, 463.0), (1.1, 389.0), (1.5, 102.0), (1.9, 21.0)] {
            let got = s.relative_permeability(b);
            assert!((got - mu).abs() / mu < 0.02, "B = {b}: {got} vs {mu}");
        }
    }

    #[test]
    fn log_permeability_slope_is_the_derivative_of_ln_mu_r() {
        let s = Steel::aisi_430();
        for b in [0.05f64, 0.3, 1.0, 1.6, 2.2, -1.3] {
            let h = 1e-6;
            let fd = (s.relative_permeability(b.abs() + h).ln()
                - s.relative_permeability(b.abs() - h).ln())
                / (2.0 * h);
            let got = s.dln_mu_r_d_abs_b(b);
            assert!(
                (got - fd).abs() < 1e-6 * fd.abs().max(1e-3),
                "B = {b}: {got} vs {fd}"
            );
        }
        assert_eq!(Steel::Constant { mu_r: 1000.0 }.dln_mu_r_d_abs_b(1.0), 0.0);
    }

    #[test]
    fn gauss_fraction_logs_are_the_nodes() {
        for (&(x, _), ln_t) in GAUSS8.iter().zip(GAUSS8_LN_T) {
            let t: f64 = 0.5 * (1.0 + x);
            assert!((ln_t.exp() - t).abs() < 2e-16 * t, "{x}: {ln_t}");
        }
        // and the co-energy with one power equals the quadrature of H with a power per point
        let s = Steel::aisi_430();
        for b in [0.0, 0.3, 1.0, 1.6, 2.2, -1.3] {
            let half = 0.5 * f64::abs(b);
            let energy: f64 = GAUSS8
                .iter()
                .map(|&(x, w)| w * half * s.field_a_per_m(half * (1.0 + x)))
                .sum();
            let direct = f64::abs(b) * s.field_a_per_m(f64::abs(b)) - energy;
            let got = s.coenergy_density_j_per_m3(b);
            assert!(
                (got - direct).abs() <= 1e-14 * direct.abs(),
                "{b}: {got} vs {direct}"
            );
        }
    }

    #[test]
    fn coenergy_density_is_integral_of_b_dh() {
        // d w'/dH = B  ⇔  d w'/dB = B·dH/dB; check by finite differences along the curve
        let s = Steel::aisi_430();
        for b in [0.3, 1.0, 1.6, 2.2] {
            let h = 1e-5;
            let dw = s.coenergy_density_j_per_m3(b + h) - s.coenergy_density_j_per_m3(b - h);
            let dh = s.field_a_per_m(b + h) - s.field_a_per_m(b - h);
            assert!((dw / dh - b).abs() < 1e-4 * b, "B = {b}: {}", dw / dh);
        }
    }
}
