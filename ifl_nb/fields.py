"""The one field registry: every editable field of a vehicle's uncertainty set.

Each :class:`FieldSpec` says where a field lives in the datasets (group and attribute, the
field path), how the uncertainty dialog shows it (tab, label, unit, the check applied to a
variation) and how the IFL pairs label it (the seed's short pair label and its place in the
seed's pair order).  :mod:`ifl_nb.parameters` (the uncertain parameters of a set) and
:mod:`ifl_nb.editor` (the dialog's model) both read this table; the datasets themselves are
the dataclasses of :mod:`ifl_nb.inp.datasets` (a test checks that every numeric field of
them is here).

Field paths are tuples from a dataset root, e.g. ``("mass", "ixx")``,
``("wheels", 1, "spin_axis", 0)``: :func:`value_at`, :func:`with_value` (a copy of the
objects on the path only) and :func:`assign` (in place) read and write them.

Units of the rate derivatives
-----------------------------
Static derivatives (``Cm_alpha``, ``Cy_beta``, the surfaces' ``Cm_delta`` ...) are per
degree.  The rate derivatives (``Ca_q``, ``Cz_q``, ``Cm_q``; ``Cy_p``, ``Cl_p``, ``Cn_p``;
``Cy_r``, ``Cl_r``, ``Cn_r``), the α-dot and β-dot derivatives and the surfaces'
deflection-rate derivatives are per radian of the non-dimensional rate: ``q c/2V``,
``p b/2V``, ``r b/2V``, ``α̇ c/2V``, ``β̇ b/2V``, ``δ̇ c/2V`` (axial, normal, pitch) or
``δ̇ b/2V`` (side, roll, yaw), the standard aeronautical definition and what the model
builds (:data:`ifl_nb.vehicle.loads.AERO_DERIVATIVES`, ``docs/equations.md``).  Their
units below say so (:data:`RATE_UNITS`).

The seed labels them otherwise: every aero line of its data files carries one "(1/deg)"
for the whole line, and its dialog shows "(1/deg/sec)" beside ``C_{m_q}``, ``C_{l_p}``,
``C_{n_r}`` and the β-dot/α-dot terms.  Taken literally, neither fits the seed's own numbers.
Isolated on the lifting body (``Cm_q = -0.5``, q̄ = 400 psf, S = 300 ft², c = 30 ft,
V = 700 ft/s, Iyy = 30000 slug-ft²), the model's ∂q̇/∂q due to ``Cm_q`` alone is
-1.29 1/s = q̄ S c Cm_q (c/2V)/Iyy, with a short-period pair at -0.82 ± 1.05j; read as
per deg/sec the same number gives -3438 1/s (a pole at -3400 rad/s), per rad/sec -60 1/s,
per degree of q c/2V -74 1/s.  Only the non-dimensional per-radian reading gives textbook
magnitudes (``Cl_p = -0.3``, ``Cn_r = -0.49``, ``Cz_q = -5`` per rad of the scaled rate),
so the seed's labels are taken as a heading, not as the unit of these entries.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import Any

__all__ = [
    "FIELDS",
    "RATE_UNITS",
    "FieldSpec",
    "assign",
    "dialog_rows",
    "dialog_tabs",
    "fields_of",
    "ifl_labels",
    "value_at",
    "with_value",
]


#: Unit of a rate derivative, by the non-dimensional rate it multiplies (module docstring)
RATE_UNITS: dict[str, str] = {
    "q": "1/rad of qc/2V",
    "p": "1/rad of pb/2V",
    "r": "1/rad of rb/2V",
    "alpha_dot": "1/rad of alpha-dot c/2V",
    "beta_dot": "1/rad of beta-dot b/2V",
    "delta_dot c": "1/rad of delta-dot c/2V",
    "delta_dot b": "1/rad of delta-dot b/2V",
}
_Q, _P, _R = RATE_UNITS["q"], RATE_UNITS["p"], RATE_UNITS["r"]
_AD, _BD = RATE_UNITS["alpha_dot"], RATE_UNITS["beta_dot"]
_DDC, _DDB = RATE_UNITS["delta_dot c"], RATE_UNITS["delta_dot b"]


@dataclass(frozen=True)
class FieldSpec:
    """One field of the uncertainty datasets.

    Attributes
    ----------
    group : str
        Dataset attribute holding it: ``"mass"``, ``"trajectory"``, ``"aero"`` (one object)
        or ``"surfaces"``, ``"engines"``, ``"wheels"``, ``"cmgs"``, ``"slosh"`` (lists).
    attr : str
        Attribute of the group object (``"ixx"``, ``"spin_axis"``).
    tab : str or None
        Dialog tab that shows it (None: not editable in the dialog).
    label : str or tuple of str
        Dialog label; a tuple of three for a vector (one per component).
    unit : str or None
        Unit shown in the dialog (ft, slug, deg, rad/sec ...).
    check : str
        Check of a variation: ``"mass"`` (the value must stay > 0), ``"damping"`` (should
        not exceed the nominal damping) or ``""``.
    ifl_label : str or None
        The seed's short pair label; ``{k}`` is the item number (1-based), ``{c}`` the
        component (x, y, z) of a vector varied one component at a time.
    ifl_rank : int or None
        Place in the seed's pair order within the group.
    """

    group: str
    attr: str
    tab: str | None
    label: str | tuple[str, ...] | None
    unit: str | None
    check: str | None
    ifl_label: str | None
    ifl_rank: int | None

    @property
    def is_vector(self) -> bool:
        return isinstance(self.label, tuple)


def _f(group, attr, tab, label, unit, check, ifl_label, ifl_rank) -> FieldSpec:
    return FieldSpec(group, attr, tab, label, unit, check or "", ifl_label, ifl_rank)


#: Every field, in dialog order within its group (fields not in the dialog last).
FIELDS: tuple[FieldSpec, ...] = (
    _f("mass", "mass", "Mass Properties", "Vehicle Mass", "slug", "mass", "Mass ", 0),
    _f("mass", "ixx", "Mass Properties", "Ixx", "slug-ft^2", "mass", "L_xx ", 1),
    _f("mass", "iyy", "Mass Properties", "Iyy", "slug-ft^2", "mass", "L_yy ", 2),
    _f("mass", "izz", "Mass Properties", "Izz", "slug-ft^2", "mass", "L_zz ", 3),
    _f("mass", "ixy", "Mass Properties", "Ixy", "slug-ft^2", "", "L_xy ", 6),
    _f("mass", "ixz", "Mass Properties", "Ixz", "slug-ft^2", "", "L_xz ", 4),
    _f("mass", "iyz", "Mass Properties", "Iyz", "slug-ft^2", "", "L_yz ", 5),
    _f("mass", "xcg", "Mass Properties", "Xcg", "ft", "", "Xcg locat", 7),
    _f("mass", "ycg", "Mass Properties", "Ycg", "ft", "", "Ycg locat", 8),
    _f("mass", "zcg", "Mass Properties", "Zcg", "ft", "", "Zcg locat", 9),
    _f("mass", "gravity", None, None, None, None, "Gravity ", 10),
    _f("mass", "earth_radius", None, None, None, None, "E_Radius ", 11),
    _f("trajectory", "mach", "Trajectory Data", "Mach Number", "-", "", "Mach ", 2),
    _f("trajectory", "velocity", "Trajectory Data", "Velocity Vo", "ft/sec", "", "V_o ", 3),
    _f("trajectory", "qbar", "Trajectory Data", "Dynamic Pressure", "psf", "", "Q_bar ", 4),
    _f("trajectory", "altitude", "Trajectory Data", "Altitude", "ft", "", "Altitude ", 5),
    _f(
        "trajectory",
        "vdot",
        "Trajectory Data",
        "Inertial Acceleration Vo_dot",
        "ft/sec^2",
        "",
        "Vo_dot ",
        6,
    ),
    _f(
        "trajectory",
        "ax",
        "Trajectory Data",
        "Sensed Acceleration Ax",
        "ft/sec^2",
        "",
        "Ax_accel ",
        7,
    ),
    _f(
        "trajectory",
        "ay",
        "Trajectory Data",
        "Sensed Acceleration Ay",
        "ft/sec^2",
        "",
        "Ay_accel ",
        8,
    ),
    _f(
        "trajectory",
        "az",
        "Trajectory Data",
        "Sensed Acceleration Az",
        "ft/sec^2",
        "",
        "Az_accel ",
        9,
    ),
    _f("trajectory", "alpha", "Trajectory Data", "Angle of Attack alpha", "deg", "", "Alpha ", 0),
    _f("trajectory", "beta", "Trajectory Data", "Sideslip Angle beta", "deg", "", "Beta ", 1),
    _f("trajectory", "alpha_dot", "Trajectory Data", "alpha rate", "deg/sec", "", "Alfa_dot ", 10),
    _f("trajectory", "beta_dot", "Trajectory Data", "beta rate", "deg/sec", "", "Beta_dot ", 11),
    _f("trajectory", "phi0", "Trajectory Data", "Euler Angle Phi_o", "deg", "", "Phi_o ", 12),
    _f("trajectory", "theta0", "Trajectory Data", "Euler Angle Thet_o", "deg", "", "Theta_o ", 13),
    _f("trajectory", "psi0", "Trajectory Data", "Euler Angle Psi_o", "deg", "", "Psi_o ", 14),
    _f("trajectory", "p0", "Trajectory Data", "Body Rate Po", "deg/sec", "", "P_o ", 15),
    _f("trajectory", "q0", "Trajectory Data", "Body Rate Qo", "deg/sec", "", "Q_o ", 16),
    _f("trajectory", "r0", "Trajectory Data", "Body Rate Ro", "deg/sec", "", "R_o ", 17),
    _f("aero", "cao", "Aero Force Coeffs", "Ca0 (along -X)", "-", "", "CA_0 ", 14),
    _f("aero", "ca_alf", "Aero Force Coeffs", "Ca_alpha", "1/deg", "", "Ca_alpha ", 3),
    _f(
        "aero",
        "dca_dv",
        "Aero Force Coeffs",
        "Partial Ca / Partial V",
        "1/(ft/sec)",
        "",
        "Ca_V ",
        15,
    ),
    _f("aero", "dca_dh", "Aero Force Coeffs", "Partial Ca / Partial H", "1/ft", "", "Ca_h ", 16),
    _f("aero", "ca_alfdot", "Aero Force Coeffs", "Ca_alpha-dot", _AD, "", "Ca_adot ", 17),
    _f("aero", "ca_q", "Aero Force Coeffs", "Ca_q", _Q, "", "Ca_q ", 18),
    _f("aero", "ca_bet", "Aero Force Coeffs", "Ca_beta", "1/deg", "", "Ca_beta ", 19),
    _f("aero", "cyo", "Aero Force Coeffs", "Cy0 (along Y)", "-", "", "CY_0 ", 20),
    _f("aero", "cy_bet", "Aero Force Coeffs", "Cy_beta", "1/deg", "", "Cy_beta ", 5),
    _f("aero", "cy_r", "Aero Force Coeffs", "Cy_r", _R, "", "Cy_r ", 21),
    _f("aero", "cy_alf", "Aero Force Coeffs", "Cy_alpha", "1/deg", "", "Cy_alfa ", 22),
    _f("aero", "cy_p", "Aero Force Coeffs", "Cy_p", _P, "", "Cy_p ", 23),
    _f("aero", "cy_betdot", "Aero Force Coeffs", "Cy_beta-dot", _BD, "", "Cy_bdot ", 24),
    _f("aero", "cy_v", "Aero Force Coeffs", "Cy_V", "1/(ft/sec)", "", "Cy_V ", 25),
    _f("aero", "czo", "Aero Force Coeffs", "Cz0 (along Z)", "-", "", "CZ_0 ", 7),
    _f("aero", "cz_alf", "Aero Force Coeffs", "Cz_alpha", "1/deg", "", "Cz_alpha ", 4),
    _f("aero", "cz_q", "Aero Force Coeffs", "Cz_q", _Q, "", "Cz_q ", 9),
    _f("aero", "cz_bet", "Aero Force Coeffs", "Cz_beta", "1/deg", "", "Cz_beta ", 26),
    _f("aero", "dcz_dh", "Aero Force Coeffs", "Partial Cz / Partial H", "1/ft", "", "Cz_h ", 27),
    _f("aero", "cz_alfdot", "Aero Force Coeffs", "Cz_alpha-dot", _AD, "", "Cz_adot ", 28),
    _f(
        "aero",
        "dcz_dv",
        "Aero Force Coeffs",
        "Partial Cz / Partial V",
        "1/(ft/sec)",
        "",
        "Cz_V ",
        29,
    ),
    _f("aero", "clo", "Aero Moment Coeffs", "Cl0 (roll, at nominal beta)", "-", "", "CL_0 ", 30),
    _f("aero", "cl_beta", "Aero Moment Coeffs", "Cl_beta", "1/deg", "", "CL_beta ", 0),
    _f("aero", "cl_betdot", "Aero Moment Coeffs", "Cl_beta-dot", _BD, "", "CL_bdot ", 31),
    _f("aero", "cl_p", "Aero Moment Coeffs", "Cl_p", _P, "", "CL_p ", 12),
    _f("aero", "cl_r", "Aero Moment Coeffs", "Cl_r", _R, "", "CL_r ", 13),
    _f("aero", "cl_alfa", "Aero Moment Coeffs", "Cl_alpha", "1/deg", "", "CL_alfa ", 32),
    _f("aero", "cmo", "Aero Moment Coeffs", "Cm0 (pitch, at nominal alpha)", "-", "", "Cm_0 ", 6),
    _f("aero", "cm_alfa", "Aero Moment Coeffs", "Cm_alpha", "1/deg", "", "Cm_alfa ", 1),
    _f("aero", "cm_alfdot", "Aero Moment Coeffs", "Cm_alpha-dot", _AD, "", "Cm_adot ", 33),
    _f("aero", "cm_bet", "Aero Moment Coeffs", "Cm_beta", "1/deg", "", "Cm_beta ", 34),
    _f("aero", "cm_q", "Aero Moment Coeffs", "Cm_q", _Q, "", "Cm_q ", 8),
    _f(
        "aero",
        "dcm_dv",
        "Aero Moment Coeffs",
        "Partial Cm / Partial V",
        "1/(ft/sec)",
        "",
        "Cm_V ",
        35,
    ),
    _f("aero", "dcm_dh", "Aero Moment Coeffs", "Partial Cm / Partial H", "1/ft", "", "Cm_h ", 36),
    _f("aero", "cno", "Aero Moment Coeffs", "Cn0 (yaw, at nominal beta)", "-", "", "Cn_0 ", 37),
    _f("aero", "cn_beta", "Aero Moment Coeffs", "Cn_beta", "1/deg", "", "Cn_beta ", 2),
    _f("aero", "cn_betdot", "Aero Moment Coeffs", "Cn_beta-dot", _BD, "", "Cn_bdot ", 38),
    _f("aero", "cn_p", "Aero Moment Coeffs", "Cn_p", _P, "", "Cn_p ", 10),
    _f("aero", "cn_r", "Aero Moment Coeffs", "Cn_r", _R, "", "Cn_r ", 11),
    _f("aero", "cn_alfa", "Aero Moment Coeffs", "Cn_alpha", "1/deg", "", "Cn_alfa ", 39),
    _f("surfaces", "mass", "Control Surfaces", "Surface Mass", "slug", "mass", "Ms_surf{k}", 12),
    _f(
        "surfaces",
        "inertia",
        "Control Surfaces",
        "Inertia about Hinge",
        "slug-ft^2",
        "mass",
        "Is_surf{k}",
        13,
    ),
    _f(
        "surfaces",
        "arm",
        "Control Surfaces",
        "Moment Arm (hinge to surface CG)",
        "ft",
        "",
        "Ar_surf{k}",
        14,
    ),
    _f("surfaces", "chord", "Control Surfaces", "Surface Chord", "ft", "", "Ch_surf{k}", 15),
    _f("surfaces", "area", "Control Surfaces", "Surface Area", "ft^2", "", "Sa_surf{k}", 16),
    _f("surfaces", "ca_del", "Control Surfaces", "Ca_delta", "1/deg", "", "Ca_surf{k}", 0),
    _f("surfaces", "cy_del", "Control Surfaces", "Cy_delta", "1/deg", "", "Cy_surf{k}", 1),
    _f("surfaces", "cz_del", "Control Surfaces", "Cz_delta", "1/deg", "", "Cz_surf{k}", 2),
    _f(
        "surfaces",
        "ca_deldot",
        "Control Surfaces",
        "Ca_delta-dot",
        _DDC,
        "",
        "Cadsurf{k}",
        6,
    ),
    _f(
        "surfaces",
        "cy_deldot",
        "Control Surfaces",
        "Cy_delta-dot",
        _DDB,
        "",
        "Cydsurf{k}",
        7,
    ),
    _f(
        "surfaces",
        "cz_deldot",
        "Control Surfaces",
        "Cz_delta-dot",
        _DDC,
        "",
        "Czdsurf{k}",
        8,
    ),
    _f("surfaces", "cl_del", "Control Surfaces", "Cl_delta", "1/deg", "", "CL_surf{k}", 3),
    _f("surfaces", "cm_del", "Control Surfaces", "Cm_delta", "1/deg", "", "Cm_surf{k}", 4),
    _f("surfaces", "cn_del", "Control Surfaces", "Cn_delta", "1/deg", "", "Cn_surf{k}", 5),
    _f(
        "surfaces",
        "cl_deldot",
        "Control Surfaces",
        "Cl_delta-dot",
        _DDB,
        "",
        "CLdsurf{k}",
        9,
    ),
    _f(
        "surfaces",
        "cm_deldot",
        "Control Surfaces",
        "Cm_delta-dot",
        _DDC,
        "",
        "Cmdsurf{k}",
        10,
    ),
    _f(
        "surfaces",
        "cn_deldot",
        "Control Surfaces",
        "Cn_delta-dot",
        _DDB,
        "",
        "Cndsurf{k}",
        11,
    ),
    _f("engines", "thrust", "Gimbal Engines/RCS", "Engine Thrust", "lb", "", "Thrust-{k}", 0),
    _f("engines", "dyn", "Gimbal Engines/RCS", "Mounting Angle Dyn", "deg", "", "Dyn -{k}", 2),
    _f("engines", "dzn", "Gimbal Engines/RCS", "Mounting Angle Dzn", "deg", "", "Dzn -{k}", 3),
    _f("engines", "mass", "Gimbal Engines/RCS", "Engine Mass", "slug", "mass", "EngMas-{k}", 4),
    _f(
        "engines",
        "inertia",
        "Gimbal Engines/RCS",
        "Inertia about Gimbal",
        "slug-ft^2",
        "mass",
        "EngIne-{k}",
        5,
    ),
    _f(
        "engines",
        "arm",
        "Gimbal Engines/RCS",
        "Moment Arm (engine CG to gimbal)",
        "ft",
        "",
        "EngArm-{k}",
        6,
    ),
    _f("engines", "max_thrust", None, None, None, None, "MaxThr-{k}", 1),
    _f("engines", "xg", None, None, None, None, "Xgimb-{k}", 7),
    _f("engines", "yg", None, None, None, None, "Ygimb-{k}", 8),
    _f("engines", "zg", None, None, None, None, "Zgimb-{k}", 9),
    _f(
        "wheels",
        "spin_axis",
        "Reaction Wheels",
        ("RW Spin Direction X", "RW Spin Direction Y", "RW Spin Direction Z"),
        "-",
        "",
        "RWdir{c}-{k}",
        0,
    ),
    _f("wheels", "speed_rpm", "Reaction Wheels", "Initial RW Speed", "rpm", "", "RWrpm-{k}", 1),
    _f(
        "wheels",
        "inertia",
        "Reaction Wheels",
        "RW Rotor Mom. Inertia",
        "slug-ft^2",
        "mass",
        "RWiner-{k}",
        2,
    ),
    _f("cmgs", "h0", "Single Gimbal CMGs", "Angular Momentum H0", "ft-lb-sec", "", "Hrng-{k}", 1),
    _f(
        "cmgs",
        "delta0",
        "Single Gimbal CMGs",
        "Initial Gimbal Angle delta0",
        "deg",
        "",
        "Delta0-{k}",
        2,
    ),
    _f(
        "cmgs",
        "gimbal_axis",
        "Single Gimbal CMGs",
        ("Gimbal Direction m, x", "Gimbal Direction m, y", "Gimbal Direction m, z"),
        "-",
        "",
        "GDirect-{k}{c}",
        6,
    ),
    _f(
        "cmgs",
        "momentum_ref",
        "Single Gimbal CMGs",
        ("Momentum Reference r, x", "Momentum Reference r, y", "Momentum Reference r, z"),
        "-",
        "",
        "HDirect-{k}{c}",
        5,
    ),
    _f(
        "cmgs",
        "beta",
        "Single Gimbal CMGs",
        "Pyramid Surface Angle beta",
        "deg",
        "",
        "Beta -{k}",
        3,
    ),
    _f(
        "cmgs",
        "gamma",
        "Single Gimbal CMGs",
        "Pyramid Surface Angle gamma",
        "deg",
        "",
        "Gamma -{k}",
        4,
    ),
    _f(
        "cmgs",
        "js",
        "Single Gimbal CMGs",
        "Moment of Inertia Js (spin)",
        "slug-ft^2",
        "mass",
        "Jspin -{k}",
        7,
    ),
    _f(
        "cmgs",
        "jg",
        "Single Gimbal CMGs",
        "Moment of Inertia Jg (gimbal)",
        "slug-ft^2",
        "mass",
        "Jgimbl-{k}",
        0,
    ),
    _f(
        "cmgs",
        "jo",
        "Single Gimbal CMGs",
        "Moment of Inertia Jo (output)",
        "slug-ft^2",
        "mass",
        "Joutpt-{k}",
        8,
    ),
    _f(
        "slosh",
        "freq_z",
        "Fuel Slosh",
        "Pitch Slosh Frequency at 1g (Z-direction)",
        "rad/sec",
        "",
        "Wslosh-{k}",
        0,
    ),
    _f(
        "slosh",
        "freq_y",
        "Fuel Slosh",
        "Yaw Slosh Frequency at 1g (Y-direction)",
        "rad/sec",
        "",
        "WslshY-{k}",
        1,
    ),
    _f(
        "slosh",
        "zeta_z",
        "Fuel Slosh",
        "Pitch Slosh Damping zeta (Z-direction)",
        "-",
        "damping",
        "Zeta_s-{k}",
        2,
    ),
    _f(
        "slosh",
        "zeta_y",
        "Fuel Slosh",
        "Yaw Slosh Damping zeta (Y-direction)",
        "-",
        "damping",
        "ZetasY-{k}",
        3,
    ),
    _f("slosh", "mass", "Fuel Slosh", "Slosh Mass", "slug", "mass", "Mslosh-{k}", 4),
    _f("slosh", "x", "Fuel Slosh", "X slosh", "ft", "", "Xslosh-{k}", 5),
    _f("slosh", "y", "Fuel Slosh", "Y slosh", "ft", "", "Yslosh-{k}", 6),
    _f("slosh", "z", "Fuel Slosh", "Z slosh", "ft", "", "Zslosh-{k}", 7),
    _f("surfaces", "trim", None, None, None, None, None, None),
    _f("surfaces", "max_defl", None, None, None, None, None, None),
    _f("surfaces", "min_defl", None, None, None, None, None, None),
    _f("surfaces", "hinge_phi", None, None, None, None, None, None),
    _f("surfaces", "hinge_lambda", None, None, None, None, None, None),
    _f("surfaces", "chm_alpha", None, None, None, None, None, None),
    _f("surfaces", "chm_beta", None, None, None, None, None, None),
    _f("surfaces", "chm_delta", None, None, None, None, None, None),
    _f("surfaces", "chm_mach", None, None, None, None, None, None),
    _f("surfaces", "xcs", None, None, None, None, None, None),
    _f("surfaces", "ycs", None, None, None, None, None, None),
    _f("surfaces", "zcs", None, None, None, None, None, None),
    _f("engines", "dymax", None, None, None, None, None, None),
    _f("engines", "dzmax", None, None, None, None, None, None),
)


def fields_of(group: str) -> list[FieldSpec]:
    """The fields of one group, in dialog order."""
    return [f for f in FIELDS if f.group == group]


def ifl_labels(group: str) -> dict[str, str]:
    """``attr -> short pair label`` of a group, in the seed's pair order."""
    fs = [f for f in fields_of(group) if f.ifl_label is not None]
    fs.sort(key=lambda f: (f.ifl_rank is None, f.ifl_rank))
    return {f.attr: f.ifl_label for f in fs}


