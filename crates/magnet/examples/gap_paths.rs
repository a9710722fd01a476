//! Where the gap flux goes and where the torque is made, at both levels, at α = 0 (the mesh level
//! as a microscope on the fast network, docs/models.md, "Where the network's torque goes"):
//!
//!     cargo run --release -p rmct-magnet --example gap_paths -- DESIGN.toml coarse|medium|fine TWIST_DEG...
//!
//! Per twist, both levels split the gap's flux and the propeller torque by path: from the stator
//! feature under a point of the gap (the pole face of pole k, or the inner face of a magnet)
//! to the nearest limb j, where k = j is the limb's own pole and k = j ± 1 its neighbours.
//! - Mesh: the faces of the gap's middle sphere ([`MeshModel::gap_field`]), each classed by its
//!   azimuth, flux B_r·A and Maxwell-stress torque; "beyond" the faces above or below the limb
//!   height (|z| > h_l/2), which the network's tubes hold as their fringe.
//! - Network: its air-gap elements ([`ReluctanceNetwork::gap_contributions`]), flux and
//!   ½·u²·∂G/∂θh, and the pole faces' leakage to the rotor core (no torque) as "own pole, beyond".
//!
//! With `PROFILE_CSV=PREFIX`, the mesh level's flux and torque per column of faces along the
//! azimuth (summed over the polar rows) go to `PREFIX.TWIST.csv`, one file per twist.
//!
//! The two splits of the torque are not the same decomposition (virtual work per element against
//! the stress where the field is), so they agree only as a whole; the flux split is like for like.
//! Fluxes are signed by the polarity of the limb's own pole (positive into a limb over a north
//! pole), in µWb; torques in mN·m.
use rmct_core::units::wrap_pi;
use rmct_core::{AngleState, Design};
use rmct_magnet::network::BranchKind;
use rmct_magnet::{Geometry, MeshModel, MeshResolution, ReluctanceNetwork};

/// Paths of the split.
const PATHS: [&str; 6] = [
    "own pole -> limb",
    "next pole -> limb",
    "magnet face -> limb",
    "own pole, beyond",
    "next pole, beyond",
    "magnet, beyond",
];

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 3 {
        eprintln!("usage: gap_paths DESIGN.toml coarse|medium|fine TWIST_DEG...");
        std::process::exit(2);
    }
    let src = std::fs::read_to_string(&args[0]).expect("design file");
    let d = Design::from_toml_str(&src).expect("design");
    let g = Geometry::from_design(d.magnetics.as_ref().expect("[magnetics]")).expect("geometry");
    let res = match args[1].as_str() {
        "coarse" => MeshResolution::coarse(),
        "medium" => MeshResolution::medium(),
        "fine" => MeshResolution::fine(),
        other => panic!("resolution {other}"),
    };
    let net = ReluctanceNetwork::from_geometry(g.clone());
    let mesh = MeshModel::new(g.clone(), res).expect("mesh");
    let (n, p) = (g.pole_count, g.pitch_rad);
    let sign = |k: usize| if k.is_multiple_of(2) { 1.0 } else { -1.0 };
    println!(
        "N = {n}, pitch {:.2} deg, pole face {:.2} deg, limb {:.2} deg, magnet {:.2} mm, gap {:.2} mm",
        p.to_degrees(),
        g.pole_face_span_rad.to_degrees(),
        g.limb_span_rad.to_degrees(),
        g.magnet_thickness_m * 1e3,
        g.air_gap_m * 1e3
    );
    for tw in &args[2..] {
        let twist = tw.parse::<f64>().expect("twist in degrees").to_radians();
        let s = AngleState::from_twist(twist, 0.0, 0.0);
        // network: [flux, torque] per path
        let mut nt = [[0.0f64; 2]; 6];
        for c in net.gap_contributions(&s).expect("network") {
            let path = if c.face > 0 {
                2
            } else if c.pole == c.limb {
                0
            } else {
                1
            };
            nt[path][0] += c.flux_wb * sign(c.limb);
            nt[path][1] += c.propeller_torque_nm;
        }
        // the pole faces' leakage to the rotor core crosses the gap beside the limbs
        for b in net.evaluate(&s).expect("network").branches {
            if let BranchKind::PoleCoreLeakage(k) = b.kind {
                nt[3][0] += b.flux_wb * sign(k);
            }
        }
        let f = mesh.gap_field(&s).expect("mesh");
        let mut mt = [[0.0f64; 2]; 6];
        let half_face = 0.5 * g.pole_face_span_rad;
        // the profile along the azimuth, summed over the polar rows: [flux, torque] per column
        let mut profile = vec![[0.0f64; 2]; mesh.grid().n_phi];
        let dphi = mesh.grid().dphi();
        for face in &f.faces {
            let ip = ((face.azimuth_rad / dphi) as usize).min(profile.len() - 1);
            profile[ip][0] += face.flux_wb;
            profile[ip][1] += face.torque_nm[2];
            let phi = face.azimuth_rad;
            // the nearest limb (limbs at j·P; the rotor at θh = 0)
            let j = ((phi / p).round() as usize) % n;
            // the stator feature under the face (poles at θm + k·P)
            let rel = phi - s.theta_m_rad;
            let k = ((rel / p).round().rem_euclid(n as f64) as usize) % n;
            let on_pole = wrap_pi(rel - k as f64 * p).abs() <= half_face;
            let beyond = (f.radius_m * face.polar_rad.cos()).abs() > 0.5 * g.limb_height_m;
            let path = match (on_pole, k == j) {
                (false, _) => 2,
                (true, true) => 0,
                (true, false) => 1,
            } + if beyond { 3 } else { 0 };
            // outward flux is from the rotor to the stator: the network's is stator → limb
            mt[path][0] -= face.flux_wb * sign(j);
            mt[path][1] += face.torque_nm[2];
        }
        if let Ok(path) = std::env::var("PROFILE_CSV") {
            // one file per twist: azimuth, outward flux and torque per column of faces
            let mut out = String::from("azimuth_deg,flux_wb,propeller_torque_nm\n");
            for (ip, v) in profile.iter().enumerate() {
                let az = (ip as f64 + 0.5) * dphi;
                out += &format!("{:.4},{:.6e},{:.6e}\n", az.to_degrees(), v[0], v[1]);
            }
            let file = format!("{path}.{:.3}.csv", twist.to_degrees());
            std::fs::write(&file, out).expect("profile file");
        }
        println!(
            "\ntwist {:.3} deg: propeller torque network {:.3} mN·m, mesh {:.3} mN·m (this sphere {:.3})",
            twist.to_degrees(),
            1e3 * nt.iter().map(|v| v[1]).sum::<f64>(),
            1e3 * f.solution.torques.propeller_nm,
            1e3 * mt.iter().map(|v| v[1]).sum::<f64>()
        );
        println!(
            "{:<22} {:>12} {:>12} {:>12} {:>12}",
            "path", "net µWb", "mesh µWb", "net mN·m", "mesh mN·m"
        );
        for (i, name) in PATHS.iter().enumerate() {
            println!(
                "{:<22} {:>12.3} {:>12.3} {:>12.3} {:>12.3}",
                name,
                1e6 * nt[i][0],
                1e6 * mt[i][0],
                1e3 * nt[i][1],
                1e3 * mt[i][1]
            );
        }
    }
}
