"""Contact solve of the coupled spatial kernel with the car implicit (``run.integrator =
"newmark"``; scheme: :mod:`.coupled_car_newmark`). SI units.

Unknowns x = (f, Q): the 4 n_w forces f of the wheels on the rail heads (order of
:mod:`.coupled_kernel`) and the 4 n_w generalised contact forces Q on the wheelsets' lateral,
vertical, roll and yaw DOFs (N, N m; wheelset w's block 4 w ... 4 w + 3). The rails' head
displacements are r = r* + A f (track flexibility A = G^T K_eff^-1 G), the wheelsets'
displacements q_w = q*_w + A_car Q (the car's flexibility A_car = E^T K_eff,car^-1 E at its
wheelset DOFs), both velocities by Newmark's rule 2/h (x - x_n) - xd_n, and the layer gives
x = Phi(r, q_w) per wheelset: f from its lateral and vertical forces, Q from all its forces and
moments (longitudinal creep forces and spin moments included). Damped Newton as
:func:`.coupled_contact.contact_solve`, the Jacobian J = I - D blockdiag(A, A_car) with
D = dPhi/d(r_w, q_w) (8 x 8 per wheelset) by forward differences (:func:`_jacobian`).
"""
from __future__ import annotations

from numba import njit

from fstcheck.contact.layer import WHEEL_COLUMN
from fstcheck.solve.spatial.coupled_contact import FAIL_NEWTON, _rails_from, wheelset_phi
from fstcheck.solve.spatial.rigid_kernel import add_wheelset_forces

_FY, _FZ = WHEEL_COLUMN["force_y"], WHEEL_COLUMN["force_z"]
#: finite-difference step of the Jacobian (m for the rails and y, z; rad for roll and yaw)
_FD_STEP = 1.0e-9
_MAX_NEWTON = 60


@njit(cache=True, inline="always")
def _wheelset_out(w, V, cn, st, wheels, phi_f, out):
    """out[4w ... 4w+3] = phi_f (rail forces) and out[n_f + 4w ...] = the generalised forces of
    ``wheels`` on the wheelset's (y, z, roll, yaw) DOFs."""
    n_f = phi_f.shape[0]
    dofs = V[12]
    for m in range(5):
        cn.Qg[dofs[w, m]] = 0.0
    add_wheelset_forces(wheels, w, dofs, cn.Qg, cn.rec)
    for m in range(4):
        out[4 * w + m] = phi_f[4 * w + m]
        out[n_f + 4 * w + m] = cn.Qg[cn.wdofs[4 * w + m]]


@njit(cache=True, inline="always")
def _car_from(cn, h):
    """q_try = q* + A_car Q at the wheelset DOFs, qd_try by Newmark's rule."""
    n_f = cn.Ac.shape[0]
    a1 = 2.0 / h
    for c in range(n_f):
        s = cn.q_star[cn.wdofs[c]]
        for k in range(n_f):
            s += cn.Ac[c, k] * cn.x[n_f + k]
        d = cn.wdofs[c]
        cn.q_try[d] = s
        cn.qd_try[d] = a1 * (s - cn.q_n[d]) - cn.qd_n[d]


@njit(cache=True)
def _residual(n, V, C, cn, st, wk, h):
    """cn.phi = Phi(x) (layer outputs into st.wheels) and cn.res = phi - x; returns a status."""
    n_f = cn.Ac.shape[0]
    _rails_from(wk, cn.x[:n_f], h)
    _car_from(cn, h)
    for w in range(st.wheels.shape[0]):
        status = wheelset_phi(w, cn.q_try, cn.qd_try, n, V, C, wk.rr, wk.rd, wk, st.wheels[w],
                              wk.phi)
        if status != 0:
            return status
        _wheelset_out(w, V, cn, st, st.wheels[w], wk.phi, cn.phi)
    for i in range(cn.x.shape[0]):
        cn.res[i] = cn.phi[i] - cn.x[i]
    return 0


@njit(cache=True)
def _fd_column(w, c, n, V, C, wk, wdofs, q_try, qd_try, phi, phi_p, Qg, rec, D, h):
    """D[:, c] of wheelset w's block by a forward difference of _FD_STEP in its input c (0-3
    the rails' y_L, z_L, y_R, z_R, 4-7 the wheelset's y, z, roll, yaw; with the Newmark
    velocity 2/h of it). Plain arrays, not the NamedTuples: a call passing those costs a
    reference count per field."""
    n_f = wdofs.shape[0]
    d = wdofs[4 * w + c - 4] if c >= 4 else 0
    if c < 4:
        wk.rr[4 * w + c] += _FD_STEP
        wk.rd[4 * w + c] += 2.0 / h * _FD_STEP
    else:
        q_try[d] += _FD_STEP
        qd_try[d] += 2.0 / h * _FD_STEP
    wheelset_phi(w, q_try, qd_try, n, V, C, wk.rr, wk.rd, wk, wk.wheels_p, wk.phi_p)
    if c < 4:
        wk.rr[4 * w + c] -= _FD_STEP
        wk.rd[4 * w + c] -= 2.0 / h * _FD_STEP
    else:
        q_try[d] -= _FD_STEP
        qd_try[d] -= 2.0 / h * _FD_STEP
    dofs = V[12]
    for m in range(5):
        Qg[dofs[w, m]] = 0.0
    add_wheelset_forces(wk.wheels_p, w, dofs, Qg, rec)
    for m in range(4):
        o = 4 * w + m
        D[o, c] = (wk.phi_p[o] - phi[o]) / _FD_STEP
        D[n_f + o, c] = (Qg[wdofs[o]] - phi[n_f + o]) / _FD_STEP


