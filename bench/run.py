#!/usr/bin/env python3
"""Peer benchmark harness (issue 6): huntmap against the same model in Python
(bench/peer: numba right-hand side, scipy solve_ivp DOP853 with event functions).

Creates bench/.venv (numpy, scipy, numba from PyPI) on first use and re-runs itself in it.
Each case runs on both sides alternately BENCH_REPS times (default 3); the peer's
classification must equal huntmap's (n and per-wheelset n-p-q symbol) or the harness fails
(exit status 1). Prints a markdown table of median wall times, ratios and RHS evaluations per
simulated second.

    python3 bench/run.py            # or: make bench-peer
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
import statistics  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402

sys.path.insert(0, os.path.join(HERE, "peer"))
import model  # noqa: E402
import simulate as peer  # noqa: E402
import nbdop  # noqa: E402

BIN = os.path.join(ROOT, "target", "release", "huntmap")
REPS = int(os.environ.get("BENCH_REPS", "3"))


def run_huntmap(args):
    t = time.perf_counter()
    r = subprocess.run([BIN] + args, capture_output=True, text=True)
    dt = time.perf_counter() - t
    if r.returncode != 0:
        sys.exit(f"huntmap {' '.join(args)} failed: {r.stderr}")
    return dt, r.stdout


def sim_case(name, v, preset):
    args = ["simulate", "--v", str(v), "--preset", preset, "--json", "--no-lyapunov"]
    P = model.to_array(model.params(preset=preset, sets=[f"v={v}"]))

    def hm():
        dt, out = run_huntmap(args)
        j = json.loads(out)
        return dt, (j["n"], [w["symbol"] for w in j["wheelsets"]])

    def pe(sim):
        t = time.perf_counter()
        rec = sim(P, model.initial_state())
        dt = time.perf_counter() - t
        c = peer.classify(rec)
        return dt, (c["n"], c["symbols"]), rec.nfev, 60.0

    return name, "huntmap " + " ".join(args), hm, pe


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
        return dt, cls

    def pe(sim):
        t = time.perf_counter()
        res, nfev, simtime = peer.ramp(model.params(), values, sim=sim)
        dt = time.perf_counter() - t
        return dt, [(round(v, 6), c["n"], c["symbols"]) for v, c in res], nfev, simtime

    return "ramp v 115->100.75 (20 pts, down)", "huntmap " + " ".join(args), hm, pe


def main():
    if not os.path.exists(BIN):
        subprocess.check_call(["cargo", "build", "--release", "--bin", "huntmap"], cwd=ROOT)
    # Compile the numba right-hand side before any timing (cache=True keeps it on disk).
    x = model.initial_state()
    model.rhs(x, __import__("numpy").zeros(3, dtype="int64"), model.to_array(model.params()),
              __import__("numpy").zeros(18))
    nbdop.simulate(model.to_array(model.params(sets=["v=114"])), x, 0.5, 0.5)
    peers = [("a", peer.simulate), ("b", nbdop.simulate)]
    cases = [sim_case("simulate v=114 new", 114, "new"), sim_case("simulate v=97 worn", 97, "worn"),
             ramp_case()]
    rows = []
    failed = False
    for name, cmd, hm, pe in cases:
        th, tp = [], {k: [] for k, _ in peers}
        ev = {}
        for rep in range(REPS):
            dt, ch = hm()
            th.append(dt)
            for key, sim in peers:
                dt, cp, nfev, simtime = pe(sim)
                tp[key].append(dt)
                ev[key] = nfev / simtime
                if rep == 0:
                    same = ch == cp
                    if isinstance(ch, list):
                        bad = [(h, q) for h, q in zip(ch, cp) if h != q] + \
                            ([("lengths", (len(ch), len(cp)))] if len(ch) != len(cp) else [])
                        classes = sorted({" ".join(c[2]) for c in ch})
                        print(f"{name}: peer ({key}) vs huntmap on {len(ch)} cells ({classes}): "
                              f"{'same' if same else 'DIFFERENT: ' + repr(bad)}", flush=True)
                    else:
                        print(f"{name}: huntmap {ch}, peer ({key}) {cp} -> "
                              f"{'same' if same else 'DIFFERENT'}", flush=True)
                    failed |= not same
        mh = statistics.median(th)
        mp = {k: statistics.median(v) for k, v in tp.items()}
        rows.append((name, cmd, mh, mp, ev))
        print(f"  huntmap {[round(t, 3) for t in th]}  " +
              "  ".join(f"peer ({k}) {[round(t, 3) for t in v]}" for k, v in tp.items()), flush=True)
    print()
    print("| case | huntmap [s] | peer (a) scipy DOP853 + numba RHS [s] | peer (b) all-numba DOP853 [s] "
          "| (a)/huntmap | (b)/huntmap | RHS evals per simulated s: huntmap | (a) | (b) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, cmd, mh, mp, ev in rows:
        print(f"| {name} | {mh:.3f} | {mp['a']:.2f} | {mp['b']:.3f} | {mp['a'] / mh:.1f}x "
              f"| {mp['b'] / mh:.2f}x | n/a | {ev['a']:.0f} | {ev['b']:.0f} |")
    print(f"\nmedians of {REPS} runs each, alternating huntmap / peer (a) / peer (b); huntmap timed "
          "as a whole process (start-up and JSON/CSV output included), the peers in-process after "
          "the numba compile. huntmap's RHS count is not printed by its CLI (n/a).")
    print("commands:")
    for name, cmd, *_ in rows:
        print(f"  {name}: {cmd}")
    if failed:
        print("\nFAIL: a peer's classification differs from huntmap's")
        sys.exit(1)
    print("\nOK: every classification agrees")


if __name__ == "__main__":
    main()
