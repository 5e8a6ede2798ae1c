"""Peer (b): an all-numba DOP853 (a port of scipy's DOP853: the same coefficients, error
estimate, step-size control and 7th-order dense output) with huntmap's treatment of the flange
switching surfaces compiled in. On every accepted step a cubic Hermite screen of each surface
of the current flange pieces (values and exact slopes at the step's ends) decides whether the
step may cross or graze it (`_suspect`); on such a step the dense output is evaluated and
sampled at NG + 1 points, a sign change is bisected and a small local minimum of the samples
(an excursion across the surface and back between two samples) is minimised by golden section
and bisected if below zero (`_crossing`). The state at the earliest crossing is put exactly on
the surface, the piece flips and the integration restarts from it with the step size it had.
Section events (y_t = 0, ydot_wi = 0) are located on the dense output too. Peer (a) uses the
same compiled crossing search. Results go into the same Recording as peer (a), so the
classification is the same code."""

import numba
import numpy as np
from scipy.integrate._ivp import dop853_coefficients as dc

import model
from simulate import Recording, piece_of

A = np.ascontiguousarray(dc.A)
B = np.ascontiguousarray(dc.B)
C = np.ascontiguousarray(dc.C)
E3 = np.ascontiguousarray(dc.E3)
E5 = np.ascontiguousarray(dc.E5)
D = np.ascontiguousarray(dc.D)
NS = dc.N_STAGES  # 12
NX = dc.N_STAGES_EXTENDED  # 16
CAP = 200000

rhs = model.rhs


@numba.njit(cache=True)
def _step(P, pieces, t, y, f, h, K, ynew, tmp):
    n = 18
    for j in range(n):
        K[0, j] = f[j]
    for s in range(1, NS):
        for j in range(n):
            acc = 0.0
            for q in range(s):
                acc += A[s, q] * K[q, j]
            tmp[j] = y[j] + h * acc
        rhs(tmp, pieces, P, K[s])
    for j in range(n):
        acc = 0.0
        for q in range(NS):
            acc += B[q] * K[q, j]
        ynew[j] = y[j] + h * acc
    rhs(ynew, pieces, P, K[NS])


@numba.njit(cache=True)
def _err(K, h, y, ynew, rtol, atol):
    e5 = 0.0
    e3 = 0.0
    for j in range(18):
        sc = atol + max(abs(y[j]), abs(ynew[j])) * rtol
        a5 = 0.0
        a3 = 0.0
        for q in range(NS + 1):
            a5 += K[q, j] * E5[q]
            a3 += K[q, j] * E3[q]
        e5 += (a5 / sc) ** 2
        e3 += (a3 / sc) ** 2
    if e5 == 0.0 and e3 == 0.0:
        return 0.0
    return abs(h) * e5 / np.sqrt((e5 + 0.01 * e3) * 18)


@numba.njit(cache=True)
def _dense(P, pieces, t_old, h, y_old, y, K, F, tmp):
    for s in range(NS + 1, NX):
        for j in range(18):
            acc = 0.0
            for q in range(s):
                acc += A[s, q] * K[q, j]
            tmp[j] = y_old[j] + h * acc
        rhs(tmp, pieces, P, K[s])
    for j in range(18):
        dy = y[j] - y_old[j]
        F[0, j] = dy
        F[1, j] = h * K[0, j] - dy
        F[2, j] = 2 * dy - h * (K[NS, j] + K[0, j])
        for r in range(4):
            acc = 0.0
            for q in range(NX):
                acc += D[r, q] * K[q, j]
            F[3 + r, j] = h * acc


@numba.njit(cache=True)
def _interp(F, y_old, x, j):
    v = 0.0
    for i in range(7):
        v += F[6 - i, j]
        if i % 2 == 0:
            v *= x
        else:
            v *= 1 - x
    return v + y_old[j]


@numba.njit(cache=True)
def _root(F, y_old, j, off, lo, hi):
    """Root of y_j(x) + off in the fraction interval [lo, hi] (sign change assumed)."""
    glo = _interp(F, y_old, lo, j) + off
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        gm = _interp(F, y_old, mid, j) + off
        if (gm < 0) == (glo < 0):
            lo, glo = mid, gm
        else:
            hi = mid
        if hi - lo < 1e-15:
            break
    return hi


NG = 8  # dense-output samples per step for the switching surfaces
GRAZE_REL = 0.1  # a sampled minimum this small (of the samples' range) is checked for grazing


