#!/usr/bin/env python3
"""Peer benchmark harness (issue 6): huntmap against the same model in Python
(bench/peer: numba right-hand side; (a0) scipy solve_ivp(method="DOP853") with event functions,
(a) scipy's DOP853 stepper and (b) an all-numba DOP853, both with huntmap's event handling,
grazing included).

Creates bench/.venv (numpy, scipy, numba from PyPI) on first use and re-runs itself in it.
Each case runs on all sides alternately BENCH_REPS times (default 3); the peer's
classification must equal huntmap's (n and per-wheelset n-p-q symbol) or the harness fails
(exit status 1); on the scans, cells may be left out of the check only by the rules of
`compare_cells` (counted and printed). Prints a markdown table of median wall times, ratios
and RHS evaluations per simulated second.

    python3 bench/run.py            # or: make bench-peer
    BENCH_REPS=5 python3 bench/run.py
    HUNTMAP=/path/to/huntmap python3 bench/run.py     # another huntmap binary
    BENCH_SCIPY_FULL=1 python3 bench/run.py           # also peer (a) on the full 16x16, once
"""

import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
VENV = os.path.join(HERE, ".venv")
VPY = os.path.join(VENV, "bin", "python")


def bootstrap():
    if os.path.realpath(sys.prefix) == os.path.realpath(VENV):
        return
    if not os.path.exists(VPY):
        subprocess.check_call([sys.executable, "-m", "venv", VENV])
    r = subprocess.run([VPY, "-c", "import numpy, scipy, numba"], capture_output=True)
    if r.returncode != 0:
        subprocess.check_call([VPY, "-m", "pip", "install", "-q", "numpy", "scipy", "numba"])
    os.execv(VPY, [VPY] + sys.argv)


bootstrap()

import csv  # noqa: E402
import json  # noqa: E402
import shutil  # noqa: E402
import statistics  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

sys.path.insert(0, os.path.join(HERE, "peer"))
import model  # noqa: E402
import simulate as peer  # noqa: E402
import nbdop  # noqa: E402
import scan as peer_scan  # noqa: E402
import solveivp  # noqa: E402
import accuracy  # noqa: E402

BIN = os.environ.get("HUNTMAP") or os.path.join(ROOT, "target", "release", "huntmap")
REPS = int(os.environ.get("BENCH_REPS", "3"))
SCIPY_FULL = os.environ.get("BENCH_SCIPY_FULL", "") not in ("", "0")
THREADS = 2
PEERS = {"a0": solveivp.simulate, "a": peer.simulate, "b": nbdop.simulate}


def busy_cpu():
    """CPU seconds the whole machine has been busy (/proc/stat), or None."""
    try:
        with open("/proc/stat") as f:
            v = [int(x) for x in f.readline().split()[1:9]]
    except OSError:
        return None
    return (sum(v) - v[3] - v[4]) / os.sysconf("SC_CLK_TCK")


def own_cpu():
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


class Timer:
    """Wall time, the CPU time of this process and its (waited-for) children, and the CPU time
    the rest of the machine used meanwhile (`other`, from /proc/stat: other sessions' load)."""

    def __enter__(self):
        self.w0, self.c0, self.b0 = time.perf_counter(), own_cpu(), busy_cpu()
        return self

    def __exit__(self, *exc):
        self.wall = time.perf_counter() - self.w0
        self.cpu = own_cpu() - self.c0
        b1 = busy_cpu()
        self.other = None if b1 is None else max(0.0, b1 - self.b0 - self.cpu)
        return False


def run_huntmap(args):
    with Timer() as dt:
        r = subprocess.run([BIN] + args, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"huntmap {' '.join(args)} failed: {r.stderr}")
    return dt, r.stdout


# ---- cases: each gives huntmap runs (label, fn -> (dt, result, rhs per simulated s or None))
# ---- and a peer run (key -> (dt, result, nfev, simulated s)), and a comparison.

