"""The huntmap bogie (crates/model/src/{contact,bogie}.rs) re-written in numpy + numba for the
peer benchmark: the same equations, frame and signs (x forward, y left, z up; the derived signs
of the wheelset-yaw contact moments and of the frame's primary roll moment), state order
Eq.(13): 9 velocities then 9 displacements. The flange piece of wheelset i is pieces[i]:
-1 left (y < -eta), 0 dead band, +1 right (y > eta), each piece extended past its boundary."""

import math

import numba
import numpy as np

# Criterion parameters (crates/model/src/params.rs), in a fixed order.
DEFAULTS = {
    "m_t": 24373.0, "m_w": 3239.0, "I_tx": 7475.0, "I_tz": 52561.0, "I_wy": 4051.0,
    "I_wz": 2450.0, "K_px": 4.113e7, "K_py1": 5.2e6, "K_py2": 5.2e6, "K_py3": 5.2e6,
    "K_pz": 2.1e6, "C_px": 0.0, "C_py": 0.0, "C_pz": 5.0e4, "K_sx": 1.2336e5, "K_sy": 5.36e5,
    "K_sz": 2.326e6, "C_sx": 0.0, "C_sy": 9.0e4, "C_sz": 9.0e4, "b1": 1.025, "b2": 1.025,
    "l1": 2.15, "h1": 0.032, "h2": 0.478, "r0": 0.625, "eta": 0.0091, "b": 0.7465, "mu": 0.15,
    "K_r": 146.0e6, "lambda": 0.056, "W": 2.06e5, "f11": 1.64e7, "f22": 1.54e7, "f23": 5.0e4,
    "f33": 1.4e2, "delta0": 0.05, "eps0": 0.0, "sigma": 0.05, "d_e": 0.0, "v": 100.0,
}
NAMES = list(DEFAULTS)
IX = {n: i for i, n in enumerate(NAMES)}


def params(preset="new", file=None, sets=()):
    """Parameters as huntmap builds them: preset, then a TOML file, then NAME=VALUE sets."""
    p = dict(DEFAULTS)
    table = {}
    if file:
        import tomllib  # Python >= 3.11

        with open(file, "rb") as f:
            table = tomllib.load(f)
        preset = table.pop("preset", preset)
    if preset == "worn":
        p["lambda"] = 0.15
    items = sorted(table.items(), key=lambda kv: kv[0] != "K_py")
    items += [(k, float(v)) for k, v in (s.split("=") for s in sets)]
    for k, v in items:
        if k == "K_py":
            p["K_py1"] = p["K_py2"] = p["K_py3"] = float(v)
        elif k in p:
            p[k] = float(v)
        else:
            raise KeyError(k)
    return p


def to_array(p):
    return np.array([p[n] for n in NAMES], dtype=np.float64)


(m_t, m_w, I_tx, I_tz, I_wy, I_wz, K_px, K_py1, K_py2, K_py3, K_pz, C_px, C_py, C_pz, K_sx,
 K_sy, K_sz, C_sx, C_sy, C_sz, b1, b2, l1, h1, h2, r0, eta, b, mu, K_r, lam, W, f11, f22, f23,
 f33, delta0, eps0, sigma, d_e, V) = range(len(NAMES))


@numba.njit(cache=True, fastmath=False)
def _wheel(P, s, y, ydot, psi, psidot, phi, phidot):
    """Eqs.(1)-(8) for wheel s (+1 left, -1 right): (F_x, F_y, M_z, N_y) in track axes."""
    v = P[V]
    omega = v / P[r0]
    r = y * (s * P[lam]) + P[r0]
    delta = y * (s * P[eps0] / P[b]) + P[delta0]
    xi_x = y * (-s * P[lam] / P[r0]) + (psi * ydot + r * psi * phidot - psidot * (s * P[b])) / v
    cd = math.cos(delta)
    sd = math.sin(delta)
    xi_y = (psi * (-v) + ydot + r * phidot) / (cd * v)
    xi_sp = ((psi * phidot - omega) * s * sd + psidot * cd) / v
    fx = -P[f11] * xi_x
    fy = -P[f22] * xi_y - xi_sp * P[f23]
    mz = xi_y * P[f23] - xi_sp * P[f33]
    gamma = delta + phi * s
    nz = 0.5 * P[W]
    cg = math.cos(gamma)
    n = nz / cg
    ny = math.tan(gamma) * (-s * nz)
    beta = math.sqrt(fx * fx + fy * fy) / (n * P[mu])
    if beta <= 3.0:
        e = beta * beta * (1.0 / 27.0) - beta * (1.0 / 3.0) + 1.0
    else:
        e = 1.0 / beta
    fx *= e
    fy *= e
    mz *= e
    cp = math.cos(psi)
    sp = math.sin(psi)
    return cp * fx - cg * sp * fy, sp * fx + cg * cp * fy, cg * mz, ny


