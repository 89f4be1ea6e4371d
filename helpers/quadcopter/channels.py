"""Performance channels of the quadcopter's LMI designs, and the norms of a closed loop.

Shared by the LMI chapters (14-17) and the LPV chapter: the performance
channels (:func:`performance_channels`, Bryson's rule, one output for the
H-infinity, H2 and peak-to-peak designs) and the closed-loop norms of a gain
recomputed without an LMI solver (:func:`closed_loop_norms`, which applies
the plant-independent :mod:`helpers.norms` to the hover linearization).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .._validation import DimensionError, as_finite_array
from ..norms import h2_norm
from ..norms import hinf_norm as _hinf_norm
from .model import QuadParams, _check_params, linearize_hover

__all__ = [
    "PERFORMANCE_OUTPUTS",
    "PerformanceChannels",
    "performance_channels",
    "ClosedLoopNorms",
    "closed_loop_norms",
]


PERFORMANCE_OUTPUTS: tuple[str, ...] = (
    "x",
    "y",
    "z",
    "phi",
    "theta",
    "psi",
    "u1",
    "u2",
    "u3",
    "u4",
)
"""Names of the 10 entries of the performance output z (each a variable over its
tolerance)."""


_Z_STATES = (0, 2, 4, 6, 8, 10)  # x, y, z, phi, theta, psi in the state vector


class PerformanceChannels(NamedTuple):
    """The performance outputs of the LMI designs, in the notation of the source's
    (4.7).

    ``z_inf = C1 x + D11 w + D12 u``, ``z_2 = C2 x + D22 u``, ``z_1 = C3 x + D31 w + D32
    u``
    with x, u the deviations from hover and w the wind force (N, 3 entries).
    A NamedTuple: ``C1, D11, D12, C2, D22, C3, D31, D32 = performance_channels(p)``, and
    ``ch._asdict()`` gives keyword arguments.

    Attributes
    ----------
    C1 : ndarray, shape (10, 12)
    D11 : ndarray, shape (10, 3)
    D12 : ndarray, shape (10, 4)
    C2 : ndarray, shape (10, 12)
    D22 : ndarray, shape (10, 4)
    C3 : ndarray, shape (10, 12)
    D31 : ndarray, shape (10, 3)
    D32 : ndarray, shape (10, 4)
    """

    C1: np.ndarray
    D11: np.ndarray
    D12: np.ndarray
    C2: np.ndarray
    D22: np.ndarray
    C3: np.ndarray
    D31: np.ndarray
    D32: np.ndarray


def _positive(name: str, value: object, n: int) -> np.ndarray:
    arr = as_finite_array(name, value)
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise DimensionError(
            f"{name} must be a number or have shape ({n},); got {arr.shape}"
        )
    if np.any(arr <= 0):
        raise ValueError(f"{name} must be positive (a tolerance); got {arr}")
    return arr


def performance_channels(
    params: QuadParams,
    *,
    position_tol: object = 0.1,
    angle_tol: object = 0.2,
    input_tol: object = (2.0, 1.0, 1.0, 0.05),
) -> PerformanceChannels:
    """Performance channels by Bryson's rule: each output is a variable over its
    tolerance.

    The source never states its channels (errata 002-14). Here the three
    designs share **one** performance output, so that H-infinity, H2 and
    peak-to-peak designs differ only in the norm they minimise::

        z = ( x/p_x, y/p_y, z/p_z,  phi/a_phi, theta/a_theta, psi/a_psi,
              u1~/r_1, u2/r_2, u3/r_3, u4/r_4 )     (10 entries, dimensionless)

    (deviations from hover; ``u1~ = u1 - m g``). ``|z_i| = 1`` means "variable i
    at its tolerance". Hence C1 = C2 = C3 (positions and attitude), D12 = D22 =
    D32 (inputs), and D11 = D31 = 0: the wind enters z only through the motion.
    The velocities are not penalised; they are observable through the
    positions, so (A, C1) is detectable and every optimum is stabilising.

    Default tolerances and why:

    * positions 0.1 m: an indoor station-keeping tolerance of 10 cm;
    * roll, pitch, yaw 0.2 rad (11.5 deg): inside the range where the
      linearization is good (chapter 12), and above the 0.115 rad of tilt
      that holding against the 0.9 N gust of Scenario 2 requires
      (``w / (m g)``);
    * thrust deviation 2 N: a quarter of the hover thrust ``m g = 7.85 N``;
    * roll and pitch inputs 1 N (torque ``l * 1 N = 0.3 N·m``): each rotor's
      thrust moves by 0.25 N, 13 % of its hover thrust;
    * yaw torque 0.05 N·m: each squared rotor speed moves by ``0.05/(4 d)``,
      30 % of its hover value.

    With these defaults the channels do not depend on ``params`` (so for the
    mass polytope of the LPV chapter only B1 and B2 vary); ``params`` is
    checked and kept in the signature so that tolerances tied to the mass can
    be added without changing callers.

    Parameters
    ----------
    params : QuadParams
    position_tol : float or array_like, shape (3,), optional
        Tolerances on x, y, z, m (default 0.1).
    angle_tol : float or array_like, shape (3,), optional
        Tolerances on phi, theta, psi, rad (default 0.2).
    input_tol : array_like, shape (4,), optional
        Tolerances on ``u1 - m g`` [N], u2 [N], u3 [N], u4 [N·m]
        (default ``(2.0, 1.0, 1.0, 0.05)``).

    Returns
    -------
    PerformanceChannels
        ``C1 = C2 = C3`` of shape (10, 12), ``D12 = D22 = D32`` of shape (10, 4),
        ``D11 = D31 = 0`` of shape (10, 3); rows named by :data:`PERFORMANCE_OUTPUTS`.

    Raises
    ------
    ValueError
        A tolerance that is not positive and finite, or of the wrong shape.

    Examples
    --------
    >>> ch = performance_channels(QuadParams())
    >>> ch.C1.shape, ch.D12.shape, float(ch.C1[0, 0]), float(ch.D12[9, 3])
    ((10, 12), (10, 4), 10.0, 20.0)
    """
    _check_params(params)
    pos = _positive("position_tol", position_tol, 3)
    ang = _positive("angle_tol", angle_tol, 3)
    inp = _positive("input_tol", input_tol, 4)
    C = np.zeros((10, 12))
    C[np.arange(6), _Z_STATES] = 1.0 / np.concatenate([pos, ang])
    D = np.zeros((10, 4))
    D[6:, :] = np.diag(1.0 / inp)
    Dw = np.zeros((10, 3))
    return PerformanceChannels(
        C, Dw, D, C.copy(), D.copy(), C.copy(), Dw.copy(), D.copy()
    )


class ClosedLoopNorms(NamedTuple):
    """Norms of the closed loop ``x' = (A + B1 K) x + B2 w`` for the performance
    channels.

    Attributes
    ----------
    hinf : float
        ``||T_{w z_inf}||_inf`` (z_inf = (C1 + D12 K) x + D11 w), by the Hamiltonian
        test.
    hinf_frequency : float
        A frequency where it is attained, rad/s.
    h2 : float
        ``||T_{w z_2}||_2`` (z_2 = (C2 + D22 K) x), from the Lyapunov equation.
    spectral_abscissa : float
        ``max Re eig(A + B1 K)``, 1/s (norms are inf unless negative).
    """

    hinf: float
    hinf_frequency: float
    h2: float
    spectral_abscissa: float


def closed_loop_norms(
    K: object,
    params: QuadParams,
    channels: PerformanceChannels | None = None,
    *,
    psi: float = 0.0,
) -> ClosedLoopNorms:
    """H-infinity and H2 norms of the closed loop with ``u = K x``, recomputed without
    an LMI solver.

    The independent check of an LMI certificate: the H-infinity norm by the
    Hamiltonian-matrix test (gamma exceeds the norm iff the Hamiltonian has no
    imaginary eigenvalue), the H2 norm from the controllability Gramian
    ``W`` solving ``A_cl W + W A_cl' + B2 B2' = 0``: ``||T||_2² = trace(C W C')``.

    Parameters
    ----------
    K : array_like, shape (4, 12)
        Gain on the deviations from hover, u - u_eq = K (x - x_eq).
    params : QuadParams
        The plant at which to evaluate (e.g. another mass).
    channels : PerformanceChannels, optional
        Default :func:`performance_channels` of ``params``.
    psi : float, optional
        Heading of the hover point, rad (default 0).

    Returns
    -------
    ClosedLoopNorms
        inf norms if ``A + B1 K`` is not Hurwitz.

    References
    ----------
    S. Boyd, V. Balakrishnan and P. Kabamba, "A bisection method for computing the
    H-infinity
    norm of a transfer matrix", *Math. Control Signals Systems* 2, 207–219, 1989;
    N. A. Bruinsma and M. Steinbuch, "A fast algorithm to compute the H-infinity norm of
    a
    transfer function matrix", *Systems & Control Letters* 14, 287–293, 1990.

    Examples
    --------
    >>> p = QuadParams()
    >>> K = np.zeros((4, 12))
    >>> closed_loop_norms(K, p).hinf    # open loop: not stable
    inf
    """
    p = _check_params(params)
    Ka = as_finite_array("K", K)
    if Ka.shape != (4, 12):
        raise DimensionError(f"K must have shape (4, 12); got {Ka.shape}")
    ch = performance_channels(p) if channels is None else channels
    A, B1, B2 = linearize_hover(p, psi)
    Acl = A + B1 @ Ka
    alpha = float(np.linalg.eigvals(Acl).real.max())
    if not alpha < 0:
        return ClosedLoopNorms(float("inf"), float("nan"), float("inf"), alpha)
    hinf, w_pk = _hinf_norm(Acl, B2, ch.C1 + ch.D12 @ Ka, ch.D11)
    h2 = h2_norm(Acl, B2, ch.C2 + ch.D22 @ Ka)
    return ClosedLoopNorms(hinf, w_pk, h2, alpha)
