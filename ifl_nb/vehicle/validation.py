"""Validation of the vehicle data before the linear model is assembled."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterator

import numpy as np
from numpy.typing import ArrayLike

from ..inp.datasets import ModalDataset, VehicleDataset
from .errors import VehicleModelError
from .geometry import DEG, inertia_tensor
from .layout import SLOSH_MODELS, WHEEL_MODELS, device_counts

ENGINE_KINDS = ("Gimbaling", "Throttling", "Single_Gimbal")
#: Largest magnitude of any number a model is built from (ft, slug, lb, s units: nothing
#: physical comes near; beyond it products and squares overflow).
MAX_MAGNITUDE = 1e30
#: Smallest value of a quantity that must be positive and is divided by (velocity, masses,
#: inertias): below it the reciprocals overflow the model's scale.
MIN_POSITIVE = 1e-30
#: The fields that must be positive, finite and within [MIN_POSITIVE, MAX_MAGNITUDE].
POSITIVE_FIELDS = (
    "mass.mass",
    "mass.ixx",
    "mass.iyy",
    "mass.izz",
    "trajectory.velocity",
)


def dataset_error(veh: VehicleDataset, msg: str) -> VehicleModelError:
    """A ``VehicleModelError`` whose message names the vehicle dataset."""
    return VehicleModelError(f"vehicle dataset {veh.title!r}: {msg}")


def unit_vector(veh: VehicleDataset, vec: ArrayLike, what: str) -> np.ndarray:
    """``vec`` normalised; a ``VehicleModelError`` naming ``what`` for a zero vector."""
    v = np.asarray(vec, dtype=float)
    nrm = float(np.linalg.norm(v))
    if not np.isfinite(nrm) or nrm < 1e-12:
        raise dataset_error(veh, f"{what} = {tuple(v)} is a zero vector; a direction is required")
    return v / nrm


def check_vehicle(veh: VehicleDataset, modes: ModalDataset | None) -> None:
    """Raise a ``VehicleModelError`` for data the linear model cannot represent.

    Parameters
    ----------
    veh : VehicleDataset
    modes : ModalDataset or None
        Required when ``veh.n_modes > 0``; it must hold the node rows of every device
        and sensor of ``veh``.

    Raises
    ------
    VehicleModelError
        Unmodelled options, a non-finite number or one beyond ``MAX_MAGNITUDE``, a mass,
        inertia or velocity that is not positive (or below ``MIN_POSITIVE``), singular
        Euler angles, unknown device kinds or missing modal data.
    """
    _check_options(veh)
    _check_scales(veh, modes)
    _check_rigid_body(veh)
    _check_devices(veh)
    if veh.n_modes > 0:
        _check_modes(veh, modes)


def numeric_fields(obj: object, prefix: str = "") -> Iterator[tuple[str, float]]:
    """``(field path, value)`` of every number in a dataset (recursing into groups, lists
    of devices and tuples), e.g. ``("trajectory.velocity", 1e300)``, ``("cmgs[2].h0", 5)``."""
    if isinstance(obj, bool):
        return
    if isinstance(obj, int | float):
        yield prefix, float(obj)
    elif isinstance(obj, tuple | list):
        for k, x in enumerate(obj, 1 if isinstance(obj, list) else 0):
            yield from numeric_fields(x, f"{prefix}[{k}]")
    elif isinstance(obj, dict):
        for key, x in obj.items():
            yield from numeric_fields(x, f"{prefix}.{key}" if prefix else str(key))
    elif dataclasses.is_dataclass(obj):
        for f in dataclasses.fields(obj):
            if f.name in ("number", "fem_number", "node", "n_modes"):
                continue
            yield from numeric_fields(
                getattr(obj, f.name), f"{prefix}.{f.name}" if prefix else f.name
            )


def _scale_problem(path: str, x: float, positive: bool) -> str | None:
    if not math.isfinite(x):
        return f"{path} = {x} is not a finite number"
    if abs(x) > MAX_MAGNITUDE:
        return f"{path} = {x:g} is beyond the magnitude {MAX_MAGNITUDE:g} a model can hold"
    if positive and 0 < x < MIN_POSITIVE:
        return f"{path} = {x:g} must be positive (at least {MIN_POSITIVE:g})"
    return None


def _check_scales(veh: VehicleDataset, modes: ModalDataset | None) -> None:
    """Every number finite and within ``MAX_MAGNITUDE``; a positive velocity, mass,
    inertia, generalized mass, wheel or gimbal inertia at least ``MIN_POSITIVE`` (the
    sign checks that follow refuse zero and negative ones)."""
    for path, x in numeric_fields(veh):
        positive = path in POSITIVE_FIELDS or (
            path.startswith(("wheels[", "cmgs[")) and path.endswith((".inertia", ".jg"))
        )
        if (msg := _scale_problem(path, x, positive)) is not None:
            raise dataset_error(veh, msg)
    if modes is None or veh.n_modes <= 0:
        return
    for j, mode in enumerate(modes.modes[: veh.n_modes], 1):
        if _mode_numbers_fine(mode):
            continue
        for path, x in numeric_fields(mode, f"modes[{j}]"):
            positive = path.endswith("generalized_mass")
            if (msg := _scale_problem(path, x, positive)) is not None:
                raise VehicleModelError(
                    f"modal dataset {modes.title!r} (for vehicle {veh.title!r}): {msg}"
                )


def _mode_numbers_fine(mode) -> bool:
    """Fast test that every number of a flex mode passes :func:`_scale_problem` (the
    mode shapes are thousands of numbers; the walk by field path, which names the
    offending one, runs only when this fails)."""
    try:
        vals = [float(mode.frequency), float(mode.damping), float(mode.generalized_mass)]
        for rows in mode.nodes.values():
            for r in rows:
                vals.extend(r.phi)
                vals.extend(r.sigma)
        x = np.asarray(vals, dtype=float)
    except (TypeError, ValueError, AttributeError):
        return False  # let the walk by field path say what is wrong
    gm = x[2]
    return bool(
        np.all(np.isfinite(x))
        and np.all(np.abs(x) <= MAX_MAGNITUDE)
        and not (0 < gm < MIN_POSITIVE)
    )


def _check_options(veh: VehicleDataset) -> None:
    """Options the model does not implement."""
    op = veh.options
    for flag, bad, what in (
        ("stability_axes", True, "stability-axes output"),
        ("euler_angles", False, "non-Euler attitude output"),
        ("gaffd", True, "modal aero forces (GAFFD)"),
        ("turn_coordination", True, "turn coordination"),
    ):
        if getattr(op, flag) is bad:
            raise dataset_error(
                veh,
                f"options.{flag} = {bad} ({op.text!r}): {what} is not modelled; the model "
                "gives body-axes outputs with Euler angles, without GAFFD and turn coordination",
            )


def _check_rigid_body(veh: VehicleDataset) -> None:
    """Mass, inertia, trim velocity and angles, reference lengths."""
    ms, tr = veh.mass, veh.trajectory
    if not ms.mass > 0:
        raise dataset_error(veh, f"mass.mass = {ms.mass} slug: the vehicle mass must be positive")
    J = inertia_tensor(ms.ixx, ms.iyy, ms.izz, ms.ixy, ms.ixz, ms.iyz, ms.products_negated)
    ev = np.linalg.eigvalsh(J)
    if not ev.min() > 0:
        raise dataset_error(
            veh,
            "mass.ixx/iyy/izz/ixy/ixz/iyz: the inertia matrix is not positive definite "
            f"(eigenvalues {np.array2string(ev, precision=4)} slug-ft^2)",
        )
    if not tr.velocity > 0:
        if tr.qbar != 0:
            raise dataset_error(
                veh,
                f"trajectory.velocity = {tr.velocity} ft/sec with non-zero dynamic pressure "
                f"trajectory.qbar = {tr.qbar} psf: the velocity must be positive",
            )
        raise dataset_error(
            veh,
            f"trajectory.velocity = {tr.velocity} ft/sec: alpha, beta and the velocity "
            "states need a positive velocity (use a small value for a hovering vehicle)",
        )
    if abs(np.cos(tr.theta0 * DEG)) < 1e-6:
        raise dataset_error(veh, f"trajectory.theta0 = {tr.theta0} deg: Euler angles are singular")
    if abs(np.cos(tr.beta * DEG)) < 1e-6:
        raise dataset_error(veh, f"trajectory.beta = {tr.beta} deg: beta = +-90 deg is singular")
    if veh.sref < 0 or veh.chord < 0 or veh.span < 0:
        raise dataset_error(
            veh,
            f"sref/chord/span = {veh.sref}/{veh.chord}/{veh.span} ft^2/ft/ft must not be negative",
        )


def _check_devices(veh: VehicleDataset) -> None:
    """Wheels, CMGs, slosh masses, sensors, engines and the disturbance."""
    for k, w in enumerate(veh.wheels, 1):
        if not w.inertia > 0:
            raise dataset_error(
                veh, f"wheels[{k}].inertia = {w.inertia} slug-ft^2 must be positive"
            )
        unit_vector(veh, w.spin_axis, f"wheels[{k}].spin_axis")
    for k, c in enumerate(veh.cmgs, 1):
        if not c.jg > 0:
            raise dataset_error(
                veh, f"cmgs[{k}].jg = {c.jg} slug-ft^2 (gimbal inertia) must be positive"
            )
    if veh.slosh and not veh.trajectory.ax > 0:
        raise dataset_error(
            veh,
            f"trajectory.ax = {veh.trajectory.ax} ft/sec^2: slosh masses need a positive "
            "axial (x) acceleration to define their spring-mass frequencies",
        )
    for k, s in enumerate(veh.slosh, 1):
        if s.mass < 0:
            raise dataset_error(veh, f"slosh[{k}].mass = {s.mass} slug must not be negative")
    for k, a in enumerate(veh.accelerometers, 1):
        if a.kind.lower() != "acceleration":
            raise dataset_error(
                veh,
                f"accelerometers[{k}].kind = {a.kind!r}: only 'Acceleration' accelerometers "
                "are modelled",
            )
    for k, g in enumerate(veh.gyros, 1):
        if g.axis.lower() not in ("roll", "pitch", "yaw"):
            raise dataset_error(veh, f"gyros[{k}].axis = {g.axis!r}: expected Roll, Pitch or Yaw")
        if g.kind.lower() not in ("attitude", "rate", "acceleration"):
            raise dataset_error(
                veh, f"gyros[{k}].kind = {g.kind!r}: expected Attitude/Rate/Acceleration"
            )
    for k, e in enumerate(veh.engines, 1):
        if e.kind.lower() not in ("gimbaling", "throttling", "single_gimbal"):
            raise dataset_error(veh, f"engines[{k}].kind = {e.kind!r}: expected {ENGINE_KINDS}")
    kind = veh.disturbance.kind.lower()
    if kind not in ("gust", "force", "torque", "none", ""):
        raise dataset_error(
            veh, f"disturbance.kind = {veh.disturbance.kind!r}: expected Gust/Force/Torque"
        )
    if kind in ("force", "torque"):
        unit_vector(veh, veh.disturbance.direction, "disturbance.direction")


def _check_modes(veh: VehicleDataset, modes: ModalDataset | None) -> None:
    """The modal dataset of a vehicle with ``n_modes > 0``: enough modes, positive
    generalized masses, non-negative frequencies, a node row for every device and sensor."""
    if modes is None:
        raise dataset_error(
            veh,
            f"n_modes = {veh.n_modes} but the modal dataset {veh.modal_title!r} is "
            "missing (pass modes=ModalDataset)",
        )
    if len(modes.modes) < veh.n_modes:
        raise dataset_error(
            veh,
            f"n_modes = {veh.n_modes} but modal dataset {modes.title!r} holds only "
            f"{len(modes.modes)} modes",
        )
    point_load = veh.disturbance.kind.lower() in ("force", "torque")
    need = device_counts(veh) | {"disturbance": 1 if point_load else 0}
    for j, mode in enumerate(modes.modes[: veh.n_modes], 1):
        if not mode.generalized_mass > 0:
            raise VehicleModelError(
                f"modal dataset {modes.title!r}: mode {j} generalized_mass = "
                f"{mode.generalized_mass}: must be positive"
            )
        if mode.frequency < 0:
            raise VehicleModelError(
                f"modal dataset {modes.title!r}: mode {j} frequency = {mode.frequency} "
                "rad/sec must not be negative"
            )
        for grp, n in need.items():
            have = len(mode.nodes.get(grp, []))
            if have < n:
                what = "sensor" if grp in ("gyros", "accelerometers") else "effector"
                raise VehicleModelError(
                    f"modal dataset {modes.title!r} (for vehicle {veh.title!r}): mode {j} "
                    f"has {have} {grp} node rows but the vehicle has {n} {grp}; the "
                    f"{what} node is missing from the modal data"
                )


def check_build_options(
    veh: VehicleDataset, round_earth: bool, wheel_model: str, slosh_model: str = "total"
) -> None:
    """Check the options of :func:`~ifl_nb.vehicle.build_linear_vehicle` against ``veh``.

    Raises
    ------
    VehicleModelError
        ``round_earth`` with a non-positive radius ``earth_radius + altitude``.
    ValueError
        An unknown ``wheel_model`` or ``slosh_model``.
    """
    ms, tr = veh.mass, veh.trajectory
    if round_earth and not ms.earth_radius + tr.altitude > 0:
        raise dataset_error(
            veh,
            f"mass.earth_radius = {ms.earth_radius} ft (altitude {tr.altitude} ft): the "
            "round-Earth model needs a positive radius earth_radius + altitude",
        )
    if wheel_model not in WHEEL_MODELS:
        raise ValueError(f"wheel_model must be one of {WHEEL_MODELS}, got {wheel_model!r}")
    if slosh_model not in SLOSH_MODELS:
        raise ValueError(f"slosh_model must be one of {SLOSH_MODELS}, got {slosh_model!r}")
