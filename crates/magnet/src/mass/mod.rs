//! Volumes, masses and the rotor's inertia from the geometry of the bodies (the same bodies as
//! the mesh network, [`crate::mesh::bodies`]):
//! - rotor: the core ball r ≤ r_c and N limbs, each the wedge of span β_l about the propeller
//!   axis z3 of the shell r_c < r ≤ R_s cut by the slab |z3| ≤ h_l/2;
//! - magnet: a block t_m × l_m × h_m (tangential × radial × axial);
//! - carrier steel: the ring between the spherical bore r ≥ R_i and the cylinder
//!   ρ ≤ R_o = R_i + l_p, |z| ≤ h_p/2, less N slots |t| ≤ t_m/2 (what the magnets sit in).
//!
//! With the ball-and-slab integrals (a = min(h/2, R)):
//! - V(R, h) = ∫_{−a}^{a} π(R² − z²) dz = π(2aR² − 2a³/3),
//! - J(R, h) = ∫_{−a}^{a} (π/2)(R² − z²)² dz = π(R⁴a − 2R²a³/3 + a⁵/5) (so ∫ρ² dV),
//!
//! the rotor's volume is (4/3)π r_c³ + N·β_l/(2π)·(V(R_s, h_l) − V(r_c, h_l)) and its inertia
//! about z3 is ρ_s·((8/15)π r_c⁵ + N·β_l/(2π)·(J(R_s, h_l) − J(r_c, h_l))): a wedge of a solid
//! of revolution holds the fraction β/2π of its volume and of its ∫ρ² dV. The carrier ring is
//! 2π R_o²·h_p/2·2 − V(R_i, h_p); one slot's part of it is
//! ∫∫_{|t|≤t_m/2, |z|≤h_p/2} (√(R_o² − t²) − √(max(0, R_i² − t² − z²))) dt dz, the first term in
//! closed form and the second by Gauss–Legendre quadrature over t of the closed-form z integral.

use crate::geometry::Geometry;
use std::f64::consts::PI;

/// Densities of the coupling's materials.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Densities {
    /// Magnet density [kg/m³] (sintered NdFeB: 7 500).
    pub magnet_kg_per_m3: f64,
    /// Steel density of the rotor and the pole pieces [kg/m³] (AISI 430: 7 700).
    pub steel_kg_per_m3: f64,
}

/// What the bodies weigh and how big they are.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Total magnet volume N·t_m·l_m·h_m [m³].
    pub magnet_volume_m3: f64,
    /// Total magnet mass [kg].
    pub magnet_mass_kg: f64,
    /// Pole pieces' steel (the carrier ring less the slots) [kg].
    pub carrier_steel_mass_kg: f64,
    /// Rotor steel (core and limbs) [kg].
    pub rotor_steel_mass_kg: f64,
    /// Rotor's moment of inertia about its own axis z3 [kg·m²].
    pub rotor_inertia_kg_m2: f64,
    /// Carrier's outer diameter: the ring's 2·R_o, or the magnets' outer corners' if they stand
    /// out further [m].
    pub carrier_outer_diameter_m: f64,
    /// Carrier's axial length along the motor axis (the pole pieces' height) [m].
    pub carrier_axial_length_m: f64,
}

/// V(R, h): volume of the ball of radius R within the slab |z| ≤ h/2 [m³].
pub fn ball_slab_volume(r: f64, h: f64) -> f64 {
    let a = (0.5 * h).min(r);
    PI * (2.0 * a * r * r - 2.0 * a * a * a / 3.0)
}

/// J(R, h): ∫ρ² dV of the ball of radius R within the slab |z| ≤ h/2 [m⁵].
pub fn ball_slab_rho2(r: f64, h: f64) -> f64 {
    let a = (0.5 * h).min(r);
    PI * (r.powi(4) * a - 2.0 * r * r * a.powi(3) / 3.0 + a.powi(5) / 5.0)
}

/// Rotor volume and ∫ρ² dV about z3 (module doc).
fn rotor(g: &Geometry) -> (f64, f64) {
    let (rc, rs, h) = (g.core_radius_m, g.sphere_radius_m, g.limb_height_m);
    let frac = (g.pole_count as f64 * g.limb_span_rad / (2.0 * PI)).min(1.0);
    let v = 4.0 / 3.0 * PI * rc.powi(3)
        + frac * (ball_slab_volume(rs, h) - ball_slab_volume(rc, h)).max(0.0);
    let j = 8.0 / 15.0 * PI * rc.powi(5)
        + frac * (ball_slab_rho2(rs, h) - ball_slab_rho2(rc, h)).max(0.0);
    (v, j)
}