def strict(h, p):
    """Single classifications and ramps: everything equal."""
    if isinstance(h, list):
        bad = [(a, b) for a, b in zip(h, p) if a != b]
        if len(h) != len(p):
            bad.append(("lengths", (len(h), len(p))))
        classes = sorted({" ".join(c[2]) for c in h})
        return not bad, f"{len(h)} cells ({classes}): " + ("same" if not bad else f"DIFFERENT: {bad!r}")
    return h == p, f"huntmap {h}, peer {p} -> {'same' if h == p else 'DIFFERENT'}"


def sim_case(name, v, preset):
    args = ["simulate", "--v", str(v), "--preset", preset, "--json", "--no-lyapunov"]
    P = model.to_array(model.params(preset=preset, sets=[f"v={v}"]))
    simulated = 60.0  # huntmap's default 40 s transient + 20 s record, as the peers

    def hm():
        dt, out = run_huntmap(args)
        j = json.loads(out)
        return dt, (j["n"], [w["symbol"] for w in j["wheelsets"]]), \
            j["rhs_evaluations"]["plain"] / simulated

    def pe(key):
        with Timer() as dt:
            rec = PEERS[key](P, model.initial_state(), 40.0, 20.0)
        c = peer.classify(rec)
        return dt, (c["n"], c["symbols"]), rec.nfev, simulated

    return {"name": name, "hm": [(name, "huntmap " + " ".join(args), hm)], "pe": pe,
            "peers": ["a0", "a", "b"], "compare": strict}


def ramp_case():
    out = tempfile.mkdtemp(prefix="bench-ramp-")
    args = ["diagram", "--axis", "v", "--from", "100.75", "--to", "115", "--step", "0.75",
            "--down", "--out", out]
    values = [115.0 - 0.75 * k for k in range(20)]

    def hm():
        dt, _ = run_huntmap(args)
        with open(os.path.join(out, "classes.csv")) as f:
            rows = list(csv.DictReader(f))
        cls = [(round(float(r["v"]), 6), int(r["n"]) if r["n"] else None,
                [r["symbol_w1"], r["symbol_w2"], r["symbol_w3"]]) for r in rows]
        return dt, cls, {"evals": meta_evaluations(out)}

    def pe(key):
        with Timer() as dt:
            res, nfev, simtime = peer.ramp(model.params(), values, sim=PEERS[key])
        return dt, [(round(v, 6), c["n"], c["symbols"]) for v, c in res], nfev, simtime

    name = "ramp v 115->100.75 (20 pts, down)"
    return {"name": name, "hm": [(name, "huntmap " + " ".join(args), hm)], "pe": pe,
            "peers": ["a0", "a", "b"], "compare": strict}


def meta_evaluations(out):
    """Right-hand-side evaluations (plain + tangent) from a diagram's or scan's meta.json."""
    with open(os.path.join(out, "meta.json")) as f:
        w = json.load(f)["rhs_evaluations"]
    return w["plain"] + w["tangent"]


def read_cells(path):
    """huntmap's cells.csv: {(line, cell): dict(kind, n, symbols, symmetric, amp)}."""
    cells = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            c = cells.setdefault((int(r["line"]), int(r["cell"])), {
                "kind": r["kind"], "n": int(r["n"]) if r["n"] else None, "symbols": [],
                "symmetric": {"true": True, "false": False}.get(r["symmetric"]), "amp": 0.0})
            c["symbols"].append(r["symbol"])
            c["amp"] = max(c["amp"], float(r["max_abs_y"]))
    return cells


GRAY = ("quasi-periodic", "chaotic", "unresolved")
STATIONARY_AMPLITUDE = 1e-6  # the classification's default (crates/scan/src/classify.rs)


def npq(sym):
    n, p, q = (int(s) for s in sym.split("-"))
    return n, p, q


