"""Peer (a0): what a scipy user writes first: solve_ivp(method="DOP853") with the numba
right-hand side and event functions (the previous peer (a) of this benchmark). The flange
switching: a terminal event on each switching surface y_wi = +-eta that bounds the current
flange piece; the integration stops there, flips the piece and restarts solve_ivp from the
located point (so no step crosses the kink). Poincare sections by non-terminal events: y_t = 0
and ydot_wi = 0. solve_ivp looks for events only by the sign of each event function at the ends
of a step, so an excursion across a flange surface and back within one step (grazing) is not
seen, and the step integrates it on the wrong flange piece; the harness runs this peer only on
the cases where its classes equal huntmap's (the single simulations and the ramp), and
peer (a) (simulate.py) is the scipy peer with the grazing check. Recording and classification:
simulate.py."""

import numpy as np
from scipy.integrate import solve_ivp

import model
from simulate import flip_piece, piece_of, transient_then_record

DIM, DOF = 18, 9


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
            flip_piece(pieces, i, side, te, x, rec)
            x[9 + i] = side * eta  # on the surface
            t = te
        else:
            x = sol.y[:, -1].copy()
            t = t1
    return x, nfev, None


def simulate(P, x0, transient=40.0, record=20.0, rtol=1e-8, atol=1e-10):
    def span(x, t0, t1, rec, h0):
        # solve_ivp chooses its own first step each time: no step size in or out.
        return (*integrate(P, x, t0, t1, rtol, atol, rec), None)

    return transient_then_record(span, x0, transient, record)
