"""Element matrices of the spatial track: torsion, section-point kinematics, fasteners, isolators.

Frame (as the spatial vehicle, :mod:`fstcheck.vehicle.spatial`): x forward, y to the right, z
DOWN, small angles, roll phi about x positive "right side down". A beam's section DOFs at a node
are its reference axis (rail: shear centre; slab: centroid) displacements w (z, m), v (y, m) and
roll phi (rad); a point of the section at arm (y, z) from the reference axis then moves by

    u_z = w + phi y,    u_y = v - phi z,    u_phi = phi

(rigid cross-section, u = t + theta x r). Bending in the two planes uses the Hermite beam
elements of :mod:`fstcheck.track.elements` with the slopes theta = dw/dx (pitch beta = -theta)
and psi = dv/dx (yaw); torsion is the two-node St Venant element below. Lateral bending and
torsion about the shear centre are uncoupled in the rail's stiffness (Vlasov warping neglected);
they couple through the fasteners, which act at the rail foot, and through the wheel loads, which
act at the rail head (seed 002 §2.1.2, rail on lateral, vertical and rotational point supports).

Sources: Przemieniecki, *Theory of Matrix Structural Analysis* (1968) ch. 5 (torsion element
stiffness) and ch. 11 (consistent mass of the torsion element, linear shape functions);
Timoshenko & Goodier (1970) §109 (Saint-Venant torsion constant of a solid rectangle).
"""
from __future__ import annotations

import numpy as np

#: Order of the section DOFs in :func:`section_point`: vertical w, lateral v, roll phi.
SECTION_DOFS: tuple[str, ...] = ("w", "v", "phi")
_SPRING = np.array([[1.0, -1.0], [-1.0, 1.0]])


def torsion_stiffness(GJ: float, length: float) -> np.ndarray:
    """Stiffness (2x2, N m/rad) of a St Venant torsion element (phi_1, phi_2).

    GJ torsional rigidity in N m^2, length in m; K = GJ/l [[1, -1], [-1, 1]] (Przemieniecki 1968
    ch. 5; governing equation GJ phi'' + m_x = 0, second order in x).
    """
    return GJ / length * _SPRING


def torsion_mass(polar_inertia: float, length: float) -> np.ndarray:
    """Consistent mass (2x2, kg m^2) of a torsion element; ``polar_inertia`` = rho I_p, the mass
    polar moment of inertia per length in kg m (= kg m^2/m), length in m.

    M = rho I_p l/6 [[2, 1], [1, 2]] from linear shape functions (Przemieniecki 1968 ch. 11,
    consistent mass).
    """
    return polar_inertia * length / 6.0 * np.array([[2.0, 1.0], [1.0, 2.0]])


def rectangle_torsion_constant(width: float, thickness: float, terms: int = 50) -> float:
    """St Venant torsion constant J (m^4) of a solid rectangle, width and thickness in m.

    Saint-Venant's series J = a b^3/3 [1 - 192 b/(pi^5 a) sum_{n odd} tanh(n pi a/(2 b))/n^5],
    a >= b the long and short sides (Timoshenko & Goodier 1970 §109); ``terms`` odd n are summed
    (the remainder after 50 is below 1e-12 relative).
    """
    a, b = max(width, thickness), min(width, thickness)
    n = 2.0 * np.arange(terms) + 1.0
    series = np.sum(np.tanh(n * np.pi * a / (2.0 * b)) / n ** 5)
    return float(a * b ** 3 / 3.0 * (1.0 - 192.0 * b / (np.pi ** 5 * a) * series))


def shear_modulus(youngs_modulus: float, poisson_ratio: float) -> float:
    """G = E/(2 (1 + nu)) in Pa of an isotropic material (E in Pa, nu dimensionless)."""
    return youngs_modulus / (2.0 * (1.0 + poisson_ratio))


def section_point(y: float, z: float) -> np.ndarray:
    """(3, 3) map from the section DOFs (w, v, phi) to the motion (u_z, u_y, phi) of a point at
    arm (y, z) in m (y right, z down) from the reference axis: u_z = w + phi y,
    u_y = v - phi z (rigid section, small angles; module docstring)."""
    return np.array([[1.0, 0.0, y], [0.0, 1.0, -z], [0.0, 0.0, 1.0]])


