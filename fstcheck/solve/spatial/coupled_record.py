"""Recording steps of the coupled spatial kernel: car states, wheel fields, sensors and the
element-force maxima of the evaluation zone (scheme: :mod:`.coupled_kernel`). SI units."""
from __future__ import annotations

import numpy as np
from numba import njit

from fstcheck.contact.layer import WHEEL_COLUMN
from fstcheck.solve.spatial.coupled_band import solve_split

_N = WHEEL_COLUMN["normal_force"]
_FX, _FY, _FZ = WHEEL_COLUMN["force_x"], WHEEL_COLUMN["force_y"], WHEEL_COLUMN["force_z"]
_ANGLE = WHEEL_COLUMN["contact_angle"]


@njit(cache=True)
def _element_maxima(T, st, wk, R, row, x_car):
    """Largest total force (sum e_k u + e_c v: compression positive, the static part included)
    into R.e_total and largest dynamic force (total - static under the static contact forces at
    the wheels' present positions, u_static = K^-1 G f_static) into R.e_max, of each group
    among its elements within R.reach of the train; |force| for the groups of R.e_abs."""
    load, us = wk.load, wk.u_static
    for j in range(wk.gd.shape[0]):
        for m in range(10):
            load[wk.gd[j, m]] += R.f_static[2 * j] * wk.g[j, 0, m] + R.f_static[2 * j + 1] * wk.g[j, 1, m]
    solve_split(T.splitK, load, us, wk.sep)
    for j in range(wk.gd.shape[0]):
        for m in range(10):
            load[wk.gd[j, m]] = 0.0
    off = st.window[0] * T.cell_dofs
    n = st.u.shape[0]
    x_lo = x_car + T.wheelset_x.min() - R.reach
    x_hi = x_car + T.wheelset_x.max() + R.reach
    for grp in range(R.e_gptr.shape[0] - 1):
        g0, g1 = R.e_gptr[grp], R.e_gptr[grp + 1]
        e0 = g0 + np.searchsorted(R.e_x[g0:g1], x_lo)
        e1 = g0 + np.searchsorted(R.e_x[g0:g1], x_hi, side="right")
        best = 0.0
        best_total = 0.0
        for e in range(e0, e1):
            total = 0.0
            static = 0.0
            for p in range(R.e_ptr[e], R.e_ptr[e + 1]):
                c = R.e_idx[p] - off
                if c < 0 or c >= n:
                    continue
                total += R.e_k[p] * st.u[c] + R.e_c[p] * st.v[c]
                static += R.e_k[p] * us[c]
            dyn = total - static
            if R.e_abs[grp] == 1:
                dyn = abs(dyn)
                total = abs(total)
            if e == e0 or dyn > best:
                best = dyn
            if e == e0 or total > best_total:
                best_total = total
        R.e_max[row, grp] = best
        R.e_total[row, grp] = best_total


@njit(cache=True)
def record(T, st, wk, R, row, x_car):
    """Row ``row`` of the records: car q, qdd, the wheels' WHEEL_RECORD fields, the sensors and
    the element-force maxima (their DOFs virtual: window index + shifts x cell DOFs)."""
    for i in range(st.q.shape[0]):
        R.q[row, i] = st.q[i]
        R.qdd[row, i] = st.qdd[i]
    for w in range(st.wheels.shape[0]):
        for k in range(2):
            R.wheels[row, w, k, 0] = st.wheels[w, k, _N]
            R.wheels[row, w, k, 1] = st.wheels[w, k, _FX]
            R.wheels[row, w, k, 2] = st.wheels[w, k, _FY]
            R.wheels[row, w, k, 3] = st.wheels[w, k, _FZ]
            R.wheels[row, w, k, 4] = st.wheels[w, k, _ANGLE]
            R.wheels[row, w, k, 5] = st.y_rel[w]
    off = st.window[0] * T.cell_dofs
    n = st.u.shape[0]
    for s in range(R.s_ptr.shape[0] - 1):
        su = 0.0
        sv = 0.0
        sa = 0.0
        for p in range(R.s_ptr[s], R.s_ptr[s + 1]):
            c = R.s_idx[p] - off
            if c < 0 or c >= n:  # a moving window's point ahead of it or left behind: at rest
                continue
            su += R.s_w[p] * st.u[c]
            sv += R.s_w[p] * st.v[c]
            sa += R.s_w[p] * st.a[c]
        R.sensor_u[row, s] = su
        R.sensor_v[row, s] = sv
        R.sensor_a[row, s] = sa
    if R.e_gptr.shape[0] > 1:
        _element_maxima(T, st, wk, R, row, x_car)
