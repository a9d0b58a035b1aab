"""Start of a time-domain passage: static equilibrium, initial conditions, and the kernel's
track, vehicle and state arrays.

The run starts from static equilibrium under gravity: the track deflected by the static wheel
loads, the wheels on the deflected rail (plus the irregularity and the static Hertz compression),
car body and bogies on their suspensions. Velocities are those of the static shape convected at
the train's speed (finite difference of the static states one step apart), accelerations from
the equations of motion. Units SI.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from fstcheck.contact import ContactLaw
from fstcheck.solve.time.banded import band_solver, factor_rows, full_rows, split_factor, to_upper_band
from fstcheck.solve.time.excitation import Irregularity, profile_values
from fstcheck.solve.time.structs import ContactParams, State, TrackArrays, VehicleArrays
from fstcheck.track.assemble import TrackSystem
from fstcheck.track.elements import hermite_shape
from fstcheck.vehicle.vertical import VerticalVehicle


def _wheel_vector(track: TrackSystem, x: float) -> tuple[np.ndarray, np.ndarray]:
    """DOFs and cubic Hermite weights of the rail displacement at position x (m)."""
    e = int(np.clip(np.searchsorted(track.rail_x, x, side="right") - 1, 0, len(track.rail_x) - 2))
    h = track.rail_x[e + 1] - track.rail_x[e]
    N = hermite_shape((x - track.rail_x[e]) / h, h)
    d = np.array([track.rail_w[e], track.rail_w[e] + 1, track.rail_w[e + 1], track.rail_w[e + 1] + 1])
    return d, N


def _load_vector(track: TrackSystem, xs: np.ndarray, loads: np.ndarray) -> np.ndarray:
    """Consistent nodal load vector (N) of point loads ``loads`` (N) at rail positions xs (m)."""
    f = np.zeros(track.n_dofs)
    for x, p in zip(xs, loads):
        d, N = _wheel_vector(track, x)
        f[d] += N * p
    return f


def _rail_at(track: TrackSystem, u: np.ndarray, xs: np.ndarray) -> np.ndarray:
    """Rail displacement (m) of track state u at positions xs (m)."""
    out = np.empty(len(xs))
    for i, x in enumerate(xs):
        d, N = _wheel_vector(track, x)
        out[i] = N @ u[d]
    return out


class StaticSolver:
    """Static equilibrium of the train standing at given wheel positions (banded Cholesky of K)."""

    def __init__(self, vehicle: VerticalVehicle, track: TrackSystem, contact: ContactLaw,
                 irr: Irregularity, bandwidth: int):
        self.vehicle, self.track, self.contact, self.irr = vehicle, track, contact, irr
        self.K_chol = sla.cholesky_banded(to_upper_band(track.K, bandwidth), lower=False)

    def state(self, xs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(u, q): track under the static wheel loads at xs (m); wheels on the rail, the rest of
        the vehicle on its suspension under gravity."""
        veh = self.vehicle
        P0 = veh.static_wheel_loads
        u_s = sla.cho_solve_banded((self.K_chol, False), _load_vector(self.track, xs, P0))
        zw = _rail_at(self.track, u_s, xs) + profile_values(self.irr, xs) + self.contact.static_compression()
        Kv, wd = veh.K, veh.wheel_dofs
        up = np.setdiff1d(np.arange(veh.n_dofs), wd)
        q_s = np.zeros(veh.n_dofs)
        q_s[wd] = zw
        rhs = veh.gravity[up] - Kv[np.ix_(up, wd)] @ zw
        q_s[up] = np.linalg.solve(Kv[np.ix_(up, up)], rhs)
        return u_s, q_s


