"""The spatial track's cross-section data from a case: :func:`spatial_track_geometry`.

The whole-track :class:`fstcheck.track.spec.TrackSpec` (:func:`fstcheck.track.spec.track_spec_from_case`)
carries bending, masses and element rates; :class:`fstcheck.track.spatial_system.SpatialTrackGeometry`
adds what the spatial model needs beyond it. This module reads those values from the case keys
(``track.rail``, ``track.fastener``, ``track.support``, ``track.side_isolator``,
``track.slab``) and fills the documented defaults:

* rail roll inertia rho I_p, I_p = ``polar_second_moment`` or I_y + I_z (the "torsional inertia
  I_0" of Zhai (2020) ch. 2 track tables), rho = ``density`` or mass per length / area;
* rail torsional rigidity G J from ``torsion_constant`` and the shear modulus;
* fastener roll rates from the vertical rates and the rail foot width (:func:`pad_roll_rate`);
* isolator lateral positions from ``per_row`` and the slab width (:func:`strip_centre_positions`),
  side isolators on the slab's side faces (:func:`side_face_positions`);
* the isolators' lateral force at ``lateral_force_height`` above the slab underside;
* on a viaduct (``foundation``) the girder's lateral bending E I_z, torsion G J with
  G = E/(2(1 + nu)), roll inertia rho I_p (I_p = ``polar_second_moment`` or I_y + I_z, the polar
  moment about the centroid by the perpendicular-axis theorem), and the bearings' lateral rates,
  positions and depth (:func:`girder_section`).

Units SI: m, kg, N m/rad, N m s/rad, N m^2.
"""
from __future__ import annotations

from typing import Any

from fstcheck.errors import CaseError
from fstcheck.track.spatial_system import GirderSection, SpatialTrackGeometry

#: why a missing value is needed, in the error message
_WHY = "needed by the spatial track model"


def pad_roll_rate(vertical_rate: float, pad_width: float) -> float:
    """Roll rate (N m/rad, or N m s/rad for a damping) of a uniform pad of ``pad_width`` b (m)
    whose vertical rate is ``vertical_rate`` k (N/m, or N s/m).

    Derivation (statics of a Winkler strip): the pad carries k/b per metre of width; a roll phi of
    the rail foot about its centre compresses the pad at arm y by y phi, so the moment is
    M = int_{-b/2}^{b/2} (k/b) y^2 phi dy = k b^2 phi / 12. ASSUMED: the pad covers the whole foot
    width with a uniform rate (a pad narrower than the foot, or a clip's own roll stiffness,
    changes the value; give ``track.fastener.roll_stiffness`` then).
    """
    return vertical_rate * pad_width ** 2 / 12.0


def strip_centre_positions(count: int, width: float) -> tuple[float, ...]:
    """Lateral positions y (m, from the centre line) of ``count`` isolators of a row under a slab
    of ``width`` (m): each at the centre of one of ``count`` equal strips of the width,
    y_i = -w/2 + (i + 1/2) w/count. ASSUMED default (an isolator carries an equal share of the
    slab's width); give ``track.support.lateral_positions`` for a real layout."""
    return tuple((i + 0.5 - count / 2) * width / count for i in range(count))


