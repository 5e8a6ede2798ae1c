"""The peer of `huntmap scan` (crates/scan/src/grid.rs) for the benchmark: a (v, K_py) plane as
lines of warm-started ramps, the lines distributed over worker processes (multiprocessing, the
same cores as huntmap's threads).

Per line (one K_py value), as huntmap's `run_line` with early stop and refinement off:
- the first cell starts from the scan's initial state (y_w1 = 5 mm) with `first_transient`;
  every later cell starts from the end state of the cell before with `transient`; a cell that
  diverged hands on no state, and the next cell starts from the initial state with
  `first_transient` again;
- each cell integrates transient + record and is classified (simulate.classify);
- a cell classified `unresolved` is recorded once more from its end state (no transient), as
  huntmap's `attractor_at` does; huntmap records that second time with the Lyapunov tangent (to
  split quasi-periodic from chaotic), the peer without it (it has no variational equation), so
  the peer does less work there. The class and the end state of that second record are the
  cell's.
"""

import multiprocessing as mp
import os
import tomllib

import numpy as np

import model
import simulate as peer_a
import nbdop

SIMULATORS = {"a": peer_a.simulate, "b": nbdop.simulate}


def read_scan(path):
    """The parts of a scan file the peer needs (the benchmark's files only: v ramped along x,
    K_py the line axis, default classification, default initial state)."""
    with open(path, "rb") as f:
        t = tomllib.load(f)
    x, y, sim = t["x"], t["y"], t.get("simulation", {})
    assert x["param"] == "v" and y["param"] == "K_py", "peer scan: x must be v, y K_py"
    assert t.get("sweep", {}).get("axis", "x") == "x"
    assert "params" not in t and "init" not in t and "classify" not in t
    assert t.get("refine", {}).get("tolerance", 0) == 0, "peer scan: no refinement"

    def values(a):
        n = int(a["points"])
        lo, hi = float(a["from"]), float(a["to"])
        return [hi if k + 1 == n else lo + (hi - lo) * k / (n - 1) for k in range(n)]

    return {
        "name": t["name"],
        "preset": t.get("preset", "new"),
        "v": values(x),
        "kpy": values(y),
        "up": t.get("sweep", {}).get("direction", "up") == "up",
        "first_transient": float(sim.get("first_transient", 40.0)),
        "transient": float(sim.get("transient", 10.0)),
        "record": float(sim.get("record", 10.0)),
        "rtol": float(sim.get("rtol", 1e-8)),
        "atol": float(sim.get("atol", 1e-10)),
        "early_stop": float(sim.get("early_stop", 1e-6)),
    }


def run_line(job):
    """One line: returns (line index, [(cell index, class)], nfev, simulated seconds)."""
    spec, j, key = job
    sim = SIMULATORS[key]
    p = model.params(preset=spec["preset"])
    p["K_py1"] = p["K_py2"] = p["K_py3"] = spec["kpy"][j]
    order = list(range(len(spec["v"])))
    if not spec["up"]:
        order.reverse()
    init = model.initial_state()
    x = None
    out = []
    nfev = 0
    simtime = 0.0
    rtol, atol, record = spec["rtol"], spec["atol"], spec["record"]
    for i in order:
        p["v"] = spec["v"][i]
        P = model.to_array(p)
        if x is None:
            x0, tr = init, spec["first_transient"]
        else:
            x0, tr = x, spec["transient"]
        rec = sim(P, x0, tr, record, rtol, atol)
        nfev += rec.nfev
        simtime += tr + record
        c = peer_a.classify(rec)
        if c["kind"] == "unresolved" and not rec.diverged:
            rec = sim(P, rec.final_state, 0.0, record, rtol, atol)
            nfev += rec.nfev
            simtime += record
            c = peer_a.classify(rec)
        c["max_abs_y"] = [float(a) for a in rec.max_abs_y]
        out.append((i, c))
        x = None if rec.diverged else rec.final_state
    return j, out, nfev, simtime


def run_scan(spec, key, processes=2, lines=None):
    """All lines (or the given line indices) over `processes` worker processes (fork: the
    workers inherit the compiled numba functions). Returns ({(line, cell): class}, nfev,
    simulated seconds)."""
    lines = range(len(spec["kpy"])) if lines is None else lines
    jobs = [(spec, j, key) for j in lines]
    ctx = mp.get_context("fork")
    cells = {}
    nfev = 0
    simtime = 0.0
    pool = ctx.Pool(processes)
    try:
        for j, out, n, s in pool.imap_unordered(run_line, jobs, chunksize=1):
            for i, c in out:
                cells[(j, i)] = c
            nfev += n
            simtime += s
        pool.close()  # the workers exit and are waited for (their CPU time is then counted)
        pool.join()
    except BaseException:
        pool.terminate()
        pool.join()
        raise
    return cells, nfev, simtime


if __name__ == "__main__":
    import sys
    import time

    spec = read_scan(sys.argv[1])
    key = sys.argv[2] if len(sys.argv) > 2 else "b"
    nbdop.simulate(model.to_array(model.params(sets=["v=114"])), model.initial_state(), 0.5, 0.5)
    t = time.perf_counter()
    cells, nfev, simtime = run_scan(spec, key, int(os.environ.get("PROCS", "2")))
    print(f"{len(cells)} cells in {time.perf_counter() - t:.2f} s, {nfev / simtime:.0f} RHS/s")
    for (j, i), c in sorted(cells.items()):
        print(j, i, spec["kpy"][j], spec["v"][i], c["kind"], c["n"], " ".join(c["symbols"]))