@numba.njit(cache=True)
def _hermite(g0, g1, d0, d1, x):
    x2 = x * x
    x3 = x2 * x
    return (2 * x3 - 3 * x2 + 1) * g0 + (x3 - 2 * x2 + x) * d0 + (3 * x2 - 2 * x3) * g1 + (x3 - x2) * d1


@numba.njit(cache=True)
def _suspect(g0, g1, d0, d1, atol):
    """Whether the step may cross or graze the surface: the cubic Hermite interpolant of g
    (values and exact slopes d = h dg/dt at both ends, dy_w/dt = ydot_w) comes near zero."""
    if g1 <= 0.0:
        return True
    lo = min(g0, g1)
    hi = max(g0, g1)
    for k in range(1, 16):
        v = _hermite(g0, g1, d0, d1, k / 16.0)
        lo = min(lo, v)
        hi = max(hi, v)
    return lo <= 0.25 * (hi - lo) or lo <= 10.0 * atol


@numba.njit(cache=True)
def _suspects(pieces, eta, h, y_old, y_new, atol, out):
    """The switching surfaces y_wi = side * eta bounding the current flange pieces that a step
    of size h from y_old to y_new may cross or graze (`_suspect`), wheelset by wheelset, side
    +1 before -1: out[k] = (i, side, c, level, g0, g1, d0, d1), with g = c (y_wi - level)
    positive inside the piece, g0 and g1 its values at the step's ends and d0 and d1 its
    slopes there times h. Returns how many."""
    n = 0
    for i in range(3):
        pc = pieces[i]
        for side in (1, -1):
            if pc != 0 and pc != side:
                continue
            c = float(-side if pc == 0 else side)
            level = side * eta
            g0 = c * (y_old[9 + i] - level)
            g1 = c * (y_new[9 + i] - level)
            d0 = c * h * y_old[i]
            d1 = c * h * y_new[i]
            if _suspect(g0, g1, d0, d1, atol):
                out[n, 0] = i
                out[n, 1] = side
                out[n, 2] = c
                out[n, 3] = level
                out[n, 4] = g0
                out[n, 5] = g1
                out[n, 6] = d0
                out[n, 7] = d1
                n += 1
    return n


@numba.njit(cache=True)
def _gval(F, y_old, j, c, level, x):
    return c * (_interp(F, y_old, x, j) - level)


@numba.njit(cache=True)
def _golden(F, y_old, j, c, level, a, b, sign):
    """Minimum of sign * g on [a, b] by golden section: (x, g(x))."""
    r = 0.6180339887498949
    x1 = b - r * (b - a)
    x2 = a + r * (b - a)
    f1 = sign * _gval(F, y_old, j, c, level, x1)
    f2 = sign * _gval(F, y_old, j, c, level, x2)
    for _ in range(80):
        if b - a < 1e-14:
            break
        if f1 < f2:
            b, x2, f2 = x2, x1, f1
            x1 = b - r * (b - a)
            f1 = sign * _gval(F, y_old, j, c, level, x1)
        else:
            a, x1, f1 = x1, x2, f2
            x2 = a + r * (b - a)
            f2 = sign * _gval(F, y_old, j, c, level, x2)
    if f1 < f2:
        return x1, sign * f1
    return x2, sign * f2


@numba.njit(cache=True)
def _bisect(F, y_old, j, c, level, lo, hi):
    """g(lo) > 0 (or lo = 0 on the surface), g(hi) <= 0: the crossing, on its far side."""
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if _gval(F, y_old, j, c, level, mid) > 0.0:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-15:
            break
    return hi


