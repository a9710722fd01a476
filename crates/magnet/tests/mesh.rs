//! The mesh level (second fidelity, `rmct_magnet::mesh`): physics on the coarse mesh, and the
//! agreement with the 3-D FEM table at the default (medium) mesh (24 poses, on two threads).
use rmct_core::design::Design;
use rmct_core::AngleState;
use rmct_magnet::{Geometry, MeshModel, MeshResolution, MeshSolver};

const FEM_DESIGN: &str = include_str!("../../../geometry/fem_n4.toml");
const FEM_CSV: &str = include_str!("../../../tests/data/fem/coupling3d_n4_linear.csv");

fn geometry() -> Geometry {
    let d = Design::from_toml_str(FEM_DESIGN).unwrap();
    Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap()
}

fn model(res: MeshResolution) -> MeshModel {
    MeshModel::new(geometry(), res).unwrap()
}

fn pose(alpha_deg: f64, theta_h_deg: f64, twist_deg: f64) -> AngleState {
    AngleState::from_twist(
        twist_deg.to_radians(),
        theta_h_deg.to_radians(),
        alpha_deg.to_radians(),
    )
}

#[test]
fn periodic_in_twist_and_odd() {
    // a carrier turned by one pitch is the same carrier with every magnet reversed, and the
    // field (ψ → −ψ) the torque does not see; the mirror y → −y of the grid and the bodies
    // reverses the twist at α = 0, θh = 0
    let m = model(MeshResolution::coarse());
    let p = 90.0;
    for a in [0.0, 30.0] {
        let t = m.evaluate(&pose(a, 0.0, 12.0)).unwrap().torques;
        let tp = m.evaluate(&pose(a, 0.0, 12.0 + p)).unwrap().torques;
        assert!(t.propeller_nm > 0.02 && t.motor_nm < -0.02, "{t:?}");
        for (x, y) in [
            (t.propeller_nm, tp.propeller_nm),
            (t.motor_nm, tp.motor_nm),
            (t.fork_nm, tp.fork_nm),
        ] {
            assert!((x - y).abs() < 1e-6, "α {a}: {x} vs {y} one pitch on");
        }
    }
    let t = m.evaluate(&pose(0.0, 0.0, 12.0)).unwrap().torques;
    let tn = m.evaluate(&pose(0.0, 0.0, -12.0)).unwrap().torques;
    assert!(
        (t.propeller_nm + tn.propeller_nm).abs() < 1e-6,
        "{t:?} {tn:?}"
    );
    assert!((t.motor_nm + tn.motor_nm).abs() < 1e-6, "{t:?} {tn:?}");
    // aligned and half-pitch poses are equilibria
    for tw in [0.0, 45.0] {
        let t = m.evaluate(&pose(0.0, 0.0, tw)).unwrap().torques;
        assert!(t.propeller_nm.abs() < 1e-6, "twist {tw}: {t:?}");
    }
}

#[test]
fn fork_torque_zero_at_alpha_0_and_odd_in_alpha() {
    // the mirror z → −z maps the grid, the carrier and a rotor tilted by α onto one tilted by −α
    let m = model(MeshResolution::coarse());
    let t0 = m.evaluate(&pose(0.0, 0.0, 10.0)).unwrap().torques;
    assert!(t0.fork_nm.abs() < 1e-6, "{t0:?}");
    let tp = m.evaluate(&pose(20.0, 0.0, 10.0)).unwrap().torques;
    let tn = m.evaluate(&pose(-20.0, 0.0, 10.0)).unwrap().torques;
    assert!(tp.fork_nm < -0.01, "pulls back toward α = 0: {tp:?}");
    assert!((tp.fork_nm + tn.fork_nm).abs() < 1e-6, "{tp:?} {tn:?}");
    assert!((tp.propeller_nm - tn.propeller_nm).abs() < 1e-6);
}

