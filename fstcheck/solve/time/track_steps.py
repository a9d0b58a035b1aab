"""Track steps of the time-stepping kernel (see :mod:`.kernel` for the scheme and its sources):
moving-window shift, average-acceleration Newmark predictor and corrector of the FE track, wheel
location on the rail, cached flexibility columns and the contact flexibility. SI units."""
from __future__ import annotations

from numba import njit

from fstcheck.solve.time.banded import band_coo_matvec


@njit(cache=True)
def _shape(xi, h, N):
    """Cubic Hermite beam shape functions at xi = (x - x_e)/h of an element of length h (m)."""
    x2 = xi * xi
    x3 = x2 * xi
    N[0] = 1 - 3 * x2 + 2 * x3
    N[1] = h * (xi - 2 * x2 + x3)
    N[2] = 3 * x2 - 2 * x3
    N[3] = h * (x3 - x2)


@njit(cache=True, inline="always")
def _split(T, rhs, out, sep, split):
    """out = K_eff^-1 rhs (``split``: the banded.split_solver of the factor T.split's width)."""
    F = T.split
    split(F[0], F[1], F[2], F[3], F[4], F[5], F[6], F[7], F[8], F[9], F[10], rhs, out, sep)


@njit(cache=True, inline="always")
def _newmark_y1(st, dt):
    """y1 = a0 u + a2 v + a (the predictor's inertia term) from the current track state."""
    a0 = 4.0 / (dt * dt)
    a2 = 4.0 / dt
    bwm = (st.y1.shape[0] - st.u.shape[0]) // 2
    for i in range(st.u.shape[0]):
        st.y1[bwm + i] = a0 * st.u[i] + a2 * st.v[i] + st.a[i]


@njit(cache=True, inline="always")
def _hold_rear(T, st):
    """Before a shift: the load b = -K_ab u_b (N, N m) on the next first cell of the DOFs b of
    the cell about to be dropped, held at their present displacement (timeline.anchor_rear)."""
    for i in range(T.rear_dofs.shape[0]):
        acc = 0.0
        for j in range(T.held_dofs.shape[0]):
            acc += T.held_k[i, j] * st.u[T.held_dofs[j]]
        st.rear_load[i] = -acc


@njit(cache=True, inline="always")
def _add_rear_load(T, st, r):
    """r += b, the held rear cell's load on the window's first cell (none on a fixed track)."""
    for i in range(T.rear_dofs.shape[0]):
        r[T.rear_dofs[i]] += st.rear_load[i]


@njit(cache=True, inline="always")
def shift_cells(T, st):
    """The moving window's shift by one cell (vertical and spatial kernels): hold the rear
    (:func:`_hold_rear`, before the cell is dropped), drop the rear cell and append one at rest
    in front (u, v, a move by T.cell_dofs), window index + 1, origin + T.period (m)."""
    _hold_rear(T, st)
    nP = T.cell_dofs
    u, v, a = st.u, st.v, st.a
    n = u.shape[0]
    for i in range(n - nP):
        u[i] = u[i + nP]
        v[i] = v[i + nP]
        a[i] = a[i + nP]
    for i in range(n - nP, n):
        u[i] = 0.0
        v[i] = 0.0
        a[i] = 0.0
    st.window[0] += 1
    st.origin[0] += T.period


