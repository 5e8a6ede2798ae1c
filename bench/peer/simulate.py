"""Peer (a): scipy's DOP853 (scipy.integrate.DOP853, the stepper that
solve_ivp(method="DOP853") drives) with the numba right-hand side, the event loop written out
as solve_ivp's is (after each step, look for crossings on the step's dense output), with the
flange switching handled like huntmap: each switching surface |y_wi| = eta bounds the current
flange piece; a step that crosses it, or grazes it (across and back within the step, which
solve_ivp's sign test at the step's ends would miss), is cut at the crossing (located on the
dense output), the state there is put on the surface, the piece flips and a new stepper starts
from that point with the step size proposed before (so no step integrates across the kink).
The crossing search is the compiled code of peer (b) (nbdop._suspects / nbdop._crossing), so
both peers handle events identically; only the integrator differs (scipy's Python stepper
against the numba port). Poincaré sections: y_t = 0 (rising = sigma_t, falling kept for the
symmetry test) and ydot_wi = 0 (extrema of y_wi, for max |y_wi|), sign changes at the step's
ends located on the dense output. Impacts: y_wi = +eta rising (right, q), y_wi = -eta falling
(left, p).
Classification: a port of crates/scan/src/classify.rs (without the Lyapunov exponent: a
non-periodic, non-stationary record is `unresolved`)."""

import numpy as np
from scipy.integrate import DOP853

import model

DIM, DOF = 18, 9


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


def flip_piece(pieces, i, side, te, x, rec):
    """Wheelset i's flange piece across the surface y_wi = side * eta, met at te in the state
    x: free flight becomes contact on `side` (an impact, recorded into `rec` if given), contact
    becomes free flight."""
    if pieces[i] == 0:
        pieces[i] = side
        if rec is not None:
            rec.impacts.append((te, i, "R" if side > 0 else "L", x[i]))
    else:
        pieces[i] = 0


def integrate(P, x0, t0, t1, rtol, atol, rec=None, derail=0.1, h0=None):
    """Integrates from t0 to t1 across the flange switches; records into `rec` if given.
    Returns (x_end, nfev, diverged_reason, h_next)."""
    import nbdop

    eta = P[model.eta]
    pieces = np.array([piece_of(x0[9 + i], eta) for i in range(3)], dtype=np.int64)
    rhs = model.rhs
    suspects, crossing, root = nbdop._suspects, nbdop._crossing, nbdop._root
    gs = np.empty(nbdop.NG + 1)
    sus = np.empty((6, 8))

    def f(t, x):
        return rhs(x, pieces, P, np.empty(DIM))

    x = np.array(x0, dtype=float)
    nfev = 0
    if rec is not None:
        for i in range(3):
            rec.max_abs_y[i] = max(rec.max_abs_y[i], abs(x[9 + i]))
    solver = DOP853(f, t0, x, t1, rtol=rtol, atol=atol, first_step=h0)
    while True:
        y_old = solver.y.copy()
        t_old = solver.t
        msg = solver.step()
        if solver.status == "failed":
            nfev += solver.nfev
            return solver.y, nfev, "integration failed: " + str(msg), None
        y_new = solver.y
        h = solver.t - t_old
        sol = None
        # the earliest switching-surface crossing in the step
        xs, wi, wside = 2.0, -1, 0
        n = suspects(pieces, eta, h, y_old, y_new, atol, sus)
        if n > 0:
            sol = solver.dense_output()
        for k in range(n):
            i, side = int(sus[k, 0]), int(sus[k, 1])
            c, level, g0, g1, d0, d1 = sus[k, 2:]
            xr = crossing(sol.F, y_old, 9 + i, c, level, g0, g1, d0, d1, atol, gs)
            if xr < xs:
                xs, wi, wside = xr, i, side
        xend = 1.0 if wi < 0 else xs
        x_end = y_new if wi < 0 else None
        if wi >= 0:
            x_end = sol(t_old + xs * h)
        if rec is not None:
            for k, j in enumerate((15, 0, 1, 2)):
                a, b = y_old[j], x_end[j]
                if (a < 0 and b >= 0) or (a > 0 and b <= 0):
                    if sol is None:
                        sol = solver.dense_output()
                    xr = root(sol.F, y_old, j, 0.0, 0.0, xend)
                    te = t_old + xr * h
                    xe = sol(te)
                    if k == 0:
                        (rec.sigma_t if b > a else rec.sigma_t_falling).append((te, xe))
                    else:
                        rec.extrema.append((te, j, xe[9 + j]))
                        rec.max_abs_y[j] = max(rec.max_abs_y[j], abs(xe[9 + j]))
        if np.any(np.abs(x_end[9:12]) > derail) or not np.all(np.isfinite(x_end)):
            nfev += solver.nfev
            return x_end, nfev, "derailed", None
        if wi >= 0:
            te = t_old + xs * h
            x = x_end.copy()
            x[9 + wi] = wside * eta  # on the surface
            flip_piece(pieces, wi, wside, te, x, rec)
            h_next = max(solver.h_abs, 1e-10)
            nfev += solver.nfev
            if te >= t1:
                return x, nfev, None, h_next
            solver = DOP853(f, te, x, t1, rtol=rtol, atol=atol, first_step=min(h_next, t1 - te))
            continue
        if solver.status == "finished":
            nfev += solver.nfev
            return y_new.copy(), nfev, None, solver.h_abs


def transient_then_record(integrate_span, x0, transient, record):
    """Integrates from x0 over the transient (not recorded), then over the record into a new
    Recording, which it returns (with the divergence that stopped either, if one did).
    `integrate_span(x, t0, t1, rec, h0)` integrates from t0 to t1, recording into `rec` if
    given, from the step size h0 (None: its own choice), and returns (x_end, nfev,
    diverged_reason, h_next)."""
    rec = Recording()
    x = np.array(x0, dtype=float)
    nfev = 0
    h = None
    if transient > 0:
        x, n, div, h = integrate_span(x, 0.0, transient, None, None)
        nfev += n
        if div:
            rec.diverged = div
            rec.final_state = x
            rec.nfev = nfev
            return rec
    rec.t0, rec.t1 = transient, transient + record
    x, n, div, h = integrate_span(x, transient, transient + record, rec, h)
    nfev += n
    rec.diverged = div
    rec.final_state = x
    rec.nfev = nfev
    return rec


def simulate(P, x0, transient=40.0, record=20.0, rtol=1e-8, atol=1e-10):
    def span(x, t0, t1, rec, h0):
        return integrate(P, x, t0, t1, rtol, atol, rec, h0=h0)

    return transient_then_record(span, x0, transient, record)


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
