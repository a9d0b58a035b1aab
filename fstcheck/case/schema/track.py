"""The ``[track]`` table: gauge, rail, fasteners, slab, slab support, side isolators, joints."""
from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import Field, ValidationInfo, field_validator, model_validator

from fstcheck.case import geometry
from fstcheck.case.messages import fail
from fstcheck.vocab import (RAIL_PROFILE_PRESETS, RAIL_PROFILE_RESERVED, RAIL_PROFILE_SUFFIXES,
                            TrackType)
from fstcheck.case.schema.fields import (Area, CaseTable, Damping, DampingPerArea,
                                         DampingPerLength, Density, Inclination, Length, LengthAny,
                                         LengthNN, LossFactor, Mass, MassPerLength, Modulus, Poisson, Quantity,
                                         RotDamping, RotStiffness, SecondMoment, Stiffness, StiffnessPerArea,
                                         StiffnessPerLength, Str, profile_choice, require_keys,
                                        )

#: Timoshenko shear coefficient (0, 1]
ShearCoefficient = Annotated[float, Quantity("number", "positive", upper=1.0000001)]
IsolatorsPerRow = Annotated[int, Field(strict=True, ge=1, le=10)]
IsolatorsPerEnd = Annotated[int, Field(strict=True, ge=0, le=20)]

#: sanity limit of fasteners / isolator rows on one slab
MAX_ELEMENTS_PER_SLAB = 2000


class RailModel(CaseTable):
    """One rail. ``preset`` (chn60, uic60, chn50) fills values that are not given."""

    preset: Str | None = None
    model: Literal["euler", "timoshenko"] = "euler"  # extension
    youngs_modulus: Modulus
    second_moment: SecondMoment  # vertical bending, about the horizontal axis
    mass_per_length: MassPerLength
    area: Area | None = None
    shear_modulus: Modulus | None = None
    shear_coefficient: ShearCoefficient | None = None
    poisson_ratio: Poisson | None = None  # extension: gives shear_modulus if that is absent
    loss_factor: LossFactor = 0.0
    density: Density | None = None
    profile: Str | None = Field(None, description=(
        'rail head profile: a preset ("uic60", "circular"; "chn60" reserved) or a SIMPACK .prr '
        '/ two-column .csv file, relative to the case file'))
    crown_radius: Length | None = Field(None, description=(
        'crown radius of profile = "circular" (m; required there, only there)'))
    inclination: Inclination = Field(1 / 40, description=(
        'rail cant towards the track centre, tan of the angle: "1:40" (default), "1:20", '
        'or 0 for none'))
    lateral_second_moment: SecondMoment | None = None  # extension: about the vertical axis
    torsion_constant: SecondMoment | None = None  # extension: St Venant torsion constant
    polar_second_moment: SecondMoment | None = Field(None, description=(
        "polar second moment of area I_p of the section (m^4, spatial model: the rail's roll "
        "inertia is density x I_p); default second_moment + lateral_second_moment"))
    foot_width: Length | None = Field(None, description=(
        "width of the rail foot (m, spatial model): the pad width of the default "
        "track.fastener.roll_stiffness"))
    foot_depth: Length | None = Field(None, description=(
        "depth of the foot underside (pad top) below the rail's shear centre (m, spatial "
        "model)"))
    head_height: Length | None = Field(None, description=(
        "height of the running surface above the rail's shear centre (m, spatial model)"))
    lateral_shear_coefficient: ShearCoefficient | None = Field(None, description=(
        "Timoshenko shear coefficient of lateral bending (spatial model); absent: lateral "
        "bending is Euler-Bernoulli"))

    @model_validator(mode="before")
    @classmethod
    def _gauge_moved(cls, data: Any) -> Any:
        if isinstance(data, dict) and "gauge" in data:
            fail(("gauge",), "the gauge is a track value: give track.gauge (default 1435 mm)")
        return data

    @field_validator("profile")
    @classmethod
    def _profile(cls, value: str | None, info: ValidationInfo) -> str | None:
        if value is None:
            return None
        return profile_choice(value, info, RAIL_PROFILE_PRESETS + RAIL_PROFILE_RESERVED,
                              RAIL_PROFILE_SUFFIXES)

    @model_validator(mode="after")
    def _derive(self) -> "RailModel":
        if self.profile == "circular" and self.crown_radius is None:
            fail(("crown_radius",), 'missing required key (needed for profile = "circular")')
        if self.crown_radius is not None and self.profile != "circular":
            fail(("crown_radius",), 'only for profile = "circular"')
        if self.shear_modulus is None and self.poisson_ratio is not None:
            self.shear_modulus = self.youngs_modulus / (2 * (1 + self.poisson_ratio))
        if self.density is None and self.area is not None:
            self.density = self.mass_per_length / self.area
        if self.model == "timoshenko":
            require_keys(self, ("area", "shear_coefficient"), 'needed for model = "timoshenko"')
            if self.shear_modulus is None:
                fail(("shear_modulus",), 'missing required key (needed for model = '
                     '"timoshenko"; or give poisson_ratio)')
        return self

    @property
    def bending_stiffness(self) -> float:
        """E I (N m^2)."""
        return self.youngs_modulus * self.second_moment


