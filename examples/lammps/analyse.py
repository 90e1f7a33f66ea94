#!/usr/bin/env python3
"""Reads the LAMMPS logs of in.deposit: the 1- and 2-rank contact statistics, the cost per pair
and step of adhfit and of granular dmt + mindlin/force, a figure.

    python3 analyse.py --np1 log.np1 --np2 log.np2 \
        [--cost-adhfit LOG ...] [--cost-granular LOG ...] \
        [--dumps DUMP_NP1 DUMP_NP2] [--figure deposit.png]

--np1/--np2: logs of the adhfit law on 1 and 2 ranks (log.lammps, or the file given with
-log). Every thermo row of the last run is compared: the contacts and stuck contacts (c_ad[1],
c_ad[2]: counts, compared exactly), the energy lost to the adhesion hysteresis and to the
tangential forces (c_ad[3], c_ad[4]), the kinetic energy; the largest relative difference
|a - b| / max(|a|, |b|) of each over all rows and the first row at which each differs.

--cost-*: logs whose timing breakdown gives the cost per pair and step: the mean "Pair" time
of the ranks divided by (neighbour pairs per rank x steps). The neighbour pairs are the mean
of the "Total # of neighbors" lines of the log (in.deposit prints them at the start, with a
`run 0`, and at the end), divided by the ranks; with `newton off` a pair whose atoms are on two
ranks is counted, and evaluated, on both. The median over the logs of each law is reported.

--dumps: the `-var dump 1` position dumps of the two runs (id x y z, sorted by id): the largest
distance between the same atom's positions on 1 and 2 ranks at each dumped step.

--figure: stuck contacts and dissipated energies against time on 1 and 2 ranks, and the
relative differences (needs matplotlib; .png or .svg).
"""

import argparse
import math
import statistics
import sys


def parse_log(path):
    """The runs of a LAMMPS log: for each `run`, its thermo columns and rows, the loop time,
    ranks, steps, the timing breakdown (section -> (min, avg, max)) and the neighbour count."""
    runs = []
    header, rows, cur = None, [], None
    with open(path) as f:
        lines = f.read().splitlines()
    for line in lines:
        words = line.split()
        if words[:1] == ["Step"]:
            header, rows = words, []
            cur = {"columns": header, "rows": rows, "timing": {}, "neighbors": None}
            runs.append(cur)
            continue
        if header is not None:
            if line.startswith("Loop time of"):
                # Loop time of T on P procs for S steps with N atoms
                cur["loop"] = float(words[3])
                cur["ranks"] = int(words[5])
                cur["steps"] = int(words[8])
                cur["atoms"] = int(words[11])
                header = None
                continue
            try:
                vals = [float(w) for w in words]
            except ValueError:
                vals = None
            if vals is not None and len(vals) == len(header):
                rows.append(vals)
            continue
        if cur is not None and "|" in line and words and words[0] in (
            "Pair", "Neigh", "Comm", "Output", "Modify", "Other"
        ):
            parts = [p.strip() for p in line.split("|")]
            if words[0] == "Other":
                cur["timing"]["Other"] = (None, float(parts[2]), None)
            else:
                cur["timing"][words[0]] = tuple(float(parts[k]) for k in (1, 2, 3))
        elif cur is not None and line.startswith("Total # of neighbors"):
            cur["neighbors"] = int(line.split("=")[1])
        elif cur is not None and line.startswith("Total wall time"):
            h, m, s = (int(x) for x in line.split()[-1].split(":"))
            cur["wall"] = 3600 * h + 60 * m + s
    if not runs:
        sys.exit(f"analyse.py: no thermo output in {path}")
    return runs


def main_run(runs):
    """The run with the most steps (in.deposit: `run 0`, then `run ${steps}`)."""
    return max(runs, key=lambda r: r.get("steps", -1))


def table(run):
    """Column name -> list of values of the run's thermo rows."""
    return {c: [row[k] for row in run["rows"]] for k, c in enumerate(run["columns"])}


STATS = [
    ("c_ad[1]", "contacts", True),
    ("c_ad[2]", "stuck contacts", True),
    ("c_ad[3]", "energy lost to W [J]", False),
    ("c_ad[4]", "energy to friction [J]", False),
    ("KinEng", "kinetic energy [J]", False),
]


def rel(a, b):
    if a == b:
        return 0.0
    return abs(a - b) / max(abs(a), abs(b))


LABELS = ["1 rank", "2 ranks"]