#[test]
fn energy_balance_maxwell_stress_against_coenergy() {
    // virtual work: W′(θh + Δ) − W′(θh − Δ) = ∫ T_h dθh at fixed θm (the rotor alone turned
    // about its axis), the Maxwell stress integrated by Simpson's rule over one azimuthal cell
    // (the co-energy of cut cells is piecewise smooth in θh: a finite difference over less than a
    // cell sees its kinks); two estimators of one discrete field, equal to the discretisation
    // error
    let m = model(MeshResolution::coarse());
    let cell = m.grid().dphi();
    for (a, tw) in [(0.0f64, 15.0f64), (0.0, 25.0), (30.0, 15.0)] {
        let at = |th: f64| AngleState {
            theta_m_rad: tw.to_radians(),
            theta_h_rad: th,
            alpha_rad: a.to_radians(),
        };
        let n = 4;
        let (mut integral, mut w) = (0.0, Vec::new());
        for k in 0..=n {
            let r = m.evaluate(&at(cell * (k as f64 / n as f64 - 0.5))).unwrap();
            let weight = match k {
                0 | 4 => 1.0,
                1 | 3 => 4.0,
                _ => 2.0,
            };
            integral += weight * r.torques.propeller_nm * cell / (3.0 * n as f64);
            w.push(r.coenergy_j);
        }
        let dw = w[n] - w[0];
        eprintln!(
            "α {a} twist {tw}: ΔW′ against ∫T dθh {:+.2} %",
            100.0 * (dw / integral - 1.0)
        );
        assert!(integral > 0.01, "{integral}");
        assert!(
            (dw - integral).abs() < 0.08 * integral,
            "α {a} twist {tw}: ΔW′ {dw} vs ∫T dθh {integral}"
        );
    }
}

#[test]
fn motor_torque_is_the_reaction_at_alpha_0() {
    let m = model(MeshResolution::coarse());
    let t = m.evaluate(&pose(0.0, 10.0, 15.0)).unwrap();
    assert!((t.torques.motor_nm + t.torques.propeller_nm).abs() < 1e-12);
    let r = t.rotor_torque_nm;
    assert!(
        r[0].abs() < 1e-3 * r[2].abs() && r[1].abs() < 1e-3 * r[2].abs(),
        "{r:?}"
    );
}

#[test]
fn torque_is_the_same_on_every_sphere_in_the_gap() {
    // the Maxwell stress is divergence-free in air: the torque on the rotor does not depend on
    // the sphere it is integrated over
    let m = model(MeshResolution::coarse());
    for (a, tw) in [(0.0, 15.0), (30.0, 10.0)] {
        let s = m.evaluate(&pose(a, 22.5, tw)).unwrap();
        assert!(s.sphere_torques_nm.len() >= 2);
        let t = s.rotor_torque_nm;
        let scale = t.iter().fold(0.0f64, |x, y| x.max(y.abs()));
        for q in &s.sphere_torques_nm {
            for k in 0..3 {
                assert!((q[k] - t[k]).abs() < 0.01 * scale, "α {a}: {q:?} vs {t:?}");
            }
        }
    }
}

#[test]
fn grid_is_graded_to_a_gap_layer_at_the_gap_edges() {
    // the cells next to the gap (both sides) and at the carrier's ends on the bore are as small
    // as a gap layer t_g, and the sizes change smoothly (docs/models.md, "Grid")
    for res in [
        MeshResolution::coarse(),
        MeshResolution::medium(),
        MeshResolution::fine(),
    ] {
        let g = geometry();
        let m = model(res);
        let gr = m.grid();
        let (rs, ri) = (g.sphere_radius_m, g.pole_face_radius_m);
        let tg = (ri - rs) / res.gap_cells as f64;
        let (k, n) = (gr.gap_first, gr.gap_cells);
        assert!((gr.r[k] - rs).abs() < 1e-12 && (gr.r[k + n] - ri).abs() < 1e-12);
        let below = gr.r[k] - gr.r[k - 1];
        let above = gr.r[k + n + 1] - gr.r[k + n];
        assert!(
            below < 1.15 * tg && above < 1.15 * tg,
            "{below} {above} vs {tg}"
        );
        // smooth: neighbouring cells between the core sphere and the carrier's outer radius
        let rc = g.core_radius_m;
        let r_max = rmct_magnet::mesh::grid::carrier_max_radius(&g);
        let sizes: Vec<f64> =
            gr.r.windows(2)
                .filter(|w| w[0] >= rc - 1e-12 && w[1] <= r_max + 1e-12)
                .map(|w| w[1] - w[0])
                .collect();
        for w in sizes.windows(2) {
            let q = w[1] / w[0];
            assert!((1.0 / 1.3..1.3).contains(&q), "radial ratio {q}");
        }
        // polar: the cell at the pole pieces' top edge on the bore
        let lat_p = (0.5 * g.pole_height_m / ri).asin();
        let theta_p = 0.5 * std::f64::consts::PI - lat_p;
        let it = gr.theta.partition_point(|&t| t <= theta_p) - 1;
        let dt = gr.theta[it + 1] - gr.theta[it];
        assert!(dt < 1.15 * tg / ri, "polar cell {dt} vs {}", tg / ri);
        assert!(dt < 0.6 * res.polar_step_rad, "{dt}");
    }
}