def track_arrays(track: TrackSystem, dt: float, bandwidth: int, window: bool, shift_at: float,
                 rear: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None) -> TrackArrays:
    """Banded matrices of ``track`` for time step dt (s); ``shift_at`` (m) and ``rear`` (a moving
    window's held rear boundary, the last three of :func:`.timeline.anchor_rear`; None: none) see
    TrackArrays."""
    bw = bandwidth
    C = track.C.tocsr()
    C.sum_duplicates()
    C.eliminate_zeros()
    Ccoo = C.tocoo()
    UM, inv_dM = factor_rows(track.M, bw)
    UK, inv_dK = factor_rows(track.K, bw)
    K_eff = track.K + (2.0 / dt) * track.C + (4.0 / dt ** 2) * track.M
    if rear is None:
        rear = (np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros((0, 0)))
    return TrackArrays(split_factor(K_eff, bw), full_rows(track.M, bw), full_rows(track.K, bw),
                       Ccoo.row.astype(np.int64), Ccoo.col.astype(np.int64), Ccoo.data.astype(float),
                       UM, inv_dM, UK, inv_dK, track.rail_x.astype(float), track.rail_w.astype(np.int64),
                       int(track.cell_dofs if window else 0), float(track.period),
                       int((len(track.rail_x) - 1) // max(track.n_cells, 1)), float(shift_at),
                       *rear)


def vehicle_arrays(vehicle: VerticalVehicle, dt: float, wheel_x0: np.ndarray, speed: float) -> VehicleArrays:
    """Vehicle matrices for time step dt (s), wheels at wheel_x0 (m) at t = 0, speed m/s."""
    K_eff = vehicle.K + (2.0 / dt) * vehicle.C + (4.0 / dt ** 2) * vehicle.M
    return VehicleArrays(np.linalg.inv(vehicle.M), vehicle.K, vehicle.C, vehicle.gravity, np.linalg.inv(K_eff),
                         vehicle.wheel_dofs.astype(np.int64), wheel_x0.astype(float), float(speed),
                         np.ascontiguousarray(vehicle.static_wheel_loads, float))


def contact_params(contact: ContactLaw) -> ContactParams:
    kind, G, k_lin, p0 = contact.kernel_params()
    return ContactParams(int(kind), float(G), float(k_lin), float(p0), float(contact.static_compression()))


def initial_state(static: StaticSolver, T: TrackArrays, Vh: VehicleArrays, n_groups: int,
                  g_start: np.ndarray, dt: float) -> State:
    """Static equilibrium at t = 0 with the convected velocities and the accelerations of the
    equations of motion (M a = -C v for the track, M_v qdd = -C_v qd for the vehicle: the static
    forces balance)."""
    track, veh = static.track, static.vehicle
    x0 = Vh.wheel_x0
    u0, q0 = static.state(x0)
    u1, q1 = static.state(x0 + Vh.speed * dt)
    v0 = (u1 - u0) / dt
    qd0 = (q1 - q0) / dt
    n, nw = track.n_dofs, len(x0)
    a0 = np.zeros(n)
    band_solver(T.M_factor.shape[1])(T.M_factor, T.M_inv_d, -(track.C @ v0), a0)
    qdd0 = Vh.M_inv @ (-(veh.C @ qd0))
    bwm = (T.M_rows.shape[1] - 1) // 2
    n_static = n if n_groups else 0
    st = State(u0.copy(), v0.copy(), a0, np.zeros(n + 2 * bwm), q0.copy(), qd0.copy(), qdd0.copy(),
               qdd0.copy(), np.full(nw, float(static.contact.kernel_params()[3])), np.zeros((4 * nw, n)),
               np.zeros(4 * nw, np.int64), np.zeros(4 * nw, np.int64), np.zeros((4 * nw, n_static)),
               -np.ones(nw, np.int64), np.zeros(nw, np.int64), g_start.copy(), g_start.copy(),
               np.zeros(1, np.int64), np.zeros(1), np.zeros(nw, np.int64), np.zeros(2, np.int64),
               np.zeros(T.rear_dofs.shape[0]))
    st.y1[bwm:bwm + n] = (4.0 / (dt * dt)) * st.u + (4.0 / dt) * st.v + st.a  # kernel's _newmark_y1
    return st
