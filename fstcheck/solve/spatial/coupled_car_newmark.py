"""The car with average-acceleration Newmark in the coupled spatial step (``run.integrator =
"newmark"``; the explicit default is :mod:`.coupled_kernel`'s Zhai predictor). SI units.

Newmark (1959), J. Eng. Mech. Div. ASCE 85(EM3), gamma = 1/2, beta = 1/4, on the car's
equations of motion (:mod:`.rigid_track`)

    M q'' + C (q' + q_c') + K (q + q_c) + B_m^T F + B_s^T f_stop(q + q_c) = F_track + E Q

at t_n+1, with qdd = a0 (q - q_n) - a2 qd_n - qdd_n, qd = a1 (q - q_n) - qd_n (a0 = 4/h^2,
a1 = 2/h, a2 = 4/h), Q the contact forces on the wheelset DOFs (y, z, roll, yaw; E places them):

* Maxwell dampers (force state F, dF/dt = k_s (e' - F/c)): the exact exponential of the Zhai path
  for the mean elongation rate over the step, F_n+1 = d F_n + c (1 - d) (e'_n + e'_n+1) / 2,
  d = exp(-h k_s / c), with e'_n+1 = b qd_n+1 implicit: F_n+1 = F0 + kappa b q_n+1,
  kappa = a1 c (1 - d) / 2 - exact within the rule, the stiffness kappa b^T b joins K_eff.
* Bump stops (piecewise linear with free play): exact on their branch - the branch (below,
  free, beyond) of each stop enters K_eff (k b^T b when engaged) and the right-hand side; after
  the contact solve the branches at q_n+1 are checked, and on a change the step's car is solved
  again with the new branches (K_eff refactored) from the converged contact forces, up to
  MAX_BRANCH_PASSES times; a stop that still switches (sitting on its kink, where its force is
  continuous) keeps the last pass and is counted (``stop_branch_steps``).
* Held DOFs (wheelset pitch): prescribed q_n+1 = q_n + h qd_n (rows and columns of K_eff unit).

So q_n+1 = q* + K_eff^-1 E Q, q* = K_eff^-1 r (r without contact): the wheelsets' DOFs move by
A_car Q, A_car = E^T K_eff^-1 E, which joins the track's flexibility in the contact solve
(:mod:`.coupled_car_contact`). The step loop is :func:`run_steps`; :func:`car_newmark_arrays`
builds its arrays.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from fstcheck.solve.spatial.coupled_car_contact import car_contact_solve
from fstcheck.solve.spatial.coupled_contact import excitation_under_wheels, update_wheels
from fstcheck.solve.spatial.coupled_kernel import (FAIL_LEFT_TRACK, FAIL_NONFINITE, _finite,
                                                   contact_flexibility, locate_wheels,
                                                   shift_window, track_correct, track_predictor,
                                                   vehicle_acceleration)
from fstcheck.solve.spatial.coupled_record import record
from fstcheck.solve.spatial.rigid_kernel import _row, add_wheelset_forces

#: passes of one step's car with the bump stops' branches of the last pass
MAX_BRANCH_PASSES = 4


class CarNewmark(NamedTuple):
    """Constants, state and scratch of the Newmark car. Constants: ``mass`` (n_v,), ``K_base``
    = K + a1 C + a0 M + sum kappa b^T b (n_v, n_v), Maxwell ``decay`` d and ``half_c`` =
    c (1 - d) / 2 (N s/m), ``wdofs`` (4 n_w,) the wheelset DOFs (y, z, roll, yaw) of Q, ``held``.
    State: ``branch`` (n_stops,) -1 below, 0 free, 1 beyond; ``K_cur`` K_eff with the stops of
    ``branch``, ``K_inv`` the inverse of K_cur with the held rows and columns unit; ``Ac``
    (4 n_w, 4 n_w) the car's flexibility at Q; ``x`` (8 n_w,) the contact unknowns (f, Q);
    ``count`` (1,) steps whose stops kept switching. The rest is scratch."""

    mass: np.ndarray
    K_base: np.ndarray
    decay: np.ndarray
    half_c: np.ndarray
    wdofs: np.ndarray
    held: np.ndarray
    branch: np.ndarray
    K_cur: np.ndarray
    K_inv: np.ndarray
    Ac: np.ndarray
    x: np.ndarray
    count: np.ndarray
    q_n: np.ndarray
    qd_n: np.ndarray
    q_star: np.ndarray
    q_try: np.ndarray
    qd_try: np.ndarray
    rhs: np.ndarray
    F0: np.ndarray
    Qg: np.ndarray
    rec: np.ndarray
    phi: np.ndarray
    phi_p: np.ndarray
    res: np.ndarray
    dx: np.ndarray
    best: np.ndarray
    D: np.ndarray
    J: np.ndarray
    piv: np.ndarray


def car_newmark_arrays(vehicle, h: float) -> CarNewmark:
    """The Newmark car's arrays for ``vehicle`` (:class:`.rigid_track.RigidTrackSystem`) at time
    step h (s); the stops free, x zero (:func:`start` sets them from the initial state)."""
    a0, a1 = 4.0 / h ** 2, 2.0 / h
    c, ks = np.asarray(vehicle.maxwell_damping, float), np.asarray(vehicle.maxwell_series_stiffness, float)
    decay = np.exp(-h * ks / c)
    half_c = 0.5 * c * (1.0 - decay)
    B = np.asarray(vehicle.maxwell_rows, float).reshape(-1, vehicle.n_dofs)
    K_base = (vehicle.K + a1 * vehicle.C + a0 * np.diag(vehicle.mass)
              + B.T @ ((a1 * half_c)[:, None] * B))
    dofs = vehicle.wheelset_dofs
    n_v, n_w, n_s = vehicle.n_dofs, dofs.shape[0], vehicle.stop_rows.shape[0]
    n_f = 4 * n_w
    z = np.zeros
    return CarNewmark(
        mass=np.asarray(vehicle.mass, float), K_base=np.ascontiguousarray(K_base), decay=decay,
        half_c=half_c, wdofs=dofs[:, [0, 1, 2, 4]].ravel().astype(np.int64),
        held=dofs[:, 3].astype(np.int64), branch=z(n_s, np.int64), K_cur=z((n_v, n_v)),
        K_inv=z((n_v, n_v)), Ac=z((n_f, n_f)), x=z(2 * n_f), count=z(1, np.int64), q_n=z(n_v),
        qd_n=z(n_v), q_star=z(n_v), q_try=z(n_v), qd_try=z(n_v), rhs=z(n_v), F0=z(B.shape[0]),
        Qg=z(n_v), rec=z((n_w, 2, 4)), phi=z(2 * n_f), phi_p=z(2 * n_f), res=z(2 * n_f),
        dx=z(2 * n_f), best=z(2 * n_f), D=z((2 * n_f, 8)), J=z((2 * n_f, 2 * n_f)),
        piv=z(2 * n_f, np.int64))


@njit(cache=True)
def stop_branch(V, q, n, j):
    """Branch of stop j at car state q, step n: 1 beyond its free play, -1 below it (two-sided
    stops only), else 0 (:func:`fstcheck.vehicle.spatial_forces.stop_forces`)."""
    B_s, gap, ref_s, one_sided, q_c = V[4], V[6], V[7], V[8], V[10]
    rel = -ref_s[j]
    qc = _row(q_c, n)
    for i in range(q.shape[0]):
        rel += B_s[j, i] * (q[i] + qc[i])
    if rel > gap[j]:
        return 1
    if rel < -gap[j] and not one_sided[j]:
        return -1
    return 0


@njit(cache=True)
def refactor(V, cn):
    """K_cur = K_base + k b^T b of the engaged stops, K_inv its inverse with the held DOFs'
    rows and columns unit, Ac = K_inv at the wheelset DOFs of Q."""
    B_s, k_s = V[4], V[5]
    cn.K_cur[:, :] = cn.K_base
    for j in range(B_s.shape[0]):
        if cn.branch[j] != 0:
            cn.K_cur[:, :] += k_s[j] * np.outer(B_s[j], B_s[j])
    K = cn.K_cur.copy()
    for d in cn.held:
        K[d, :] = 0.0
        K[:, d] = 0.0
        K[d, d] = 1.0
    cn.K_inv[:, :] = np.linalg.inv(K)
    for c in range(cn.wdofs.shape[0]):
        for k in range(cn.wdofs.shape[0]):
            cn.Ac[c, k] = cn.K_inv[cn.wdofs[c], cn.wdofs[k]]


@njit(cache=True)
def car_predict(V, cn, st, n, h):
    """q* = K_inv r: the Newmark right-hand side at t_n+1 without contact forces (module
    docstring), the Maxwell forces' constant part F0 and the stops of cn.branch; held DOFs
    prescribed."""
    (inv_mass, K, Cv, B_m, B_s, k_s, gap, ref_s, one_sided, load, q_c, qd_c, dofs, held) = V
    a0, a1, a2 = 4.0 / (h * h), 2.0 / h, 4.0 / h
    q, qd, qdd, r = st.q, st.qd, st.qdd, cn.rhs
    qc, qdc0, qdc1, load1 = _row(q_c, n + 1), _row(qd_c, n), _row(qd_c, n + 1), _row(load, n + 1)
    for i in range(q.shape[0]):
        cn.q_n[i] = q[i]
        cn.qd_n[i] = qd[i]
        s = load1[i] + cn.mass[i] * (a0 * q[i] + a2 * qd[i] + qdd[i])
        for k in range(q.shape[0]):
            s += Cv[i, k] * (a1 * q[k] + qd[k] - qdc1[k]) - K[i, k] * qc[k]
        r[i] = s
    for j in range(B_m.shape[0]):
        e_n = 0.0
        e_c = 0.0
        for i in range(q.shape[0]):
            e_n += B_m[j, i] * (qd[i] + qdc0[i])
            e_c += B_m[j, i] * (qdc1[i] - a1 * q[i] - qd[i])
        cn.F0[j] = cn.decay[j] * st.F[j] + cn.half_c[j] * (e_n + e_c)
        for i in range(q.shape[0]):
            r[i] -= cn.F0[j] * B_m[j, i]
    for j in range(B_s.shape[0]):
        if cn.branch[j] != 0:
            f = -ref_s[j] - cn.branch[j] * gap[j]
            for i in range(q.shape[0]):
                f += B_s[j, i] * qc[i]
            for i in range(q.shape[0]):
                r[i] -= k_s[j] * f * B_s[j, i]
    for d in held:
        cn.q_try[d] = q[d] + h * qd[d]
    for d in held:
        for i in range(q.shape[0]):
            r[i] -= cn.K_cur[i, d] * cn.q_try[d]
    for d in held:
        r[d] = cn.q_try[d]
    for i in range(q.shape[0]):
        s = 0.0
        for k in range(q.shape[0]):
            s += cn.K_inv[i, k] * r[k]
        cn.q_star[i] = s
        cn.q_try[i] = s
        cn.qd_try[i] = a1 * (s - q[i]) - qd[i]


@njit(cache=True)
def car_correct(n, V, cn, st, wk, h):
    """q = q* + K_inv E Q, qd by Newmark's rule, F = F0 + kappa b q, and qdd at t_n+1 from the
    equations of motion (:func:`.coupled_kernel.vehicle_acceleration`; equal to Newmark's
    a0 (q - q_n) - a2 qd_n - qdd_n, whose recursion would accumulate the rounding of q times
    4/h^2 from step to step), into st."""
    B_m = V[3]
    a1 = 2.0 / h
    n_f = cn.wdofs.shape[0]
    q, qd = st.q, st.qd
    for i in range(q.shape[0]):
        s = cn.q_star[i]
        for k in range(n_f):
            s += cn.K_inv[i, cn.wdofs[k]] * cn.x[n_f + k]
        qd[i] = a1 * (s - cn.q_n[i]) - cn.qd_n[i]
        q[i] = s
    for j in range(B_m.shape[0]):
        e = 0.0
        for i in range(q.shape[0]):
            e += B_m[j, i] * q[i]
        st.F[j] = cn.F0[j] + a1 * cn.half_c[j] * e
    vehicle_acceleration(V, q, qd, st.F, n + 1, st, wk, st.qdd)


@njit(cache=True)
def car_step(n, V, C, cn, st, wk, h):
    """The car and the contact forces at t_n+1 (the track's predictor and flexibility done):
    predictor, contact solve, the stops' branches at q_n+1 (a new pass on a change), corrector.
    Returns a status (0 or the contact solve's)."""
    n_v = st.q.shape[0]
    for p in range(MAX_BRANCH_PASSES):
        car_predict(V, cn, st, n, h)
        status = car_contact_solve(n + 1, V, C, cn, st, wk, h)
        for i in range(n_v):  # the car's last iterate, for the failure message's wheelset
            wk.q_new[i] = cn.q_try[i]
        if status != 0:
            return status
        for i in range(n_v):  # q_n+1 of this pass into q_try, for the stops' branches
            s = cn.q_star[i]
            for k in range(cn.wdofs.shape[0]):
                s += cn.K_inv[i, cn.wdofs[k]] * cn.x[cn.wdofs.shape[0] + k]
            cn.q_try[i] = s
        changed = False
        for j in range(cn.branch.shape[0]):
            b = stop_branch(V, cn.q_try, n + 1, j)
            if b != cn.branch[j]:
                changed = True
                cn.branch[j] = b
        if not changed:
            break
        if p == MAX_BRANCH_PASSES - 1:
            cn.count[0] += 1
            break
        refactor(V, cn)
    car_correct(n, V, cn, st, wk, h)
    return 0


@njit(cache=True)
def start(V, cn, st):
    """The Newmark car at the initial state (after :func:`.coupled_kernel.start`): the stops'
    branches, K_inv, and x = (st.f, the generalised contact forces of st.wheels)."""
    for j in range(cn.branch.shape[0]):
        cn.branch[j] = stop_branch(V, st.q, 0, j)
    refactor(V, cn)
    n_f = cn.wdofs.shape[0]
    dofs = V[12]
    cn.Qg[:] = 0.0
    for w in range(dofs.shape[0]):
        add_wheelset_forces(st.wheels[w], w, dofs, cn.Qg, cn.rec)
    for i in range(n_f):
        cn.x[i] = st.f[i]
        cn.x[n_f + i] = cn.Qg[cn.wdofs[i]]


@njit(cache=True)
def run_steps(step0, step1, h, x_start, T, V, C, st, wk, R, cn):
    """Steps step0 ... step1 - 1 of the coupled scheme (:mod:`.coupled_kernel`) with the car by
    Newmark: window shift, track predictor, wheel location and flexibility, :func:`car_step`,
    track corrector, records every R.every steps. Sets st.status as the Zhai loop does."""
    for n in range(step0, step1):
        n1 = n + 1
        x_car = x_start + C.speed * n1 * h
        if not shift_window(T, st, wk, x_car - C.speed * h, h):
            st.status[0] = FAIL_LEFT_TRACK
            st.status[1] = n1
            return
        track_predictor(T, st, wk, h)
        if not locate_wheels(T, st, wk, x_car):
            st.status[0] = FAIL_LEFT_TRACK
            st.status[1] = n1
            return
        contact_flexibility(st, wk)
        excitation_under_wheels(T, C, wk, x_car)
        status = car_step(n, V, C, cn, st, wk, h)
        if status != 0:
            st.status[0] = status
            st.status[1] = n1
            return
        track_correct(st, wk, h)
        update_wheels(V, C, st, wk, st.q)
        if not _finite(st) or not math.isfinite(st.qd[0]):
            st.status[0] = FAIL_NONFINITE
            st.status[1] = n1
            return
        if n1 % R.every == 0:
            record(T, st, wk, R, n1 // R.every, x_car)
    st.status[0] = 0
    st.status[1] = step1
