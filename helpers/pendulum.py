"""The rigid pendulum on a motor shaft (chapters 1 and 2), angle from the upright.

The model in the signature ``f(t, x, u, params)`` of every plant in the book:
a frozen parameter dataclass with units, a right-hand side that accepts a
single state ``(2,)`` or a batch ``(m, 2)`` (so that the batched integrators
of :mod:`helpers.integrators` sweep initial conditions in one call), and the
mechanical energy. :func:`helpers.simulation.closed_loop` turns it and a
control law into the ``f(t, x)`` an integrator expects.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["PendulumParams", "pendulum", "pendulum_energy"]


@dataclass(frozen=True)
class PendulumParams:
    """Rigid pendulum on a motor shaft, angle measured from the upright position.

    Attributes
    ----------
    m : float
        Point mass at the tip, kg.
    l : float
        Rod length (pivot to mass), m.
    b : float
        Viscous friction at the pivot, N·m·s/rad.
    g : float
        Gravitational acceleration, m/s².
    """

    m: float = 0.5
    l: float = 0.5
    b: float = 0.05
    g: float = 9.81

    def __post_init__(self) -> None:
        for name in ("m", "l", "g"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                raise ValueError(
                    f"PendulumParams.{name} must be positive and finite; got {v!r}"
                )
        if not (np.isfinite(self.b) and self.b >= 0):
            raise ValueError(
                f"PendulumParams.b must be >= 0 and finite; got {self.b!r}"
            )

    @property
    def inertia(self) -> float:
        """Moment of inertia about the pivot, m l², kg·m²."""
        return self.m * self.l**2


def pendulum(
    t: float, x: np.ndarray, u: np.ndarray | float, params: PendulumParams
) -> np.ndarray:
    """Pendulum dynamics ``m l² θ'' = m g l sin θ − b θ' + u``, θ = 0 upright.

    Parameters
    ----------
    t : float
        Time, s (unused: the plant is time-invariant).
    x : ndarray, shape (2,) or (m, 2)
        State ``(θ [rad], θ' [rad/s])``.
    u : float or ndarray, shape () or (m,)
        Torque at the pivot, N·m.
    params : PendulumParams

    Returns
    -------
    ndarray, shape of x
        ``(θ', θ'')``.
    """
    x = np.asarray(x, dtype=float)
    if x.shape[-1:] != (2,) or x.ndim > 2:
        raise ValueError(f"x must have shape (2,) or (m, 2); got {x.shape}")
    p = params
    theta, omega = x[..., 0], x[..., 1]
    alpha = (
        p.m * p.g * p.l * np.sin(theta) - p.b * omega + np.asarray(u, dtype=float)
    ) / p.inertia
    return np.stack([omega, alpha], axis=-1)


def pendulum_energy(x: np.ndarray, params: PendulumParams) -> np.ndarray:
    """Mechanical energy ``½ m l² θ'² + m g l cos θ`` (J); constant when b = 0 and u =
    0."""
    x = np.asarray(x, dtype=float)
    p = params
    return 0.5 * p.inertia * x[..., 1] ** 2 + p.m * p.g * p.l * np.cos(x[..., 0])
