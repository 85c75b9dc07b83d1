"""The scipy baseline: one equilibrium per `minimize_scalar`
call, the way one would write the SI model in Python.

Default design (Table 2), SI scene (strain + electric + bending, with
L = l(theta) in K = Y I_U / L), energy U(theta) minimised on a bracket with
scipy's bounded Brent method, xatol 1e-12 rad. Prints theta at 5 kV (check:
dea solve gives 41.33312290878854 deg), then the time per equilibrium
(median and p95 of individual calls) over a V sweep, and the rate.

    pip install scipy && python3 benches/scipy_baseline.py [N]
"""
import math
import sys
import time

from scipy.optimize import minimize_scalar

EPS0 = 8.85e-12
mm = 1e-3
l_opp, h_p0, h_c0, h_a0, w_c0, w_m0 = 60 * mm, 0.5 * mm, 0.5 * mm, 0.5 * mm, 20 * mm, 5 * mm
eps_r, c = 3.21, (0.014070e6, -1.8493e-4 * 1e6, 4.042e-6 * 1e6)
Y = 0.26e6
l0, h_b0 = l_opp, h_p0 + h_c0

# U-section second moment (Eq. 8-15).
h_t = h_b0 + h_a0
a_a, g_a, i_a = w_m0 * h_t, h_t / 2, w_m0 * h_t**3 / 12
a_b, g_b, i_b = w_c0 * h_b0, h_b0 / 2, w_c0 * h_b0**3 / 12
a_u = 2 * a_a + a_b
g_u = (2 * a_a * g_a + a_b * g_b) / a_u
I_U = 2 * (i_a + a_a * (g_a - g_u) ** 2) + i_b + a_b * (g_u - g_b) ** 2


def energy(theta, v):
    b = l_opp + h_b0 * theta
    l = (b + math.sqrt(b * b + 2 * h_a0 * l0 * theta)) / 2  # Eq. 4
    lam = l / l0
    i1m3 = (lam - 1 / lam) ** 2
    u_strain = l0 * w_c0 * h_a0 * (c[0] * i1m3 + c[1] * i1m3**2 + c[2] * i1m3**3)
    u_elec = -0.5 * EPS0 * eps_r * l0 * w_c0 * lam * lam / h_a0 * v * v
    u_bend = 0.5 * Y * I_U / l * theta * theta
    return u_strain + u_elec + u_bend


def solve(v_kv):
    r = minimize_scalar(energy, bounds=(0.0, 10.0), args=(v_kv * 1e3,),
                        method="bounded", options={"xatol": 1e-12})
    return r.x


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 20000
    print(f"theta(5 kV) = {math.degrees(solve(5.0)):.10f} deg")
    times = []
    t0 = time.perf_counter()
    for i in range(n):
        v = 0.5 + 9.5 * i / (n - 1)  # 0.5-10 kV: theta < 10 rad on the branch
        a = time.perf_counter_ns()
        solve(v)
        times.append(time.perf_counter_ns() - a)
    total = time.perf_counter() - t0
    times.sort()
    med, p95 = times[len(times) // 2], times[int(0.95 * len(times))]
    print(f"{n} equilibria: median {med / 1e3:.1f} us, p95 {p95 / 1e3:.1f} us, "
          f"{n / total:.0f} equilibria/s")


if __name__ == "__main__":
    main()