@njit(cache=True, inline="always")
def shift_window(T, Vh, st, w, t1, dt, solve):
    """Moving window: when the leading wheel has advanced one cell, drop the rear cell, append
    a cell at rest in front, hold the dropped cell's nodes that join the new first cell at their
    present displacement (their load b, :func:`_hold_rear`) and set the accelerations
    consistent with the equations of motion of the new window, M a = sum N_j P_j + b - K u - C v
    (the average-acceleration rule would otherwise carry the cut's inconsistency as a
    non-decaying Nyquist oscillation of a). ``solve``: the banded.band_solver of the track's
    factor width."""
    nP = T.cell_dofs
    if nP <= 0 or Vh.wheel_x0[0] + Vh.speed * t1 - st.origin[0] <= T.shift_at:
        return
    shift_cells(T, st)
    u, v, a, y1 = st.u, st.v, st.a, st.y1
    n = u.shape[0]
    bwm = (y1.shape[0] - n) // 2
    for j in range(Vh.wheel_x0.shape[0]):
        st.elem[j] -= T.elements_per_cell
        st.flex_elem[j] = -1
    r = w.r
    for i in range(n):
        y1[bwm + i] = u[i]
    band_coo_matvec(T.K_rows, y1, T.c_row, T.c_col, T.c_val, 0.0, v, v, r)
    for i in range(n):
        r[i] = -r[i]
        y1[bwm + i] = 0.0
    for j in range(Vh.wheel_x0.shape[0]):
        x = Vh.wheel_x0[j] + Vh.speed * (t1 - dt) - st.origin[0]
        e = st.elem[j]
        h = T.rail_x[e + 1] - T.rail_x[e]
        _shape((x - T.rail_x[e]) / h, h, w.N[j])
        r[T.rail_w[e]] += w.N[j, 0] * st.P[j]
        r[T.rail_w[e] + 1] += w.N[j, 1] * st.P[j]
        r[T.rail_w[e + 1]] += w.N[j, 2] * st.P[j]
        r[T.rail_w[e + 1] + 1] += w.N[j, 3] * st.P[j]
    _add_rear_load(T, st, r)
    solve(T.M_factor, T.M_inv_d, r, a)
    _newmark_y1(st, dt)


@njit(cache=True, inline="always")
def track_predictor(T, st, w, dt, split):
    """u* (no contact forces): K_eff u* = M y1 + C (a1 u + v) + b, y1 = a0 u + a2 v + a formed
    with the last state update, b the held rear cell's load on a moving window."""
    band_coo_matvec(T.M_rows, st.y1, T.c_row, T.c_col, T.c_val, 2.0 / dt, st.u, st.v, w.r)
    _add_rear_load(T, st, w.r)
    _split(T, w.r, w.us, w.sep, split)


@njit(cache=True, inline="always")
def locate_wheels(T, Vh, st, w, t1):
    """Rail element, Hermite weights and DOFs of each wheel at t1; False if a wheel left the
    track model."""
    rail_x, rail_w, dofs, elem = T.rail_x, T.rail_w, w.dofs, st.elem
    nr = rail_x.shape[0]
    for j in range(Vh.wheel_x0.shape[0]):
        x = Vh.wheel_x0[j] + Vh.speed * t1 - st.origin[0]
        e = elem[j]
        while e < nr - 2 and rail_x[e + 1] <= x:
            e += 1
        elem[j] = e
        h = rail_x[e + 1] - rail_x[e]
        _shape((x - rail_x[e]) / h, h, w.N[j])
        if e < 0 or x < rail_x[0] or x > rail_x[nr - 1]:
            return False
        dofs[j, 0] = rail_w[e]
        dofs[j, 1] = rail_w[e] + 1
        dofs[j, 2] = rail_w[e + 1]
        dofs[j, 3] = rail_w[e + 1] + 1
    return True


@njit(cache=True, inline="always")
def _flex_column(T, st, w, c, split, solve):
    """Column c of the cache: K_eff^-1 e_d (with its support) and K^-1 e_d, d = w.unit's 1."""
    n = st.u.shape[0]
    _split(T, w.unit, w.col, w.sep, split)
    if st.flex_static.shape[1] > 0:
        solve(T.K_factor, T.K_inv_d, w.unit, st.flex_static[c])
    # the columns decay exponentially away from the wheel: keep the range where they exceed
    # 1e-16 of their peak (measured: +-6 m on the seed 002 FST)
    flex, col = st.flex, w.col
    cmax = 0.0
    for i in range(n):
        flex[c, i] = col[i]
        if abs(col[i]) > cmax:
            cmax = abs(col[i])
    lo = 0
    while lo < n - 1 and abs(col[lo]) <= 1e-16 * cmax:
        lo += 1
    hi = n
    while hi > lo + 1 and abs(col[hi - 1]) <= 1e-16 * cmax:
        hi -= 1
    st.flex_lo[c] = lo
    st.flex_hi[c] = hi


