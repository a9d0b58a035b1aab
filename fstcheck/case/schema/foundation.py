"""The ``[foundation]`` table: rigid bed or a simply supported viaduct span (seed 000)."""
from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from fstcheck.case.messages import fail
from fstcheck.case.schema.fields import (Area, CaseTable, Damping, Density, Length, LengthAny,
    LengthNN, LossFactor, Modulus, Poisson, SecondMoment, Stiffness, require_keys)



_VIADUCT_KEYS = ("span", "density", "youngs_modulus", "area", "second_moment", "loss_factor",
                 "bearing_stiffness", "bearing_damping", "bearing_loss_factor",
                 "lateral_second_moment", "torsion_constant", "polar_second_moment",
                 "poisson_ratio", "bearing_lateral_positions", "bearing_lateral_stiffness",
                 "bearing_lateral_damping", "bearing_depth", "slab_underside_height")


class FoundationModel(CaseTable):
    """Rigid bed (default) or a simply supported viaduct span on bearings (seed 000)."""

    type: Literal["rigid", "viaduct"] = "rigid"
    span: Length | None = None
    density: Density | None = None
    youngs_modulus: Modulus | None = None
    area: Area | None = None
    second_moment: SecondMoment | None = None
    loss_factor: LossFactor = 0.0
    bearing_stiffness: Stiffness | None = None  # one bearing (one at each span end)
    bearing_damping: Damping | None = None
    bearing_loss_factor: LossFactor | None = None
    # spatial model only (run.model = "spatial"): the girder's lateral bending and torsion and
    # the bearings' lateral rates and positions
    lateral_second_moment: SecondMoment | None = Field(None, description=(
        "viaduct, spatial model: second moment of area of the girder about its vertical axis "
        "(lateral bending)"))
    torsion_constant: SecondMoment | None = Field(None, description=(
        "viaduct, spatial model: St Venant torsion constant J of the girder"))
    polar_second_moment: SecondMoment | None = Field(None, description=(
        "viaduct, spatial model: polar second moment of area of the girder about its centroid "
        "(its roll inertia is density x I_p); default second_moment + lateral_second_moment"))
    poisson_ratio: Poisson = Field(0.2, description=(
        "viaduct, spatial model: Poisson's ratio of the girder, G = E/(2(1 + nu)); default 0.2 "
        "(concrete, EN 1992-1-1 §3.1.3)"))
    bearing_lateral_positions: list[LengthAny] | None = Field(None, description=(
        "viaduct, spatial model: lateral position y of each bearing of a span end, from the "
        "track centre line above the girder's centre line, right positive (two or more "
        "different values); bearing_stiffness and bearing_damping are shared equally among them"))
    bearing_lateral_stiffness: Stiffness | None = Field(None, description=(
        "viaduct, spatial model: lateral stiffness of a span end's bearings together"))
    bearing_lateral_damping: Damping | None = Field(None, description=(
        "viaduct, spatial model: lateral damping of a span end's bearings together; default 0"))
    bearing_depth: LengthNN | None = Field(None, description=(
        "viaduct, spatial model: depth below the girder's centroid of the bearings' seat, "
        "where their lateral force acts (the girder underside)"))
    slab_underside_height: LengthNN | None = Field(None, description=(
        "viaduct, spatial model: height of the slab underside above the girder's centroid "
        "(girder top above its centroid + installed height of the isolators)"))

    @model_validator(mode="after")
    def _check(self) -> "FoundationModel":
        if self.type == "rigid":
            extra = [k for k in _VIADUCT_KEYS if k in self.model_fields_set]
            if extra:
                fail((extra[0],), 'only for type = "viaduct" (the foundation is rigid)')
            return self
        require_keys(self, ("span", "density", "youngs_modulus", "area", "second_moment",
                        "bearing_stiffness"), 'type = "viaduct"')
        if self.bearing_damping is None and self.bearing_loss_factor is None:
            fail(("bearing_damping",), 'missing required key (type = "viaduct": give '
                 'bearing_damping or bearing_loss_factor)')
        return self

    @property
    def mass_per_length(self) -> float | None:
        if self.density is None or self.area is None:
            return None
        return self.density * self.area