#[test]
fn deterministic() {
    let m = model(MeshResolution::coarse());
    let a = m.evaluate(&pose(30.0, 22.5, 10.0)).unwrap();
    let b = m.evaluate(&pose(30.0, 22.5, 10.0)).unwrap();
    assert_eq!(a, b);
    let t = std::thread::spawn(move || m.evaluate(&pose(30.0, 22.5, 10.0)).unwrap());
    assert_eq!(t.join().unwrap(), a);
}

#[test]
fn mesh_converges_toward_the_fem() {
    // the FEM table is a converged solution of the same magnetostatic problem: refining the mesh
    // (coarse → medium: half the cell size in φ and θ) brings the α = 0 torque closer to it where
    // the edges matter most (past the peak)
    for (tw, fem) in [(20.0, 0.239512), (30.0, 0.105164)] {
        let t = |r: MeshResolution| {
            model(r)
                .evaluate(&pose(0.0, 0.0, tw))
                .unwrap()
                .torques
                .propeller_nm
        };
        let (c, m) = (t(MeshResolution::coarse()), t(MeshResolution::medium()));
        assert!(
            (m - fem).abs() < 0.8 * (c - fem).abs(),
            "twist {tw}: coarse {c}, medium {m}, FEM {fem}"
        );
    }
}

#[test]
fn coarse_mesh_near_the_fem() {
    // an independent number: the FEM's α = 0 peak region and the α = 30° fork torque, within
    // the coarse mesh's discretisation error (medium → coarse moves them by up to ~10 %)
    let m = model(MeshResolution::coarse());
    for (a, tw, fem_prop, fem_fork) in [
        (0.0, 20.0, 0.239512, 0.0),
        (30.0, 10.0, 0.133051, -0.143872),
    ] {
        let t = m.evaluate(&pose(a, 0.0, tw)).unwrap().torques;
        assert!(
            (t.propeller_nm - fem_prop).abs() < 0.2 * fem_prop,
            "α {a} twist {tw}: {t:?}"
        );
        if fem_fork != 0.0 {
            assert!((t.fork_nm - fem_fork).abs() < 0.2 * fem_fork.abs(), "{t:?}");
        }
    }
}

/// One pose of the FEM table: (α, θh, twist) [deg], propeller, fork torque [N·m].
fn fem_table() -> Vec<([f64; 3], f64, f64)> {
    let mut lines = FEM_CSV.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let c = [
        col("alpha_deg"),
        col("theta_h_deg"),
        col("twist_deg"),
        col("propeller_torque_nm"),
        col("fork_torque_nm"),
    ];
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.trim().parse().unwrap()).collect();
            ([v[c[0]], v[c[1]], v[c[2]]], v[c[3]], v[c[4]])
        })
        .collect()
}

/// Peak of a curve (twist [deg], torque) sorted by twist: the largest sample refined by the
/// parabola through it and its neighbours (the estimator of `studies compare`).
fn parabola_peak(c: &[(f64, f64)]) -> (f64, f64) {
    let i = (1..c.len() - 1)
        .max_by(|&a, &b| c[a].1.total_cmp(&c[b].1))
        .unwrap();
    let ((x1, y0), y1, y2) = ((c[i].0, c[i - 1].1), c[i].1, c[i + 1].1);
    let h = c[i].0 - c[i - 1].0;
    let d = y2 - 2.0 * y1 + y0;
    (
        y1 - (y0 - y2).powi(2) / (8.0 * d),
        x1 + 0.5 * h * (y0 - y2) / d,
    )
}

