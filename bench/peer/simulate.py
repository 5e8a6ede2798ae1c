"""Peer (a): scipy solve_ivp(method="DOP853") with the numba right-hand side, the flange
switching handled like huntmap (a terminal event on each switching surface |y_wi| = eta that
bounds the current piece; the integration stops there, flips the piece and restarts, so the
integrator never steps across the kink), Poincaré sections by non-terminal events:
y_t = 0 (rising = sigma_t, falling kept for the symmetry test) and ydot_wi = 0 (extrema of
y_wi, for max |y_wi|). Impacts: y_wi = +eta rising (right, q), y_wi = -eta falling (left, p).
Classification: a port of crates/scan/src/classify.rs (without the Lyapunov exponent: a
non-periodic, non-stationary record is `unresolved`)."""

import numpy as np
from scipy.integrate import solve_ivp

import model

DIM, DOF = 18, 9


class Counter:
    def __init__(self):
        self.nfev = 0


def _make_events(eta):
    """events[(i, side, direction)] for the switching surfaces; section events."""
    ev = {}
    for i in range(3):
        for side, off in ((+1, -eta), (-1, +eta)):
            for d in (+1, -1):
                def g(t, x, i=i, off=off):
                    return x[9 + i] + off
                g.terminal = True
                g.direction = d
                ev[(i, side, d)] = g
    def yt(t, x):
        return x[15]
    sec = [yt]
    for i in range(3):
        def e(t, x, i=i):
            return x[i]
        sec.append(e)
    return ev, sec


def piece_of(y, eta):
    return 1 if y > eta else (-1 if y < -eta else 0)


class Recording:
    def __init__(self):
        self.sigma_t = []          # (t, x)
        self.sigma_t_falling = []
        self.impacts = []          # (t, wheelset, side, velocity) side 'L'/'R'
        self.extrema = []          # (t, i, y)
        self.max_abs_y = np.zeros(3)
        self.final_state = None
        self.nfev = 0
        self.diverged = None


def integrate(P, x0, t0, t1, rtol, atol, rec=None, derail=0.1):
    """Integrates from t0 to t1 across the flange switches; records into `rec` if given.
    Returns (x_end, nfev, diverged_reason)."""
    eta = P[model.eta]
    sw, sec = _make_events(eta)
    pieces = np.array([piece_of(x0[9 + i], eta) for i in range(3)], dtype=np.int64)
    out = np.empty(DIM)
    rhs = model.rhs

    def f(t, x):
        return rhs(x, pieces, P, np.empty(DIM))

    x = np.array(x0, dtype=float)
    t = t0
    nfev = 0
    if rec is not None:
        for i in range(3):
            rec.max_abs_y[i] = max(rec.max_abs_y[i], abs(x[9 + i]))
    while t < t1:
        events = []
        for i in range(3):
            pc = pieces[i]
            if pc == 0:
                events.append(sw[(i, +1, +1)])   # y = +eta rising -> right
                events.append(sw[(i, -1, -1)])   # y = -eta falling -> left
            elif pc > 0:
                events.append(sw[(i, +1, -1)])   # back into the dead band
            else:
                events.append(sw[(i, -1, +1)])
        nsw = len(events)
        if rec is not None:
            events = events + sec
        sol = solve_ivp(f, (t, t1), x, method="DOP853", rtol=rtol, atol=atol,
                        events=events, dense_output=False)
        nfev += sol.nfev
        if sol.status == -1:
            return sol.y[:, -1], nfev, "integration failed: " + sol.message
        if np.any(np.abs(sol.y[9:12, :]) > derail) or not np.all(np.isfinite(sol.y)):
            return sol.y[:, -1], nfev, "derailed"
        if rec is not None:
            for k, s in enumerate(sec):
                for te, xe in zip(sol.t_events[nsw + k], sol.y_events[nsw + k]):
                    if k == 0:
                        (rec.sigma_t if xe[6] > 0 else rec.sigma_t_falling).append((te, xe.copy()))
                    else:
                        i = k - 1
                        rec.extrema.append((te, i, xe[9 + i]))
                        rec.max_abs_y[i] = max(rec.max_abs_y[i], abs(xe[9 + i]))
        if sol.status == 1:
            # Terminal: a switching surface. Which one fired first (the last stop).
            te = sol.t[-1]
            x = sol.y[:, -1].copy()
            k = next(k for k in range(nsw) if len(sol.t_events[k]) and sol.t_events[k][0] == te)
            g = events[k]
            i = next(i for i in range(3) for key, fn in sw.items() if fn is g and key[0] == i)
            side, d = next(key[1:] for key, fn in sw.items() if fn is g)
            if pieces[i] == 0:
                pieces[i] = side
                if rec is not None:
                    rec.impacts.append((te, i, "R" if side > 0 else "L", x[i]))
            else:
                pieces[i] = 0
            x[9 + i] = side * eta  # on the surface
            t = te
        else:
            x = sol.y[:, -1].copy()
            t = t1
    return x, nfev, None


