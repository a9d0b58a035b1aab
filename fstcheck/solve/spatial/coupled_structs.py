"""Array bundles of the coupled spatial kernel (:mod:`.coupled_kernel`): plain NamedTuples of
numpy arrays and scalars, built once per run by :mod:`.coupled` (SI units)."""
from __future__ import annotations

from typing import NamedTuple

import numpy as np


class TrackArrays(NamedTuple):
    """The FE track for the step: banded LDL^T factor rows of K_eff = K + 4/h^2 M + 2/h C
    (``L``, ``inv_d``; the flexibility columns), its separator partition ``split``
    (:func:`fstcheck.solve.time.banded.split_factor`; the predictor) and that of K ``splitK``
    (the static state and the static solves at recorded steps); M as CSR (``m_ptr``,
    ``m_idx``, ``m_val``), C as COO (``c_row``, ``c_col``, ``c_val``); rail node positions
    ``rail_x`` (m) and DOFs ``rail_idx`` (2 sides, nodes, 5: w, theta, v, psi, phi);
    ``head_height`` (m, running surface above the shear centre); ``wheelset_x`` (m, from the
    car centre). Moving window (else ``cell_dofs`` 0): ``cell_dofs``, ``period`` (m),
    ``elements_per_cell``, ``shift_at`` (m, window x of the leading wheel that triggers a
    shift), K as CSR (``k_ptr``, ``k_idx``, ``k_val``), M's partition ``splitM`` and the rear
    boundary (:func:`fstcheck.solve.time.timeline.rear_boundary`): the rails' first-node DOFs ``rear_dofs``,
    the held node's DOFs before a shift ``held_dofs`` and their coupling ``held_k`` (N/m)."""

    L: np.ndarray
    inv_d: np.ndarray
    split: tuple
    splitK: tuple
    m_ptr: np.ndarray
    m_idx: np.ndarray
    m_val: np.ndarray
    c_row: np.ndarray
    c_col: np.ndarray
    c_val: np.ndarray
    rail_x: np.ndarray
    rail_idx: np.ndarray
    head_height: float
    wheelset_x: np.ndarray
    cell_dofs: int
    period: float
    elements_per_cell: int
    shift_at: float
    k_ptr: np.ndarray
    k_idx: np.ndarray
    k_val: np.ndarray
    splitM: tuple
    rear_dofs: np.ndarray
    held_dofs: np.ndarray
    held_k: np.ndarray


class ContactArrays(NamedTuple):
    """Contact layer scalars and table (``ContactLayer.scalars()``), speed (m/s), wheelset
    curvature rows (n_t or 1, n_w) 1/m, the table's centred heave (m), the excitation grid
    (x0, dx in m) with the cubic B-spline coefficients of z and y (n + 2 PAD, 2), the Newton
    tolerance and the largest residual accepted at the friction switch (N), whether the
    contact offset from the rail centre loads the rail in torsion (1/0)."""

    y0: float
    dy: float
    values: np.ndarray
    r0: float
    G: float
    mu_t: float
    mu_f: float
    onset: float
    speed: float
    curvature: np.ndarray
    heave0: float
    exc_x0: float
    exc_dx: float
    exc_z: np.ndarray
    exc_y: np.ndarray
    tol: float
    fallback: float
    use_offset: int


class State(NamedTuple):
    """Carried state: car q, qd, qdd, qdd of the step before, Maxwell forces F; track u, v, a and
    the predictor term y1 = 4/h^2 u + 4/h v + a; contact forces f (4 n_w) on the rails; per wheel
    the rail element, the element of its cached columns, the columns K_eff^-1 e_d (10 n_wh, n)
    with their supports, the contact offsets (m); loss/flange step counts (n_w, 2); the layer's
    wheel outputs (n_w, 2, fields) and the wheelsets' lateral position on the rails (n_w); the
    moving window's shifts, origin (model x of window x = 0, m) and the load of the held rail
    node behind it on the rails' first node (N, N m; :func:`fstcheck.solve.time.timeline.rear_boundary`)."""

    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    qdd_old: np.ndarray
    F: np.ndarray
    u: np.ndarray
    v: np.ndarray
    a: np.ndarray
    y1: np.ndarray
    f: np.ndarray
    elem: np.ndarray
    flex_elem: np.ndarray
    flex: np.ndarray
    flex_lo: np.ndarray
    flex_hi: np.ndarray
    offset: np.ndarray
    loss: np.ndarray
    flange: np.ndarray
    wheels: np.ndarray
    y_rel: np.ndarray
    status: np.ndarray
    window: np.ndarray
    origin: np.ndarray
    rear_load: np.ndarray


class Work(NamedTuple):
    """Scratch arrays of the step (allocated once)."""

    g: np.ndarray
    gd: np.ndarray
    N: np.ndarray
    us: np.ndarray
    r: np.ndarray
    A: np.ndarray
    r_star: np.ndarray
    r_n: np.ndarray
    rd_n: np.ndarray
    rr: np.ndarray
    rd: np.ndarray
    phi: np.ndarray
    phi_p: np.ndarray
    D: np.ndarray
    J: np.ndarray
    Jw: np.ndarray
    res: np.ndarray
    df: np.ndarray
    Q: np.ndarray
    q_new: np.ndarray
    qd_new: np.ndarray
    exc: np.ndarray
    rails: np.ndarray
    scratch: np.ndarray
    wheels_p: np.ndarray
    wheelset: np.ndarray
    rec: np.ndarray
    u_static: np.ndarray
    load: np.ndarray
    sep: np.ndarray
    f_best: np.ndarray


class Records(NamedTuple):
    """Recorded rows (row k = step k * every): car q, qdd; wheels (n_out, n_w, 2, 6) of
    WHEEL_RECORD; sensors u, v, a (n_out, n_s) from CSR rows (``s_ptr``, ``s_idx``, ``s_w``);
    element groups (``e_gptr`` per group into the elements, sorted by ``e_x``; CSR rows
    ``e_ptr``, ``e_idx``, ``e_k``, ``e_c``) with ``e_abs`` 1 for |force| maxima; ``e_max``
    (n_out, groups) the largest dynamic and ``e_total`` the largest total force (N); static
    contact forces ``f_static`` (N) and ``reach`` (m) of the maxima."""

    every: int
    q: np.ndarray
    qdd: np.ndarray
    wheels: np.ndarray
    s_ptr: np.ndarray
    s_idx: np.ndarray
    s_w: np.ndarray
    sensor_u: np.ndarray
    sensor_v: np.ndarray
    sensor_a: np.ndarray
    e_gptr: np.ndarray
    e_x: np.ndarray
    e_ptr: np.ndarray
    e_idx: np.ndarray
    e_k: np.ndarray
    e_c: np.ndarray
    e_abs: np.ndarray
    e_max: np.ndarray
    e_total: np.ndarray
    f_static: np.ndarray
    reach: float
