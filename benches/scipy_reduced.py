"""The reduced model (eq. 14, FEM-fit law, paper projection) in Python for a timing comparison
with scipy's solve_ivp (LSODA), on the bench scenario of benches/reduced.rs: 6.44 V step from
rest, alpha = 30 deg, 20 s, output every 1 ms.

Run: python3 benches/scipy_reduced.py [DESIGN.toml] [RTOL[:ATOL] ...] [--save PREFIX]
(default geometry/chocron2014.toml, rtol 1e-7, atol 1e-9). Prints the wall and CPU time of
solve_ivp, its evaluations and the final motor speed; --save writes each run's samples so that
`cargo run --release -p rmct-reduced --example accuracy PREFIX_*.csv` measures their error
against a tight reference, in r/min. Numbers and the comparison: crates/reduced/README.md."""
import math, sys, time, tomllib
import numpy as np
from scipy.integrate import solve_ivp

path = sys.argv[1] if len(sys.argv) > 1 else "geometry/chocron2014.toml"
with open(path, "rb") as f:
    doc = tomllib.load(f)

def v(x):
    return x["value"] if isinstance(x, dict) else x

m, p, ff, fr = doc["motor"], doc["propeller"], doc["fem_fit"], doc.get("friction", {})
R, L, lam, J1 = v(m["resistance_ohm"]), v(m["inductance_h"]), v(m["torque_constant_nm_per_a"]), v(m["inertia_kg_m2"])
sm, fm = v(m["dry_friction_nm"]), v(m["viscous_friction_nm_s_per_rad"])
J3, sh, fh = v(p["inertia_z_kg_m2"]), v(p["dry_friction_nm"]), v(p["viscous_friction_nm_s_per_rad"])
qh = v(p.get("quadratic_drag_nm_s2_per_rad2", 0.0))
A, e, N = v(ff["amplitude_nm"]), v(ff["alpha_exponent"]), int(ff["pole_count"])
eps = v(fr.get("velocity_scale_rad_per_s", 0.05))
U, alpha, T = 6.44, math.radians(30.0), 20.0
ca = math.cos(alpha)
scale = A * abs(ca) ** e
phis = [k * 2.0 * math.pi / N for k in range(N // 2)]

def rhs(t, y):
    th_m, twist, i, wm, wh = y
    th_h = th_m - twist
    s = 0.0
    for phi in phis:
        th = th_m + phi - math.atan2(math.sin(th_h + phi) * ca, math.cos(th_h + phi))
        s += math.sin(N * th)
    gamma = scale * s
    t_m, t_h = -gamma, gamma * ca  # paper projection, eq. 13
    di = (U - R * i - lam * wm) / L
    dwm = (lam * i + t_m - (sm * math.tanh(wm / eps) + fm * wm)) / J1
    dwh = (t_h - (sh * math.tanh(wh / eps) + fh * wh + qh * wh * abs(wh))) / J3
    return [wm, wm - wh, di, dwm, dwh]

t_eval = np.arange(0, 20001) * 1e-3
# Optional: rtol values (default 1e-7), and --save PREFIX to write each run's samples
# (t_s, omega_m, omega_h in rad/s, one line per 1 ms sample) for the accuracy comparison of
# crates/reduced/examples/accuracy.rs (error against a tight-tolerance reference, in r/min).
args = sys.argv[2:]
save = None
if "--save" in args:
    i = args.index("--save")
    save = args[i + 1]
    del args[i:i + 2]
# each tolerance argument is RTOL or RTOL:ATOL (default ATOL 1e-9, as for rtol 1e-7)
tols = [(float(a.split(":")[0]), float(a.split(":")[1]) if ":" in a else 1e-9) for a in args]
for rtol, atol in tols or [(1e-7, 1e-9)]:
    t0, c0 = time.perf_counter(), time.process_time()
    sol = solve_ivp(rhs, (0.0, T), [0.0, 0.0, 0.0, 0.0, 0.0], method="LSODA", rtol=rtol,
                    atol=atol, t_eval=t_eval)
    dt, dc = time.perf_counter() - t0, time.process_time() - c0
    print(f"LSODA rtol {rtol:g} atol {atol:g}: {dt:.3f} s wall, {dc:.3f} s CPU, status {sol.status}, "
          f"nfev {sol.nfev}, final omega_m {sol.y[3, -1]:.12g} rad/s, "
          f"mean last 0.5 s {sol.y[3, -501:].mean():.12g}", flush=True)
    if save:
        np.savetxt(f"{save}_{rtol:g}_{atol:g}.csv", np.column_stack([sol.t, sol.y[3], sol.y[4]]),
                   delimiter=",", fmt="%.17g")
