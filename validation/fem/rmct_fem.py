#!/usr/bin/env python3
"""Independent 3-D finite-element check of an RMCT coupling (NGSolve), outside the test suite.

Magnetostatics with the total scalar potential phi (H = -grad phi) and magnetisation sources:
    div B = 0,  B = mu H + B_r m  (m the unit magnetisation of a magnet, 0 elsewhere),
weak form  integral mu grad(phi).grad(v) = integral B_r m.grad(v), phi = 0 on a far sphere.
Second-order H1 elements on a curved tetrahedral mesh (netgen, from an OpenCascade model of the
bodies).  Materials are linear (air mu0, magnets mu0 mu_rec, steel mu0 mu_r): the design's steel
must be `constant`, or `--mu-r` replaces it.

Torque on the inner rotor, about its centre, by the Maxwell stress averaged over the whole air
shell between the limb tips (r = R_s) and the spherical bore (r = R_i):
    T = 1 / (mu0 (R_i - R_s)) * integral_shell (x cross B) (B . x/|x|) dV ,
the volume average of the surface integral over every sphere in the shell (on a sphere
x cross n = 0, so only the B (B.n) part of the stress contributes).  The carrier takes -T.

The bodies and the pose convention are those of the mesh level (docs/models.md, "Mesh
reluctance network"): rotor frame R3 = Rot(y0, alpha) Rot(z, theta_h), limb j centred at
azimuth j 2pi/N; carrier frame Rot(z, theta_m), theta_m = theta_h + twist, magnet k centred at
(k + 1/2) 2pi/N, magnetised along -t (k even) or +t (k odd).

Columns written (the FEM-table format of tests/data/fem): alpha_deg, theta_h_deg, twist_deg,
motor_torque_nm (about z1 on the carrier), propeller_torque_nm (about z3 on the rotor),
fork_torque_nm (about y0 on the rotor), rotor_torque_{x,y,z}_nm, coenergy_j.

Usage (see validation/fem/README.md):
    python rmct_fem.py DESIGN.toml --poses 0:0:10,30:0:20 [--mesh medium] [--out out.csv]
    python rmct_fem.py DESIGN.toml --table tests/data/fem/coupling3d_n4_linear.csv  # its poses
"""

import argparse
import csv
import math
import sys
import time
import tomllib

MU0 = 4e-7 * math.pi


def value(x):
    return x["value"] if isinstance(x, dict) else x


def load_geometry(path, mu_r=None):
    with open(path, "rb") as f:
        d = tomllib.load(f)
    m = d["magnetics"]
    mm = 1e-3
    steel = m.get("steel", {})
    if mu_r is None:
        if steel.get("model", "constant") != "constant":
            sys.exit(f"{path}: magnetics.steel.model must be 'constant' (or give --mu-r)")
        mu_r = value(steel["relative_permeability"])
    g = dict(
        n=int(value(m["pole_count"])),
        rs=value(m["sphere_radius_mm"]) * mm,
        rc=value(m["core_radius_mm"]) * mm,
        limb_span=math.radians(value(m["limb_span_deg"])),
        hl=value(m["limb_height_mm"]) * mm,
        gap=value(m["air_gap_mm"]) * mm,
        lp=value(m["pole_radial_length_mm"]) * mm,
        hp=value(m["pole_height_mm"]) * mm,
        tm=value(m["magnet_thickness_mm"]) * mm,
        lm=value(m["magnet_radial_length_mm"]) * mm,
        hm=value(m["magnet_height_mm"]) * mm,
        br=value(m["remanence_t"]),
        mu_rec=value(m["recoil_permeability"]),
        mu_r=mu_r,
    )
    g["ri"] = g["rs"] + g["gap"]
    return g


MESHES = {
    # (steel/magnet maxh, gap maxh, gap layers, far-field radius factor) in metres / counts
    "draft": (4e-3, 1.5e-3, 1, 3.0),
    "coarse": (2.5e-3, 1.0e-3, 2, 4.0),
    "medium": (1.8e-3, 0.6e-3, 3, 4.0),
    "fine": (1.2e-3, 0.4e-3, 4, 4.0),
}


