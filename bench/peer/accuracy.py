"""Accuracy at equal tolerances (bench/run.py): the period of the attractor and the leading
wheelset's impact velocities at v = 114 m/s (new wheels, 40 s transient + 20 s record from
y_w1 = 5 mm), from huntmap and the peers at the benchmark's rtol 1e-8 / atol 1e-10, against a
reference from huntmap at rtol 1e-12 / atol 1e-14 (and the all-numba peer at the same tight
tolerances, as a check of the reference).

huntmap ends a step exactly on a flange surface (it redoes the step until its end lies on
|y_wi| = eta) and reads the impact velocity off that step's end; the peers locate the crossing
on the dense output of the step that crossed, put the state there and read the velocity off
the interpolant."""

import json
import subprocess
import time

import model
import simulate as peer

V = 114.0


def huntmap(bin_, rtol, atol):
    out = subprocess.run([bin_, "simulate", "--v", str(V), "--preset", "new", "--json",
                          "--no-lyapunov", "--rtol", str(rtol), "--atol", str(atol)],
                         capture_output=True, text=True, check=True).stdout
    j = json.loads(out)
    w = j["wheelsets"][0]
    return {"period": j["period"], "right": w["impact_velocities_right"],
            "left": w["impact_velocities_left"], "symbols": [x["symbol"] for x in j["wheelsets"]]}


def peer_run(sim, rtol, atol):
    P = model.to_array(model.params(preset="new", sets=[f"v={V}"]))
    rec = sim(P, model.initial_state(), 40.0, 20.0, rtol, atol)
    c = peer.classify(rec)
    n = c["n"]
    k = len(rec.sigma_t)
    ta, tb = rec.sigma_t[k - 1 - n][0], rec.sigma_t[k - 1][0]
    hits = [m for m in rec.impacts if m[1] == 0 and ta <= m[0] < tb]
    right = sorted((m[3] for m in hits if m[2] == "R"), key=abs, reverse=True)
    left = sorted((m[3] for m in hits if m[2] == "L"), key=abs, reverse=True)
    return {"period": c["period"], "right": right, "left": left, "symbols": c["symbols"]}


def errors(r, ref):
    """|period - ref| [s] and the largest |impact velocity - ref| of wheelset 1 [m/s]."""
    assert r["symbols"] == ref["symbols"] and len(r["right"]) == len(ref["right"]) and \
        len(r["left"]) == len(ref["left"]), (r, ref)
    dv = [abs(a - b) for a, b in zip(r["right"] + r["left"], ref["right"] + ref["left"])]
    return abs(r["period"] - ref["period"]), max(dv)


def table(bin_, peers):
    """Rows (side, rtol, atol, result, period error [s], impact-velocity error [m/s], wall
    time [s]); the all-numba peer also at tighter tolerances, to see what it takes to match
    huntmap's accuracy."""
    def timed(fn, *a):
        t = time.perf_counter()
        r = fn(*a)
        return r, time.perf_counter() - t

    ref, tref = timed(huntmap, bin_, 1e-12, 1e-14)
    rows = [("huntmap (reference)", 1e-12, 1e-14, ref, 0.0, 0.0, tref)]
    runs = [("huntmap", lambda r, a: huntmap(bin_, r, a), 1e-8, 1e-10)]
    runs += [(f"peer ({k})", (lambda r, a, s=s: peer_run(s, r, a)), 1e-8, 1e-10)
             for k, s in peers.items()]
    if "b" in peers:
        runs += [("peer (b)", lambda r, a: peer_run(peers["b"], r, a), rt, at)
                 for rt, at in ((1e-9, 1e-11), (1e-10, 1e-12), (1e-12, 1e-14))]
    for name, fn, rtol, atol in runs:
        r, dt = timed(fn, rtol, atol)
        dp, dv = errors(r, ref)
        rows.append((name, rtol, atol, r, dp, dv, dt))
    return ref, rows