def simulate(P, x0, transient=40.0, record=20.0, rtol=1e-8, atol=1e-10):
    rec = Recording()
    x = np.array(x0, dtype=float)
    nfev = 0
    if transient > 0:
        x, n, div = integrate(P, x, 0.0, transient, rtol, atol)
        nfev += n
        if div:
            rec.diverged = div
            rec.final_state = x
            rec.nfev = nfev
            return rec
    rec.t0, rec.t1 = transient, transient + record
    x, n, div = integrate(P, x, transient, transient + record, rtol, atol, rec)
    nfev += n
    rec.diverged = div
    rec.final_state = x
    rec.nfev = nfev
    return rec


# ---- classification: crates/scan/src/classify.rs ----

def scales(points):
    s = np.zeros(DIM)
    for _, x in points:
        s = np.maximum(s, np.abs(x))
    for lo, hi in ((0, DOF), (DOF, DIM)):
        floor = max(1e-12, s[lo:hi].max(initial=0.0)) * 1e-3
        s[lo:hi] = np.maximum(s[lo:hi], floor)
    return s


def distance(a, b, s, sign):
    return float(np.max(np.abs(a - sign * b) / s))


def converging(points, m, s):
    if len(points) < m + 8:
        return False
    d = [distance(points[j + m][1], points[j][1], s, 1.0) for j in range(len(points) - m)]
    q = len(d) // 4
    quarters = [np.mean(d[i * q:(i + 1) * q]) for i in range(4)]
    return all(quarters[i + 1] < quarters[i] for i in range(3)) and quarters[3] < 0.8 * quarters[0]


def detect_period(points, n_max, tol):
    s = scales(points)
    k = len(points)
    found = None
    for n in range(1, n_max + 1):
        pairs = max(n, 3)
        if k < n + pairs:
            continue
        if all(distance(points[j + n][1], points[j][1], s, 1.0) < tol for j in range(k - n - pairs, k - n)):
            found = n
            break
    if found is None:
        return None
    for m in range(1, found):
        if found % m == 0 and converging(points, m, s):
            return m
    return found


def decaying(points):
    a = [abs(x[6]) for _, x in points]
    return len(a) >= 4 and all(a[i + 1] < a[i] for i in range(len(a) - 1)) and a[-1] < 0.9 * a[0]


def growing(rec):
    e = [abs(y) for _, i, y in rec.extrema if i == 0]
    if len(e) < 8:
        return False
    k = len(e) // 4
    return np.mean(e[-k:]) > 1.05 * np.mean(e[:k])


def uniform(sym):
    return {"kind": sym, "n": None, "symbols": [sym] * 3}


def classify(rec, n_max=16, period_tol=1e-4, stationary_amplitude=1e-6):
    if rec.diverged:
        return uniform("diverged")
    amp = rec.max_abs_y.max()
    if amp < stationary_amplitude or (len(rec.sigma_t) < 2 and not rec.impacts):
        if growing(rec):
            return uniform("unresolved")
        return uniform("SHM")
    n = detect_period(rec.sigma_t, n_max, period_tol)
    if n is None:
        if decaying(rec.sigma_t) and not rec.impacts:
            return uniform("SHM")
        return uniform("unresolved")
    k = len(rec.sigma_t)
    ta, tb = rec.sigma_t[k - 1 - n][0], rec.sigma_t[k - 1][0]
    period = rec.sigma_t[k - n:]
    s = scales(rec.sigma_t)
    falling = [p for p in rec.sigma_t_falling if ta <= p[0] < tb]
    symmetric = len(falling) == n and all(
        any(distance(p[1], f[1], s, -1.0) < 10 * period_tol for f in falling) for p in period)
    syms = []
    for i in range(3):
        hits = [m for m in rec.impacts if m[1] == i and ta <= m[0] < tb]
        p = sum(1 for m in hits if m[2] == "L")
        q = sum(1 for m in hits if m[2] == "R")
        syms.append(f"{n}-{p}-{q}")
    return {"kind": "periodic", "n": n, "symbols": syms, "symmetric": symmetric,
            "period": tb - ta}


def ramp(p, values, axis="v", first_transient=40.0, transient=10.0, record=10.0,
         rtol=1e-8, atol=1e-10, x0=None, sim=None):
    """huntmap diagram: the state at the end of each step starts the next."""
    x = model.initial_state() if x0 is None else x0
    out = []
    nfev = 0
    simtime = 0.0
    for k, val in enumerate(values):
        q = dict(p)
        if axis == "K_py":
            q["K_py1"] = q["K_py2"] = q["K_py3"] = val
        else:
            q[axis] = val
        P = model.to_array(q)
        tr = first_transient if k == 0 else transient
        rec = (sim or simulate)(P, x, tr, record, rtol, atol)
        nfev += rec.nfev
        simtime += tr + record
        out.append((val, classify(rec)))
        if rec.diverged:
            x = model.initial_state()
        else:
            x = rec.final_state
    return out, nfev, simtime
