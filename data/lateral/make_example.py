#!/usr/bin/env python3
"""Writes example.csv: friction loops of the reference silica pair (docs/model.md §8) from the
closed form of docs/model.md §10, independently of adhfit. Loading branch (both limits agree there):
h* = ((F_N + F_L)/K)^(2/3), K = (4/3) E* sqrt(R); k_T = 8 G_eff sqrt(R h*); k_eff = k_T in series
with k_lat; F_c = mu (F_N + F_L); stick/slip by the return mapping per sample,
F_j = clip(F_{j-1} - k_eff (x_j - x_{j-1}), -F_c, F_c), the spring at zero at a contact's first
sample, kept (and clipped) through a load change. Run: python3 make_example.py > example.csv"""
import math

R, E, NU, G_EFF, MU, F_L = 0.6e-6, 75e9, 0.17, 5.838e9, 0.3, 5e-9
E_STAR = 1.0 / (2.0 * (1.0 - NU**2) / E)
K = 4.0 / 3.0 * E_STAR * math.sqrt(R)
K_LAT = 100.0  # lateral stiffness of lever and tip [N/m]
A, N = 1e-9, 80  # amplitude [m], samples per leg from -A to +A

def k_eff(load):
    h = ((load + F_L) / K) ** (2.0 / 3.0)
    k_t = 8.0 * G_EFF * math.sqrt(R * h)
    return k_t * K_LAT / (k_t + K_LAT)

def leg(frm, to, n):
    return [frm + (to - frm) * i / n for i in range(1, n + 1)]

# (contact, record, load [N], samples as (x [m], cycle)); record 2 continues where record 1 ended.
first = [(0.0, 0)] + [(x, 0) for x in leg(0.0, A, N // 2)]
cycle = [(x, 1) for x in leg(A, -A, N) + leg(-A, A, N)]
records = [
    ("1", "1", 20e-9, first + cycle),
    ("1", "2", 50e-9, [(A, 1)] + cycle),
    ("2", "1", 100e-9, first + cycle),
]

print("# Friction loops of the reference silica pair (docs/model.md §8 and §10); see README.md.")
print("# k_lat = 100 N/m, f_init = 0, AD1 = AD2 (every record on the loading branch).")
print("contact,record,segment,cycle,x_nm,force_lat_nN,force_normal_nN")
f, contact, x_prev = 0.0, None, None
for c, r, load, samples in records:
    if c != contact:
        f, contact, x_prev = 0.0, c, samples[0][0]
    k, f_c = k_eff(load), MU * (load + F_L)
    f = max(-f_c, min(f_c, f))
    for j, (x, cyc) in enumerate(samples):
        f = max(-f_c, min(f_c, f - k * (x - x_prev)))
        nxt = samples[j + 1][0] if j + 1 < len(samples) else x
        prv = samples[j - 1][0] if j > 0 else x
        seg = "trace" if (x > prv or (j == 0 and nxt >= x)) else "retrace"
        print(f"{c},{r},{seg},{cyc},{x * 1e9:.10g},{f * 1e9:.10g},{load * 1e9:.10g}")
        x_prev = x