@njit(cache=True)
def _jacobian(n, V, C, cn, st, wk, h):
    """J = I - D blockdiag(A, A_car), D = dPhi/d(r_w, q_w) per wheelset at the inputs of the
    last residual (whose Phi is cn.phi). The layer sees a wheelset's lateral position and
    velocity relative to the mean of its rails' and its vertical position relative to each
    rail (:func:`.rigid_kernel.wheelset_contact`), so D's columns of the rails' y_R and of the
    wheelset's y are those of y_L times 1 and -2, the wheelset's z column minus the sum of the
    rails' z columns; y_L, z_L, z_R, roll and yaw by forward differences (5 layer calls)."""
    n_f = cn.Ac.shape[0]
    D, J, A, Ac = cn.D, cn.J, wk.A, cn.Ac
    for w in range(n_f // 4):
        for c in (0, 1, 3, 6, 7):
            _fd_column(w, c, n, V, C, wk, cn.wdofs, cn.q_try, cn.qd_try, cn.phi, cn.phi_p,
                       cn.Qg, cn.rec, D, h)
        for m in range(4):
            for o in (4 * w + m, n_f + 4 * w + m):
                D[o, 2] = D[o, 0]
                D[o, 4] = -2.0 * D[o, 0]
                D[o, 5] = -(D[o, 1] + D[o, 3])
    for i in range(2 * n_f):
        b = 4 * ((i % n_f) // 4)
        for k in range(n_f):
            s_f = 0.0
            s_q = 0.0
            for c in range(4):
                s_f += D[i, c] * A[b + c, k]
                s_q += D[i, 4 + c] * Ac[b + c, k]
            J[i, k] = -s_f
            J[i, n_f + k] = -s_q
        J[i, i] += 1.0


@njit(cache=True)
def _lu_factor(J, piv):
    """J = P L U in place (Gaussian elimination with partial pivoting; Golub & Van Loan (2013),
    Matrix Computations, alg. 3.4.1), the row order into piv."""
    n = J.shape[0]
    for k in range(n):
        p = k
        for i in range(k + 1, n):
            if abs(J[i, k]) > abs(J[p, k]):
                p = i
        piv[k] = p
        if p != k:
            for j in range(n):
                t = J[k, j]
                J[k, j] = J[p, j]
                J[p, j] = t
        for i in range(k + 1, n):
            J[i, k] /= J[k, k]
            f = J[i, k]
            for j in range(k + 1, n):
                J[i, j] -= f * J[k, j]


@njit(cache=True)
def _lu_solve(LU, piv, b, x):
    """x = J^-1 b from :func:`_lu_factor`'s LU and piv (b unchanged)."""
    n = b.shape[0]
    for i in range(n):
        x[i] = b[i]
    for k in range(n):
        p = piv[k]
        if p != k:
            t = x[k]
            x[k] = x[p]
            x[p] = t
    for i in range(n):
        s = x[i]
        for j in range(i):
            s -= LU[i, j] * x[j]
        x[i] = s
    for i in range(n - 1, -1, -1):
        s = x[i]
        for j in range(i + 1, n):
            s -= LU[i, j] * x[j]
        x[i] = s / LU[i, i]


@njit(cache=True)
def car_contact_solve(n, V, C, cn, st, wk, h):
    """x = Phi(x) by damped Newton from the last step's x (module docstring; the rules of
    :func:`.coupled_contact.contact_solve`): a new Jacobian, factored once
    (:func:`_lu_factor`), when the residual fell by less than 4x, else chord steps with the
    last factors; a rising residual halves the step up to 8 times; at the tread/flange friction
    switch the iterate of least residual below C.fallback is taken and counted in
    st.status[4]. The layer's outputs go to st.wheels, f to st.f; Jacobians and iterations are
    counted (st.status[2], [3]). Returns a status (0, the layer's, or FAIL_NEWTON)."""
    x, res, dx, best = cn.x, cn.res, cn.dx, cn.best
    n_f = cn.Ac.shape[0]
    err_old = 1e300
    err_best = 1e300
    halvings = 0
    for it in range(_MAX_NEWTON):
        st.status[3] += 1
        status = _residual(n, V, C, cn, st, wk, h)
        if status != 0:
            return status
        err = 0.0
        for i in range(x.shape[0]):
            err = max(err, abs(res[i]))
        if err <= C.tol:
            for i in range(x.shape[0]):
                x[i] = cn.phi[i]
            for i in range(n_f):
                st.f[i] = x[i]
            return 0
        if err < err_best:
            err_best = err
            best[:] = x
        if it > 0 and err > err_old and halvings < 8:
            for i in range(x.shape[0]):
                dx[i] *= 0.5
                x[i] -= dx[i]
            halvings += 1
            continue
        if it == 0 or halvings > 0 or err > 0.25 * err_old:
            _jacobian(n, V, C, cn, st, wk, h)
            _lu_factor(cn.J, cn.piv)
            st.status[2] += 1
        halvings = 0
        err_old = err
        _lu_solve(cn.J, cn.piv, res, dx)
        for i in range(x.shape[0]):
            x[i] += dx[i]
    if err_best > C.fallback:
        return FAIL_NEWTON
    x[:] = best
    status = _residual(n, V, C, cn, st, wk, h)
    for i in range(n_f):
        st.f[i] = x[i]
    for w in range(st.wheels.shape[0]):
        for k in range(2):
            st.wheels[w, k, _FY] = -x[4 * w + 2 * k]
            st.wheels[w, k, _FZ] = -x[4 * w + 2 * k + 1]
    st.status[4] += 1
    return status