def side_face_positions(count: int, width: float, file: str | None = None) -> tuple[float, ...]:
    """Lateral positions (m) of ``count`` side-mounted isolators of a slab end of ``width`` (m):
    half on each side face, y = -w/2 and +w/2. ASSUMED: "side-mounted" (seed 002 §3.3, Figures
    6-8) read as mounted on the slab's side faces. An odd count needs explicit positions
    (CaseError)."""
    if count % 2:
        raise CaseError(f"missing required key (count_per_end = {count} is odd: the default puts "
                        "half of the side isolators on each side face)", file=file,
                        key="track.side_isolator.lateral_positions")
    return (-width / 2,) * (count // 2) + (width / 2,) * (count // 2)


def _required(value: float | None, key: str, file: str | None, hint: str = "") -> float:
    if value is None:
        raise CaseError(f"missing required key ({_WHY}{hint})", file=file, key=key)
    return float(value)


def _rail_density(rail: Any, file: str | None) -> float:
    if rail.density is not None:
        return float(rail.density)
    return _required(None, "track.rail.density", file, "; or give track.rail.area")


def _rail_values(rail: Any, file: str | None) -> dict[str, float | None]:
    """Rail section data: heights, rho I_p, G J and the optional lateral Timoshenko data."""
    out: dict[str, float | None] = {
        "rail_foot_depth": _required(rail.foot_depth, "track.rail.foot_depth", file),
        "rail_head_height": _required(rail.head_height, "track.rail.head_height", file)}
    torsion = _required(rail.torsion_constant, "track.rail.torsion_constant", file)
    shear = _required(rail.shear_modulus, "track.rail.shear_modulus", file,
                      "; or give track.rail.poisson_ratio")
    density = _rail_density(rail, file)
    polar = rail.polar_second_moment
    if polar is None:
        polar = rail.second_moment + _required(
            rail.lateral_second_moment, "track.rail.lateral_second_moment", file,
            "; or give track.rail.polar_second_moment")
    out["rail_polar_inertia"] = density * polar
    out["rail_torsion_stiffness"] = shear * torsion
    if rail.lateral_shear_coefficient is not None:
        area = _required(rail.area, "track.rail.area", file,
                         "; needed for lateral_shear_coefficient")
        lateral = _required(rail.lateral_second_moment, "track.rail.lateral_second_moment", file)
        out["rail_lateral_shear_stiffness"] = rail.lateral_shear_coefficient * shear * area
        out["rail_lateral_rotary_inertia"] = density * lateral
    return out


def _fastener_roll(fastener: Any, foot_width: float | None, file: str | None
                   ) -> dict[str, float]:
    """Roll stiffness and damping of one fastener: given, or the pad rates over the foot width."""
    hint = "; or give track.rail.foot_width for the default k b^2/12"
    out = {}
    for name, vertical in (("roll_stiffness", fastener.vertical_stiffness),
                           ("roll_damping", fastener.vertical_damping)):
        value = getattr(fastener, name)
        if value is None:
            width = _required(foot_width, f"track.fastener.{name}", file, hint)
            value = pad_roll_rate(vertical or 0.0, width)
        out[f"fastener_{name}"] = float(value)
    return out


def _isolator_values(track: Any, file: str | None) -> dict[str, Any]:
    """Isolator lateral positions, side-isolator positions, depth and the slab's Poisson ratio."""
    slab, support, side = track.slab, track.support, track.side_isolator
    height = support.lateral_force_height or 0.0
    out: dict[str, Any] = {"slab_poisson_ratio": float(slab.poisson_ratio),
                           "isolator_depth": slab.thickness / 2 - height}
    if support.kind == "discrete":
        given = support.lateral_positions
        out["isolator_lateral_positions"] = (tuple(given) if given is not None else
                                             strip_centre_positions(support.per_row, slab.width))
    if side is not None and side.count_per_end > 0:
        given = side.lateral_positions
        out["side_isolator_lateral_positions"] = (
            tuple(given) if given is not None
            else side_face_positions(side.count_per_end, slab.width, file))
    return out


def girder_section(foundation: Any, file: str | None = None) -> GirderSection:
    """The :class:`GirderSection` of a validated ``[foundation]`` table of type "viaduct" (SI):
    E I_z from ``lateral_second_moment``, G J from ``torsion_constant`` with
    G = E/(2(1 + nu)) (``poisson_ratio``), rho I_p from ``density`` and ``polar_second_moment``
    (default ``second_moment`` + ``lateral_second_moment``: I_p = I_y + I_z about the centroid,
    the perpendicular-axis theorem), the bearings' lateral data (``bearing_lateral_damping``
    default 0). A missing required key raises :class:`CaseError` naming it (exit 2)."""
    fd = foundation

    def need(name: str, hint: str = "") -> Any:
        return _required(getattr(fd, name), f"foundation.{name}", file, hint)

    lateral = need("lateral_second_moment")
    polar = fd.polar_second_moment if fd.polar_second_moment is not None \
        else fd.second_moment + lateral
    E = fd.youngs_modulus
    positions = fd.bearing_lateral_positions
    if positions is None:
        raise CaseError(f"missing required key ({_WHY}: the lateral positions of a span end's "
                        "bearings)", file=file, key="foundation.bearing_lateral_positions")
    try:
        return GirderSection(
            lateral_bending_stiffness=E * lateral,
            torsion_stiffness=E / (2.0 * (1.0 + fd.poisson_ratio)) * need("torsion_constant"),
            polar_inertia=fd.density * polar, bearing_lateral_positions=tuple(positions),
            bearing_lateral_stiffness=need("bearing_lateral_stiffness"),
            bearing_lateral_damping=float(fd.bearing_lateral_damping or 0.0),
            bearing_depth=need("bearing_depth"),
            slab_underside_height=need("slab_underside_height"))
    except CaseError as err:
        raise CaseError(err.message, file=file, key=err.key) from None


def spatial_track_geometry(case: Any, file: str | None = None) -> SpatialTrackGeometry:
    """The :class:`SpatialTrackGeometry` of a validated case (its ``track`` table, SI values).

    ``file`` (default the case's source file) names the file in errors. A value the spatial
    model needs and neither the case nor its rail preset gives raises :class:`CaseError` naming
    the key (``track.rail.foot_depth``, ``track.rail.torsion_constant``,
    ``track.fastener.roll_stiffness`` without ``track.rail.foot_width``, ...), exit 2.
    Monolithic beds have no isolators (empty positions, no depth).
    """
    file = file if file is not None else (getattr(case, "source_file", "") or None)
    track = case.track
    values: dict[str, Any] = _rail_values(track.rail, file)
    values.update(_fastener_roll(track.fastener, track.rail.foot_width, file))
    if track.type != "monolithic":
        values.update(_isolator_values(track, file))
    foundation = getattr(case, "foundation", None)
    if foundation is not None and foundation.type == "viaduct":
        values["girder"] = girder_section(foundation, file)
    return SpatialTrackGeometry(**values)