def build(g, alpha_deg, theta_h_deg, twist_deg, mesh_kind):
    from netgen.occ import (Axes, Axis, Box, Cylinder, Glue, OCCGeometry, Pnt, Sphere,
                            WorkPlane, X, Y, Z)

    n = g["n"]
    pitch = 2 * math.pi / n
    o = Pnt(0, 0, 0)
    h_body, h_gap, layers, far = MESHES[mesh_kind]
    # rotor: core sphere and N limbs (sector prisms cut by the limb-tip sphere)
    rotor = Sphere(o, g["rc"])
    hb = 0.5 * g["limb_span"]
    reach = 3.0 * g["rs"]
    for j in range(n):
        c = j * pitch
        wp = WorkPlane(Axes((0, 0, -0.5 * g["hl"]), n=Z, h=X))
        wp.MoveTo(0, 0)
        for k in range(7):
            a = c - hb + 2 * hb * k / 6
            wp.LineTo(reach * math.cos(a), reach * math.sin(a))
        wedge = wp.Close().Face().Extrude(g["hl"])
        rotor = rotor + wedge * Sphere(o, g["rs"])
    rotor = rotor.Rotate(Axis((0, 0, 0), Z), theta_h_deg).Rotate(Axis((0, 0, 0), Y), alpha_deg)
    rotor.mat("steel")
    air_in = Sphere(o, g["rs"]) - rotor
    air_in.mat("air")
    # gap shell, in layers (the torque integral's domain)
    radii = [g["rs"] + (g["ri"] - g["rs"]) * i / layers for i in range(layers + 1)]
    shells = []
    for i in range(layers):
        s = Sphere(o, radii[i + 1]) - Sphere(o, radii[i])
        s.mat("gap")
        s.maxh = h_gap
        shells.append(s)
    # carrier: pole annulus (spherical bore, outer cylinder) cut by the slots; magnets
    theta_m = theta_h_deg + twist_deg
    rho_o = g["ri"] + g["lp"]
    ring = Cylinder(Pnt(0, 0, -0.5 * g["hp"]), Z, r=rho_o, h=g["hp"]) - Sphere(o, g["ri"])
    magnets = []
    for k in range(n):
        az = theta_m + math.degrees((k + 0.5) * pitch)
        slot = Box(Pnt(0, -0.5 * g["tm"], -g["hp"]), Pnt(2 * rho_o + g["lm"], 0.5 * g["tm"], g["hp"]))
        ring = ring - slot.Rotate(Axis((0, 0, 0), Z), az)
        mag = Box(Pnt(g["ri"], -0.5 * g["tm"], -0.5 * g["hm"]),
                  Pnt(g["ri"] + g["lm"], 0.5 * g["tm"], 0.5 * g["hm"]))
        mag = mag.Rotate(Axis((0, 0, 0), Z), az)
        mag.mat(f"magnet{k}")
        mag.maxh = h_body
        magnets.append(mag)
    ring.mat("steel")
    ring.maxh = h_body
    r_far = far * (rho_o + g["lm"] + 0.5 * g["hp"])
    far_ball = Sphere(o, r_far)
    far_ball.faces.name = "far"
    air_out = far_ball - Sphere(o, g["ri"]) - ring
    for mag in magnets:
        air_out = air_out - mag
    air_out.mat("air")
    rotor.maxh = h_body
    parts = [rotor, air_in] + shells + magnets + [ring, air_out]
    shape = Glue(parts)
    geo = OCCGeometry(shape)
    return geo, theta_m, r_far