def head_load(vertical: float, lateral: float, height: float, offset: float = 0.0) -> np.ndarray:
    """Shear-centre loads (F_z in N, F_y in N, torque T_x in N m) of a force on the rail head.

    ``vertical`` F_z (N, positive down) and ``lateral`` F_y (N, positive right) act at a point
    ``height`` (m) above the shear centre and ``offset`` (m, positive right) beside it. By virtual
    work with :func:`section_point` (arm y = offset, z = -height): T_x = F_z offset + F_y height
    (statics, moment of the force about the x axis through the shear centre).
    """
    return section_point(offset, -height).T[:, :2] @ np.array([vertical, lateral])


def point_connection(top: np.ndarray, bottom: np.ndarray | None,
                     values: np.ndarray) -> np.ndarray:
    """Matrix (N/m, N m/rad, or damping) of springs between two section points.

    ``top``, ``bottom``: (3, 3) :func:`section_point` maps of the two ends (``bottom`` None: rigid
    ground); ``values``: (3,) spring rates in (u_z, u_y, phi) (N/m, N/m, N m/rad) or the damping
    rates (N s/m, N s/m, N m s/rad). The relative motion is d = B u with B = [top, -bottom], the
    matrix B^T diag(values) B on the DOFs (w, v, phi)_top then (w, v, phi)_bottom (6x6, or 3x3 on
    rigid ground): free of force under any common rigid motion of the two ends' points.
    """
    B = relative_motion(top, bottom)
    return B.T @ (np.asarray(values, float)[:, None] * B)


def relative_motion(top: np.ndarray, bottom: np.ndarray | None) -> np.ndarray:
    """B = [top, -bottom] (3x6; ``top`` alone on rigid ground): the relative motion (u_z, u_y,
    phi) of two section points (:func:`section_point` maps) from their sections' DOFs. The
    element force in each direction is values * (B u), positive in compression (top moving down,
    right, or rolling more than bottom)."""
    return top if bottom is None else np.hstack([top, -bottom])


def fastener_matrix(values: np.ndarray, foot_depth: float, slab_point: tuple[float, float] | None
                    ) -> np.ndarray:
    """Fastener (rail pad and clip) between the rail foot and the slab (or a rigid base).

    ``values`` (3,): vertical, lateral and roll rates (N/m, N/m, N m/rad; or damping N s/m,
    N s/m, N m s/rad) of one fastener; ``foot_depth`` (m): the rail foot below the rail's shear
    centre, where the pad's lateral force acts; ``slab_point`` (y, z) in m: the pad seat on the
    slab from the slab centroid (y of the rail, z = -thickness/2 on the top surface), None on a
    rigid base. Returns the 6x6 matrix on rail (w, v, phi) and slab (w, v, phi), or 3x3 on the
    rail only. Seed 002 §2.1.2: the rail on fastener points with vertical, lateral and rotational
    stiffness at the real fastener positions.
    """
    slab = None if slab_point is None else section_point(*slab_point)
    return point_connection(section_point(0.0, foot_depth), slab, values)


def fastener_motion(foot_depth: float, slab_point: tuple[float, float] | None) -> np.ndarray:
    """:func:`relative_motion` of a fastener: the rail foot (``foot_depth`` m below the shear
    centre) against the pad seat ``slab_point`` (y, z) in m on the slab, or a rigid base (None)."""
    slab = None if slab_point is None else section_point(*slab_point)
    return relative_motion(section_point(0.0, foot_depth), slab)


def isolator_matrix(vertical: float, lateral: float, arm: tuple[float, float],
                    base: tuple[float, float] | None = None) -> np.ndarray:
    """Isolator (steel spring or rubber bearing) under the slab, or a girder's bearing:
    ``vertical`` and ``lateral`` rate (N/m or N s/m) acting at ``arm`` (y, z) in m from the
    carried section's reference axis (its lateral position and the depth below the axis where
    its lateral force acts). ``base`` None: on a rigid foundation (3x3 on the carried section's
    (w, v, phi)); else the same point's arm (y, z) in m from the carrying section's axis (a
    viaduct girder under the slab; 6x6 on (w, v, phi) of both). Its own rotational stiffness is
    neglected."""
    return point_connection(section_point(*arm), None if base is None else section_point(*base),
                            np.array([vertical, lateral, 0.0]))


def isolator_motion(arm: tuple[float, float], base: tuple[float, float] | None = None
                    ) -> np.ndarray:
    """:func:`relative_motion` of an isolator or bearing of :func:`isolator_matrix` (``arm``,
    ``base`` (y, z) in m)."""
    return relative_motion(section_point(*arm), None if base is None else section_point(*base))