@numba.njit(cache=True, fastmath=False)
def rhs(x, pieces, P, out):
    """Eq.(10) on the flange pieces `pieces` (int64[3])."""
    yt, pst, pht = x[15], x[16], x[17]
    vyt, vpst, vpht = x[6], x[7], x[8]
    sfx = sfy = sfz = yawfy = 0.0
    k = P[sigma] / P[b]
    omega = P[V] / P[r0]
    for i in range(3):
        y = x[9 + i]
        ydot = x[i]
        psi = x[12 + i]
        psidot = x[3 + i]
        phi_w = y * k
        phidot_w = ydot * k
        lfx, lfy, lmz, lny = _wheel(P, 1.0, y, ydot, psi, psidot, phi_w, phidot_w)
        rfx, rfy, rmz, rny = _wheel(P, -1.0, y, ydot, psi, psidot, phi_w, phidot_w)
        if i == 0:
            xi = P[l1] - P[d_e]
            kpy = P[K_py1]
        elif i == 1:
            xi = -P[d_e]
            kpy = P[K_py2]
        else:
            xi = -(P[l1] + P[d_e])
            kpy = P[K_py3]
        pfx = (psi - pst) * (2.0 * P[K_px] * P[b1]) + (psidot - vpst) * (2.0 * P[C_px] * P[b1])
        dy = y - yt - pst * xi - pht * P[h1]
        dyd = ydot - vyt - vpst * xi - vpht * P[h1]
        pfy = dy * (2.0 * kpy) + dyd * (2.0 * P[C_py])
        pfz = (phi_w - pht) * (2.0 * P[K_pz] * P[b1]) + (phidot_w - vpht) * (2.0 * P[C_pz] * P[b1])
        pc = pieces[i]
        if pc > 0:
            ft = (y - P[eta]) * P[K_r]
        elif pc < 0:
            ft = (y + P[eta]) * P[K_r]
        else:
            ft = 0.0
        lat = -pfy + lfy + rfy + lny + rny - ft
        contact = -((lfx - rfx) * P[b] + psi * (lfy + lny - rfy - rny) * P[b])
        yaw = -pfx * P[b1] + contact + lmz + rmz - phidot_w * (P[I_wy] * omega)
        out[i] = lat / P[m_w]
        out[3 + i] = yaw / P[I_wz]
        out[9 + i] = ydot
        out[12 + i] = psidot
        sfx += pfx
        sfy += pfy
        sfz += pfz
        yawfy += pfy * xi
    s_fx = pst * (2.0 * P[K_sx] * P[b2]) + vpst * (2.0 * P[C_sx] * P[b2])
    s_fy = (yt - pht * P[h2] - pst * P[d_e]) * (2.0 * P[K_sy]) + (vyt - vpht * P[h2] - vpst * P[d_e]) * (2.0 * P[C_sy])
    s_fz = pht * (2.0 * P[K_sz] * P[b2]) + vpht * (2.0 * P[C_sz] * P[b2])
    out[6] = (-s_fy + sfy) / P[m_t]
    out[7] = (-s_fx * P[b2] + s_fy * P[d_e] + sfx * P[b1] + yawfy) / P[I_tz]
    out[8] = (sfz * P[b1] + sfy * P[h1] - s_fz * P[b2] + s_fy * P[h2]) / P[I_tx]
    out[15] = vyt
    out[16] = vpst
    out[17] = vpht
    return out


def initial_state(yw1=0.005):
    x = np.zeros(18)
    x[9] = yw1
    return x