def solve(g, alpha_deg, theta_h_deg, twist_deg, mesh_kind="medium", verbose=False):
    import ngsolve as ng

    t0 = time.time()
    geo, theta_m, r_far = build(g, alpha_deg, theta_h_deg, twist_deg, mesh_kind)
    ngmesh = geo.GenerateMesh(maxh=r_far / 6, grading=0.3)
    mesh = ng.Mesh(ngmesh)
    mesh.Curve(2)
    t_mesh = time.time() - t0
    n = g["n"]
    pitch = 2 * math.pi / n
    mats = {"steel": MU0 * g["mu_r"], "air": MU0, "gap": MU0}
    mag_dir = {}
    for k in range(n):
        az = math.radians(theta_m) + (k + 0.5) * pitch
        sgn = -1.0 if k % 2 == 0 else 1.0
        mats[f"magnet{k}"] = MU0 * g["mu_rec"]
        mag_dir[f"magnet{k}"] = ng.CF((-sgn * math.sin(az), sgn * math.cos(az), 0.0))
    mu = mesh.MaterialCF(mats, default=MU0)
    br = mesh.MaterialCF({k: g["br"] * v for k, v in mag_dir.items()}, default=ng.CF((0, 0, 0)))
    fes = ng.H1(mesh, order=2, dirichlet="far")
    u, v = fes.TnT()
    a = ng.BilinearForm(mu * ng.grad(u) * ng.grad(v) * ng.dx)
    f = ng.LinearForm(br * ng.grad(v) * ng.dx)
    pre = ng.Preconditioner(a, "bddc")
    a.Assemble()
    f.Assemble()
    phi = ng.GridFunction(fes)
    inv = ng.CGSolver(a.mat, pre.mat, tol=1e-10, maxiter=2000)
    phi.vec.data = inv * f.vec
    h = -ng.grad(phi)
    b = mu * h + br
    x = ng.CF((ng.x, ng.y, ng.z))
    r = ng.sqrt(ng.x * ng.x + ng.y * ng.y + ng.z * ng.z)
    bn = (b * x) / r
    cross = ng.CF((x[1] * b[2] - x[2] * b[1], x[2] * b[0] - x[0] * b[2], x[0] * b[1] - x[1] * b[0]))
    shell = mesh.Materials("gap")
    tq = ng.Integrate(cross * bn, mesh, definedon=shell, order=6)
    tq = [t / (MU0 * (g["ri"] - g["rs"])) for t in tq]
    coenergy = ng.Integrate(0.5 * mu * h * h + br * h, mesh, order=4)
    al = math.radians(alpha_deg)
    z3 = (math.sin(al), 0.0, math.cos(al))
    row = dict(
        alpha_deg=alpha_deg, theta_h_deg=theta_h_deg, twist_deg=twist_deg,
        motor_torque_nm=-tq[2],
        propeller_torque_nm=sum(a_ * b_ for a_, b_ in zip(tq, z3)),
        fork_torque_nm=tq[1],
        rotor_torque_x_nm=tq[0], rotor_torque_y_nm=tq[1], rotor_torque_z_nm=tq[2],
        coenergy_j=coenergy,
        dofs=fes.ndof, seconds=time.time() - t0, mesh_seconds=t_mesh,
    )
    if verbose:
        print(f"  pose {alpha_deg:g}/{theta_h_deg:g}/{twist_deg:g}: {fes.ndof} dofs, "
              f"{inv.GetSteps()} CG steps, {row['seconds']:.1f} s", file=sys.stderr)
    return row


COLUMNS = ["alpha_deg", "theta_h_deg", "twist_deg", "motor_torque_nm", "propeller_torque_nm",
           "fork_torque_nm", "rotor_torque_x_nm", "rotor_torque_y_nm", "rotor_torque_z_nm",
           "coenergy_j", "dofs", "seconds"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("design", help="design file (TOML, [magnetics] section)")
    ap.add_argument("--poses", help="alpha:theta_h:twist in degrees, comma-separated")
    ap.add_argument("--table", help="take the poses of this FEM-table CSV")
    ap.add_argument("--mesh", default="medium", choices=sorted(MESHES))
    ap.add_argument("--mu-r", type=float, help="linear steel of this relative permeability")
    ap.add_argument("--out", help="CSV to write (default stdout)")
    args = ap.parse_args()
    g = load_geometry(args.design, args.mu_r)
    poses = []
    if args.poses:
        for p in args.poses.split(","):
            a, t, w = (float(s) for s in p.split(":"))
            poses.append((a, t, w))
    if args.table:
        with open(args.table) as f:
            for r in csv.DictReader(f):
                poses.append((float(r["alpha_deg"]), float(r["theta_h_deg"]), float(r["twist_deg"])))
    if not poses:
        sys.exit("give --poses or --table")
    out = open(args.out, "w", newline="") if args.out else sys.stdout
    w = csv.DictWriter(out, fieldnames=COLUMNS, extrasaction="ignore")
    w.writeheader()
    for a, t, tw in poses:
        w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v)
                    for k, v in solve(g, a, t, tw, args.mesh, verbose=True).items()})
        out.flush()


if __name__ == "__main__":
    main()
