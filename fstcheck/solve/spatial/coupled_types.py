"""Inputs and results of the coupled spatial vehicle-track solver (plain data, SI units).

The case side (:mod:`fstcheck.solve.spatial.from_case`) builds a :class:`CoupledInputs`; the
solver (:func:`fstcheck.solve.spatial.coupled.run_coupled`) returns a :class:`CoupledResult`;
:mod:`fstcheck.solve.spatial.histories` turns it into the typed channels of
:class:`fstcheck.results.Histories`. Frames: track frame x forward, y right, z down
(:mod:`fstcheck.vehicle.spatial`); model x is the position along the track model (m).
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from fstcheck.contact.layer import ContactLayer
from fstcheck.results import ChannelKey
from fstcheck.solve.spatial.rigid_track import RigidTrackSystem
from fstcheck.track.curve import CurveLayout
from fstcheck.track.spatial_system import SpatialTrackSystem

#: per-wheel fields of :attr:`CoupledResult.wheels` (last axis), vehicle/track frame, SI:
#: normal force N (N, >= 0), contact forces of the RAIL ON THE WHEEL force_x, force_y, force_z
#: (N; z down, so the wheel load is P = -force_z), contact angle (rad, + towards the flange),
#: lateral position of the wheelset relative to the rails' mean (m, + right)
WHEEL_RECORD = ("normal_force", "force_x", "force_y", "force_z", "contact_angle", "lateral_offset")

#: what a track sensor records at its point
SENSOR_DIRECTIONS = ("vertical", "lateral", "roll")


@dataclass(frozen=True)
class RailExcitation:
    """Rail irregularity inputs on a uniform grid x0 + dx * i (model x, m).

    ``z`` (n, 2) vertical and ``y`` (n, 2) lateral position of the left (column 0) and right
    (column 1) rail's running surface relative to the design geometry (m, z down, y right), as
    :func:`fstcheck.irregularity.rails.rail_inputs` combines vertical profile, alignment, cross
    level and gauge. Zero before the ramp-in, so that the run starts from static equilibrium.
    """

    x0: float
    dx: float
    z: np.ndarray
    y: np.ndarray


@dataclass(frozen=True)
class TrackSensor:
    """One recorded track quantity: the displacement, velocity and acceleration of a point.

    ``layer`` "rail" (running surface of the ``side`` rail at ``x``: head displacement of
    :meth:`fstcheck.track.spatial_system.SpatialTrackSystem.rail_head_displacement`), "slab"
    (the slab centroid line at ``x``; ``side`` None) or "girder" (a viaduct girder's centre
    line); ``direction`` one of :data:`SENSOR_DIRECTIONS`; ``x`` model position (m); ``key`` the
    channel identity of the displacement (its velocity/acceleration channels change only
    ``quantity``); ``relative_to_girder``: minus the girder's motion at the point below (the
    rail's lateral position, or the centre line; vertical only).
    """

    layer: Literal["rail", "slab", "girder"]
    direction: str
    x: float
    side: str | None
    key: ChannelKey
    relative_to_girder: bool = False


@dataclass(frozen=True)
class CoupledInputs:
    """Everything one run of the coupled spatial solver needs.

    ``track`` the assembled spatial track; ``vehicle`` the 35-DOF car's matrices
    (:func:`fstcheck.solve.spatial.rigid_track.system_from_vehicle`); ``layer`` the contact
    layer; ``speed`` (m/s); ``time_step`` (s); ``duration`` (s) simulated; ``x_start`` model
    position of the car centre at t = 0 (m); ``excitation`` the rail inputs; ``curve`` the curve
    layout in model coordinates (None = tangent); ``sensors`` the track points to record;
    ``evaluation_zone`` (m, model x) where element-force maxima are taken; ``record_every``
    steps between recorded samples; ``integrator`` of the vehicle ("zhai" explicit or
    "newmark"); ``q0`` an initial vehicle state (None = static equilibrium computed by the
    solver); ``moving_window``: ``track`` is a window of whole cells (slab + joint) that travels
    with the car (model x of the window = model x - whole cells; sensors, zone and excitation
    stay in model x), else the full track of the run.
    """

    track: SpatialTrackSystem
    vehicle: RigidTrackSystem
    layer: ContactLayer
    speed: float
    time_step: float
    duration: float
    x_start: float
    excitation: RailExcitation
    curve: CurveLayout | None = None
    sensors: tuple[TrackSensor, ...] = ()
    evaluation_zone: tuple[float, float] = (0.0, 0.0)
    record_every: int = 1
    integrator: Literal["zhai", "newmark"] = "zhai"
    q0: np.ndarray | None = None
    moving_window: bool = False


@dataclass(frozen=True)
class CoupledResult:
    """Recorded states of a coupled spatial run (n_out samples every ``record_every`` steps).

    ``time`` (n_out,) s; ``vehicle_q`` and ``vehicle_qdd`` (n_out, n_v): vehicle DOFs relative
    to the local track frame (m, rad) and their accelerations (m/s^2, rad/s^2; in a curve the
    track-frame accelerations of the body, i.e. what a floor accelerometer in the car measures
    minus gravity); ``car_x`` (n_out,) model position of the car centre (m); ``wheels``
    (n_out, n_wheelsets, 2, len(:data:`WHEEL_RECORD`)) per wheel [left, right];
    ``sensor_u``, ``sensor_v``, ``sensor_a`` (n_out, n_sensors) of :attr:`CoupledInputs.sensors`
    (m, m/s, m/s^2; rad for "roll"); ``element_force_max`` name -> (n_out,) largest element force
    in the evaluation zone (N), names ``fastener_vertical``, ``fastener_lateral``,
    ``isolator_vertical``, ``isolator_lateral``, ``foundation_vertical`` (dynamic part: total
    minus the static force) and the same with ``_total`` (total force, static part included;
    compression positive, lateral as |force|; one fastener, one rail's share of an isolator row,
    one rail's share of a slab's isolators: :func:`fstcheck.solve.spatial.coupled_setup.group_elements`);
    ``contact_loss_steps`` and ``flange_contact_steps`` (n_wheelsets, 2) step counts;
    ``info`` solver facts for the solver block (dofs, time step, wall time, steps, ...).
    """

    time: np.ndarray
    vehicle_q: np.ndarray
    vehicle_qdd: np.ndarray
    car_x: np.ndarray
    wheels: np.ndarray
    sensor_u: np.ndarray
    sensor_v: np.ndarray
    sensor_a: np.ndarray
    element_force_max: dict[str, np.ndarray] = field(default_factory=dict)
    contact_loss_steps: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), int))
    flange_contact_steps: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), int))
    info: dict[str, float | int | str] = field(default_factory=dict)

    def wheel_field(self, name: str) -> np.ndarray:
        """(n_out, n_wheelsets, 2) one field of :data:`WHEEL_RECORD`."""
        return self.wheels[..., WHEEL_RECORD.index(name)]


#: progress callback of long runs: (steps done, steps in all)
Progress = Callable[[int, int], None]
