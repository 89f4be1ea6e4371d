"""The result of a closed-loop simulation of the quadcopter: ClosedLoopResponse.

Returned by :func:`helpers.quadcopter.simulate_state_feedback` and
:func:`helpers.quadcopter.simulate_pid`, read by
:func:`helpers.quadcopter.response_metrics`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .model import QuadParams

__all__ = ["ClosedLoopResponse"]


@dataclass(frozen=True)
class ClosedLoopResponse:
    """A simulated closed-loop response on the nonlinear model.

    Shapes use N = len(t) and, for a batch of m simulations, an extra axis m
    after the time axis (as :func:`helpers.rk4` returns them).

    Attributes
    ----------
    t : ndarray, shape (N,)
        Time, s.
    x : ndarray, shape (N, 12) or (N, m, 12)
        Absolute state (m, m/s, rad, rad/s).
    u : ndarray, shape (N, 4) or (N, m, 4)
        Input applied to the plant (after rotor saturation if any): N, N, N, N·m.
    u_cmd : ndarray, shape of u
        Input commanded by the controller (equal to u without saturation).
    u_eq : ndarray, shape of u
        The controller's feed-forward along t (the hover input, or a scheduled one).
    w : ndarray, shape (N, 3) or (N, m, 3)
        Wind force at the sample times, N (zeros without wind).
    x_eq : ndarray, shape (12,)
        Target state (hover point).
    params : QuadParams
        Parameters of the controller's model (used for l, b, d in
        :func:`response_metrics`).
    omega_max : float or None
        Rotor speed limit used, rad/s (None: ideal actuators).
    controller_state : ndarray or None
        Internal states of a dynamic controller (the PID's 6 integrators), shape (N,
        [m,] 6).
    """

    t: np.ndarray
    x: np.ndarray
    u: np.ndarray
    u_cmd: np.ndarray
    u_eq: np.ndarray
    w: np.ndarray
    x_eq: np.ndarray
    params: QuadParams
    omega_max: float | None = None
    controller_state: np.ndarray | None = None

    @property
    def batch(self) -> int | None:
        """Number of simulations in a batch, or None for a single one."""
        return None if self.x.ndim == 2 else int(self.x.shape[1])

    def member(self, i: int) -> ClosedLoopResponse:
        """The i-th simulation of a batch, as a single response."""
        if self.batch is None:
            raise ValueError(
                "member(i) needs a batch response; this one is a single simulation"
            )
        if not -self.batch <= int(i) < self.batch:
            raise IndexError(f"i must be in [0, {self.batch}); got {i}")
        cs = None if self.controller_state is None else self.controller_state[:, i]
        return ClosedLoopResponse(
            self.t,
            self.x[:, i],
            self.u[:, i],
            self.u_cmd[:, i],
            self.u_eq[:, i],
            self.w[:, i],
            self.x_eq,
            self.params,
            self.omega_max,
            cs,
        )
