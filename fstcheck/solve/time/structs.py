"""Named array bundles the compiled time-stepping kernel works on (numba accepts NamedTuples of
arrays and scalars as arguments; the arrays inside stay mutable).

Lengths m, times s, forces N, masses kg; z positive down. Built by :mod:`.initial` and
:mod:`.sensors`, read back by :mod:`.channels`.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

#: Time integration of the vehicle (``run.integrator``).
ZHAI = 0  # Zhai's explicit two-step formulas
NEWMARK = 1  # average-acceleration Newmark, implicit
INTEGRATORS = {"zhai": ZHAI, "newmark": NEWMARK}

#: Kernel status codes (``State.status[0]``; ``status[1]`` the step where it stopped).
OK = 0
DIVERGED = 1  # non-finite or runaway state
LEFT_TRACK = 2  # a wheel ran off the track model


class TrackArrays(NamedTuple):
    """Track matrices in banded form and the rail geometry."""

    split: tuple  # banded.split_factor of K_eff = K + 2/dt C + 4/dt^2 M
    M_rows: np.ndarray  # banded.full_rows of M
    K_rows: np.ndarray  # banded.full_rows of K
    c_row: np.ndarray  # C as COO (row, col, value)
    c_col: np.ndarray
    c_val: np.ndarray
    M_factor: np.ndarray  # banded.factor_rows of M (L, 1/D)
    M_inv_d: np.ndarray
    K_factor: np.ndarray  # banded.factor_rows of K (static flexibility)
    K_inv_d: np.ndarray
    rail_x: np.ndarray  # rail node positions (m)
    rail_w: np.ndarray  # DOF of w at each rail node (theta = w + 1)
    cell_dofs: int  # moving window: DOFs dropped per shift; 0 = fixed track
    period: float  # cell length (m)
    elements_per_cell: int  # rail elements per cell
    shift_at: float  # the window shifts when the leading wheel passes origin + shift_at (m)
    rear_dofs: np.ndarray  # moving window's rear boundary (timeline.anchor_rear): loaded DOFs,
    held_dofs: np.ndarray  # the held DOFs of the cell about to be dropped (before the shift)
    held_k: np.ndarray  # and their coupling K_ab (N/m, N/rad); empty on a fixed track


class VehicleArrays(NamedTuple):
    """Vehicle matrices (full, small) and the wheels."""

    M_inv: np.ndarray
    K: np.ndarray
    C: np.ndarray
    gravity: np.ndarray  # gravity load vector (N)
    K_eff_inv: np.ndarray  # (K + 2/dt C + 4/dt^2 M)^-1 (Newmark vehicle)
    wheel_dofs: np.ndarray
    wheel_x0: np.ndarray  # wheel positions at t = 0 (m)
    speed: float  # m/s
    static_loads: np.ndarray  # static wheel loads (N)


class ContactParams(NamedTuple):
    """Normal contact law of every wheel (contact.normal): kind HERTZ or LINEAR."""

    kind: int
    G: float  # Hertz constant (m/N^(2/3))
    k_linear: float  # linearised stiffness (N/m)
    static_load: float  # N
    static_compression: float  # m


class SensorArrays(NamedTuple):
    """Recorded linear combinations of track u, v, a (CSR-like) and the element groups."""

    ptr: np.ndarray  # sensor i: entries ptr[i]..ptr[i+1]
    idx: np.ndarray  # virtual DOF index
    cu: np.ndarray
    cv: np.ndarray
    ca: np.ndarray
    row: np.ndarray  # column in Records.sensors of sensor i, -1 = group member only
    g_ptr: np.ndarray  # group g: g_sens[g_ptr[g]..g_ptr[g+1]] sorted by position
    g_sens: np.ndarray
    g_pos: np.ndarray
    g_reach: float  # m: group members within this of a wheel are scanned
    slab_x: np.ndarray  # slab nodes (moving slab point under the leading wheel)
    slab_w: np.ndarray
    slab_same: np.ndarray  # 1 when node k and k + 1 are on the same slab


class Records(NamedTuple):
    """Per-step records of the evaluation window (time-major rows)."""

    wheel_force: np.ndarray  # (n, n_wheels)
    vehicle_acc: np.ndarray  # (n, vehicle DOFs)
    sensors: np.ndarray  # (n, kept sensors)
    group_max: np.ndarray  # (n, groups) largest total element force
    group_dynamic_max: np.ndarray  # (n, groups) largest dynamic element force
    slab_under_wheel: np.ndarray  # (n,)
    first_step: int  # global step recorded in row 0


class State(NamedTuple):
    """Everything that carries over from one step to the next (so that the run can be split into
    chunks of steps without changing a bit)."""

    u: np.ndarray  # track displacement, velocity, acceleration
    v: np.ndarray
    a: np.ndarray
    y1: np.ndarray  # a0 u + a2 v + a, padded by the half-bandwidth of M on each side
    q: np.ndarray  # vehicle displacement, velocity, acceleration, previous acceleration
    qd: np.ndarray
    qdd: np.ndarray
    qdd_prev: np.ndarray
    P: np.ndarray  # wheel-rail forces (N)
    flex: np.ndarray  # (4 n_w, n) K_eff^-1 e_d of the rail DOFs under each wheel
    flex_lo: np.ndarray  # support [lo, hi) of each flex column
    flex_hi: np.ndarray
    flex_static: np.ndarray  # (4 n_w, n or 0) K^-1 e_d of the same DOFs
    flex_elem: np.ndarray  # rail element of each wheel's cached columns (-1: none)
    elem: np.ndarray  # rail element under each wheel
    g_lo: np.ndarray  # scanned range of each element group
    g_hi: np.ndarray
    window: np.ndarray  # [cells shifted] (int)
    origin: np.ndarray  # [x of the window's origin] (m)
    loss: np.ndarray  # contact-loss steps per wheel
    status: np.ndarray  # [code, step]
    rear_load: np.ndarray  # load -K_ab u_held (N, N m) on T.rear_dofs (moving window)


class Work(NamedTuple):
    """Scratch arrays of one step (nothing in here carries over)."""

    r: np.ndarray  # (n,) right-hand sides
    us: np.ndarray  # (n,) u* then u
    col: np.ndarray  # (n,) one flexibility column
    unit: np.ndarray  # (n,) unit vector e_d
    sep: np.ndarray  # separator work array of banded.split_solve
    N: np.ndarray  # (n_w, 4) Hermite weights of each wheel
    dofs: np.ndarray  # (n_w, 4) rail DOFs under each wheel
    zr_star: np.ndarray  # (n_w,) rail displacement u*_j under each wheel
    base: np.ndarray  # (n_w,) wheel displacement - u*_j - eta_j
    A: np.ndarray  # (n_w, n_w) contact flexibility
    J: np.ndarray  # Newton: Jacobian, its work copy, residual, update
    Jw: np.ndarray
    F: np.ndarray
    dP: np.ndarray
    q_new: np.ndarray  # (n_v,) vehicle predictor / corrector
    qd_new: np.ndarray
    qdd_new: np.ndarray
    rv: np.ndarray
    tmp: np.ndarray
    w_static: np.ndarray  # (n_w, 4) static wheel load x Hermite weight
    N_slab: np.ndarray  # (4,) Hermite weights of the moving slab point


def new_work(n: int, n_wheels: int, n_vehicle: int, n_separator: int) -> Work:
    """Zeroed :class:`Work` for a track of n DOFs."""
    z = np.zeros
    return Work(z(n), z(n), z(n), z(n), z(n_separator), z((n_wheels, 4)), z((n_wheels, 4), np.int64),
                z(n_wheels), z(n_wheels), z((n_wheels, n_wheels)), z((n_wheels, n_wheels)),
                z((n_wheels, n_wheels)), z(n_wheels), z(n_wheels), z(n_vehicle), z(n_vehicle),
                z(n_vehicle), z(n_vehicle), z(n_vehicle), z((n_wheels, 4)), z(4))