@njit(cache=True, inline="always")
def update_flexibility(T, st, w, split, solve):
    """Cached flexibility columns of the 4 rail DOFs under each wheel: recomputed when the wheel
    enters a new element (its first node's 2 columns are the old second node's)."""
    n = st.u.shape[0]
    for j in range(st.elem.shape[0]):
        e = st.elem[j]
        if st.flex_elem[j] == e:
            continue
        m0 = 0
        if st.flex_elem[j] == e - 1:
            for m in range(2):
                c_new = 4 * j + m
                c_old = 4 * j + m + 2
                flex, flex_static = st.flex, st.flex_static
                for i in range(n):
                    flex[c_new, i] = flex[c_old, i]
                for i in range(flex_static.shape[1]):
                    flex_static[c_new, i] = flex_static[c_old, i]
                st.flex_lo[c_new] = st.flex_lo[c_old]
                st.flex_hi[c_new] = st.flex_hi[c_old]
            m0 = 2
        for m in range(m0, 4):
            w.unit[w.dofs[j, m]] = 1.0
            _flex_column(T, st, w, 4 * j + m, split, solve)
            w.unit[w.dofs[j, m]] = 0.0
        st.flex_elem[j] = e


@njit(cache=True, inline="always")
def contact_flexibility(st, w):
    """u*_j = N_j^T u* and A_jk = N_j^T K_eff^-1 N_k of every wheel pair."""
    nw = st.elem.shape[0]
    N, us, dofs, flex, A = w.N, w.us, w.dofs, st.flex, w.A
    for j in range(nw):
        s = 0.0
        for m in range(4):
            s += N[j, m] * us[dofs[j, m]]
        w.zr_star[j] = s
        for k in range(nw):
            acc = 0.0
            for l in range(4):
                cl = 0.0
                for m in range(4):
                    cl += N[k, m] * flex[4 * k + m, dofs[j, l]]
                acc += N[j, l] * cl
            A[j, k] = acc


@njit(cache=True, inline="always")
def track_correct(st, w, dt):
    """u = u* + sum_j P_j K_eff^-1 N_j (over the union of each wheel's column supports), then
    the Newmark update of v, a and the next predictor's y1."""
    a0 = 4.0 / (dt * dt)
    a2 = 4.0 / dt
    us = w.us
    for j in range(st.elem.shape[0]):
        c = 4 * j
        lo = min(min(st.flex_lo[c], st.flex_lo[c + 1]), min(st.flex_lo[c + 2], st.flex_lo[c + 3]))
        hi = max(max(st.flex_hi[c], st.flex_hi[c + 1]), max(st.flex_hi[c + 2], st.flex_hi[c + 3]))
        p = st.P[j]
        w0 = p * w.N[j, 0]
        w1 = p * w.N[j, 1]
        w2 = p * w.N[j, 2]
        w3 = p * w.N[j, 3]
        k0 = st.flex[c]
        k1 = st.flex[c + 1]
        k2 = st.flex[c + 2]
        k3 = st.flex[c + 3]
        for i in range(lo, hi):
            us[i] += w0 * k0[i] + w1 * k1[i] + w2 * k2[i] + w3 * k3[i]
    u, v, a, y1 = st.u, st.v, st.a, st.y1
    bwm = (y1.shape[0] - u.shape[0]) // 2
    for i in range(u.shape[0]):
        un = us[i]
        an = a0 * (un - u[i]) - a2 * v[i] - a[i]
        vn = v[i] + 0.5 * dt * (a[i] + an)
        v[i] = vn
        a[i] = an
        u[i] = un
        y1[bwm + i] = a0 * un + a2 * vn + an
