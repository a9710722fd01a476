//! The Wageningen B-series open-water regression (Oosterveld & van Oossanen 1975).
//!
//! K_T = Σ C_T·J^s·(P/D)^t·(A_E/A_0)^u·Z^v (39 terms), K_Q = Σ C_Q·J^s·(P/D)^t·(A_E/A_0)^u·Z^v
//! (47 terms), at a blade Reynolds number R_n = 2·10⁶, valid for Z 2–7, P/D 0.5–1.4,
//! A_E/A_0 0.30–1.05. Above R_n = 2·10⁶ the same paper gives corrections ΔK_T (9 terms) and
//! ΔK_Q (13 terms) in L = log₁₀ R_n − 0.301 (see [`BSeries::reynolds_correction`]).
//! Coefficients transcribed from the paper's tables (docs/models.md, "Propeller in water").

/// One regression term: (C, s, t, u, v) for C·J^s·(P/D)^t·(A_E/A_0)^u·Z^v.
type Term = (f64, i32, i32, i32, i32);

/// The 39 K_T terms.
pub const KT_TERMS: [Term; 39] = [
    (0.00880496, 0, 0, 0, 0),
    (-0.204554, 1, 0, 0, 0),
    (0.166351, 0, 1, 0, 0),
    (0.158114, 0, 2, 0, 0),
    (-0.147581, 2, 0, 1, 0),
    (-0.481497, 1, 1, 1, 0),
    (0.415437, 0, 2, 1, 0),
    (0.0144043, 0, 0, 0, 1),
    (-0.0530054, 2, 0, 0, 1),
    (0.0143481, 0, 1, 0, 1),
    (0.0606826, 1, 1, 0, 1),
    (-0.0125894, 0, 0, 1, 1),
    (0.0109689, 1, 0, 1, 1),
    (-0.133698, 0, 3, 0, 0),
    (0.00638407, 0, 6, 0, 0),
    (-0.00132718, 2, 6, 0, 0),
    (0.168496, 3, 0, 1, 0),
    (-0.0507214, 0, 0, 2, 0),
    (0.0854559, 2, 0, 2, 0),
    (-0.0504475, 3, 0, 2, 0),
    (0.010465, 1, 6, 2, 0),
    (-0.00648272, 2, 6, 2, 0),
    (-0.00841728, 0, 3, 0, 1),
    (0.0168424, 1, 3, 0, 1),
    (-0.00102296, 3, 3, 0, 1),
    (-0.0317791, 0, 3, 1, 1),
    (0.018604, 1, 0, 2, 1),
    (-0.00410798, 0, 2, 2, 1),
    (-0.000606848, 0, 0, 0, 2),
    (-0.0049819, 1, 0, 0, 2),
    (0.0025983, 2, 0, 0, 2),
    (-0.000560528, 3, 0, 0, 2),
    (-0.00163652, 1, 2, 0, 2),
    (-0.000328787, 1, 6, 0, 2),
    (0.000116502, 2, 6, 0, 2),
    (0.000690904, 0, 0, 1, 2),
    (0.00421749, 0, 3, 1, 2),
    (0.0000565229, 3, 6, 1, 2),
    (-0.00146564, 0, 3, 2, 2),
];

/// The 47 K_Q terms.
pub const KQ_TERMS: [Term; 47] = [
    (0.00379368, 0, 0, 0, 0),
    (0.00886523, 2, 0, 0, 0),
    (-0.032241, 1, 1, 0, 0),
    (0.00344778, 0, 2, 0, 0),
    (-0.0408811, 0, 1, 1, 0),
    (-0.108009, 1, 1, 1, 0),
    (-0.0885381, 2, 1, 1, 0),
    (0.188561, 0, 2, 1, 0),
    (-0.00370871, 1, 0, 0, 1),
    (0.00513696, 0, 1, 0, 1),
    (0.0209449, 1, 1, 0, 1),
    (0.00474319, 2, 1, 0, 1),
    (-0.00723408, 2, 0, 1, 1),
    (0.00438388, 1, 1, 1, 1),
    (-0.0269403, 0, 2, 1, 1),
    (0.0558082, 3, 0, 1, 0),
    (0.0161886, 0, 3, 1, 0),
    (0.00318086, 1, 3, 1, 0),
    (0.015896, 0, 0, 2, 0),
    (0.0471729, 1, 0, 2, 0),
    (0.0196283, 3, 0, 2, 0),
    (-0.0502782, 0, 1, 2, 0),
    (-0.030055, 3, 1, 2, 0),
    (0.0417122, 2, 2, 2, 0),
    (-0.0397722, 0, 3, 2, 0),
    (-0.00350024, 0, 6, 2, 0),
    (-0.0106854, 3, 0, 0, 1),
    (0.00110903, 3, 3, 0, 1),
    (-0.000313912, 0, 6, 0, 1),
    (0.0035985, 3, 0, 1, 1),
    (-0.00142121, 0, 6, 1, 1),
    (-0.00383637, 1, 0, 2, 1),
    (0.0126803, 0, 2, 2, 1),
    (-0.00318278, 2, 3, 2, 1),
    (0.00334268, 0, 6, 2, 1),
    (-0.00183491, 1, 1, 0, 2),
    (0.000112451, 3, 2, 0, 2),
    (-0.0000297228, 3, 6, 0, 2),
    (0.000269551, 1, 0, 1, 2),
    (0.00083265, 2, 0, 1, 2),
    (0.00155334, 0, 2, 1, 2),
    (0.000302683, 0, 6, 1, 2),
    (-0.0001843, 0, 0, 2, 2),
    (-0.000425399, 0, 3, 2, 2),
    (0.0000869243, 3, 3, 2, 2),
    (-0.0004659, 0, 6, 2, 2),
    (0.0000554194, 1, 6, 2, 2),
];