def compare(run1, run2):
    t1, t2 = table(run1), table(run2)
    steps = sorted(set(t1["Step"]) & set(t2["Step"]))
    idx1 = {s: k for k, s in enumerate(t1["Step"])}
    idx2 = {s: k for k, s in enumerate(t2["Step"])}
    print(f"{LABELS[0]} against {LABELS[1]}, {len(steps)} thermo rows (steps {int(steps[0])} to "
          f"{int(steps[-1])}):")
    print(f"{'step':>8} " + " ".join(f"{name:>22}" for _, name, _ in STATS))
    per_row = {c: [] for c, _, _ in STATS}
    for s in steps:
        cells = []
        for c, _, count in STATS:
            a, b = t1[c][idx1[s]], t2[c][idx2[s]]
            d = rel(a, b)
            per_row[c].append(d)
            cells.append(f"{int(a)}/{int(b)}" if count else f"{d:.2e}")
        print(f"{int(s):>8} " + " ".join(f"{x:>22}" for x in cells))
    summary = {}
    for c, name, count in STATS:
        ds = per_row[c]
        first = next((int(s) for s, d in zip(steps, ds) if d > 0.0), None)
        last = (t1[c][idx1[steps[-1]]], t2[c][idx2[steps[-1]]])
        summary[c] = (max(ds), first, last)
        extra = ""
        if count:
            extra = (f", largest count difference "
                     f"{max(abs(t1[c][idx1[s]] - t2[c][idx2[s]]) for s in steps):g}")
        print(f"  {name}: largest relative difference {max(ds):.3e}{extra}; first differs at "
              f"step {first if first is not None else 'never'}; at the end {last[0]:.17g} "
              f"({LABELS[0]}) and {last[1]:.17g} ({LABELS[1]})")
    return steps, per_row, summary


def cost(paths, label):
    """The cost per neighbour pair and step of each log, and their median."""
    values = []
    for path in paths:
        runs = parse_log(path)
        run = main_run(runs)
        neigh = [r["neighbors"] for r in runs if r.get("neighbors") is not None]
        pairs = statistics.mean(neigh) / run["ranks"]
        pair_time = run["timing"]["Pair"][1]
        c = pair_time / (pairs * run["steps"])
        values.append(c)
        contact = ""
        t = table(run)
        if "v_pairs" in t:
            mean = statistics.mean(t["v_pairs"])
            contact = (f"; pairs in contact (v_pairs) {mean:.0f} on average, "
                       f"{mean / (pairs * run['ranks']):.1%} of the neighbour pairs, "
                       f"{t['v_pairs'][-1]:.0f} at the end")
        print(f"  {label} {path}: {run['ranks']} rank(s), {run['atoms']} atoms, {run['steps']} "
              f"steps, Pair {pair_time:.4g} s (mean of the ranks), loop {run['loop']:.4g} s, "
              f"wall {run.get('wall', float('nan'))} s, neighbour pairs "
              f"{'/'.join(str(n) for n in neigh)} -> {pairs:.1f} per rank: "
              f"{c * 1e9:.2f} ns per pair and step{contact}")
    med = statistics.median(values)
    print(f"  {label}: median {med * 1e9:.2f} ns per pair and step over {len(values)} run(s) "
          f"(min {min(values) * 1e9:.2f}, max {max(values) * 1e9:.2f})")
    return med


def read_dump(path):
    """step -> {id: (x, y, z)} of a LAMMPS custom dump with columns id x y z."""
    frames, f = {}, open(path)
    with f:
        while True:
            line = f.readline()
            if not line:
                break
            if line.startswith("ITEM: TIMESTEP"):
                step = int(f.readline())
                f.readline()
                n = int(f.readline())
                for _ in range(4):
                    f.readline()
                cols = f.readline().split()[2:]
                assert cols[:4] == ["id", "x", "y", "z"], cols
                frame = {}
                for _ in range(n):
                    w = f.readline().split()
                    frame[int(w[0])] = (float(w[1]), float(w[2]), float(w[3]))
                frames[step] = frame
    return frames


def compare_dumps(p1, p2):
    d1, d2 = read_dump(p1), read_dump(p2)
    out = []
    print(f"Positions, {LABELS[0]} against {LABELS[1]} (largest distance of the same atom):")
    for step in sorted(set(d1) & set(d2)):
        a, b = d1[step], d2[step]
        if set(a) != set(b):
            print(f"  step {step}: the atom IDs differ")
            continue
        dmax = max(math.dist(a[i], b[i]) for i in a)
        out.append((step, dmax))
        print(f"  step {step:>8}: {dmax:.3e} m")
    return out