class FastenerModel(CaseTable):
    """One fastener (rail pad) of one rail."""

    spacing: Length
    vertical_stiffness: Stiffness
    vertical_damping: Damping
    lateral_stiffness: Stiffness | None = None
    lateral_damping: Damping | None = None
    loss_factor: LossFactor | None = None  # extension: hysteretic, for frequency-domain models
    roll_stiffness: RotStiffness | None = Field(None, description=(
        "roll (rotational) stiffness of one fastener about the rail axis (N m/rad, spatial "
        "model); default vertical_stiffness x b^2/12, b = track.rail.foot_width (a uniform "
        "pad under the whole foot)"))
    roll_damping: RotDamping | None = Field(None, description=(
        "roll damping of one fastener (N m s/rad, spatial model); default vertical_damping x "
        "b^2/12, b = track.rail.foot_width"))


class SlabModel(CaseTable):
    """One slab. Mass and second moment derive from the dimensions unless given."""

    length: Length
    width: Length
    thickness: Length
    gap: LengthNN = 0.02
    density: Density = 2500.0
    youngs_modulus: Modulus
    poisson_ratio: Poisson = 0.2
    loss_factor: LossFactor = 0.0
    mass: Mass | None = None  # explicit total mass of one slab
    second_moment: SecondMoment | None = None  # explicit, whole cross-section

    @property
    def mass_total(self) -> float:
        """Mass of one slab (kg)."""
        if self.mass is not None:
            return self.mass
        return self.density * self.length * self.width * self.thickness

    @property
    def second_moment_total(self) -> float:
        """Second moment of the whole cross-section (m^4): explicit or width*thickness^3/12."""
        if self.second_moment is not None:
            return self.second_moment
        return self.width * self.thickness ** 3 / 12

    @property
    def mass_per_length(self) -> float:
        return self.mass_total / self.length

    @property
    def bending_stiffness(self) -> float:
        """E I of the whole slab (N m^2)."""
        return self.youngs_modulus * self.second_moment_total

    @property
    def pitch(self) -> float:
        """Distance between the starts of consecutive slabs: length + gap."""
        return self.length + self.gap


_DISCRETE_KEYS = ("spacing", "per_row", "end_offset", "vertical_stiffness", "vertical_damping",
                  "lateral_stiffness", "lateral_damping", "loss_factor", "lateral_positions",
                  "lateral_force_height")
_CONTINUOUS_KEYS = ("stiffness_per_area", "damping_per_area", "stiffness_per_length",
                    "damping_per_length", "width")