def compare_cells(h, p):
    """The rule for the scans (results/BENCHMARKS.md, "Which cells are compared"). A cell is
    equal when n and the three n-p-q symbols are the same. It is left out of the check, by
    reason, only when
      noise:     both sides record max |y_wi| < 1e-6 m (the stationary amplitude): the motion
                 has decayed to the round-off floor (~1e-12 m), and SHM against unresolved is
                 the `growing` test reading that noise,
      gray:      either side finds neither a period nor a stationary state (huntmap's
                 quasi-periodic / chaotic / unresolved; the peer, without the Lyapunov
                 exponent, calls all of these unresolved),
      mirror:    both periodic with the same n, each wheelset's p and q swapped, an asymmetric
                 orbit on huntmap's side: the orbit's mirror image (y -> -y), which coexists
                 with it; which of the two a ramp lands on is decided by round-off,
      multiple:  both periodic, one n = m x the other (m >= 2) and every wheelset's p and q
                 m times the other's: the same orbit counted over m periods, its period-n
                 points split by about the period test's tolerance (just past a period
                 doubling).
    Anything else is a mismatch and fails the harness. Returns (ok, message, counts)."""
    counts = {"equal": 0, "gray": 0, "noise": 0, "mirror": 0, "multiple": 0, "mismatch": 0}
    bad = []
    for k in sorted(h):
        a, b = h[k], p.get(k)
        if b is None:
            bad.append((k, "missing on the peer's side"))
            counts["mismatch"] += 1
            continue
        if a["n"] == b["n"] and a["symbols"] == b["symbols"]:
            counts["equal"] += 1
            continue
        if a["amp"] < STATIONARY_AMPLITUDE and max(b["max_abs_y"]) < STATIONARY_AMPLITUDE:
            counts["noise"] += 1
            continue
        if a["kind"] in GRAY or b["kind"] == "unresolved":
            counts["gray"] += 1
            continue
        if a["kind"] == "periodic" and b["kind"] == "periodic":
            ha = [npq(s) for s in a["symbols"]]
            pb = [npq(s) for s in b["symbols"]]
            if a["n"] == b["n"] and a["symmetric"] is False and \
                    all((x[1], x[2]) == (y[2], y[1]) for x, y in zip(ha, pb)):
                counts["mirror"] += 1
                continue
            lo, hi = (ha, pb) if a["n"] < b["n"] else (pb, ha)
            m = hi[0][0] // lo[0][0]
            if m >= 2 and hi[0][0] == m * lo[0][0] and \
                    all((y[1], y[2]) == (m * x[1], m * x[2]) for x, y in zip(lo, hi)):
                counts["multiple"] += 1
                continue
        counts["mismatch"] += 1
        bad.append((k, f"huntmap {a['kind']} {a['symbols']} S={a['symmetric']}",
                    f"peer {b['kind']} {b['symbols']} S={b.get('symmetric')}"))
    compared = counts["equal"]
    excluded = counts["gray"] + counts["noise"] + counts["mirror"] + counts["multiple"]
    msg = (f"{len(h)} cells: {compared} compared and equal, {excluded} left out "
           f"(gray {counts['gray']}, noise floor {counts['noise']}, mirror image "
           f"{counts['mirror']}, period multiple {counts['multiple']}), "
           f"{counts['mismatch']} mismatches" + (f": {bad!r}" if bad else ""))
    return not bad, msg, counts


def scan_case(name, files, peers):
    """files: [(row label, scan file, same_work)]; the peer runs the first (same-work) file."""
    spec = peer_scan.read_scan(os.path.join(ROOT, files[0][1]))

    def hm_for(path, same_work):
        def hm():
            out = tempfile.mkdtemp(prefix="bench-scan-")
            try:
                dt, _ = run_huntmap(["scan", path, "--out", out, "--threads", str(THREADS),
                                     "--fresh"])
                evals = {"evals": meta_evaluations(out)} if same_work else None
                return dt, read_cells(os.path.join(out, "cells.csv")), evals
            finally:
                shutil.rmtree(out, ignore_errors=True)
        return hm

    def pe(key):
        with Timer() as dt:
            cells, nfev, simtime = peer_scan.run_scan(spec, key, THREADS)
        res = {k: {"kind": c["kind"], "n": c["n"], "symbols": c["symbols"],
                   "symmetric": c.get("symmetric"), "max_abs_y": c["max_abs_y"]}
               for k, c in cells.items()}
        return dt, res, nfev, simtime

    hms = [(label, f"huntmap scan {path} --out DIR --threads {THREADS} --fresh",
            hm_for(path, same_work))
           for label, path, same_work in files]
    return {"name": name, "hm": hms, "pe": pe, "peers": peers, "compare": compare_cells}