/// 16-point Gauss–Legendre nodes and weights on [−1, 1] (positive half; symmetric).
const GL16: [(f64, f64); 8] = [
    (0.095_012_509_837_637_44, 0.189_450_610_455_068_5),
    (0.281_603_550_779_258_9, 0.182_603_415_044_923_6),
    (0.458_016_777_657_227_4, 0.169_156_519_395_002_5),
    (0.617_876_244_402_643_7, 0.149_595_988_816_576_7),
    (0.755_404_408_355_003, 0.124_628_971_255_533_9),
    (0.865_631_202_387_831_8, 0.095_158_511_682_492_78),
    (0.944_575_023_073_232_6, 0.062_253_523_938_647_89),
    (0.989_400_934_991_649_9, 0.027_152_459_411_754_09),
];

/// ∫_{−c}^{c} f over `panels` equal panels of 16-point Gauss–Legendre.
fn gauss(f: impl Fn(f64) -> f64, c: f64, panels: usize) -> f64 {
    let w = 2.0 * c / panels as f64;
    (0..panels)
        .map(|k| {
            let mid = -c + (k as f64 + 0.5) * w;
            GL16.iter()
                .map(|&(x, wt)| wt * (f(mid + 0.5 * w * x) + f(mid - 0.5 * w * x)))
                .sum::<f64>()
                * 0.5
                * w
        })
        .sum()
}

/// ∫_{−c}^{c} √(R² − u²) du = c√(R² − c²) + R²·asin(c/R) (c ≤ R).
fn chord_integral(r: f64, c: f64) -> f64 {
    let c = c.min(r);
    c * (r * r - c * c).max(0.0).sqrt() + r * r * (c / r).asin()
}

/// Volume of one slot |t| ≤ t_m/2 (x > 0) within the carrier ring (module doc).
fn slot_in_ring(g: &Geometry) -> f64 {
    let (ri, c, b) = (
        g.pole_face_radius_m,
        0.5 * g.magnet_thickness_m,
        0.5 * g.pole_height_m,
    );
    let ro = ri + g.pole_radial_length_m;
    let outer = 2.0 * b * chord_integral(ro, c);
    // the bore's ball part over the slot: for each t, ∫_{|z|≤min(b, ρ)} √(ρ² − z²) dz with
    // ρ = √(R_i² − t²); half of chord_integral's 2-sided form, both sides of z
    let inner = gauss(
        |t| {
            let rho = (ri * ri - t * t).max(0.0).sqrt();
            chord_integral(rho, b.min(rho))
        },
        c.min(ri),
        8,
    );
    outer - inner
}

/// Volumes, masses, inertia and envelope of geometry `g` (module doc).
pub fn mass_properties(g: &Geometry, d: &Densities) -> MassProperties {
    let n = g.pole_count as f64;
    let magnet_volume_m3 = n * g.magnet_thickness_m * g.magnet_radial_length_m * g.magnet_height_m;
    let (rotor_v, rotor_j) = rotor(g);
    let ri = g.pole_face_radius_m;
    let ro = ri + g.pole_radial_length_m;
    let ring = PI * ro * ro * g.pole_height_m - ball_slab_volume(ri, g.pole_height_m);
    let carrier_v = (ring - n * slot_in_ring(g)).max(0.0);
    let magnet_corner =
        ((ri + g.magnet_radial_length_m).powi(2) + (0.5 * g.magnet_thickness_m).powi(2)).sqrt();
    MassProperties {
        magnet_volume_m3,
        magnet_mass_kg: d.magnet_kg_per_m3 * magnet_volume_m3,
        carrier_steel_mass_kg: d.steel_kg_per_m3 * carrier_v,
        rotor_steel_mass_kg: d.steel_kg_per_m3 * rotor_v,
        rotor_inertia_kg_m2: d.steel_kg_per_m3 * rotor_j,
        carrier_outer_diameter_m: 2.0 * ro.max(magnet_corner),
        carrier_axial_length_m: g.pole_height_m.max(g.magnet_height_m),
    }
}

#[cfg(test)]
mod tests;