@numba.njit(cache=True)
def _crossing(F, y_old, j, c, level, g0, g1, d0, d1, atol, gs):
    """The earliest fraction of the step at which g = c (y_j - level), positive on the current
    side, becomes <= 0, on the dense output (2.0: none). Sampled at NG + 1 points; a sign change
    is bisected; a small local minimum of the samples (grazing: an excursion across and back
    between two samples) is minimised by golden section and, if below zero, bisected from the
    sample before it. A step that starts on the surface (landed there by the last step) and is
    back across it at the first sample is bisected from the maximum in between."""
    gs[0] = g0
    gs[NG] = g1
    for k in range(1, NG):
        gs[k] = _gval(F, y_old, j, c, level, k / NG)
    landed = g0 == 0.0
    first = -1
    for k in range(1, NG + 1):
        if gs[k] < 0.0 or (k == NG and gs[k] <= 0.0):
            first = k
            break
    best = 2.0
    if first > 0:
        lo = (first - 1) / NG
        if gs[first - 1] > 0.0:
            best = _bisect(F, y_old, j, c, level, lo, first / NG)
        else:
            xm, gm = _golden(F, y_old, j, c, level, lo, first / NG, -1.0)
            best = _bisect(F, y_old, j, c, level, xm if gm > 0.0 else lo, first / NG)
    last = first if first > 0 else NG
    vmin = gs[0]
    vmax = gs[0]
    for k in range(1, last + 1):
        vmin = min(vmin, gs[k])
        vmax = max(vmax, gs[k])
    thr = max(GRAZE_REL * (vmax - vmin), atol)
    for k in range(0, last + 1):
        if best <= max(k - 1, 0) / NG:
            break
        if gs[k] > thr or gs[k] < 0.0:
            continue
        if k == 0:
            if landed or not (gs[0] > 0.0 and gs[1] >= gs[0] and d0 < 0.0):
                continue
            a, b = 0.0, 1.0 / NG
        elif k == NG:
            if not (gs[NG - 1] > 0.0 and gs[NG] <= gs[NG - 1] and d1 > 0.0):
                continue
            a, b = (NG - 1.0) / NG, 1.0
        else:
            if not (gs[k - 1] > 0.0 and gs[k] <= gs[k - 1] and k + 1 <= last
                    and gs[k + 1] >= 0.0 and gs[k] <= gs[k + 1]):
                continue
            a, b = (k - 1.0) / NG, (k + 1.0) / NG
        xm, gm = _golden(F, y_old, j, c, level, a, b, 1.0)
        if gm < 0.0:
            r = _bisect(F, y_old, j, c, level, a, xm)
            if r < best:
                best = r
            break
    return best


@numba.njit(cache=True)
def integrate(P, x0, t0, t1, rtol, atol, rec, derail, h0,
              sig, nsig, imp, nimp, ext, next_, maxy):
    """rec: record sections. sig[k] = (t, dir, x[18]); imp[k] = (t, i, side, v);
    ext[k] = (t, i, y). Returns (x, t, nfev, status, h)."""
    eta = P[model.eta]
    pieces = np.zeros(3, dtype=np.int64)
    for i in range(3):
        yi = x0[9 + i]
        pieces[i] = 1 if yi > eta else (-1 if yi < -eta else 0)
    K = np.empty((NX, 18))
    F = np.empty((7, 18))
    y = x0.copy()
    ynew = np.empty(18)
    tmp = np.empty(18)
    f = np.empty(18)
    fnew = np.empty(18)
    gs = np.empty(NG + 1)
    sus = np.empty((6, 8))
    rhs(y, pieces, P, f)
    nfev = 1
    t = t0
    if h0 <= 0:
        # scipy's select_initial_step
        d0 = 0.0
        d1 = 0.0
        for j in range(18):
            sc = atol + abs(y[j]) * rtol
            d0 += (y[j] / sc) ** 2
            d1 += (f[j] / sc) ** 2
        d0 = np.sqrt(d0 / 18)
        d1 = np.sqrt(d1 / 18)
        hh = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
        hh = min(hh, t1 - t0)
        for j in range(18):
            tmp[j] = y[j] + hh * f[j]
        rhs(tmp, pieces, P, fnew)
        nfev += 1
        d2 = 0.0
        for j in range(18):
            sc = atol + abs(y[j]) * rtol
            d2 += ((fnew[j] - f[j]) / sc) ** 2
        d2 = np.sqrt(d2 / 18) / hh
        if d1 <= 1e-15 and d2 <= 1e-15:
            h1 = max(1e-6, hh * 1e-3)
        else:
            h1 = (0.01 / max(d1, d2)) ** (1 / 8)
        h_abs = min(100 * hh, h1)
    else:
        h_abs = h0
    if rec:
        for i in range(3):
            maxy[i] = max(maxy[i], abs(y[9 + i]))
    while t < t1:
        rejected = False
        while True:
            if h_abs < 1e-14:
                return y, t, nfev, 2, h_abs
            h = h_abs
            tn = t + h
            if tn > t1:
                tn = t1
            h = tn - t
            _step(P, pieces, t, y, f, h, K, ynew, tmp)
            nfev += NS
            en = _err(K, h, y, ynew, rtol, atol)
            if en < 1:
                fac = 10.0 if en == 0 else min(10.0, 0.9 * en ** (-1 / 8))
                if rejected:
                    fac = min(1.0, fac)
                h_next = h * fac
                break
            h_abs = h * max(0.2, 0.9 * en ** (-1 / 8))
            rejected = True
        # switching surfaces of the current pieces (sign changes and grazing excursions)
        xs = 2.0
        wi = -1
        wside = 0
        n = _suspects(pieces, eta, h, y, ynew, atol, sus)
        dense = n > 0
        if dense:
            _dense(P, pieces, t, h, y, ynew, K, F, tmp)
            nfev += 3
        for k in range(n):
            i, side = int(sus[k, 0]), int(sus[k, 1])
            c, level, g0, g1, d0, d1 = sus[k, 2:]
            xr = _crossing(F, y, 9 + i, c, level, g0, g1, d0, d1, atol, gs)
            if xr < xs:
                xs, wi, wside = xr, i, side
        xend = 1.0 if wi < 0 else xs
        if rec:
            # sections on [0, xend]
            for c in range(4):
                j = 15 if c == 0 else c - 1
                a = y[j]
                if wi < 0:
                    b = ynew[j]
                else:
                    if not dense:
                        _dense(P, pieces, t, h, y, ynew, K, F, tmp)
                        nfev += 3
                        dense = True
                    b = _interp(F, y, xend, j)
                if (a < 0 and b >= 0) or (a > 0 and b <= 0):
                    if not dense:
                        _dense(P, pieces, t, h, y, ynew, K, F, tmp)
                        nfev += 3
                        dense = True
                    xr = _root(F, y, j, 0.0, 0.0, xend)
                    te = t + xr * h
                    if c == 0:
                        k = nsig[0]
                        if k < sig.shape[0]:
                            sig[k, 0] = te
                            sig[k, 1] = 1.0 if b > a else -1.0
                            for q in range(18):
                                sig[k, 2 + q] = _interp(F, y, xr, q)
                            nsig[0] = k + 1
                    else:
                        i = c - 1
                        k = next_[0]
                        yv = _interp(F, y, xr, 9 + i)
                        if k < ext.shape[0]:
                            ext[k, 0] = te
                            ext[k, 1] = i
                            ext[k, 2] = yv
                            next_[0] = k + 1
                        maxy[i] = max(maxy[i], abs(yv))
        if wi >= 0:
            t = t + xs * h
            for q in range(18):
                ynew[q] = _interp(F, y, xs, q)
            ynew[9 + wi] = wside * eta
            if pieces[wi] == 0:
                pieces[wi] = wside
                if rec:
                    k = nimp[0]
                    if k < imp.shape[0]:
                        imp[k, 0] = t
                        imp[k, 1] = wi
                        imp[k, 2] = wside
                        imp[k, 3] = ynew[wi]
                        nimp[0] = k + 1
            else:
                pieces[wi] = 0
            y[:] = ynew
            rhs(y, pieces, P, f)
            nfev += 1
            h_abs = max(h_next, 1e-10)
        else:
            t = tn
            y[:] = ynew
            f[:] = K[NS]
            h_abs = h_next
        for i in range(3):
            if abs(y[9 + i]) > derail or not np.isfinite(y[9 + i]):
                return y, t, nfev, 1, h_abs
    return y, t, nfev, 0, h_abs


