"""Peer (b): an all-numba DOP853 (a port of scipy's DOP853: the same coefficients, error
estimate, step-size control and 7th-order dense output) with the event handling of peer (a)
compiled in: on a step whose end points straddle a switching surface of the current flange
piece, the crossing is located on the dense output (bisection to 1e-14 s), the state there is
put exactly on the surface, the piece flips and the integration restarts from it with the step
size it had. Section events (y_t = 0, ydot_wi = 0) are located on the dense output too.
Results go into the same Recording as peer (a), so the classification is the same code."""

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
        # switching surfaces of the current pieces
        xs = 2.0
        wi = -1
        wside = 0
        dense = False
        for i in range(3):
            a = y[9 + i]
            b = ynew[9 + i]
            for side in (1, -1):
                g0 = a - side * eta
                g1 = b - side * eta
                pc = pieces[i]
                hit = False
                if pc == 0:
                    hit = (side == 1 and g0 < 0 and g1 >= 0) or (side == -1 and g0 > 0 and g1 <= 0)
                elif pc == side:
                    hit = (side == 1 and g0 > 0 and g1 <= 0) or (side == -1 and g0 < 0 and g1 >= 0)
                if hit:
                    if not dense:
                        _dense(P, pieces, t, h, y, ynew, K, F, tmp)
                        nfev += 3
                        dense = True
                    xr = _root(F, y, 9 + i, -side * eta, 0.0, 1.0)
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