def figure(path, run1, run2, steps, per_row, dumps):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t1, t2 = table(run1), table(run2)
    dt = run1.get("dt")
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.4))
    time1 = [s * dt * 1e6 for s in t1["Step"]]
    time2 = [s * dt * 1e6 for s in t2["Step"]]
    ax = axes[0]
    ax.plot(time1, t1["c_ad[1]"], "-", color="0.6", lw=2.5, label=f"contacts, {LABELS[0]}")
    ax.plot(time2, t2["c_ad[1]"], ":", color="k", lw=1.2, label=f"contacts, {LABELS[1]}")
    ax.plot(time1, t1["c_ad[2]"], "-", color="tab:blue", lw=2.5, alpha=0.5,
            label=f"stuck, {LABELS[0]}")
    ax.plot(time2, t2["c_ad[2]"], "--", color="tab:blue", lw=1.2, label=f"stuck, {LABELS[1]}")
    ax.set_xlabel("t [µs]")
    ax.set_ylabel("contacts")
    ax.legend(fontsize=7, frameon=False)
    ax = axes[1]
    for c, name, color in (("c_ad[3]", "to W", "tab:red"), ("c_ad[4]", "to friction",
                                                           "tab:green")):
        ax.plot(time1, [v * 1e15 for v in t1[c]], "-", color=color, lw=2.5, alpha=0.5,
                label=f"{name}, {LABELS[0]}")
        ax.plot(time2, [v * 1e15 for v in t2[c]], "--", color=color, lw=1.2,
                label=f"{name}, {LABELS[1]}")
    ax.set_xlabel("t [µs]")
    ax.set_ylabel("energy taken so far [fJ]")
    ax.legend(fontsize=7, frameon=False)
    ax = axes[2]
    ts = [s * dt * 1e6 for s in steps]
    equal = []
    for c, name, _ in STATS:
        if max(per_row[c]) == 0.0:
            equal.append(name.split(" [")[0])
            continue
        ys = [d if d > 0.0 else float("nan") for d in per_row[c]]
        ax.semilogy(ts, ys, ".-", ms=3, lw=0.8, label=name.split(" [")[0])
    ax.set_xlabel("t [µs]")
    ax.set_ylabel(f"relative difference, {LABELS[1]} vs {LABELS[0]}", fontsize=8)
    if equal:
        ax.set_title(" and ".join(equal) + ": equal at every row", fontsize=7)
    lines, labels = ax.get_legend_handles_labels()
    if dumps:
        ax2 = ax.twinx()
        ax2.semilogy([s * dt * 1e6 for s, d in dumps if d > 0.0],
                     [d for _, d in dumps if d > 0.0], "k^--", ms=4, lw=0.8)
        ax2.set_ylabel("largest |Δx| of an atom [m] (triangles)")
        lines.append(ax2.lines[0])
        labels.append("largest |Δx| [m]")
    ax.legend(lines, labels, fontsize=6.5, frameon=False, loc="lower right")
    atoms = run1["atoms"]
    fig.suptitle(f"in.deposit: {atoms} silica spheres (R = 0.6 µm, AD1) settling onto a wall, "
                 f"dt = {dt:g} s", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    print(f"figure: {path}")


def timestep(path):
    with open(path) as f:
        for line in f:
            w = line.split()
            if w[:1] == ["timestep"] and len(w) == 2:
                try:
                    dt = float(w[1])
                except ValueError:
                    continue
    return dt


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--np1", help="log of the adhfit law on 1 rank")
    ap.add_argument("--np2", help="log of the adhfit law on 2 ranks")
    ap.add_argument("--cost-adhfit", nargs="*", default=[], help="logs for the adhfit cost")
    ap.add_argument("--cost-granular", nargs="*", default=[], help="logs for the granular cost")
    ap.add_argument("--dumps", nargs=2, metavar=("DUMP_NP1", "DUMP_NP2"))
    ap.add_argument("--figure", help="the figure (.png or .svg)")
    ap.add_argument("--labels", nargs=2, default=LABELS, metavar=("NP1", "NP2"),
                    help="names of the two runs in the output (default: 1 rank, 2 ranks)")
    args = ap.parse_args()
    LABELS[:] = args.labels
    run1 = run2 = None
    if args.np1 and args.np2:
        run1, run2 = main_run(parse_log(args.np1)), main_run(parse_log(args.np2))
        run1["dt"], run2["dt"] = timestep(args.np1), timestep(args.np2)
        for name, r in zip(LABELS, (run1, run2)):
            print(f"{name}: {r['atoms']} atoms, {r['steps']} steps of {run1['dt']:g} s, loop "
                  f"{r['loop']:.4g} s, wall {r.get('wall', float('nan'))} s")
        steps, per_row, _ = compare(run1, run2)
    dumps = compare_dumps(*args.dumps) if args.dumps else None
    med = {}
    if args.cost_adhfit or args.cost_granular:
        print("Cost per neighbour pair and step (Pair time / (pairs x steps)):")
    if args.cost_adhfit:
        med["adhfit"] = cost(args.cost_adhfit, "adhfit")
    if args.cost_granular:
        med["granular"] = cost(args.cost_granular, "granular dmt + mindlin/force")
    if len(med) == 2:
        print(f"  adhfit / granular: {med['adhfit'] / med['granular']:.2f}")
    if args.figure:
        if run1 is None:
            sys.exit("analyse.py: --figure needs --np1 and --np2")
        figure(args.figure, run1, run2, steps, per_row, dumps)


if __name__ == "__main__":
    main()