/// A B-series propeller's geometry: the regression reduced to cubics in J.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BSeries {
    /// Blade count Z.
    pub blade_count: u32,
    /// Pitch ratio P/D.
    pub pitch_ratio: f64,
    /// Expanded blade-area ratio A_E/A_0.
    pub area_ratio: f64,
    /// K_T = Σ a_s·J^s (s = 0..3), summed from the 39 terms at this geometry.
    kt_poly: [f64; 4],
    /// K_Q = Σ b_s·J^s.
    kq_poly: [f64; 4],
}

fn collapse(terms: &[Term], pd: f64, ae: f64, z: f64) -> [f64; 4] {
    let mut c = [0.0; 4];
    for &(k, s, t, u, v) in terms {
        c[s as usize] += k * pd.powi(t) * ae.powi(u) * z.powi(v);
    }
    c
}

fn cubic(c: &[f64; 4], j: f64) -> f64 {
    ((c[3] * j + c[2]) * j + c[1]) * j + c[0]
}

impl BSeries {
    /// The propeller Z-(100·A_E/A_0) at pitch ratio P/D. Ranges are checked by the design
    /// file (`rmct_core::design::HydroDesign::validate`), not here.
    pub fn new(blade_count: u32, pitch_ratio: f64, area_ratio: f64) -> Self {
        let z = blade_count as f64;
        Self {
            blade_count,
            pitch_ratio,
            area_ratio,
            kt_poly: collapse(&KT_TERMS, pitch_ratio, area_ratio, z),
            kq_poly: collapse(&KQ_TERMS, pitch_ratio, area_ratio, z),
        }
    }

    /// Thrust coefficient K_T(J) at R_n = 2·10⁶.
    pub fn kt(&self, j: f64) -> f64 {
        cubic(&self.kt_poly, j)
    }

    /// Torque coefficient K_Q(J) at R_n = 2·10⁶.
    pub fn kq(&self, j: f64) -> f64 {
        cubic(&self.kq_poly, j)
    }

    /// Open-water efficiency η0 = J·K_T/(2π·K_Q).
    pub fn efficiency(&self, j: f64) -> f64 {
        j * self.kt(j) / (2.0 * std::f64::consts::PI * self.kq(j))
    }

    /// The advance ratio of zero thrust, K_T(J) = 0, the end of the first quadrant's useful
    /// range (bisection on [0, 2]; `None` if K_T does not change sign there).
    pub fn zero_thrust_j(&self) -> Option<f64> {
        let (mut a, mut b) = (0.0, 2.0);
        if self.kt(a) <= 0.0 || self.kt(b) >= 0.0 {
            return None;
        }
        for _ in 0..80 {
            let m = 0.5 * (a + b);
            if self.kt(m) > 0.0 {
                a = m
            } else {
                b = m
            }
        }
        Some(0.5 * (a + b))
    }

    /// Chord at 0.75 R for diameter `d_m`: c_0.75 = 2.073·(A_E/A_0)·D/Z [m].
    pub fn chord_075_m(&self, d_m: f64) -> f64 {
        2.073 * self.area_ratio * d_m / self.blade_count as f64
    }

