"""Case -> spatial model: the one place where a validated case becomes the coupled solver's inputs.

:func:`build_spatial_model` does for the coupled spatial model (35-DOF car on two rails, slabs
with lateral and roll motion) what :func:`fstcheck.model.build_vertical_model` does for the
vertical one, with the same rules imported, not copied: the time step
(:func:`fstcheck.solve.time.default_time_step`), the end margin (:func:`fstcheck.model.default_margin`),
the start position, lead-in and evaluation zone (:func:`fstcheck.solve.time.make_timeline`), the
track length (:func:`fstcheck.solve.time.required_length`) and the irregularity with its ramp-in
(:func:`fstcheck.model.irregularity_model`) and the moving window (the vertical model's rule
:func:`fstcheck.model.use_moving_window`; rear margin
:func:`fstcheck.solve.time.timeline.rear_margin`, front margin :data:`WINDOW_FRONT_MARGIN`).

Model x is the position along the track model (m, 0 at its start), the vertical model's
full-track coordinate; a curve's :class:`~fstcheck.track.curve.CurveLayout` is laid out in the
same x. Frames and signs: x forward, y right, z down (:mod:`fstcheck.vehicle.spatial`); rail
inputs as :func:`fstcheck.irregularity.rails.rail_inputs` (docs/model.md, "Spatial model").
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from fstcheck.contact.layer import layer_from_case
from fstcheck.errors import CaseError
from fstcheck.irregularity.rails import rail_inputs, sample_components
from fstcheck.model import (default_margin, irregularity_model, sample_spacing, shortest_wavelength,
                            use_moving_window)
from fstcheck.results import ChannelKey
from fstcheck.solve.spatial.coupled_types import CoupledInputs, RailExcitation, TrackSensor
from fstcheck.solve.spatial.rigid_track import system_from_vehicle
from fstcheck.solve.time import default_time_step, make_timeline, required_length
from fstcheck.solve.time.timeline import WINDOW_FRONT_MARGINS, rear_margin
from fstcheck.solve.time.excitation import PAD, Irregularity, make_irregularity, profile_values
from fstcheck.track import cell_length, model_length, track_spec_from_case
from fstcheck.track.curve import CurveLayout, curve_layout_for_run, track_segments_in_run
from fstcheck.track.spatial_assemble import build_spatial_track
from fstcheck.track.spatial_case import spatial_track_geometry
from fstcheck.track.spatial_system import SIDES, SpatialTrackGeometry, SpatialTrackSystem
from fstcheck.track.spec import TrackSpec
from fstcheck.vehicle import build_vertical_vehicle
from fstcheck.vehicle.spatial import build_spatial_vehicle
from fstcheck.vehicle.spatial_params import spatial_params_from_case

__all__ = ["SpatialModel", "build_spatial_model", "friction_coefficients", "rail_excitation",
           "track_sensors", "curve_layout", "excitation_spacing", "DEFAULT_FRICTION",
           "EXCITATION_SAMPLES_PER_WAVELENGTH", "DEFAULT_FLOOR_HEIGHT", "floor_points",
           "WINDOW_FRONT_MARGIN", "spatial_window_length", "track_extent"]

#: Wheel-rail friction coefficient (-) of tread and flange when the case gives none
#: (``run.friction_tread`` / ``run.friction_flange``): 0.3, dry clean rail. This is the value of
#: the OpenVSD code's contact force routine and the common textbook value for dry steel on steel
#: in rolling contact (Iwnicki (2006), wheel-rail contact chapter); wet or contaminated rail
#: lies at 0.1-0.2. It enters the saturated creep forces (Shen, Hedrick & Elkins (1983)) and
#: with them Q and the derailment coefficient.
DEFAULT_FRICTION = 0.3

#: Height (m) of the car-body floor above the rail where the floor accelerations are taken when
#: the case gives no ``vehicle.floor_height``. ASSUMED: 1.25 m, the high-platform height of
#: Chinese EMU stations, to which the floor of such cars is built; GB/T 5599-2019 measures on
#: the floor above the bogie centres (the points ``front``/``rear``), here on the centre line.
DEFAULT_FLOOR_HEIGHT = 1.25

#: Rail inputs are given every ``dx`` (m) with at least this many samples per shortest harmonic
#: wavelength (harmonic waves are vertical only and evaluated analytically).
EXCITATION_SAMPLES_PER_WAVELENGTH = 20.0

#: Track (m) a moving window keeps ahead of the car at least (the vertical model's
#: WINDOW_FRONT_MARGINS x margin where that is longer). Chosen when the rails' lateral
#: acceleration RMS on the seed 002 track at 50 m/s came out +12 % with 45 m ahead and -2 % with
#: 75 m (tests/test_spatial_coupled_lateral.py); most of that was the window's former free rear
#: end: with the held rear node (:func:`fstcheck.solve.time.timeline.rear_boundary`) +1.75 % with 45 m ahead.
WINDOW_FRONT_MARGIN = 60.0


@dataclass(frozen=True)
class SpatialModel:
    """The coupled solver's inputs of one condition plus what the solver block reports.

    ``inputs`` the :class:`CoupledInputs`; ``spec`` the whole-track spec; ``lead_in``,
    ``distance``, ``margin`` (m) as the vertical model; ``zone`` the evaluation zone (m, model
    x of the fixed track points the whole car passes after the lead-in); ``x_lead0`` model x of
    the leading wheelset at t = 0 (m); ``lead_in_steps``, ``evaluation_steps`` time steps of
    the lead-in and of the evaluated travel; ``friction`` (tread, flange) coefficients (-);
    ``vertical_profile`` the vertical model's profile of the same case and condition (the
    vertical rail input is this profile evaluated on the excitation grid); ``floor_points``
    name -> arm (m, x forward, y right, z down) of the floor points ``front``, ``mid``, ``rear``
    from the car body's centre of gravity; ``notes`` facts for the solver block.
    """

    inputs: CoupledInputs
    spec: TrackSpec
    lead_in: float
    distance: float
    margin: float
    zone: tuple[float, float]
    x_lead0: float
    lead_in_steps: int
    evaluation_steps: int
    friction: tuple[float, float]
    vertical_profile: Irregularity
    floor_points: dict[str, np.ndarray]
    notes: tuple[str, ...] = ()

    @property
    def track(self) -> SpatialTrackSystem:
        return self.inputs.track

    @property
    def time_step(self) -> float:
        return self.inputs.time_step

    @property
    def dofs(self) -> int:
        return self.inputs.track.n_dofs + self.inputs.vehicle.n_dofs

    @property
    def lead_in_time(self) -> float:
        return self.lead_in_steps * self.inputs.time_step

    @property
    def run_start(self) -> float:
        """Model x (m) of the car centre at the end of the lead-in, where the evaluation starts."""
        return self.inputs.x_start + self.lead_in

    def track_segments(self) -> dict[str, tuple[float, float]]:
        """The curve's segments in the evaluated run (model x of the car centre, m;
        :func:`fstcheck.track.curve.track_segments_in_run`); empty on tangent track."""
        if self.inputs.curve is None:
            return {}
        return track_segments_in_run(self.inputs.curve, self.run_start, self.distance)

    def unbalanced_lateral_acceleration(self) -> float | None:
        """Unbalanced lateral acceleration (m/s^2, + outwards) in the middle of the circular
        curve at the condition's speed (:meth:`CurveLayout.unbalanced_lateral_acceleration`,
        EN 13803 a_q); None on tangent track."""
        curve = self.inputs.curve
        if curve is None:
            return None
        x0, x1 = curve.segment_bounds()["circular"]
        return float(curve.unbalanced_lateral_acceleration(0.5 * (x0 + x1), self.inputs.speed))


def friction_coefficients(run) -> tuple[float, float]:
    """(tread, flange) friction coefficients (-): ``run.friction_tread`` and
    ``run.friction_flange``, else :data:`DEFAULT_FRICTION`; the flange value defaults to the
    tread value (one coefficient for dry rail)."""
    tread = getattr(run, "friction_tread", None)
    tread = DEFAULT_FRICTION if tread is None else float(tread)
    flange = getattr(run, "friction_flange", None)
    return tread, tread if flange is None else float(flange)


def excitation_spacing(profile_dx: float, harmonic_wavelength: float | None) -> float:
    """Spacing (m) of the rail-input grid: the vertical profile's sample spacing ``profile_dx``
    (m), divided by the smallest whole number that makes it at most lambda_h / 20 of the
    shortest harmonic wave (m; None: no harmonic wave, the spacing itself). The coupled solver
    evaluates the rail inputs by the cubic B-spline through the samples, as the vertical model
    evaluates its profile, so on the vertical model's own grid the two run over the same
    spline (measured: the same indicators to five digits as on a grid 13 times finer;
    docs/model.md); the harmonic waves, which the vertical model evaluates analytically, are
    sampled finely enough for the spline. A whole divisor keeps the vertical model's sample
    points on the grid."""
    if not harmonic_wavelength:
        return profile_dx
    limit = harmonic_wavelength / EXCITATION_SAMPLES_PER_WAVELENGTH
    return profile_dx / max(1, math.ceil(profile_dx / limit - 1e-9))


def rail_excitation(irr_spec: dict, vertical: Irregularity, length: float, dx: float
                    ) -> RailExcitation:
    """The four irregularity components as rail inputs on x = x0, x0 + dx, ... >= ``length``
    (m, model x; x0 = ``vertical.x0``, the start of the profile).

    Vertical profile: ``vertical``, the vertical model's :class:`Irregularity` (B-spline of its
    samples, harmonic waves, ramp-in), so the two models run over the same rail. Alignment,
    cross level and gauge: :func:`~fstcheck.irregularity.rails.sample_components` of
    ``irr_spec`` (SI ``[irregularity]`` mapping) on the vertical model's sample grid, each
    through the same C2 B-spline and the same ramp-in (:func:`make_irregularity`). Combined by
    :func:`~fstcheck.irregularity.rails.rail_inputs`: z_L = z_v - c/2, z_R = z_v + c/2,
    y_L = y_a - g/2, y_R = y_a + g/2 (m, z down, y right; EN 13848-1 components).
    """
    x0 = float(vertical.x0)
    x = x0 + dx * np.arange(int(math.ceil((length - x0) / dx - 1e-9)) + 1)
    grid = vertical.dx * np.arange(len(vertical.coef) - 2 * PAD)  # the vertical samples' positions
    parts = sample_components(irr_spec, grid)
    ramp = (vertical.ramp_start, vertical.ramp_end)

    def smooth(samples: np.ndarray) -> np.ndarray:
        if not np.any(samples):
            return np.zeros_like(x)
        return profile_values(make_irregularity(vertical.x0, vertical.dx, samples, ramp), x)

    rails = rail_inputs(profile_values(vertical, x), smooth(parts.alignment),
                        smooth(parts.cross_level), smooth(parts.gauge))
    return RailExcitation(x0=x0, dx=float(dx), z=np.column_stack([rails.z_left, rails.z_right]),
                          y=np.column_stack([rails.y_left, rails.y_right]))


def _rail_points(track: SpatialTrackSystem, xc: float) -> dict[str, float]:
    """Model x of the rail evaluation points nearest ``xc`` (m): the fastener (``support``),
    the middle of its span (``mid_span``) and, on a slab bed, the middle of the slab
    (``mid_slab``) and of the joint behind it (``slab_joint``), as the vertical model."""
    fx = np.unique(np.round(track.fastener_x, 9))
    i = min(int(np.argmin(np.abs(fx - xc))), len(fx) - 2)
    points = {"support": float(fx[i]), "mid_span": float(0.5 * (fx[i] + fx[i + 1]))}
    if track.slab_x:
        k = _slab_near(track, xc)
        points["mid_slab"] = float(0.5 * (track.slab_x[k][0] + track.slab_x[k][-1]))
        points["slab_joint"] = float(0.5 * (track.slab_x[k][-1] + track.slab_x[k + 1][0]))
    return points


def _slab_near(track: SpatialTrackSystem, xc: float) -> int:
    centres = np.array([0.5 * (s[0] + s[-1]) for s in track.slab_x])
    return min(int(np.argmin(np.abs(centres - xc))), len(centres) - 2)


def track_sensors(track: SpatialTrackSystem, zone: tuple[float, float], window: bool = False
                  ) -> tuple[TrackSensor, ...]:
    """Track points recorded in the middle of the evaluation zone ``zone`` (m): each rail's
    running surface at the rail points of the vertical model (support, mid_span, mid_slab,
    slab_joint), vertical and lateral, and the slab centroid line at mid_slab and slab_end
    (the slab's front end), vertical and lateral. Keys: ``rail_disp`` with ``side``,
    ``slab_disp`` without (their accelerations change only the quantity). With ``window``
    ``track`` is a moving window of whole cells: the points are found on the cell image of the
    zone's middle inside the window and placed back by the same whole cells (fixed model x)."""
    xc = 0.5 * (zone[0] + zone[1])
    shift = 0.0
    if window and track.period > 0.0:
        shift = track.period * max(0, math.ceil((xc - 0.5 * track.length) / track.period))
    xc -= shift
    out = []
    for point, x in _rail_points(track, xc).items():
        for side in SIDES:
            for direction in ("vertical", "lateral"):
                out.append(TrackSensor("rail", direction, x + shift, side,
                                       ChannelKey("rail_disp", direction, side=side, point=point)))
    if track.slab_x:
        k = _slab_near(track, xc)
        slab = track.slab_x[k]
        for point, x in (("mid_slab", 0.5 * (slab[0] + slab[-1])), ("slab_end", slab[-1])):
            for direction in ("vertical", "lateral"):
                out.append(TrackSensor("slab", direction, float(x) + shift, None,
                                       ChannelKey("slab_disp", direction, point=point)))
    if track.girder_x:
        out.extend(_deck_sensors(track, out, xc))
    return tuple(out)


def _deck_sensors(track: SpatialTrackSystem, sensors: list[TrackSensor], xc: float
                  ) -> list[TrackSensor]:
    """On a viaduct, as the vertical model: each vertical rail and slab displacement sensor
    again relative to the girder below (``deck_rel_<quantity>``, the FST's own deformation; the
    girder's deflection is a bridge check), and the girder's centre line at mid-span of the span
    nearest ``xc`` (m; ``bridge_disp``)."""
    out = [replace(s, key=replace(s.key, quantity="deck_rel_" + s.key.quantity),
                   relative_to_girder=True) for s in sensors if s.direction == "vertical"]
    mid = min((0.5 * (xs[0] + xs[-1]) for xs in track.girder_x), key=lambda m: abs(m - xc))
    out.append(TrackSensor("girder", "vertical", float(mid), None,
                           ChannelKey("bridge_disp", point="mid_span")))
    return out


def spatial_window_length(car_length: float, margin: float, period: float) -> float:
    """Length (m) of the spatial model's moving window: the vertical model's rear margin
    (:func:`fstcheck.solve.time.timeline.rear_margin`, whole cells of ``period`` m), the car
    (``car_length`` m), the front margin max(:data:`WINDOW_FRONT_MARGIN`,
    WINDOW_FRONT_MARGINS x ``margin`` m) and one cell of travel."""
    front = max(WINDOW_FRONT_MARGIN, WINDOW_FRONT_MARGINS * margin)
    return rear_margin(margin, True, period) + car_length + front + period


def curve_layout(condition, run_start: float, run_length: float, gauge: float,
                 key: str = "transition_length") -> CurveLayout | None:
    """The condition's curve in model x (None on tangent track):
    :func:`fstcheck.track.curve.curve_layout_for_run` with the evaluation starting at
    ``run_start`` (m, the car centre at the end of the lead-in) over ``run_length`` (m), so that
    the lead-in runs on tangent track (the run starts from the tangent-track static
    equilibrium) and the evaluation from the start of the entry transition.

    A canted curve without an entry (or exit) transition is refused (CaseError naming ``key``):
    its cant would step from 0 to h at one point, i.e. each rail would jump by h/2, which no
    track has and the wheel-rail contact cannot follow."""
    if condition.curve_radius is None:
        return None
    cant = condition.cant or 0.0
    for length, name in ((condition.entry_transition, "entry"), (condition.exit_transition, "exit")):
        if cant > 0.0 and not length > 0.0:
            raise CaseError(f"a canted curve needs an {name} transition: without one the cant steps "
                            f"by {cant * 1e3:g} mm at a point (each rail by {cant * 5e2:g} mm); give "
                            "the transition length (ASSUMED if the source gives none)", key=key)
    return curve_layout_for_run(condition, run_start, run_length, gauge)


def floor_points(vehicle, bogie_centre_spacing: float, cg_height: float) -> dict[str, np.ndarray]:
    """Arms (m) from the car body's centre of gravity (``cg_height`` m above the rail) of the
    floor points above the front bogie centre, the car centre and the rear bogie centre
    (``bogie_centre_spacing`` m apart), on the centre line at ``vehicle.floor_height`` (m
    above the rail; :data:`DEFAULT_FLOOR_HEIGHT` when absent). z is down: the floor below the
    centre of gravity has a positive arm."""
    floor = getattr(vehicle, "floor_height", None)
    depth = cg_height - (DEFAULT_FLOOR_HEIGHT if floor is None else float(floor))
    half = 0.5 * bogie_centre_spacing
    return {name: np.array([x, 0.0, depth]) for name, x in (("front", half), ("mid", 0.0),
                                                           ("rear", -half))}


def track_extent(spec: TrackSpec, run, car, margin: float) -> tuple[float, bool]:
    """(length in m of the track model to build, moving window used) for ``run`` (the case's
    ``[run]``: lead-in, distance, ``moving_window``) with ``car`` (its ``length`` in m, the
    timeline's car: :func:`fstcheck.vehicle.build_vertical_vehicle`) and end
    margins of ``margin`` m: the window of :func:`spatial_window_length` where the vertical
    model's rule :func:`fstcheck.model.use_moving_window` takes one (``run.moving_window``, or
    unset: cells up to its measured length; never on a viaduct or where the window is not
    shorter), else the full track (:func:`fstcheck.solve.time.required_length`)."""
    full = required_length(car, run.lead_in, run.distance, margin)
    period = cell_length(spec)
    window_m = model_length(spec, spatial_window_length(car.length, margin, period))
    if use_moving_window(getattr(run, "moving_window", None), spec.viaduct is not None, period,
                         window_m, model_length(spec, full)):
        return window_m, True
    return full, False


def _condition_key(case, condition, name: str) -> str:
    """``condition[i].<name>``: the dotted key of a condition's value (messages)."""
    index = next((i for i, c in enumerate(case.conditions) if c.name == condition.name), None)
    return name if index is None else f"condition[{index}].{name}"


def _check_case(case) -> str | None:
    """The case's file; CaseError for what the spatial model cannot run (a train of cars) or
    lacks (the wheel and rail profiles of the contact)."""
    file = str(case.source_file) if getattr(case, "source_file", None) else None
    if int(getattr(case.vehicle, "cars", 1) or 1) != 1:
        raise CaseError("the spatial model runs one car: set vehicle.cars = 1 or "
                        'run.model = "vertical"', file=file, key="vehicle.cars")
    for key, value, presets in (("vehicle.wheel_profile", case.vehicle.wheel_profile, '"s1002", "conical"'),
                                ("track.rail.profile", case.track.rail.profile, '"uic60", "circular"')):
        if value is None:
            raise CaseError(f"missing required key (needed by the spatial model's wheel-rail "
                            f'contact): a preset ({presets}) or a profile file; or run.model = '
                            '"vertical"', file=file, key=key)
    return file


def build_spatial_model(case, condition, geometry: SpatialTrackGeometry | None = None
                        ) -> SpatialModel:
    """Assemble the coupled spatial model of ``condition`` of ``case`` (``geometry`` overrides
    the track cross-section data of :func:`fstcheck.track.spatial_case.spatial_track_geometry`).
    A value the model cannot take raises :class:`CaseError` naming the key and the case file."""
    file = _check_case(case)
    try:
        return _assemble(case, condition, geometry, file)
    except CaseError as err:
        if err.file:
            raise
        raise CaseError(err.message, file=file, key=err.key) from None


def _assemble(case, condition, geometry: SpatialTrackGeometry | None, file: str | None) -> SpatialModel:
    run = case.run
    spec = track_spec_from_case(case.track, case.foundation, run)
    vertical_car = build_vertical_vehicle(case.vehicle)  # the timeline's car length and margins
    speed = condition.speed
    irr_spec = condition.irregularity_model(case.irregularity).as_spec()
    f_cut = run.rail_max_frequency or 2000.0
    dt = run.time_step or default_time_step(speed, shortest_wavelength(irr_spec), f_cut)
    margin = run.track_margin or default_margin(spec)
    lead_in, distance = run.lead_in, run.distance
    full_length = required_length(vertical_car, lead_in, distance, margin)
    period = cell_length(spec)
    built, window = track_extent(spec, run, vertical_car, margin)
    track = build_spatial_track(spec, built, geometry or spatial_track_geometry(case, file))
    # the profile is that of the full-track run (same seed -> same rail under the wheels); a
    # window's model x is shifted by its longer rear margin (whole cells), as the vertical model's
    tl = make_timeline(vertical_car, lead_in, distance, margin)
    x_trail0 = tl.x_lead0 - vertical_car.length
    shift = make_timeline(vertical_car, lead_in, distance, margin, window, period).x_lead0 - tl.x_lead0
    tl = make_timeline(vertical_car, lead_in, distance, margin, window, period)
    length = max(full_length, model_length(spec, full_length)) + shift  # model x covered
    profile = irregularity_model(irr_spec, max(full_length, model_length(spec, full_length)),
                                 (x_trail0, x_trail0 + 0.5 * lead_in), shift)
    dx = excitation_spacing(sample_spacing(irr_spec),
                            min((h["wavelength"] for h in irr_spec.get("harmonic") or []), default=None))
    params = spatial_params_from_case(case.vehicle, file=file)
    vehicle = system_from_vehicle(build_spatial_vehicle(params))
    x_start = tl.x_lead0 - float(vehicle.wheelset_x[0])  # car centre at t = 0
    friction = friction_coefficients(run)
    n_lead = int(round(lead_in / (speed * dt)))
    n_eval = int(round(distance / (speed * dt)))
    curve = curve_layout(condition, x_start + lead_in, distance, spec.gauge,
                         _condition_key(case, condition, "transition_length"))
    inputs = CoupledInputs(
        track=track, vehicle=vehicle, layer=layer_from_case(case, *friction), speed=speed,
        time_step=dt, duration=(n_lead + n_eval) * dt, x_start=x_start,
        excitation=rail_excitation(irr_spec, profile, length, dx),
        curve=curve,
        sensors=track_sensors(track, tl.zone, window), evaluation_zone=tl.zone,
        integrator=run.integrator or "zhai", moving_window=window)
    return SpatialModel(inputs=inputs, spec=spec, lead_in=lead_in, distance=distance, margin=margin,
                        zone=tl.zone, x_lead0=tl.x_lead0, lead_in_steps=n_lead,
                        evaluation_steps=n_eval, friction=friction, vertical_profile=profile,
                        floor_points=floor_points(case.vehicle, params.bogie_centre_spacing,
                                                  params.car_body_cg_height),
                        notes=tuple(track.notes))
