//! The mass properties against analytic limits (a ball: V = 4/3·πR³, I = 2/5·m·R²; a ring
//! with no slot) and against the mesh network's own bodies ([`crate::mesh::bodies`]) sampled
//! at random points: two descriptions of the same solids must give the same volumes.

use super::*;
use crate::mesh::bodies::{Bodies, Material};
use nalgebra::{Rotation3, Vector3};
use rmct_core::Design;

fn proto() -> Geometry {
    let d = Design::from_toml_str(include_str!("../../../../geometry/chocron2014.toml")).unwrap();
    Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap()
}

const D: Densities = Densities {
    magnet_kg_per_m3: 7500.0,
    steel_kg_per_m3: 7700.0,
};

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

#[test]
fn a_rotor_whose_limbs_fill_the_sphere_is_a_solid_ball() {
    let mut g = proto();
    let r = g.sphere_radius_m;
    // limbs spanning the whole turn and taller than the ball
    g.limb_span_rad = g.pitch_rad;
    g.limb_height_m = 3.0 * r;
    let m = mass_properties(&g, &D);
    let v = 4.0 / 3.0 * PI * r.powi(3);
    assert!(close(m.rotor_steel_mass_kg, 7700.0 * v, 1e-12));
    assert!(close(
        m.rotor_inertia_kg_m2,
        0.4 * m.rotor_steel_mass_kg * r * r,
        1e-12
    ));
    // and a core as large as the sphere, whatever the limbs
    let mut g = proto();
    g.core_radius_m = g.sphere_radius_m;
    let m = mass_properties(&g, &D);
    assert!(close(
        m.rotor_inertia_kg_m2,
        0.4 * m.rotor_steel_mass_kg * r * r,
        1e-12
    ));
}

#[test]
fn the_slab_integrals_match_their_limits() {
    // a thin slab of height h through the centre: V → πR²h, ∫ρ² → πR⁴h/2 (a disc)
    let (r, h) = (0.02, 1e-6);
    assert!(close(ball_slab_volume(r, h), PI * r * r * h, 1e-6));
    assert!(close(ball_slab_rho2(r, h), PI * r.powi(4) * h / 2.0, 1e-6));
    // a magnet volume is N·t·l·h exactly, its mass ρ·V
    let g = proto();
    let m = mass_properties(&g, &D);
    assert!(close(m.magnet_volume_m3, 4.0 * 8e-3 * 15e-3 * 20e-3, 1e-12));
    assert!(close(m.magnet_mass_kg, 7500.0 * m.magnet_volume_m3, 1e-12));
}

#[test]
fn a_carrier_without_slots_is_the_ring_between_cylinder_and_bore() {
    let mut g = proto();
    g.magnet_thickness_m = 0.0;
    let m = mass_properties(&g, &D);
    let (ri, ro, h) = (
        g.pole_face_radius_m,
        g.pole_face_radius_m + g.pole_radial_length_m,
        g.pole_height_m,
    );
    let a = h / 2.0;
    let ring = PI * ro * ro * h - PI * (2.0 * a * ri * ri - 2.0 * a.powi(3) / 3.0);
    assert!(close(m.carrier_steel_mass_kg, 7700.0 * ring, 1e-12));
    assert!(close(m.carrier_outer_diameter_m, 2.0 * ro, 1e-12));
    assert_eq!(m.carrier_axial_length_m, h);
}

/// Volumes of the mesh network's bodies by Monte Carlo: 4·10⁵ uniform points in the carrier's
/// bounding box; each body's volume within 5 standard deviations (and 2 %) of the formulas.
#[test]
fn volumes_agree_with_the_mesh_bodies_sampled_at_random() {
    for n in [4usize, 8] {
        let mut g = proto();
        if n == 8 {
            g.pole_count = 8;
            g.pitch_rad = PI / 4.0;
            g.limb_span_rad = 25f64.to_radians();
            g.magnet_thickness_m = 4e-3;
        }
        let m = mass_properties(&g, &D);
        let bodies = Bodies::new(&g, 0.0, &Rotation3::identity());
        let half = 0.5 * m.carrier_outer_diameter_m;
        let hz = 0.5 * m.carrier_axial_length_m.max(2.0 * g.sphere_radius_m);
        let box_v = (2.0 * half) * (2.0 * half) * (2.0 * hz);
        let mut rng = 0x1234_5678_u64;
        let mut u = || {
            rng = rng.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = rng;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        let samples = 400_000;
        let (mut rotor, mut carrier, mut magnet) = (0usize, 0usize, 0usize);
        for _ in 0..samples {
            let p = Vector3::new(
                half * (2.0 * u() - 1.0),
                half * (2.0 * u() - 1.0),
                hz * (2.0 * u() - 1.0),
            );
            match bodies.material(&p) {
                Material::Steel if p.norm() <= g.sphere_radius_m => rotor += 1,
                Material::Steel => carrier += 1,
                Material::Magnet(_) => magnet += 1,
                Material::Air => {}
            }
        }
        for (name, hits, formula) in [
            ("rotor", rotor, m.rotor_steel_mass_kg / 7700.0),
            ("carrier", carrier, m.carrier_steel_mass_kg / 7700.0),
            ("magnet", magnet, m.magnet_volume_m3),
        ] {
            let f = hits as f64 / samples as f64;
            let sd = (f * (1.0 - f) / samples as f64).sqrt() * box_v;
            let mc = f * box_v;
            assert!(
                (mc - formula).abs() <= (5.0 * sd).max(0.0)
                    && (mc - formula).abs() <= 0.02 * formula,
                "N = {n}, {name}: Monte Carlo {mc:e} ± {sd:e}, formula {formula:e}"
            );
        }
    }
}

/// Limbs spanning the whole turn in a thin slab h ≪ r_c: the rotor is the core ball plus the
/// flat annulus r_c < ρ ≤ R_s of thickness h, I = ρ_s·((8/15)π r_c⁵ + π h (R_s⁴ − r_c⁴)/2)
/// and m = ρ_s·((4/3)π r_c³ + π h (R_s² − r_c²)), to O(h³); half the limb span halves the
/// annulus' share.
#[test]
fn thin_full_limbs_make_a_ball_and_an_annulus() {
    let mut g = proto();
    let (rc, rs, h) = (g.core_radius_m, g.sphere_radius_m, 1e-5);
    g.limb_span_rad = g.pitch_rad;
    g.limb_height_m = h;
    let m = mass_properties(&g, &D);
    let ball_i = 8.0 / 15.0 * PI * rc.powi(5);
    let ring_i = PI * h * (rs.powi(4) - rc.powi(4)) / 2.0;
    let ball_v = 4.0 / 3.0 * PI * rc.powi(3);
    let ring_v = PI * h * (rs * rs - rc * rc);
    assert!(close(
        m.rotor_inertia_kg_m2,
        7700.0 * (ball_i + ring_i),
        1e-9
    ));
    assert!(close(
        m.rotor_steel_mass_kg,
        7700.0 * (ball_v + ring_v),
        1e-9
    ));
    g.limb_span_rad = 0.5 * g.pitch_rad;
    let half = mass_properties(&g, &D);
    assert!(close(
        half.rotor_inertia_kg_m2,
        7700.0 * (ball_i + 0.5 * ring_i),
        1e-9
    ));
}
