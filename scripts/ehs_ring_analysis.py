#!/usr/bin/env python3
"""Eigenvalues of the linearised EHS force loop (docs/models.md, "EHS ring").

A numerical Jacobian of the EHS plant's equations (include/ehctl/plant/ehs_plant.hpp,
default parameters of `ehctl params ehs`) with the PID force loop of paper B closed
around it (kp on the pressure-calculated force through the 1 kHz zero-order hold,
approximated by a first-order Padé delay of half a tick). Operating points: piston stuck
at 3000 N (the holds of ehs-square) and sliding at constant speeds through the Stribeck
band (the sine, and the holds whenever the steady compensator kicks the piston).

Prints, per physics variant, the frequency [Hz] and damping ratio of the hydraulic mode.
Independent of the C++ code: the equations are written again here from the header.
Usage: scripts/ehs_ring_analysis.py [--kp 2.5e-4]
"""
import argparse

import numpy as np

A = np.pi / 4 * (0.04**2 - 0.028**2)
BETA, MASS, DEAD = 1.0e9, 8.0, 4.5e-5
V0 = A * 0.25 + DEAD
K_OR = 0.61 * 0.0314159 * 3e-4 * np.sqrt(2 / 870)
PS = 10.5e6
TAU_V = 0.01
C_L = 2e-13
MU = 0.0348
LUGRE_POS = dict(fc=163.152, fs=456.037, vs=0.00756, s0=2e6, s1=1000.0, s2=175.202)


def land_leakage(rc):
    return np.pi * rc**2 * 0.0314159 / (32 * MU)


def g(v, b):
    return b['fc'] + (b['fs'] - b['fc']) * np.exp(-(v / b['vs'])**2)


def derivative(x, u, v_op, variant):
    """x = [y, v, p1, p2, xv, z, xi(PID integral, unused in the Jacobian), d(Padé)]."""
    y, v, p1, p2, xv, z, d = x
    b = LUGRE_POS
    G = land_leakage(variant['rc'])
    kappa = variant['kappa']
    vd = variant['vd']
    # valve (x_v > 0 around the operating point; regularised sqrt not needed away from 0)
    q1 = K_OR * max(xv, 0) * np.sqrt(max(PS - p1, 1e3)) - K_OR * max(-xv, 0) * np.sqrt(max(p1, 1e3))
    q2 = K_OR * max(-xv, 0) * np.sqrt(max(PS - p2, 1e3)) - K_OR * max(xv, 0) * np.sqrt(max(p2, 1e3))
    q1 += G * (PS - p1) - G * p1
    q2 += G * (PS - p2) - G * p2
    leak = C_L * (p1 - p2)
    av = abs(v)
    zdot = v - b['s0'] * av * z / g(v, b) if av > 0 else v
    s1 = b['s1'] * (np.exp(-(v / vd)**2) if vd else 1.0)
    f = (b['s0'] * z + s1 * zdot + b['s2'] * v) * (1 + kappa * abs(p1 - p2))
    spring = 2e5 * y
    acc = (A * (p1 - p2) - f - spring) / MASS
    V1, V2 = V0 + A * y, V0 - A * y
    dp1 = BETA / V1 * (q1 - A * v - leak)
    dp2 = BETA / V2 * (q2 + A * v + leak)
    # PID (proportional part; the integral is slow): u = kp·(F_ref − A(p1 − p2)),
    # delayed by half a tick (Padé: d' = (2/T)(u_cmd − d) − u_cmd' ... first order form)
    return np.array([v, acc, dp1, dp2, 0.0, zdot, 0.0])


def closed_loop_matrix(op, variant, kp, hold_delay=0.5e-3):
    x0 = op
    n = 6
    J = np.zeros((n + 1, n + 1))
    eps = np.array([1e-7, 1e-5, 1e2, 1e2, 1e-6, 1e-9])
    for i in range(n):
        dx = np.zeros(7)
        dx[i] = eps[i]
        J[:n, i] = (derivative(x0 + dx, 0, 0, variant)[:n] - derivative(x0 - dx, 0, 0, variant)[:n]) / (2 * eps[i])
    # spool: xv' = (d − xv)/τ ; delayed command d (Padé 1st order of e^{-sT}):
    # d' = −(2/T)·d + (2/T)·u_c − u_c', u_c = −kp·A·(p1 − p2) (+ constants)
    T = hold_delay
    J[4, :] = 0
    J[4, 4] = -1 / TAU_V
    J[4, 6] = 1 / TAU_V
    # u_c' = −kp·A·(p1' − p2')
    row_uc = np.zeros(7)
    row_uc[2], row_uc[3] = -kp * A, kp * A
    row_ucdot = -kp * A * (J[2, :] - J[3, :])
    J[6, :] = (2 / T) * row_uc - row_ucdot
    J[6, 6] += -2 / T
    return J


def operating_point(v0, force=3000.0):
    """Sliding at v0 (or stuck when v0 = 0) with the spring at `force`."""
    b = LUGRE_POS
    y = force / 2e5
    z = np.sign(v0) * g(v0, b) / b['s0'] if v0 else 0.0
    ff = b['s0'] * z + b['s2'] * v0
    dp = (force + ff) / A
    p1, p2 = PS / 2 + dp / 2, PS / 2 - dp / 2
    xv = (A * v0) / (K_OR * np.sqrt(PS - p1)) if v0 else 0.0
    return np.array([y, v0, p1, p2, xv, z, xv])


def hydraulic_mode(J):
    ev = np.linalg.eigvals(J)
    osc = [e for e in ev if abs(e.imag) > 2 * np.pi * 40]
    e = max(osc, key=lambda e: e.real) if osc else None
    if e is None:
        return float('nan'), float('nan')
    return abs(e.imag) / (2 * np.pi), -e.real / abs(e)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--kp', type=float, default=2.5e-4)
    a = ap.parse_args()
    variants = {
        'old: LuGre, no land leakage': dict(rc=0.0, kappa=0.0, vd=None),
        'LuGre + land leakage (5 um)': dict(rc=5e-6, kappa=0.0, vd=None),
        'seal family + land leakage': dict(rc=5e-6, kappa=3.5e-8, vd=LUGRE_POS['vs']),
    }
    speeds = [0.0, 0.001, 0.003, 0.005, 0.007, 0.01, 0.015, 0.02]
    for kp in (0.0, a.kp):
        print(f"kp = {kp:g} 1/N")
        print("  variant                        " + "".join(f"  v={v*1e3:4.1f}mm/s " for v in speeds))
        for name, var in variants.items():
            cells = []
            for v0 in speeds:
                f, zeta = hydraulic_mode(closed_loop_matrix(operating_point(v0), var, kp))
                cells.append(f"{f:5.0f}Hz {zeta:+.3f}")
            print(f"  {name:30s} " + " ".join(cells))


if __name__ == '__main__':
    main()