class SupportModel(CaseTable):
    """What carries the slab: discrete isolators (per isolator) or a continuous layer."""

    # discrete (steel springs), per isolator
    spacing: Length | None = None
    per_row: IsolatorsPerRow = 2
    end_offset: LengthNN | None = None
    vertical_stiffness: Stiffness | None = None
    vertical_damping: Damping | None = None
    lateral_stiffness: Stiffness | None = None
    lateral_damping: Damping | None = None
    loss_factor: LossFactor | None = None  # extension
    lateral_positions: list[LengthAny] | None = Field(None, description=(
        "lateral position y of each isolator of a row, from the track centre line, right "
        "positive (m, spatial model; per_row values); default: the centres of per_row equal "
        "strips of the slab width"))
    lateral_force_height: LengthNN | None = Field(None, description=(
        "height above the slab underside at which the isolators' lateral force acts (m, "
        "spatial model; also for the side isolators); default 0: the slab underside"))
    # continuous (rubber pad, damping pad, CA layer)
    stiffness_per_area: StiffnessPerArea | None = None
    damping_per_area: DampingPerArea | None = None
    stiffness_per_length: StiffnessPerLength | None = None
    damping_per_length: DampingPerLength | None = None
    width: Length | None = None  # extension: loaded width of the layer (default slab width)

    @model_validator(mode="after")
    def _check(self) -> "SupportModel":
        given = self.model_fields_set
        discrete = [k for k in _DISCRETE_KEYS if k in given]
        continuous = [k for k in _CONTINUOUS_KEYS if k in given]
        if discrete and continuous:
            fail((continuous[0],), "discrete-isolator keys (" + ", ".join(discrete)
                 + ") and continuous-layer keys (" + ", ".join(continuous)
                 + ") cannot be mixed")
        if not discrete and not continuous:
            fail((), "give discrete isolators (spacing, vertical_stiffness, vertical_damping) "
                 "or a continuous layer (stiffness_per_area or stiffness_per_length, with "
                 "damping_per_area or damping_per_length)")
        if discrete:
            require_keys(self, ("spacing", "vertical_stiffness", "vertical_damping"),
                     "discrete isolators")
        else:
            if (self.stiffness_per_area is None) == (self.stiffness_per_length is None):
                key = "stiffness_per_length" if self.stiffness_per_area is not None \
                    else "stiffness_per_area"
                fail((key,), "give exactly one of stiffness_per_area and stiffness_per_length")
            if self.damping_per_area is not None and self.damping_per_length is not None:
                fail(("damping_per_length",),
                     "give only one of damping_per_area and damping_per_length")
            if self.damping_per_area is None and self.damping_per_length is None:
                key = "damping_per_area" if self.stiffness_per_area is not None \
                    else "damping_per_length"
                fail((key,), "missing required key (continuous layer damping; "
                     "damping_per_area or damping_per_length)")
        return self

    @property
    def kind(self) -> str:
        """``"discrete"`` (isolators) or ``"continuous"`` (elastic layer)."""
        return "discrete" if self.spacing is not None else "continuous"

    def vertical_stiffness_per_length(self, slab_width: float) -> float:
        """Vertical stiffness per metre of track (N/m^2), whole slab width.

        Continuous: stiffness_per_length, or stiffness_per_area x (``width`` or slab width).
        Discrete: smeared per_row * k / spacing.
        """
        if self.kind == "discrete":
            assert self.vertical_stiffness is not None and self.spacing is not None  # validated
            return self.per_row * self.vertical_stiffness / self.spacing
        if self.stiffness_per_length is not None:
            return self.stiffness_per_length
        assert self.stiffness_per_area is not None  # validated: one of the two is given
        return self.stiffness_per_area * (self.width or slab_width)

    def vertical_damping_per_length(self, slab_width: float) -> float:
        """Vertical damping per metre of track (N s/m^2), like the stiffness."""
        if self.kind == "discrete":
            assert self.vertical_damping is not None and self.spacing is not None  # validated
            return self.per_row * self.vertical_damping / self.spacing
        if self.damping_per_length is not None:
            return self.damping_per_length
        assert self.damping_per_area is not None  # validated: one of the two is given
        return self.damping_per_area * (self.width or slab_width)


class SideIsolatorModel(CaseTable):
    """Side-mounted isolators at each slab end (seed 002), values per isolator."""

    count_per_end: IsolatorsPerEnd  # 0 = none (for with/without comparisons)
    vertical_stiffness: Stiffness
    vertical_damping: Damping
    lateral_stiffness: Stiffness | None = None
    lateral_damping: Damping | None = None
    lateral_positions: list[LengthAny] | None = Field(None, description=(
        "lateral position y of each side isolator of a slab end, from the track centre line, "
        "right positive (m, spatial model; count_per_end values); default: half on each side "
        "face of the slab, y = -+width/2 (even count_per_end); unused when count_per_end = 0"))


class JointModel(CaseTable):
    """Shear hinge between adjacent slabs (whole joint)."""

    vertical_stiffness: Stiffness
    vertical_damping: Damping = 0.0


def _check_lateral_positions(table: tuple[str, ...], positions: list[float] | None, count: int,
                             count_key: str, slab_width: float) -> None:
    """One lateral position per isolator (``count`` of them), all within the slab width."""
    if positions is None:
        return
    where = table + ("lateral_positions",)
    if len(positions) != count:
        fail(where, f"expected {count_key} = {count} positions, got {len(positions)}")
    outside = [y for y in positions if abs(y) > slab_width / 2 + geometry.TOLERANCE]
    if outside:
        fail(where, f"position {outside[0]:g} m is outside the slab (half width "
             f"{slab_width / 2:g} m)")