def fmt_runs(ts):
    """Each run: wall s (CPU s, other load in cores)."""
    return "[" + ", ".join(
        f"{t.wall:.3f} ({t.cpu:.2f} cpu" +
        ("" if t.other is None else f", other {t.other / t.wall:.2f}") + ")" for t in ts) + "]"


def warm_up():
    x = model.initial_state()
    P = model.to_array(model.params(sets=["v=114"]))
    model.rhs(x, np.zeros(3, dtype="int64"), P, np.zeros(18))
    for sim in PEERS.values():
        sim(P, x, 0.5, 0.5)


def lscpu():
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
        info = dict(l.split(":", 1) for l in out.splitlines() if ":" in l)
        return f"{info.get('Model name', '?').strip()}, {info.get('CPU(s)', '?').strip()} CPUs"
    except OSError:
        return "?"


def main():
    if not os.path.exists(BIN):
        subprocess.check_call(["cargo", "build", "--release", "--bin", "huntmap"], cwd=ROOT)
    warm_up()  # the numba compile (cache=True keeps it on disk), before any timing
    print(f"machine: {lscpu()}; load average at start {os.getloadavg()}; huntmap {BIN}",
          flush=True)
    cases = [
        sim_case("simulate v=114 new", 114, "new"),
        sim_case("simulate v=97 worn", 97, "worn"),
        ramp_case(),
        scan_case("scan 16x2 (lines K_py = 6, 8 MN/m of the 16x16)",
                  [("scan 16x2 (K_py = 6, 8 MN/m; 32 cells)", "scans/bench-16x2.toml", True)],
                  ["a", "b"]),
        scan_case("scan 16x16",
                  [("scan 16x16 (256 cells)", "scans/bench-16x16.toml", True),
                   ("scan 16x16, huntmap defaults: early stop on (not the same work)",
                    "scans/bench-16x16-early.toml", False)],
                  ["a", "b"] if SCIPY_FULL else ["b"]),
    ]
    rows = []
    failed = False
    checks = []
    for case in cases:
        th = {label: [] for label, _, _ in case["hm"]}
        tp = {k: [] for k in case["peers"]}
        ev = {}
        hrhs = {}
        results = {}
        for rep in range(REPS):
            for label, _, hm in case["hm"]:
                dt, ch, r = hm()
                th[label].append(dt)
                hrhs[label] = r
                results.setdefault(label, ch)
            for key in case["peers"]:
                if key == "a" and case["name"] == "scan 16x16" and rep > 0:
                    continue  # the full scipy scan: once
                dt, cp, nfev, simtime = case["pe"](key)
                tp[key].append(dt)
                ev[key] = nfev / simtime
                # huntmap's count of a ramp or scan over the simulated seconds of the same
                # schedule (the peers count them; the same for every peer)
                for label in hrhs:
                    if isinstance(hrhs[label], dict):
                        hrhs[label] = hrhs[label]["evals"] / simtime
                if rep == 0:
                    for label, _, _ in case["hm"]:
                        ok, msg, *rest = case["compare"](results[label], cp)
                        print(f"{label}: peer ({key}) vs huntmap: {msg}", flush=True)
                        checks.append((label, key, msg))
                        failed |= not ok
        for label, cmd, _ in case["hm"]:
            rows.append((label, cmd, th[label], tp, ev, hrhs[label]))
            print(f"  {label}: huntmap {fmt_runs(th[label])}  " +
                  "  ".join(f"peer ({k}) {fmt_runs(v)}" for k, v in tp.items()), flush=True)
    print()

    def f(x, d):
        return "n/a" if x is None else f"{x:.{d}f}"

    def ratio(x, y, d):
        return "n/a" if x is None or y is None else f"{x / y:.{d}f}x"

    def med(ts, attr):
        return statistics.median(getattr(t, attr) for t in ts) if ts else None

    for attr, title in (("wall", "wall time"), ("cpu", "CPU time (user + sys, all processes "
                                                        "of the side)")):
        print(f"{title}, medians of {REPS} runs:")
        print(f"| case | huntmap [s] | peer (a0) solve_ivp DOP853 + events [s] | peer (a) scipy "
              "DOP853 stepper [s] | peer (b) all-numba DOP853 [s] | (a0)/huntmap | (a)/huntmap "
              "| (b)/huntmap |" + (" RHS evals per simulated s: huntmap | (a0) | (a) | (b) |"
                                   if attr == "wall" else ""))
        print("|---|---|---|---|---|---|---|---|" + ("---|---|---|---|" if attr == "wall" else ""))
        for label, cmd, th, tp, ev, hr in rows:
            mh = med(th, attr)
            mp = {k: med(v, attr) for k, v in tp.items()}
            once = {k: " (1 run)" if len(tp.get(k, [])) == 1 and REPS > 1 else "" for k in PEERS}
            line = (f"| {label} | {mh:.3f} | {f(mp.get('a0'), 2)} | {f(mp.get('a'), 2)}"
                    f"{once['a']} | {f(mp.get('b'), 3)} | {ratio(mp.get('a0'), mh, 1)} | "
                    f"{ratio(mp.get('a'), mh, 1)} | {ratio(mp.get('b'), mh, 2)} |")
            if attr == "wall":
                line += (f" {f(hr, 0)} | {f(ev.get('a0'), 0)} | {f(ev.get('a'), 0)} | "
                         f"{f(ev.get('b'), 0)} |")
            print(line)
        print()
    other = max((t.other / t.wall for _, _, th, tp, _, _ in rows
                 for t in th + [x for v in tp.values() for x in v] if t.other is not None),
                default=None)
    print(f"alternating huntmap / peer (a0) / (a) / (b); huntmap timed as a whole process "
          "(start-up and output files included), the peers in-process after the numba "
          f"compile; scans on {THREADS} threads / {THREADS} worker processes. huntmap's RHS "
          "count: `simulate --json` rhs_evaluations.plain / 60 s; for `diagram` and `scan` "
          "meta.json's rhs_evaluations (plain + tangent) over the simulated seconds of the "
          "same schedule as the peers count them (n/a where the work differs). Other load on the machine during the timed runs (CPU seconds of "
          "other processes per wall second, /proc/stat): at most "
          f"{'n/a' if other is None else f'{other:.2f}'} cores.")
    print("\naccuracy at v = 114 m/s (new wheels, 40 s + 20 s; one run each): errors against "
          "huntmap at rtol 1e-12 / atol 1e-14")
    print("| side | rtol | atol | period [s] | period error [s] | wheelset 1 impact velocity "
          "[m/s] | its largest error [m/s] | wall time [s] |")
    print("|---|---|---|---|---|---|---|---|")
    _, acc = accuracy.table(BIN, {"a": peer.simulate, "b": nbdop.simulate})
    for name, rtol, atol, r, dp, dv, dt in acc:
        print(f"| {name} | {rtol:g} | {atol:g} | {float(r['period']):.13f} | {dp:.1e} | "
              f"{float(r['right'][0]):.12f} | {dv:.1e} | {dt:.3f} |")
    print(f"load average at end {os.getloadavg()}")
    print("commands:")
    for label, cmd, *_ in rows:
        print(f"  {label}: {cmd}")
    if failed:
        print("\nFAIL: a peer's classification differs from huntmap's")
        sys.exit(1)
    print("\nOK: every compared classification agrees")


if __name__ == "__main__":
    main()
