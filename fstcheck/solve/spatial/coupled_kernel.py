"""Compiled time steps of the coupled spatial vehicle-track solver (scheme: :mod:`.coupled`).

One step t_n -> t_n+1 (:func:`run_steps`): Zhai's explicit predictor of the car (Zhai 1996,
IJNME 39:4199, eq. (1), as :mod:`.rigid_kernel`); the average-acceleration Newmark predictor of
the track without contact forces (Newmark 1959), u* = K_eff^-1 (M y1 + C (2/h u + v)); the
rail-head flexibility A = G^T K_eff^-1 G of the 2 forces (lateral, vertical) of every wheel
from cached columns K_eff^-1 e_d of the rail DOFs under each wheel; the contact forces
f = Phi(r* + A f) by Newton iteration with a finite-difference Jacobian per wheelset; the track
corrector u = u* + K_eff^-1 G f and the car's accelerations from its equations of motion.

Unknown order: force i = 2 j + d of wheel j = 2 w + k (wheelset w, k 0 left / 1 right), d 0
lateral (N, right +), 1 vertical (N, down +): the force of the wheel ON the rail head. A
wheelset's block 4 w ... 4 w + 3 is (y_left, z_left, y_right, z_right). Rail node DOFs in the
order (w, theta, v, psi, phi) (:mod:`fstcheck.track.spatial_assemble`). All SI.
"""
from __future__ import annotations

import math

from numba import njit

from fstcheck.solve.spatial.coupled_band import column_solve, newmark_rhs, solve_split
from fstcheck.solve.spatial.coupled_contact import (FAIL_NEWTON, contact_solve,
                                                    excitation_under_wheels, update_wheels,
                                                    wheelset_phi)
from fstcheck.solve.spatial.coupled_record import record
from fstcheck.solve.spatial.rigid_kernel import _row, _suspension, add_wheelset_forces
from fstcheck.solve.time.track_steps import _add_rear_load, _shape, shift_cells

#: failure codes (0 ok; 1 outside the table and 2 not Hertzian as the contact layer; FAIL_NEWTON 4)
FAIL_NONFINITE, FAIL_LEFT_TRACK = 3, 5
__all__ = ["FAIL_NONFINITE", "FAIL_NEWTON", "FAIL_LEFT_TRACK", "run_steps", "start",
           "wheelset_phi", "update_wheels", "excitation_under_wheels", "head_weights"]


@njit(cache=True)
def head_weights(rail_x, e, x, height, offset, N, g):
    """Load weights g (2, 10) of a unit lateral (row 0) and vertical (row 1) force on the rail
    head at x (m) in element e, ``height`` above the shear centre and ``offset`` beside it (m):
    Hermite weights on (v, psi) and (w, theta), linear on phi with the torques F_y h and F_z e
    (:func:`fstcheck.track.spatial_elements.head_load`); g^T u is the head displacement."""
    le = rail_x[e + 1] - rail_x[e]
    xi = (x - rail_x[e]) / le
    _shape(xi, le, N)
    for m in range(10):
        g[0, m] = 0.0
        g[1, m] = 0.0
    for node in range(2):
        b = 5 * node
        g[1, b] = N[2 * node]
        g[1, b + 1] = N[2 * node + 1]
        g[0, b + 2] = N[2 * node]
        g[0, b + 3] = N[2 * node + 1]
        lin = 1.0 - xi if node == 0 else xi
        g[0, b + 4] = lin * height
        g[1, b + 4] = lin * offset


@njit(cache=True)
def _column(L, inv_d, d, flex, lo, hi, c):
    """flex[c] = K_eff^-1 e_d over its support [lo[c], hi[c]) (:func:`column_solve`)."""
    col = flex[c]
    for i in range(lo[c], hi[c]):
        col[i] = 0.0
    lo[c], hi[c] = column_solve(L, inv_d, d, col)


@njit(cache=True)
def _copy_column(flex, lo, hi, src, dst):
    """flex[dst] = flex[src] (supports only)."""
    for i in range(lo[dst], hi[dst]):
        flex[dst, i] = 0.0
    for i in range(lo[src], hi[src]):
        flex[dst, i] = flex[src, i]
    lo[dst] = lo[src]
    hi[dst] = hi[src]