    /// Reynolds correction (ΔK_T, ΔK_Q) at J and blade Reynolds number R_n (zero for
    /// R_n ≤ 2·10⁶, where the regression was made), with L = log₁₀ R_n − 0.301:
    ///
    /// ΔK_T = 0.000353485 − 0.00333758·A·J² − 0.00478125·A·P·J + 0.000257792·L²·A·J²
    /// + 0.0000643192·L·P⁶·J² − 0.0000110636·L²·P⁶·J² − 0.0000276305·L²·Z·A·J²
    /// + 0.0000954·L·Z·A·P·J + 0.0000032049·L·Z²·A·P³·J;
    ///
    /// ΔK_Q = −0.000591412 + 0.00696898·P − 0.0000666654·Z·P⁶ + 0.0160818·A²
    /// − 0.000938091·L·P − 0.00059593·L·P² + 0.0000782099·L²·P² + 0.0000052199·L·Z·A·J²
    /// − 0.00000088528·L²·Z·A·P·J + 0.0000230171·L·Z·P⁶ − 0.00000184341·L²·Z·P⁶
    /// − 0.00400252·L·A² + 0.000220915·L²·A²  (P = P/D, A = A_E/A_0).
    pub fn reynolds_correction(&self, j: f64, reynolds: f64) -> (f64, f64) {
        if reynolds.is_nan() || reynolds <= 2e6 {
            return (0.0, 0.0);
        }
        let l = reynolds.log10() - 0.301;
        let (p, a, z) = (self.pitch_ratio, self.area_ratio, self.blade_count as f64);
        let (l2, j2, p3, p6) = (l * l, j * j, p.powi(3), p.powi(6));
        let dkt = 0.000353485 - 0.00333758 * a * j2 - 0.00478125 * a * p * j
            + 0.000257792 * l2 * a * j2
            + 0.0000643192 * l * p6 * j2
            - 0.0000110636 * l2 * p6 * j2
            - 0.0000276305 * l2 * z * a * j2
            + 0.0000954 * l * z * a * p * j
            + 0.0000032049 * l * z * z * a * p3 * j;
        let dkq = -0.000591412 + 0.00696898 * p - 0.0000666654 * z * p6 + 0.0160818 * a * a
            - 0.000938091 * l * p
            - 0.00059593 * l * p * p
            + 0.0000782099 * l2 * p * p
            + 0.0000052199 * l * z * a * j2
            - 0.00000088528 * l2 * z * a * p * j
            + 0.0000230171 * l * z * p6
            - 0.00000184341 * l2 * z * p6
            - 0.00400252 * l * a * a
            + 0.000220915 * l2 * a * a;
        (dkt, dkq)
    }
}

#[cfg(test)]
mod tests {
    //! Against published open-water values of the B-series.
    use super::*;

    fn within(x: f64, expect: f64, rel: f64) -> bool {
        ((x - expect) / expect).abs() <= rel
    }

    #[test]
    fn the_tables_have_39_and_47_terms_with_exponents_in_range() {
        assert_eq!(KT_TERMS.len(), 39);
        assert_eq!(KQ_TERMS.len(), 47);
        for &(_, s, t, u, v) in KT_TERMS.iter().chain(KQ_TERMS.iter()) {
            assert!((0..=3).contains(&s) && (0..=6).contains(&t));
            assert!((0..=2).contains(&u) && (0..=2).contains(&v));
        }
        // no (s, t, u, v) appears twice
        for table in [&KT_TERMS[..], &KQ_TERMS[..]] {
            let mut keys: Vec<_> = table.iter().map(|t| (t.1, t.2, t.3, t.4)).collect();
            keys.sort();
            keys.dedup();
            assert_eq!(keys.len(), table.len());
        }
    }

    /// B4-70 at P/D = 1.0: K_T(0) = 0.455, 10·K_Q(0) = 0.675, K_T(0.6) = 0.226,
    /// 10·K_Q(0.6) = 0.373, η0(0.6) = 0.58 (B-series open-water chart values).
    #[test]
    fn b4_70_at_unit_pitch_matches_published_values_within_1_percent() {
        let p = BSeries::new(4, 1.0, 0.70);
        let got = [
            p.kt(0.0),
            10.0 * p.kq(0.0),
            p.kt(0.6),
            10.0 * p.kq(0.6),
            p.efficiency(0.6),
        ];
        let expect = [0.455, 0.675, 0.226, 0.373, 0.58];
        for (g, e) in got.iter().zip(expect) {
            assert!(within(*g, e, 0.01), "got {got:?}, expected {expect:?}");
        }
    }