class TrackModel(CaseTable):
    type: TrackType
    gauge: Length = Field(1.435, description="track gauge (m), default 1435 mm")
    gauge_measuring_depth: Length = Field(0.014, description=(
        "depth below the running surface at which the gauge is measured (m): 14 mm "
        "(EN 13848-1, EN 15302); Chinese practice uses 16 mm"))
    rail: RailModel
    fastener: FastenerModel
    slab: SlabModel | None = None
    support: SupportModel | None = None
    side_isolator: SideIsolatorModel | None = None
    joint: JointModel | None = None

    @model_validator(mode="after")
    def _check(self) -> "TrackModel":
        t = self.type
        if t == "monolithic":
            for name in ("slab", "support", "side_isolator", "joint"):
                if getattr(self, name) is not None:
                    fail((name,), f'a monolithic track (rail on fasteners on a rigid bed) has no '
                         f'[track.{name}]')
            return self
        if self.slab is None:
            fail(("slab",), f'missing required table [track.slab] (track type "{t}")')
        if self.support is None:
            fail(("support",), f'missing required table [track.support] (track type "{t}")')
        slab, sup, fas = self.slab, self.support, self.fastener
        if t == "steel-spring-fst" and sup.kind != "discrete":
            fail(("support",), '"steel-spring-fst" needs discrete isolators: spacing, '
                 'vertical_stiffness, vertical_damping (per isolator)')
        if t in ("rubber-pad-fst", "slab-track") and sup.kind != "continuous":
            fail(("support",), f'"{t}" needs a continuous layer: stiffness_per_area (or '
                 'stiffness_per_length) and damping_per_area (or damping_per_length)')
        if slab.length / fas.spacing > MAX_ELEMENTS_PER_SLAB:
            fail(("slab", "length"), f"too many fasteners on one slab ({slab.length:g} m / "
                 f"{fas.spacing:g} m > {MAX_ELEMENTS_PER_SLAB})")
        if slab.length < 2 * fas.spacing - geometry.TOLERANCE:
            fail(("slab", "length"), f"slab shorter than two fastener spacings "
                 f"({slab.length:g} m < 2 x {fas.spacing:g} m)")
        if sup.spacing is not None:  # discrete isolators
            if sup.spacing > slab.length + geometry.TOLERANCE:
                fail(("support", "spacing"), f"isolator spacing longer than the slab "
                     f"({sup.spacing:g} m > {slab.length:g} m)")
            if slab.length / sup.spacing > MAX_ELEMENTS_PER_SLAB:
                fail(("support", "spacing"), f"too many isolator rows on one slab "
                     f"({slab.length:g} m / {sup.spacing:g} m > {MAX_ELEMENTS_PER_SLAB})")
            if sup.end_offset is not None:
                if 2 * sup.end_offset > slab.length + geometry.TOLERANCE:
                    fail(("support", "end_offset"), f"isolators outside the slab: end_offset "
                         f"{sup.end_offset:g} m is more than half the slab length "
                         f"({slab.length:g} m)")
            offsets = self.isolator_offsets()
            if offsets[0] < -geometry.TOLERANCE or offsets[-1] > slab.length + geometry.TOLERANCE:
                fail(("support", "end_offset"), "isolators outside the slab")
            _check_lateral_positions(("support",), sup.lateral_positions, sup.per_row,
                                     "per_row", slab.width)
            if sup.lateral_force_height is not None and sup.lateral_force_height > slab.thickness:
                fail(("support", "lateral_force_height"), f"above the slab top "
                     f"({sup.lateral_force_height:g} m > thickness {slab.thickness:g} m)")
        if self.side_isolator is not None and self.side_isolator.count_per_end > 0:
            # count_per_end = 0 switches the side isolators off (a with/without comparison
            # overrides only the count): the positions of the isolators it removes are unused
            _check_lateral_positions(("side_isolator",), self.side_isolator.lateral_positions,
                                     self.side_isolator.count_per_end, "count_per_end",
                                     slab.width)
        return self

    def fastener_offsets(self) -> list[float]:
        """Fastener positions on one slab, from its start (slab beds only)."""
        if self.slab is None:
            raise ValueError("a monolithic track has no slab")
        return geometry.fastener_offsets(self.slab.length, self.fastener.spacing)

    def isolator_offsets(self) -> list[float]:
        """Isolator row positions on one slab, from its start (discrete support only)."""
        if self.slab is None or self.support is None or self.support.spacing is None:
            raise ValueError("no discrete isolators")
        return geometry.isolator_offsets(self.slab.length, self.support.spacing,
                                         self.support.end_offset)
