"""What a tracking experiment on the PHANToM arm needs besides the control law.

* :class:`SampledReference`: a joint-space reference tabulated on a fine grid,
  looked up at the Runge–Kutta stage times (a time off the grid is an error,
  so a step that does not fit the table cannot go unnoticed);
* :func:`arm_points`: the shoulder, elbow and tip of configurations, for
  drawing the arm's two links (chapters 10 and 11);
* :func:`tip_error`: the task-space distance to the reference.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._validation import DimensionError
from .kinematics import PhantomParams, _check_params, _vec, phantom_fk
from .trajectories import phantom_joint_reference, rose_trajectory

__all__ = ["SampledReference", "arm_points", "tip_error"]


@dataclass(frozen=True)
class SampledReference:
    """A joint reference ``q_d, q_d', q_d''`` and its tip path on the grid ``k dt``.

    Calling it with a time returns ``(q_d, dq_d, ddq_d)`` there: one float
    (inside a simulation) gives three arrays of shape (3,), an array of times
    gives shape (N, 3) each.

    Attributes
    ----------
    dt : float
        Grid step, s.
    t : ndarray, shape (N,)
        The grid ``0, dt, ..., t_end``, s.
    q, dq, ddq : ndarray, shape (N, 3)
        Joint angles, rates, accelerations (rad, rad/s, rad/s²).
    p : ndarray, shape (N, 3)
        Task-space reference (tip), m.

    Examples
    --------
    >>> P = PhantomParams()
    >>> ref = SampledReference.rose(1.0, 1e-3, P, r=0.08)
    >>> q, dq, ddq = ref(0.5)
    >>> bool(np.allclose(phantom_fk(q, P), ref.p[500]))
    True
    """

    dt: float
    t: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    ddq: np.ndarray
    p: np.ndarray
    _rows: np.ndarray = field(repr=False, compare=False)

    @classmethod
    def rose(
        cls,
        t_end: float,
        dt: float,
        params: PhantomParams,
        *,
        r: float,
        n: int = 3,
        lam: float = 1.0,
        center: object = (0.0, 0.0, 0.0),
    ) -> SampledReference:
        """The rose of :func:`rose_trajectory` on ``0, dt, ..., t_end``, in joint space.

        Raises
        ------
        ValueError
            A non-positive ``dt`` or ``t_end``.
        WorkspaceError
            The rose leaves the arm's reach.
        """
        if not (np.isfinite(dt) and dt > 0 and np.isfinite(t_end) and t_end > 0):
            raise ValueError(f"dt and t_end must be positive; got {dt!r}, {t_end!r}")
        t = dt * np.arange(int(round(t_end / dt)) + 1)
        task = rose_trajectory(t, r=r, n=n, lam=lam, center=center)
        ref = phantom_joint_reference(task, _check_params(params))
        rows = np.hstack([ref.pos, ref.vel, ref.acc])
        return cls(float(dt), t, ref.pos, ref.vel, ref.acc, task.pos, rows)

    def index(self, t: object) -> np.ndarray:
        """Grid indices of the times t (any shape).

        Raises
        ------
        ValueError
            A time more than 1e-9 s off the grid.
        """
        tt = np.asarray(t, dtype=float)
        k = np.rint(tt / self.dt).astype(int)
        if np.any(np.abs(k * self.dt - tt) > 1e-9):
            raise ValueError(
                f"t = {t} is not on the reference grid (dt = {self.dt} s): choose"
                " h with h/2 a multiple of dt"
            )
        return k

    def __call__(self, t: object) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        if isinstance(t, float):  # one time (inside a simulation): a cheap lookup
            k = int(t / self.dt + 0.5)
            if abs(k * self.dt - t) > 1e-9:
                raise ValueError(
                    f"t = {t} is not on the reference grid (dt = {self.dt} s)"
                )
            row = self._rows[k]
            return row[:3], row[3:6], row[6:]
        k = self.index(t)
        return self.q[k], self.dq[k], self.ddq[k]


def arm_points(q: object, params: PhantomParams) -> np.ndarray:
    """Shoulder, elbow and tip (m) of configurations q, for drawing the two links.

    The elbow is at ``shoulder + l1 (s1 c2, s2, c1 c2)`` (the proximal link
    elevated by q2, turned by q1 about the base axis); the tip is
    :func:`phantom_fk`, so the distal link has length l2 by construction.

    Parameters
    ----------
    q : array_like, shape (..., 3)
        Joint angles, rad.
    params : PhantomParams

    Returns
    -------
    ndarray, shape (..., 3, 3)
        ``[..., point, xyz]`` with the points shoulder, elbow, tip.

    Examples
    --------
    >>> P = PhantomParams()
    >>> pts = arm_points(np.zeros(3), P)
    >>> bool(np.allclose(pts[2], 0.0))  # the tip is the origin at q = 0
    True
    """
    p = _check_params(params)
    qq = _vec("q", q)
    s1, c1 = np.sin(qq[..., 0]), np.cos(qq[..., 0])
    s2, c2 = np.sin(qq[..., 1]), np.cos(qq[..., 1])
    shoulder = np.broadcast_to(p.shoulder, qq.shape)
    elbow = shoulder + p.l1 * np.stack([s1 * c2, s2, c1 * c2], axis=-1)
    return np.stack([shoulder, elbow, phantom_fk(qq, p)], axis=-2)


def tip_error(q: object, p_ref: object, params: PhantomParams) -> np.ndarray:
    """``|phantom_fk(q) - p_ref|``, m, over the leading axes of q.

    Raises
    ------
    DimensionError
        If q and p_ref do not have one shape.
    """
    qq, pr = _vec("q", q), _vec("p_ref", p_ref)
    if qq.shape != pr.shape:
        raise DimensionError(
            f"q and p_ref must have one shape; got {qq.shape} and {pr.shape}"
        )
    return np.linalg.norm(phantom_fk(qq, params) - pr, axis=-1)