def dialog_tabs() -> tuple[str, ...]:
    """The dialog tabs that show registered fields, in registry order."""
    return tuple(dict.fromkeys(f.tab for f in FIELDS if f.tab is not None))


def dialog_rows(tab: str) -> tuple[str, list[tuple[str, str, str, str]]]:
    """``(group, [(attr or "attr[c]", label, unit, check), ...])`` of a dialog tab."""
    fs = [f for f in FIELDS if f.tab == tab]
    if not fs:
        raise KeyError(f"no field registered for tab {tab!r}")
    rows: list[tuple[str, str, str, str]] = []
    for f in fs:
        if f.is_vector:
            rows += [(f"{f.attr}[{c}]", lab, f.unit, f.check) for c, lab in enumerate(f.label)]
        else:
            rows.append((f.attr, f.label, f.unit, f.check))
    return fs[0].group, rows


def value_at(obj: Any, path: tuple[Any, ...]) -> Any:
    """The value at ``path`` (attribute names and list/tuple indices) below ``obj``."""
    for p in path:
        obj = obj[p] if isinstance(p, int) else getattr(obj, p)
    return obj


def with_value(obj: Any, path: tuple[Any, ...], value: Any) -> Any:
    """A copy of ``obj`` with the item at ``path`` replaced; only the path is copied."""
    if not path:
        return value
    head, rest = path[0], path[1:]
    if isinstance(head, int):
        new = with_value(obj[head], rest, value)
        if isinstance(obj, tuple):
            return obj[:head] + (new,) + obj[head + 1 :]
        out = list(obj)
        out[head] = new
        return out
    out = copy.copy(obj)
    object.__setattr__(out, head, with_value(getattr(obj, head), rest, value))
    return out


def assign(obj: Any, path: tuple[Any, ...], value: Any) -> None:
    """Set the item at ``path`` below ``obj`` in place (a tuple component is replaced by
    rebuilding the tuple)."""
    *head, last = path
    parent = value_at(obj, tuple(head[:-1])) if head else None
    if head and isinstance(last, int) and isinstance(value_at(obj, tuple(head)), tuple):
        vec = list(value_at(obj, tuple(head)))
        vec[last] = value
        holder, name = parent, head[-1]
        if isinstance(name, int):
            holder[name] = tuple(vec)
        else:
            setattr(holder, name, tuple(vec))
        return
    target = value_at(obj, tuple(head))
    if isinstance(last, int):
        target[last] = value
    else:
        setattr(target, last, value)