    /// Two more published combinations: B6-65 at P/D 1.4 and B2-30 (P/D 0.7 for K_T, 1.2 for
    /// K_Q), from the open-water tables of Kuiper (1992), The Wageningen Propeller Series,
    /// MARIN publication 92-001, pp. 128 and 111 (`docs/models.md`, "Propeller in water").
    #[test]
    fn kuiper_tables_for_b6_65_and_b2_30_within_1_percent() {
        /// (Z, A_E/A_0, P/D, J, K_T or None, 10·K_Q or None)
        type Row = (u32, f64, f64, f64, Option<f64>, Option<f64>);
        let rows: &[Row] = &[
            (6, 0.65, 1.4, 0.0, Some(0.6034), Some(1.2095)),
            (6, 0.65, 1.4, 0.1, Some(0.5890), Some(1.1769)),
            (6, 0.65, 1.4, 0.2, Some(0.5692), Some(1.1386)),
            (6, 0.65, 1.4, 0.3, Some(0.5446), Some(1.0945)),
            (6, 0.65, 1.4, 1.2, Some(0.1613), Some(0.4203)),
            (6, 0.65, 1.4, 1.3, Some(0.1075), Some(0.3129)),
            (6, 0.65, 1.4, 1.4, Some(0.0528), Some(0.1987)),
            (2, 0.30, 0.7, 0.0, Some(0.2427), None),
            (2, 0.30, 0.7, 0.1, Some(0.2192), None),
            (2, 0.30, 0.7, 0.2, Some(0.1933), None),
            (2, 0.30, 0.7, 0.3, Some(0.1653), None),
            (2, 0.30, 0.7, 0.4, Some(0.1354), None),
            (2, 0.30, 0.7, 0.5, Some(0.1038), None),
            (2, 0.30, 0.7, 0.6, Some(0.0710), None),
            (2, 0.30, 1.2, 0.0, None, Some(0.6542)),
            (2, 0.30, 1.2, 0.2, None, Some(0.5804)),
            (2, 0.30, 1.2, 0.4, None, Some(0.4983)),
            (2, 0.30, 1.2, 0.6, None, Some(0.4080)),
        ];
        for &(z, ae, pd, j, kt, kq10) in rows {
            let p = BSeries::new(z, pd, ae);
            if let Some(e) = kt {
                let g = p.kt(j);
                assert!(
                    within(g, e, 0.01),
                    "B{z}-{ae} P/D {pd} J {j}: K_T {g} against {e}"
                );
            }
            if let Some(e) = kq10 {
                let g = 10.0 * p.kq(j);
                assert!(
                    within(g, e, 0.01),
                    "B{z}-{ae} P/D {pd} J {j}: 10·K_Q {g} against {e}"
                );
            }
        }
    }

    /// The cubic collapse agrees with the term-by-term sum of the tables (a transcription or
    /// exponent error in `collapse` would show), for a second combination, B3-50 at P/D 0.8.
    #[test]
    fn collapsed_cubics_equal_the_term_sums() {
        let (z, pd, ae) = (3u32, 0.8, 0.5);
        let p = BSeries::new(z, pd, ae);
        let sum = |t: &[Term], j: f64| -> f64 {
            t.iter()
                .map(|&(c, s, tt, u, v)| {
                    c * j.powi(s) * pd.powi(tt) * ae.powi(u) * (z as f64).powi(v)
                })
                .sum()
        };
        for j in [0.0, 0.25, 0.5, 0.8] {
            assert!((p.kt(j) - sum(&KT_TERMS, j)).abs() < 1e-14);
            assert!((p.kq(j) - sum(&KQ_TERMS, j)).abs() < 1e-15);
        }
        // K_T(0) of B4-70 at P/D = 1, expanded by hand from the (s = 0) terms
        let hand =
            0.00880496 + 0.166351 + 0.158114 + 0.415437 * 0.7 + 0.0144043 * 4.0 + 0.0143481 * 4.0
                - 0.0125894 * 0.7 * 4.0
                - 0.133698
                + 0.00638407
                - 0.0507214 * 0.49
                - 0.00841728 * 4.0
                - 0.0317791 * 0.7 * 4.0
                - 0.00410798 * 0.49 * 4.0
                - 0.000606848 * 16.0
                + 0.000690904 * 0.7 * 16.0
                + 0.00421749 * 0.7 * 16.0
                - 0.00146564 * 0.49 * 16.0;
        assert!((BSeries::new(4, 1.0, 0.7).kt(0.0) - hand).abs() < 1e-12);
    }

    #[test]
    fn reynolds_correction_vanishes_at_the_regression_reynolds_number() {
        let p = BSeries::new(4, 1.0, 0.7);
        assert_eq!(p.reynolds_correction(0.5, 2e6), (0.0, 0.0));
        let (dkt, dkq) = p.reynolds_correction(0.5, 2e7);
        // a higher R_n lowers the blade drag: more thrust, less torque, small corrections
        assert!(dkt.abs() < 0.01 && dkq.abs() < 0.002, "{dkt} {dkq}");
    }

    #[test]
    fn zero_thrust_is_near_the_pitch_ratio() {
        // a B-series propeller stops thrusting a little above J = P/D·0.9
        let j0 = BSeries::new(4, 1.0, 0.7).zero_thrust_j().unwrap();
        assert!((0.9..1.2).contains(&j0), "{j0}");
    }
}
