//! Adaptive Dormand–Prince 8(5,3), "DOP853" (Hairer, Nørsett & Wanner, *Solving ODEs I*,
//! §II.5 and §II.10; the coefficients of Hairer's public `dop853.f`): an 8th-order explicit
//! Runge–Kutta pair with 12 stages, FSAL (the derivative at the step end is the next step's
//! first stage), an error estimate that blends an embedded 5th- and 3rd-order solution, and a
//! 7th-order continuous extension (3 more stages, only for steps that hold a sample).
//!
//! The same [`SegmentIntegrator`] as [`crate::dopri::DormandPrince`] ([`Tolerances`],
//! [`StepState`], [`Samples`]); only the method differs. On smooth problems the local error is
//! O(h⁹) against O(h⁶) for Dormand–Prince 5(4), so at a tight tolerance the steps are several
//! times longer and each costs 12 (+3) evaluations instead of 6.
#![allow(clippy::excessive_precision)]

use crate::dopri::{StepState, Tolerances};
use crate::error::Error;
use crate::ode::{all_finite, Samples, SegmentIntegrator};

/// Nodes c_i of the 12 stages, the FSAL stage (c = 1) and the 3 dense-output stages.
const C: [f64; 16] = [
    0.0,
    0.526001519587677318785587544488e-01,
    0.789002279381515978178381316732e-01,
    0.118350341907227396726757197510,
    0.281649658092772603273242802490,
    0.333333333333333333333333333333,
    0.25,
    0.307692307692307692307692307692,
    0.651282051282051282051282051282,
    0.6,
    0.857142857142857142857142857142,
    1.0,
    1.0,
    0.1,
    0.2,
    0.777777777777777777777777777778,
];
/// Stage matrix a_ij (row 12: the 8th-order weights b_j; rows 13–15: dense-output stages).
#[rustfmt::skip]
const A: [[f64; 16]; 16] = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [5.26001519587677318785587544488e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [1.97250569845378994544595329183e-2, 5.91751709536136983633785987549e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [2.95875854768068491816892993775e-2, 0.0, 8.87627564304205475450678981324e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [2.41365134159266685502369798665e-1, 0.0, -8.84549479328286085344864962717e-1, 9.24834003261792003115737966543e-1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.7037037037037037037037037037e-2, 0.0, 0.0, 1.70828608729473871279604482173e-1, 1.25467687566822425016691814123e-1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.7109375e-2, 0.0, 0.0, 1.70252211019544039314978060272e-1, 6.02165389804559606850219397283e-2, -1.7578125e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.70920001185047927108779319836e-2, 0.0, 0.0, 1.70383925712239993810214054705e-1, 1.07262030446373284651809199168e-1, -1.53194377486244017527936158236e-2, 8.27378916381402288758473766002e-3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [6.24110958716075717114429577812e-1, 0.0, 0.0, -3.36089262944694129406857109825, -8.68219346841726006818189891453e-1, 2.75920996994467083049415600797e1, 2.01540675504778934086186788979e1, -4.34898841810699588477366255144e1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [4.77662536438264365890433908527e-1, 0.0, 0.0, -2.48811461997166764192642586468, -5.90290826836842996371446475743e-1, 2.12300514481811942347288949897e1, 1.52792336328824235832596922938e1, -3.32882109689848629194453265587e1, -2.03312017085086261358222928593e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [-9.3714243008598732571704021658e-1, 0.0, 0.0, 5.18637242884406370830023853209, 1.09143734899672957818500254654, -8.14978701074692612513997267357, -1.85200656599969598641566180701e1, 2.27394870993505042818970056734e1, 2.49360555267965238987089396762, -3.0467644718982195003823669022, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [2.27331014751653820792359768449, 0.0, 0.0, -1.05344954667372501984066689879e1, -2.00087205822486249909675718444, -1.79589318631187989172765950534e1, 2.79488845294199600508499808837e1, -2.85899827713502369474065508674, -8.87285693353062954433549289258, 1.23605671757943030647266201528e1, 6.43392746015763530355970484046e-1, 0.0, 0.0, 0.0, 0.0, 0.0],
    [5.42937341165687622380535766363e-2, 0.0, 0.0, 0.0, 0.0, 4.45031289275240888144113950566, 1.89151789931450038304281599044, -5.8012039600105847814672114227, 3.1116436695781989440891606237e-1, -1.52160949662516078556178806805e-1, 2.01365400804030348374776537501e-1, 4.47106157277725905176885569043e-2, 0.0, 0.0, 0.0, 0.0],
    [5.61675022830479523392909219681e-2, 0.0, 0.0, 0.0, 0.0, 0.0, 2.53500210216624811088794765333e-1, -2.46239037470802489917441475441e-1, -1.24191423263816360469010140626e-1, 1.5329179827876569731206322685e-1, 8.20105229563468988491666602057e-3, 7.56789766054569976138603589584e-3, -8.298e-3, 0.0, 0.0, 0.0],
    [3.18346481635021405060768473261e-2, 0.0, 0.0, 0.0, 0.0, 2.83009096723667755288322961402e-2, 5.35419883074385676223797384372e-2, -5.49237485713909884646569340306e-2, 0.0, 0.0, -1.08347328697249322858509316994e-4, 3.82571090835658412954920192323e-4, -3.40465008687404560802977114492e-4, 1.41312443674632500278074618366e-1, 0.0, 0.0],
    [-4.28896301583791923408573538692e-1, 0.0, 0.0, 0.0, 0.0, -4.69762141536116384314449447206, 7.68342119606259904184240953878, 4.06898981839711007970213554331, 3.56727187455281109270669543021e-1, 0.0, 0.0, 0.0, -1.39902416515901462129418009734e-3, 2.9475147891527723389556272149, -9.15095847217987001081870187138, 0.0],
];
/// 5th-order error weights (b_j − b̂_j of the embedded 5th-order pair), stages 0–11.
const ER: [f64; 12] = [
    0.1312004499419488073250102996e-1,
    0.0,
    0.0,
    0.0,
    0.0,
    -0.1225156446376204440720569753e+1,
    -0.4957589496572501915214079952,
    0.1664377182454986536961530415e+1,
    -0.3503288487499736816886487290,
    0.3341791187130174790297318841,
    0.8192320648511571246570742613e-1,
    -0.2235530786388629525884427845e-1,
];
/// Weights b̃ of the embedded 3rd-order solution (stages 0, 8 and 11).
const BHH: [f64; 3] = [
    0.244094488188976377952755905512,
    0.733846688281611857341361741547,
    0.220588235294117647058823529412e-1,
];
/// Dense-output coefficients d_4j … d_7j over the 16 stages.
#[rustfmt::skip]
const D: [[f64; 16]; 4] = [
    [-0.84289382761090128651353491142e+1, 0.0, 0.0, 0.0, 0.0, 0.56671495351937776962531783590, -0.30689499459498916912797304727e+1, 0.23846676565120698287728149680e+1, 0.21170345824450282767155149946e+1, -0.87139158377797299206789907490, 0.22404374302607882758541771650e+1, 0.63157877876946881815570249290, -0.88990336451333310820698117400e-1, 0.18148505520854727256656404962e+2, -0.91946323924783554000451984436e+1, -0.44360363875948939664310572000e+1],
    [0.10427508642579134603413151009e+2, 0.0, 0.0, 0.0, 0.0, 0.24228349177525818288430175319e+3, 0.16520045171727028198505394887e+3, -0.37454675472269020279518312152e+3, -0.22113666853125306036270938578e+2, 0.77334326684722638389603898808e+1, -0.30674084731089398182061213626e+2, -0.93321305264302278729567221706e+1, 0.15697238121770843886131091075e+2, -0.31139403219565177677282850411e+2, -0.93529243588444783865713862664e+1, 0.35816841486394083752465898540e+2],
    [0.19985053242002433820987653617e+2, 0.0, 0.0, 0.0, 0.0, -0.38703730874935176555105901742e+3, -0.18917813819516756882830838328e+3, 0.52780815920542364900561016686e+3, -0.11573902539959630126141871134e+2, 0.68812326946963000169666922661e+1, -0.10006050966910838403183860980e+1, 0.77771377980534432092869265740, -0.27782057523535084065932004339e+1, -0.60196695231264120758267380846e+2, 0.84320405506677161018159903784e+2, 0.11992291136182789328035130030e+2],
    [-0.25693933462703749003312586129e+2, 0.0, 0.0, 0.0, 0.0, -0.15418974869023643374053993627e+3, -0.23152937917604549567536039109e+3, 0.35763911791061412378285349910e+3, 0.93405324183624310003907691704e+2, -0.37458323136451633156875139351e+2, 0.10409964950896230045147246184e+3, 0.29840293426660503123344363579e+2, -0.43533456590011143754432175058e+2, 0.96324553959188282948394950600e+2, -0.39177261675615439165231486172e+2, -0.14972683625798562581422125276e+3],
];

/// y + h·Σ_{j<S} a_Sj·k_j: the argument of stage S (S = 12: the 8th-order solution). S is a
/// constant, so the sum is unrolled on the coefficients of row S.
#[inline(always)]
fn combine<const N: usize, const S: usize>(y: &[f64; N], h: f64, k: &[[f64; N]; 16]) -> [f64; N] {
    std::array::from_fn(|i| {
        let mut acc = 0.0;
        let mut j = 0;
        while j < S {
            if A[S][j] != 0.0 {
                acc += A[S][j] * k[j][i];
            }
            j += 1;
        }
        y[i] + h * acc
    })
}

/// DOP853 as a [`SegmentIntegrator`]: its tolerances, and the step state carried from one
/// segment to the next.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dop853<const N: usize> {
    /// Tolerances and the largest step.
    pub tol: Tolerances<N>,
    /// The step to try next, the PI controller's memory and the step budget.
    pub step: StepState,
}

impl<const N: usize> SegmentIntegrator<N> for Dop853<N> {
    /// Integrates y' = f(t, y) from (t0, y0) to t1 (f smooth on [t0, t1]) with DOP853, calling
    /// `out(t, y)` at each sample time of `cursor` in (t0, t1] from the 7th-order dense output.
    ///
    /// Error norm (dop853.f): with e5_i = h·Σ ER_j k_ji, e3_i = h·(Σ b_j k_ji − Σ b̃_j k_ji) and
    /// sc_i = `atol` (angles) or `atol + rtol·max(|y0_i|, |y1_i|)`,
    /// err = Σ(e5_i/sc_i)² / √(N·(Σ(e5_i/sc_i)² + 0.01·Σ(e3_i/sc_i)²)) (the 5th-order estimate,
    /// damped where the 3rd-order one says it is too optimistic at large steps). PI step control
    /// of dop853.f with β = 0.04: h_new = h·min(6, max(1/3, 0.9·err^(−(1/8 − 0.2β))·err_prev^β))
    /// after an accepted step (no growth right after a rejection), h·max(1/3, 0.9·err^(−(1/8 −
    /// 0.2β))) after a rejected one; the derivative at the step end is evaluated only once the
    /// step is accepted. Returns y(t1).
    fn integrate_segment(
        &mut self,
        f: &impl Fn(f64, &[f64; N]) -> [f64; N],
        t0: f64,
        t1: f64,
        y0: [f64; N],
        samples: &mut Samples<'_, '_, N>,
    ) -> Result<[f64; N], Error> {
        let (tol, step) = (&self.tol, &mut self.step);
        let Samples {
            cursor, out, stats, ..
        } = samples;

        const SAFE: f64 = 0.9;
        const SHRINK_MIN: f64 = 1.0 / 3.0;
        const GROW_MAX: f64 = 6.0;
        // PI control (Gustafsson), β = 0.04 as in dopri5.f: on this model it halves the rejected
        // steps of dop853.f's default β = 0 where the step sits at the stability boundary
        const BETA: f64 = 0.04;
        const EXPO: f64 = 1.0 / 8.0 - 0.2 * BETA;
        let mut t = t0;
        let mut y = y0;
        let mut k = [[0.0; N]; 16];
        k[0] = f(t, &y);
        stats.rhs_evals += 1;
        if !all_finite(&k[0]) {
            return Err(Error::NonFinite { t_s: t });
        }
        let mut h = step.h.min(tol.h_max);
        let mut rejected_last = false;
        while t < t1 {
            step.charge(stats, t)?;
            let h_min = 1e-14 * t.abs().max(1.0);
            let last = t + h >= t1 - h_min;
            let h_try = if last { t1 - t } else { h };
            macro_rules! stages {
                ($($s:literal)*) => {$(
                    k[$s] = f(t + C[$s] * h_try, &combine::<N, $s>(&y, h_try, &k));
                )*};
            }
            stages!(1 2 3 4 5 6 7 8 9 10 11);
            stats.rhs_evals += 11;
            let y1 = combine::<N, 12>(&y, h_try, &k);
            let mut sum5 = 0.0;
            let mut sum3 = 0.0;
            for i in 0..N {
                let mut e5 = 0.0;
                let mut b = 0.0;
                for j in 0..12 {
                    e5 += ER[j] * k[j][i];
                    b += A[12][j] * k[j][i];
                }
                let e3 = b - BHH[0] * k[0][i] - BHH[1] * k[8][i] - BHH[2] * k[11][i];
                let sc = if tol.absolute_only[i] {
                    tol.atol
                } else {
                    tol.atol + tol.rtol * y[i].abs().max(y1[i].abs())
                };
                sum5 += (e5 / sc) * (e5 / sc);
                sum3 += (e3 / sc) * (e3 / sc);
            }
            let deno = sum5 + 0.01 * sum3;
            let deno = if deno > 0.0 { deno } else { 1.0 };
            let err = h_try.abs() * sum5 / (N as f64 * deno).sqrt();
            if !err.is_finite() || !all_finite(&y1) {
                stats.rejected += 1;
                h = 0.2 * h_try;
                rejected_last = true;
                if h < h_min {
                    return Err(Error::NonFinite { t_s: t });
                }
                continue;
            }
            let fac11 = err.max(1e-300).powf(EXPO);
            let fac = SAFE / fac11;
            if err > 1.0 {
                stats.rejected += 1;
                h = h_try * fac.clamp(SHRINK_MIN, 1.0);
                rejected_last = true;
                if h < h_min {
                    return Err(Error::StepSizeTooSmall { t_s: t, step_s: h });
                }
                continue;
            }
            let t_new = if last { t1 } else { t + h_try };
            k[12] = f(t_new, &y1);
            stats.rhs_evals += 1;
            if !all_finite(&k[12]) {
                stats.rejected += 1;
                h = 0.2 * h_try;
                rejected_last = true;
                if h < h_min {
                    return Err(Error::NonFinite { t_s: t });
                }
                continue;
            }
            stats.steps += 1;
            // dense output for samples in (t, t_new]: 3 more stages, then the 7th-order polynomial
            // y(s) = y0 + s(F0 + (1−s)(F1 + s(F2 + (1−s)(F3 + s(F4 + (1−s)(F5 + s·F6)))))).
            let mut dense: Option<[[f64; N]; 7]> = None;
            while let Some(ts) = cursor.pop_until(t_new) {
                let r = dense.get_or_insert_with(|| {
                    stages!(13 14 15);
                    stats.rhs_evals += 3;
                    let f0: [f64; N] = std::array::from_fn(|i| y1[i] - y[i]);
                    let f1: [f64; N] = std::array::from_fn(|i| h_try * k[0][i] - f0[i]);
                    let f2: [f64; N] =
                        std::array::from_fn(|i| 2.0 * f0[i] - h_try * (k[12][i] + k[0][i]));
                    let d = |r: usize| -> [f64; N] {
                        std::array::from_fn(|i| {
                            let mut acc = 0.0;
                            for j in 0..16 {
                                acc += D[r][j] * k[j][i];
                            }
                            h_try * acc
                        })
                    };
                    [f0, f1, f2, d(0), d(1), d(2), d(3)]
                });
                let s = ((ts - t) / h_try).clamp(0.0, 1.0);
                let s1 = 1.0 - s;
                let v: [f64; N] = std::array::from_fn(|i| {
                    let inner = r[3][i] + s * (r[4][i] + s1 * (r[5][i] + s * r[6][i]));
                    y[i] + s * (r[0][i] + s1 * (r[1][i] + s * (r[2][i] + s1 * inner)))
                });
                out(ts, &v);
            }
            let grow = (SAFE / (fac11 / step.err_prev.powf(BETA))).clamp(SHRINK_MIN, GROW_MAX);
            let grow = if rejected_last { grow.min(1.0) } else { grow };
            step.err_prev = err.max(1e-4);
            rejected_last = false;
            if !last {
                h = (h_try * grow).min(tol.h_max);
            }
            t = t_new;
            y = y1;
            k[0] = k[12];
        }
        step.h = h;
        Ok(y)
    }
}