/// The acceptance bounds of the mesh level at its default resolution, against the 24 FEM poses
/// (no calibration).
#[test]
fn mesh_level_meets_its_bounds_against_the_fem() {
    let m = model(MeshResolution::default_level());
    let table = fem_table();
    let rows: Vec<_> = std::thread::scope(|s| {
        let chunks: Vec<_> = table.chunks(table.len().div_ceil(2)).collect();
        let hs: Vec<_> = chunks
            .into_iter()
            .map(|ch| {
                let m = &m;
                s.spawn(move || {
                    ch.iter()
                        .map(|&(p, fem_h, fem_f)| {
                            let t = m.evaluate(&pose(p[0], p[1], p[2])).unwrap().torques;
                            (p, fem_h, fem_f, t.propeller_nm, t.fork_nm)
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        hs.into_iter().flat_map(|h| h.join().unwrap()).collect()
    });
    let fem_peak = rows.iter().fold(0.0f64, |a, r| a.max(r.1.abs()));
    let rms = (rows.iter().map(|r| (r.3 - r.1).powi(2)).sum::<f64>() / rows.len() as f64).sqrt();
    let rms_pct = 100.0 * rms / fem_peak;
    eprintln!("RMS {rms_pct:.2} % of the FEM peak");
    assert!(rms_pct <= 10.0, "RMS {rms_pct} %");
    let curve = |a: f64, which: usize| {
        let mut c: Vec<(f64, f64)> = rows
            .iter()
            .filter(|r| r.0[0] == a && r.0[1] == 0.0)
            .map(|r| (r.0[2], if which == 0 { r.1 } else { r.3 }))
            .collect();
        c.sort_by(|x, y| x.0.total_cmp(&y.0));
        c
    };
    let (fp, ft) = parabola_peak(&curve(0.0, 0));
    let (mp, mt) = parabola_peak(&curve(0.0, 1));
    eprintln!("peak {mp:.4} at {mt:.2}° (FEM {fp:.4} at {ft:.2}°)");
    assert!((mp - fp).abs() <= 0.1 * fp, "peak {mp} vs {fp}");
    assert!((mt - ft).abs() <= 2.0, "peak twist {mt} vs {ft}");
    for a in [0.0, 30.0] {
        let k = |c: Vec<(f64, f64)>| (c[1].1 - c[0].1) / (c[1].0 - c[0].0).to_radians();
        let (kf, km) = (k(curve(a, 0)), k(curve(a, 1)));
        eprintln!("α {a}: secant stiffness {km:.4} (FEM {kf:.4}) N·m/rad");
        assert!((km - kf).abs() <= 0.2 * kf, "α {a}: stiffness {km} vs {kf}");
    }
    for r in rows.iter().filter(|r| r.0[0] == 30.0 && r.0[2] == 10.0) {
        eprintln!("θh {}: {:.4} (FEM {:.4})", r.0[1], r.3, r.1);
        assert!((r.3 - r.1).abs() <= 0.02, "θh point {r:?}");
    }
    for r in rows.iter().filter(|r| r.0[0] != 0.0) {
        let err = (r.4 - r.2) / r.2;
        eprintln!(
            "fork α {} θh {} twist {}: {:.4} (FEM {:.4}, {:+.1} %)",
            r.0[0],
            r.0[1],
            r.0[2],
            r.4,
            r.2,
            100.0 * err
        );
        // within 20 % at every α = 10, 20 and 30° pose
        assert!(err.abs() <= 0.2, "fork {r:?}: {:+.1} %", 100.0 * err);
    }
}

#[test]
fn multigrid_mic_and_warm_starts_give_the_same_torques() {
    // the two preconditioners solve one system to the CG tolerance, and a warm start from the
    // previous pose changes the answer only to that tolerance: torques within 1e-4 of the peak
    // (about 0.25 N·m on this geometry), co-energy to 1e-7
    let mg = model(MeshResolution::coarse());
    assert_eq!(mg.solver(), MeshSolver::Multigrid);
    let mic = model(MeshResolution::coarse()).with_solver(MeshSolver::Mic);
    let poses = [
        pose(0.0, 0.0, 20.0),
        pose(30.0, 22.5, 10.0),
        pose(30.0, 22.5, 12.5),
    ];
    let all = mg.evaluate_poses(&poses);
    let bound = 1e-4 * 0.25;
    let mut psi = Vec::new();
    for (s, p) in poses.iter().zip(all) {
        let a = p.unwrap();
        assert_eq!(a, mg.evaluate(s).unwrap(), "in parallel, the same bytes");
        let b = mic.evaluate(s).unwrap();
        // warm: from the previous pose's potential
        let w = mg.evaluate_warm(s, &mut psi).unwrap();
        assert!(
            a.iterations < b.iterations,
            "{} vs {}",
            a.iterations,
            b.iterations
        );
        for (x, y) in [(&a, &b), (&a, &w)] {
            let (t, u) = (x.torques, y.torques);
            for (p, q) in [
                (t.propeller_nm, u.propeller_nm),
                (t.motor_nm, u.motor_nm),
                (t.fork_nm, u.fork_nm),
            ] {
                assert!((p - q).abs() < bound, "{s:?}: {t:?} vs {u:?}");
            }
            assert!((x.coenergy_j - y.coenergy_j).abs() < 1e-7 * x.coenergy_j.abs());
        }
    }
}

/// The fidelity audit's design of N = 8 limbs over a 0.84 mm gap (3.56 mm magnets, 32.2° limbs).
fn small_gap_n8() -> Geometry {
    let mut g = geometry();
    g.pole_count = 8;
    g.pitch_rad = std::f64::consts::PI / 4.0;
    g.sphere_radius_m = 18.7624e-3;
    g.core_radius_m = 0.75 * g.sphere_radius_m;
    g.air_gap_m = 0.8382e-3;
    g.pole_face_radius_m = g.sphere_radius_m + g.air_gap_m;
    g.limb_span_rad = 32.2361f64.to_radians();
    g.limb_height_m = 7.0517e-3;
    g.magnet_thickness_m = 3.5603e-3;
    g.magnet_radial_length_m = 7.2665e-3;
    g.magnet_height_m = 14.4573e-3;
    g.pole_face_span_rad =
        g.pitch_rad - 2.0 * (0.5 * g.magnet_thickness_m / g.pole_face_radius_m).asin();
    g
}

#[test]
fn azimuth_cells_follow_the_pitch_and_the_gap() {
    // the FEM table's geometry keeps each preset's cells
    let g = geometry();
    for (res, cells) in [
        (MeshResolution::coarse(), 60),
        (MeshResolution::medium(), 120),
        (MeshResolution::fine(), 180),
    ] {
        assert_eq!(res.azimuth_cells_for(&g), cells);
        assert_eq!(model(res).grid().n_phi, cells);
    }
    // N = 12: 30 cells per pitch at the medium mesh
    let mut g12 = g.clone();
    g12.pole_count = 12;
    assert_eq!(MeshResolution::medium().azimuth_cells_for(&g12), 360);
    // a 0.6 mm gap at N = 4: cells at most 0.8 gaps long at the bore, a multiple of N
    let mut g6 = g.clone();
    g6.air_gap_m = 0.6e-3;
    g6.pole_face_radius_m = g6.sphere_radius_m + g6.air_gap_m;
    let n = MeshResolution::medium().azimuth_cells_for(&g6);
    assert_eq!(n % 4, 0);
    assert!(g6.pole_face_radius_m * 2.0 * std::f64::consts::PI / n as f64 <= 0.8 * 0.6e-3);
    assert!(g6.pole_face_radius_m * 2.0 * std::f64::consts::PI / (n - 4) as f64 > 0.8 * 0.6e-3);
}

#[test]
fn azimuth_rule_moves_a_small_gap_high_n_design_toward_the_converged_torque() {
    // at a quarter pitch of the N = 8, 0.84 mm design the torque is a small difference of the
    // fringe fields at four edges: the coarse preset's 60 cells over 2π alone (64, a multiple
    // of N: 8 per pitch, 2.2 gaps long at the bore) are far from the 480-cell torque, the
    // rule's 120 cells halve the distance
    let g = small_gap_n8();
    let s = pose(0.0, 0.0, 11.25);
    let at = |res: MeshResolution| {
        MeshModel::new(g.clone(), res)
            .unwrap()
            .evaluate(&s)
            .unwrap()
            .torques
            .propeller_nm
    };
    let mut fixed = MeshResolution::coarse();
    fixed.cells_per_pitch = 0;
    fixed.azimuth_cell_of_gap = f64::INFINITY;
    let mut reference = MeshResolution::coarse();
    reference.azimuth_cells = 480;
    assert_eq!(fixed.azimuth_cells_for(&g), 64);
    assert_eq!(MeshResolution::coarse().azimuth_cells_for(&g), 120);
    let (t_fixed, t_rule, t_ref) = (at(fixed), at(MeshResolution::coarse()), at(reference));
    assert!(t_ref > 0.0, "{t_ref}");
    assert!(
        (t_rule - t_ref).abs() < 0.6 * (t_fixed - t_ref).abs(),
        "fixed {t_fixed}, rule {t_rule}, 480 cells {t_ref}"
    );
}

#[test]
fn gap_field_closes_the_flux_and_splits_the_sphere_torque() {
    // ∇·B = 0: the flux out of the gap's middle sphere, which encloses the rotor, is zero; its
    // faces' Maxwell-stress torques sum to that sphere's torque; and the flux into the rotor
    // alternates in sign with the poles' polarity (pole k north for even k)
    let m = model(MeshResolution::coarse());
    let s = pose(0.0, 22.5, 10.0);
    let f = m.gap_field(&s).unwrap();
    let net: f64 = f.faces.iter().map(|q| q.flux_wb).sum();
    let gross: f64 = f.faces.iter().map(|q| q.flux_wb.abs()).sum();
    assert!(net.abs() < 1e-4 * gross, "net {net:e} of {gross:e} Wb");
    let sphere = m.grid().gap_cells / 2 - 1;
    let t = f.solution.sphere_torques_nm[sphere];
    for (k, tk) in t.iter().enumerate() {
        let sum: f64 = f.faces.iter().map(|q| q.torque_nm[k]).sum();
        assert!(
            (sum - tk).abs() <= 1e-12 * tk.abs().max(1e-9),
            "{k}: {sum} vs {tk}"
        );
    }
    let g = geometry();
    let (n, p) = (g.pole_count, g.pitch_rad);
    let mut into_rotor = vec![0.0; n];
    for q in &f.faces {
        let k = (((q.azimuth_rad - s.theta_m_rad) / p)
            .round()
            .rem_euclid(n as f64)) as usize
            % n;
        into_rotor[k] -= q.flux_wb;
    }
    for (k, phi) in into_rotor.iter().enumerate() {
        let north = k % 2 == 0;
        assert_eq!(*phi > 0.0, north, "pole {k}: {phi:e} Wb into the rotor");
    }
}

/// A family refined by one ratio keeps the grid's shape: `refined(1)` is the preset itself, and
/// the medium mesh refined by 3/2 has 6 gap layers (4 × 3/2) and about (3/2)³ times the cells
/// (the counts are rounded up per region).
#[test]
fn a_refined_family_scales_every_direction_by_one_ratio() {
    use rmct_magnet::mesh::grid::Grid;
    let g = geometry();
    let m = MeshResolution::medium();
    assert_eq!(Grid::new(&g, &m.refined(1.0)), Grid::new(&g, &m));
    let (a, b) = (Grid::new(&g, &m), Grid::new(&g, &m.refined(2.0 / 3.0)));
    assert_eq!(b.gap_cells, 6);
    for (na, nb) in [
        (a.n_r(), b.n_r()),
        (a.n_theta(), b.n_theta()),
        (a.n_phi, b.n_phi),
    ] {
        let q = nb as f64 / na as f64;
        assert!((1.35..=1.65).contains(&q), "{na} -> {nb}: {q}");
    }
    let q = b.cells() as f64 / a.cells() as f64;
    assert!(
        (3.0..=3.9).contains(&q),
        "cells {} -> {}: {q}",
        a.cells(),
        b.cells()
    );
}

/// The extrapolated level (the medium mesh refined by 3/2 and by 9/4, Richardson at the first
/// order of the rounded edges) against the 24 FEM poses: its RMS is less than half the medium
/// mesh's (7.2 %), the peak within 2 %, the stiffness 0–5° within 5 %, the fork torque at
/// α = 30° within 5 % (no calibration: the order is the mixing rule's).
#[test]
fn the_extrapolated_level_removes_the_first_order_bias() {
    use rmct_magnet::{MeshLevelModel, MeshLevelSpec};
    let table = fem_table();
    let poses: Vec<AngleState> = table
        .iter()
        .map(|(p, _, _)| pose(p[0], p[1], p[2]))
        .collect();
    let x = MeshLevelModel::new(geometry(), MeshLevelSpec::extrapolated()).unwrap();
    let t: Vec<_> = x
        .evaluate_poses(&poses)
        .into_iter()
        .map(|r| r.unwrap().torques)
        .collect();
    let medium = model(MeshResolution::medium());
    let tm: Vec<_> = medium
        .evaluate_poses(&poses)
        .into_iter()
        .map(|r| r.unwrap().torques.propeller_nm)
        .collect();
    let fem_peak = table.iter().fold(0.0f64, |a, r| a.max(r.1.abs()));
    let rms = |v: &mut dyn Iterator<Item = f64>| {
        let e: Vec<f64> = v.zip(&table).map(|(a, r)| (a - r.1).powi(2)).collect();
        100.0 * (e.iter().sum::<f64>() / e.len() as f64).sqrt() / fem_peak
    };
    let rx = rms(&mut t.iter().map(|t| t.propeller_nm));
    let rm = rms(&mut tm.iter().copied());
    eprintln!("RMS extrapolated {rx:.2} %, medium {rm:.2} % of the FEM peak");
    assert!(rx <= 0.5 * rm && rx <= 3.5, "RMS {rx} % (medium {rm} %)");
    let curve = |a: f64, fem: bool| {
        let mut c: Vec<(f64, f64)> = table
            .iter()
            .zip(&t)
            .filter(|(r, _)| r.0[0] == a && r.0[1] == 0.0)
            .map(|(r, t)| (r.0[2], if fem { r.1 } else { t.propeller_nm }))
            .collect();
        c.sort_by(|x, y| x.0.total_cmp(&y.0));
        c
    };
    let (fp, _) = parabola_peak(&curve(0.0, true));
    let (xp, _) = parabola_peak(&curve(0.0, false));
    eprintln!("peak {xp:.4} (FEM {fp:.4})");
    assert!((xp - fp).abs() <= 0.02 * fp, "peak {xp} vs {fp}");
    for a in [0.0, 30.0] {
        let k = |c: Vec<(f64, f64)>| (c[1].1 - c[0].1) / (c[1].0 - c[0].0).to_radians();
        let (kf, kx) = (k(curve(a, true)), k(curve(a, false)));
        eprintln!("α {a}: secant stiffness {kx:.4} (FEM {kf:.4}) N·m/rad");
        assert!(
            (kx - kf).abs() <= 0.05 * kf,
            "α {a}: stiffness {kx} vs {kf}"
        );
    }
    for (r, t) in table.iter().zip(&t).filter(|(r, _)| r.0[0] == 30.0) {
        let err = (t.fork_nm - r.2) / r.2;
        assert!(
            err.abs() <= 0.05,
            "fork at {:?}: {} vs {}",
            r.0,
            t.fork_nm,
            r.2
        );
    }
}

/// The prototype near alignment (linear steel μr = 1000, α = 0, twist 2°), where the medium mesh
/// is outside the asymptotic range: the independent FEM (validation/fem/README.md, 348 000
/// unknowns) gives 0.0303 N·m, the medium mesh 11 % more. The extrapolated level is within 5 %
/// of it; an extrapolation from the medium mesh and its refinement by 3/2 would give 21 % less.
#[test]
fn the_extrapolated_level_meets_the_fem_near_alignment_on_the_prototype() {
    use rmct_magnet::{MeshLevelModel, MeshLevelSpec};
    let src = include_str!("../../../geometry/chocron2014.toml").replacen(
        "model = \"roschke\"",
        "model = \"constant\"\nrelative_permeability = { value = 1000.0, source = \"test\" }",
        1,
    );
    let d = Design::from_toml_str(&src).unwrap();
    let g = Geometry::from_design(d.magnetics.as_ref().unwrap()).unwrap();
    let s = pose(0.0, 0.0, 2.0);
    let fem = 0.0303;
    let medium = MeshModel::new(g.clone(), MeshResolution::medium())
        .unwrap()
        .evaluate(&s)
        .unwrap()
        .torques
        .propeller_nm;
    let x = MeshLevelModel::new(g, MeshLevelSpec::extrapolated())
        .unwrap()
        .evaluate(&s)
        .unwrap()
        .torques
        .propeller_nm;
    eprintln!("twist 2°: extrapolated {x:.5}, medium {medium:.5}, FEM {fem}");
    assert!(
        medium > 1.05 * fem,
        "medium {medium}: the case this test is for"
    );
    assert!(
        (x - fem).abs() <= 0.05 * fem,
        "extrapolated {x} vs FEM {fem}"
    );
}