@njit(cache=True)
def locate_wheels(T, st, wk, x_car):
    """Element, head weights, DOFs and cached flexibility columns of every wheel at car position
    x_car (m, model x; the window's x is model x - st.origin); returns False when a wheel is off
    the track model."""
    rail_x, rail_idx, height, wheel_x = T.rail_x, T.rail_idx, T.head_height, T.wheelset_x
    elem, flex_elem, flex, lo, hi = st.elem, st.flex_elem, st.flex, st.flex_lo, st.flex_hi
    g, gd, N = wk.g, wk.gd, wk.N
    nr = rail_x.shape[0]
    for j in range(elem.shape[0]):
        x = x_car - st.origin[0] + wheel_x[j // 2]
        if x < rail_x[0] or x > rail_x[nr - 1]:
            return False
        e = max(elem[j], 0)
        while e < nr - 2 and rail_x[e + 1] <= x:
            e += 1
        while e > 0 and rail_x[e] > x:
            e -= 1
        elem[j] = e
        head_weights(rail_x, e, x, height, st.offset[j], N, g[j])
        side = j % 2
        for m in range(10):
            gd[j, m] = rail_idx[side, e + m // 5, m % 5]
        if flex_elem[j] == e:
            continue
        m0 = 0
        if flex_elem[j] == e - 1:
            for m in range(5):
                _copy_column(flex, lo, hi, 10 * j + m + 5, 10 * j + m)
            m0 = 5
        for m in range(m0, 10):
            _column(T.L, T.inv_d, gd[j, m], flex, lo, hi, 10 * j + m)
        flex_elem[j] = e
    return True


@njit(cache=True)
def contact_flexibility(st, wk):
    """A (16, 16) = G^T K_eff^-1 G, and per force the head displacement of the predictor
    r* = g^T u*, of the last state g^T u_n and its velocity g^T v_n (g at the new position)."""
    u, v, flex = st.u, st.v, st.flex
    g, gd, us, A, r_star, r_n, rd_n = wk.g, wk.gd, wk.us, wk.A, wk.r_star, wk.r_n, wk.rd_n
    n_wh = gd.shape[0]
    for j in range(n_wh):
        for d in range(2):
            i = 2 * j + d
            s0 = 0.0
            s1 = 0.0
            s2 = 0.0
            for m in range(10):
                s0 += g[j, d, m] * us[gd[j, m]]
                s1 += g[j, d, m] * u[gd[j, m]]
                s2 += g[j, d, m] * v[gd[j, m]]
            r_star[i] = s0
            r_n[i] = s1
            rd_n[i] = s2
    for j in range(n_wh):
        for k in range(n_wh):
            for c in range(2):
                for d in range(2):
                    acc = 0.0
                    for m in range(10):
                        cl = 0.0
                        for l in range(10):
                            cl += g[k, c, l] * flex[10 * k + l, gd[j, m]]
                        acc += g[j, d, m] * cl
                    A[2 * j + d, 2 * k + c] = acc


@njit(cache=True)
def shift_window(T, st, wk, x_car, h):
    """Moving window: when the leading wheel has advanced one cell past T.shift_at, drop the
    rear cell and append one at rest in front (the state shifts by T.cell_dofs, the origin by
    T.period, every cached column is recomputed), hold the dropped cell's nodes that join the
    new first cell at their present displacement (the load b on the rails' new first node;
    :func:`fstcheck.solve.time.track_steps.shift_cells`) and make the accelerations consistent
    with the new window's equations of motion at the wheels' present positions (car at x_car,
    m), M a = G f + b - K u - C v (else the average-acceleration rule carries the cut as an
    undamped oscillation of a); y1 follows.
    Returns False when a wheel is off the window."""
    nP = T.cell_dofs
    if nP <= 0 or x_car + T.wheelset_x.max() - st.origin[0] <= T.shift_at:
        return True
    shift_cells(T, st)
    u, v, a, n = st.u, st.v, st.a, st.u.shape[0]
    for j in range(st.elem.shape[0]):
        st.elem[j] = max(st.elem[j] - T.elements_per_cell, 0)
        st.flex_elem[j] = -2
    if not locate_wheels(T, st, wk, x_car):
        return False
    r = wk.r
    for i in range(n):
        acc = 0.0
        for p in range(T.k_ptr[i], T.k_ptr[i + 1]):
            acc += T.k_val[p] * u[T.k_idx[p]]
        r[i] = -acc
    for p in range(T.c_row.shape[0]):
        r[T.c_row[p]] -= T.c_val[p] * v[T.c_col[p]]
    for j in range(wk.gd.shape[0]):
        for m in range(10):
            r[wk.gd[j, m]] += st.f[2 * j] * wk.g[j, 0, m] + st.f[2 * j + 1] * wk.g[j, 1, m]
    _add_rear_load(T, st, r)
    solve_split(T.splitM, r, a, wk.sep)
    a0 = 4.0 / (h * h)
    a2 = 4.0 / h
    for i in range(n):
        st.y1[i] = a0 * u[i] + a2 * v[i] + a[i]
    return True


@njit(cache=True)
def track_predictor(T, st, wk, h):
    """u* = K_eff^-1 (M y1 + C (2/h u + v) + b) (average-acceleration Newmark without contact;
    b the held rear node's load on a moving window)."""
    newmark_rhs(T.m_ptr, T.m_idx, T.m_val, st.y1, T.c_row, T.c_col, T.c_val, 2.0 / h, st.u,
                st.v, wk.r)
    _add_rear_load(T, st, wk.r)
    solve_split(T.split, wk.r, wk.us, wk.sep)


@njit(cache=True)
def track_correct(st, wk, h):
    """u = u* + sum_i f_i K_eff^-1 g_i over the columns' supports; Newmark update of v, a, y1."""
    us, flex, g = wk.us, st.flex, wk.g
    for j in range(wk.gd.shape[0]):
        for m in range(10):
            c = 10 * j + m
            wgt = st.f[2 * j] * g[j, 0, m] + st.f[2 * j + 1] * g[j, 1, m]
            if wgt != 0.0:
                col = flex[c]
                for i in range(st.flex_lo[c], st.flex_hi[c]):
                    us[i] += wgt * col[i]
    a0 = 4.0 / (h * h)
    a2 = 4.0 / h
    u, v, a, y1 = st.u, st.v, st.a, st.y1
    for i in range(u.shape[0]):
        un = us[i]
        an = a0 * (un - u[i]) - a2 * v[i] - a[i]
        vn = v[i] + 0.5 * h * (a[i] + an)
        u[i] = un
        v[i] = vn
        a[i] = an
        y1[i] = a0 * un + a2 * vn + an


@njit(cache=True)
def vehicle_predict(V, st, wk, n, h, maxwell_c, decay):
    """Zhai's explicit q, qd at n+1 (psi = phi = 1/2, 0 on the first step) and the Maxwell
    forces' exact-exponential update (as :mod:`.rigid_kernel`) into wk.q_new, wk.qd_new, st.F."""
    psi = 0.5 if n > 0 else 0.0
    q, qd, qdd, old = st.q, st.qd, st.qdd, st.qdd_old
    for i in range(q.shape[0]):
        wk.q_new[i] = q[i] + qd[i] * h + (0.5 + psi) * qdd[i] * h * h - psi * old[i] * h * h
        wk.qd_new[i] = qd[i] + (1.0 + psi) * qdd[i] * h - psi * old[i] * h
    B_m, qd_c = V[3], V[11]
    rate = 0.5 * (B_m @ (qd + _row(qd_c, n)) + B_m @ (wk.qd_new + _row(qd_c, n + 1)))
    for i in range(st.F.shape[0]):
        st.F[i] = maxwell_c[i] * rate[i] + (st.F[i] - maxwell_c[i] * rate[i]) * decay[i]


@njit(cache=True)
def vehicle_acceleration(V, q, qd, F, n, st, wk, qdd):
    """qdd (n_v,) of the car at step n with the contact of st.wheels (pitch DOFs held)."""
    (inv_mass, K, Cv, B_m, B_s, k_s, gap, ref_s, one_sided, load, q_curve, qd_curve, dofs,
     held) = V
    _suspension(q + _row(q_curve, n), qd + _row(qd_curve, n), F, K, Cv, B_m, B_s, k_s, gap,
                ref_s, one_sided, wk.Q)
    Q, load_n = wk.Q, _row(load, n)
    for i in range(Q.shape[0]):
        Q[i] += load_n[i]
    for w in range(dofs.shape[0]):
        add_wheelset_forces(st.wheels[w], w, dofs, wk.Q, wk.rec)
    for i in range(qdd.shape[0]):
        qdd[i] = inv_mass[i] * wk.Q[i]
    for j in held:
        qdd[j] = 0.0


@njit(cache=True)
def _finite(st):
    for i in range(st.f.shape[0]):
        if not math.isfinite(st.f[i]) or abs(st.f[i]) > 1e8:
            return False
    for i in range(st.q.shape[0]):
        if not (math.isfinite(st.q[i]) and math.isfinite(st.qdd[i])):
            return False
    return math.isfinite(st.u[0]) and math.isfinite(st.a[0])


@njit(cache=True)
def start(T, V, C, st, wk, R, x_start):
    """Step 0: the contact at the initial (static) track state with the rails at rest, the car's
    accelerations from it, record row 0. Returns False when a wheel is off the track."""
    if not locate_wheels(T, st, wk, x_start):
        return False
    for i in range(st.u.shape[0]):
        wk.us[i] = st.u[i]
    contact_flexibility(st, wk)
    excitation_under_wheels(T, C, wk, x_start)
    for i in range(st.f.shape[0]):
        wk.rr[i] = wk.r_star[i]
        wk.rd[i] = wk.rd_n[i]
    for w in range(st.wheels.shape[0]):
        status = wheelset_phi(w, st.q, st.qd, 0, V, C, wk.rr, wk.rd, wk, st.wheels[w], st.f)
        if status != 0:
            st.status[0] = status
            return True
    vehicle_acceleration(V, st.q, st.qd, st.F, 0, st, wk, st.qdd)
    update_wheels(V, C, st, wk, st.q)
    record(T, st, wk, R, 0, x_start)
    return True


@njit(cache=True)
def run_steps(step0, step1, h, x_start, T, V, C, st, wk, R, maxwell_c, decay):
    """Steps step0 ... step1 - 1 (t_n -> t_n+1 = (n + 1) h) of the scheme in the module
    docstring; records every R.every steps. Sets st.status to (code, step, Newton iterations)."""
    for n in range(step0, step1):
        n1 = n + 1
        x_car = x_start + C.speed * n1 * h
        if not shift_window(T, st, wk, x_car - C.speed * h, h):
            st.status[0] = FAIL_LEFT_TRACK
            st.status[1] = n1
            return
        vehicle_predict(V, st, wk, n, h, maxwell_c, decay)
        track_predictor(T, st, wk, h)
        if not locate_wheels(T, st, wk, x_car):
            st.status[0] = FAIL_LEFT_TRACK
            st.status[1] = n1
            return
        contact_flexibility(st, wk)
        excitation_under_wheels(T, C, wk, x_car)
        status = contact_solve(wk.q_new, wk.qd_new, n1, V, C, st, wk, h)
        if status != 0:
            st.status[0] = status
            st.status[1] = n1
            return
        track_correct(st, wk, h)
        for i in range(st.q.shape[0]):
            st.qdd_old[i] = st.qdd[i]
            st.q[i] = wk.q_new[i]
            st.qd[i] = wk.qd_new[i]
        vehicle_acceleration(V, st.q, st.qd, st.F, n1, st, wk, st.qdd)
        update_wheels(V, C, st, wk, st.q)
        if not _finite(st):
            st.status[0] = FAIL_NONFINITE
            st.status[1] = n1
            return
        if n1 % R.every == 0:
            record(T, st, wk, R, n1 // R.every, x_car)
    st.status[0] = 0
    st.status[1] = step1
