"""Writes data/soft/jkr_gel.csv: a JKR force curve of a colloidal probe on a soft adhesive gel.

R = 5 µm, E* = 20 kPa (E = 15 kPa, ν = 0.5, rigid probe), work of adhesion w = 1 mJ/m²
(Johnson, Kendall & Roberts 1971): δ(a) = a²/R − √(2π w a/E*), F(a) = 4E*a³/(3R) −
√(8π w E* a³). The contact radius at each indentation is found by bisection on the stable
branch (a ≥ a*, a*³ = π w R²/(8E*)), independently of adhfit's Newton solve. The approach
makes contact at δ = 0; the retract stays on the branch down to δ* = δ(a*). Contact point
300 nm, force offset 1 nN, Gaussian noise σ = 0.2 nN (seed 5), 800 points per segment.

Run with numpy: python3 scripts/jkr_curve.py data/soft/jkr_gel.csv
"""

import sys

import numpy as np

R, E_STAR, W = 5e-6, 20e3, 1e-3
CONTACT, OFFSET, SIGMA = 0.3e-6, 1e-9, 0.2e-9


def contact_radius(d: float) -> float | None:
    """The contact radius [m] on the stable branch at indentation d [m], or None (no contact)."""
    beta = np.sqrt(2 * np.pi * W / E_STAR)
    u_star = (beta * R / 4) ** (1 / 3)

    def g(u: float) -> float:
        return u**4 / R - beta * u - d

    if g(u_star) > 0:
        return None
    lo, hi = u_star, max(u_star, (2 * R * abs(d)) ** 0.25, (2 * R * beta) ** (1 / 3))
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if g(mid) > 0:
            hi = mid
        else:
            lo = mid
    return float((0.5 * (lo + hi)) ** 2)


def force(a: float) -> float:
    """JKR's force [N] at contact radius a [m]."""
    return float(4 * E_STAR * a**3 / (3 * R) - np.sqrt(8 * np.pi * W * E_STAR * a**3))


def main(path: str) -> None:
    z = np.linspace(-0.4e-6, 1.2e-6, 800)
    rng = np.random.default_rng(5)
    with open(path, "w") as out:
        out.write(
            "# JKR curve (scripts/jkr_curve.py): R = 5e-6 m, E_star = 2e4 Pa, w_adh = 1e-3 J/m^2, "
            "contact offset 3e-7 m, force offset 1e-9 N, noise sigma 2e-10 N, seed 5\n"
        )
        out.write("h_nm,force_nN,segment\n")
        for segment, heights in (("approach", z), ("retract", z[::-1])):
            for h in heights:
                d = float(h) - CONTACT
                a = contact_radius(d) if (segment == "retract" or d >= 0) else None
                f = (force(a) if a is not None else 0.0) + OFFSET + rng.normal(0, SIGMA)
                out.write(f"{float(h) * 1e9!r},{float(f) * 1e9!r},{segment}\n")


if __name__ == "__main__":
    main(sys.argv[1])