def simulate(P, x0, transient=40.0, record=20.0, rtol=1e-8, atol=1e-10, derail=0.1):
    rec = Recording()
    sig = np.empty((CAP // 10, 20))
    imp = np.empty((CAP, 4))
    ext = np.empty((CAP, 3))
    nsig = np.zeros(1, np.int64)
    nimp = np.zeros(1, np.int64)
    next_ = np.zeros(1, np.int64)
    maxy = np.zeros(3)
    x = np.array(x0, dtype=float)
    nfev = 0
    h = 0.0
    if transient > 0:
        x, _, n, st, h = integrate(P, x, 0.0, transient, rtol, atol, False, derail, 0.0,
                                   sig, nsig, imp, nimp, ext, next_, maxy)
        nfev += n
        if st:
            rec.diverged = "derailed" if st == 1 else "step size underflow"
            rec.final_state, rec.nfev = x, nfev
            return rec
    x, _, n, st, h = integrate(P, x, transient, transient + record, rtol, atol, True, derail, h,
                               sig, nsig, imp, nimp, ext, next_, maxy)
    nfev += n
    for k in range(nsig[0]):
        (rec.sigma_t if sig[k, 1] > 0 else rec.sigma_t_falling).append((sig[k, 0], sig[k, 2:].copy()))
    for k in range(nimp[0]):
        rec.impacts.append((imp[k, 0], int(imp[k, 1]), "R" if imp[k, 2] > 0 else "L", imp[k, 3]))
    for k in range(next_[0]):
        rec.extrema.append((ext[k, 0], int(ext[k, 1]), ext[k, 2]))
    rec.max_abs_y = maxy
    rec.diverged = None if st == 0 else ("derailed" if st == 1 else "step size underflow")
    rec.final_state, rec.nfev = x, nfev
    return rec
