"""Phase-plane tools for planar systems: vector fields on a grid, portraits, equilibrium
types.

Planar right-hand sides follow the integrators' convention ``f(t, x)`` with
``x`` of shape ``(2,)`` or a batch ``(m, 2)``; here ``f`` is always evaluated on
the whole grid in one batched call.

References
----------
H. K. Khalil, *Nonlinear Systems*, 3rd ed., Prentice Hall, 2002, §2.1–2.3
(qualitative behaviour near equilibria).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._validation import DimensionError, as_finite_array

__all__ = [
    "VectorField",
    "vector_field",
    "plot_vector_field",
    "classify_equilibrium",
    "lambdify_field",
]


@dataclass(frozen=True)
class VectorField:
    """A planar vector field sampled on a regular grid.

    Attributes
    ----------
    x1, x2 : ndarray, shape (n2, n1)
        Grid coordinates (``numpy.meshgrid`` order: ``x1`` varies along columns).
    f1, f2 : ndarray, shape (n2, n1)
        Components of ``f`` at the grid points (NaN where ``f`` is not finite).
    """

    x1: np.ndarray
    x2: np.ndarray
    f1: np.ndarray
    f2: np.ndarray

    @property
    def speed(self) -> np.ndarray:
        """``|f|`` at each grid point."""
        return np.hypot(self.f1, self.f2)


def _check_lim(name: str, lim: Sequence[float]) -> tuple[float, float]:
    arr = as_finite_array(name, lim)
    if arr.shape != (2,) or not arr[0] < arr[1]:
        raise ValueError(f"{name} must be (low, high) with low < high; got {lim!r}")
    return float(arr[0]), float(arr[1])


def vector_field(
    f: Callable[[float, np.ndarray], np.ndarray],
    xlim: Sequence[float],
    ylim: Sequence[float],
    n: int | tuple[int, int] = 25,
    t: float = 0.0,
) -> VectorField:
    """Evaluate a planar ``f(t, x)`` on an ``n x n`` grid over ``xlim x ylim``, in one
    batched call.

    Parameters
    ----------
    f : callable ``f(t, x) -> dx/dt``
        Batched right-hand side: ``x`` of shape ``(m, 2)`` gives ``(m, 2)``.
    xlim, ylim : (float, float)
        Ranges of x1 and x2.
    n : int or (int, int), optional
        Grid points per axis (default 25), at least 2.
    t : float, optional
        Time at which a non-autonomous field is frozen.

    Returns
    -------
    VectorField
        Entries where ``f`` is NaN or inf (e.g. a singularity) are NaN, so that
        plots leave them blank.
    """
    x_lo, x_hi = _check_lim("xlim", xlim)
    y_lo, y_hi = _check_lim("ylim", ylim)
    n1, n2 = (n, n) if np.isscalar(n) else tuple(n)
    if int(n1) != n1 or int(n2) != n2 or n1 < 2 or n2 < 2:
        raise ValueError(f"n must be an integer >= 2 or a pair of them; got {n!r}")
    X1, X2 = np.meshgrid(
        np.linspace(x_lo, x_hi, int(n1)), np.linspace(y_lo, y_hi, int(n2))
    )
    pts = np.column_stack([X1.ravel(), X2.ravel()])
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        F = np.asarray(f(t, pts), dtype=float)
    if F.shape != pts.shape:
        raise DimensionError(
            f"f(t, x) must return shape {pts.shape} for a batch of grid points; got"
            f" {F.shape}"
        )
    F = np.where(np.isfinite(F), F, np.nan)
    return VectorField(X1, X2, F[:, 0].reshape(X1.shape), F[:, 1].reshape(X1.shape))


def plot_vector_field(
    ax: Any,
    f: Callable[[float, np.ndarray], np.ndarray],
    xlim: Sequence[float],
    ylim: Sequence[float],
    *,
    kind: str = "stream",
    n: int = 25,
    normalize: bool = True,
    color: str = "0.55",
    **kwargs: Any,
) -> VectorField:
    """Draw a planar vector field on ``ax`` as streamlines or arrows; return the sampled
    field.

    Parameters
    ----------
    ax : matplotlib Axes
    f, xlim, ylim, n
        As in :func:`vector_field`.
    kind : {"stream", "quiver"}, optional
        Streamlines (``ax.streamplot``) or arrows (``ax.quiver``).
    normalize : bool, optional
        For ``"quiver"``: unit-length arrows (direction only), so that slow
        regions stay visible; the speed is then shown by the arrow colour.
    color : str, optional
        Colour of streamlines or arrows (ignored for normalised quivers).
    **kwargs
        Passed to ``streamplot`` or ``quiver``.
    """
    if kind not in ("stream", "quiver"):
        raise ValueError(f"kind must be 'stream' or 'quiver'; got {kind!r}")
    vf = vector_field(f, xlim, ylim, n)
    if kind == "stream":
        ax.streamplot(
            vf.x1,
            vf.x2,
            vf.f1,
            vf.f2,
            color=color,
            linewidth=0.8,
            density=1.2,
            arrowsize=0.9,
            **kwargs,
        )
    else:
        if normalize:
            s = vf.speed
            with np.errstate(invalid="ignore", divide="ignore"):
                u, v = vf.f1 / s, vf.f2 / s
            q = ax.quiver(
                vf.x1,
                vf.x2,
                u,
                v,
                np.log10(s + 1e-12),
                cmap="viridis",
                angles="xy",
                pivot="mid",
                **kwargs,
            )
            ax.figure.colorbar(q, ax=ax, label=r"$\log_{10}|f|$")
        else:
            ax.quiver(
                vf.x1,
                vf.x2,
                vf.f1,
                vf.f2,
                color=color,
                angles="xy",
                pivot="mid",
                **kwargs,
            )
    ax.set_xlim(*_check_lim("xlim", xlim))
    ax.set_ylim(*_check_lim("ylim", ylim))
    return vf


def classify_equilibrium(J: Any, tol: float = 1e-9) -> str:
    """Name the type of a planar equilibrium from its Jacobian (Khalil §2.1).

    Parameters
    ----------
    J : array_like, shape (2, 2)
        Jacobian of ``f`` at the equilibrium.
    tol : float, optional
        Eigenvalues with ``|Re| <= tol * max(1, |J|)`` count as on the imaginary axis.

    Returns
    -------
    str
        One of ``"stable node"``, ``"unstable node"``, ``"saddle"``,
        ``"stable focus"``, ``"unstable focus"``, ``"center (linearization)"``
        — a center of the linearization is not decisive for the nonlinear
        system — or ``"non-hyperbolic"`` (a zero eigenvalue).
    """
    A = as_finite_array("J", J)
    if A.shape != (2, 2):
        raise DimensionError(f"J must have shape (2, 2); got {A.shape}")
    if not (np.isfinite(tol) and tol >= 0):
        raise ValueError(f"tol must be a finite number >= 0; got {tol!r}")
    lam = np.linalg.eigvals(A)
    eps = tol * max(1.0, float(np.abs(A).max()))
    re, im = lam.real, lam.imag
    if np.any(np.abs(lam) <= eps):
        return "non-hyperbolic"
    if np.all(np.abs(re) <= eps):
        return "center (linearization)"
    if np.any(np.abs(im) > eps):
        return "stable focus" if re[0] < 0 else "unstable focus"
    if np.any(np.abs(re) <= eps):
        return "non-hyperbolic"
    if re[0] * re[1] < 0:
        return "saddle"
    return "stable node" if re[0] < 0 else "unstable node"


def lambdify_field(
    f_sym: Any, x: Sequence[Any]
) -> Callable[[float, np.ndarray], np.ndarray]:
    """Turn a sympy vector field ``f(x)`` into a batched numpy ``f(t, x)`` for the
    integrators.

    Parameters
    ----------
    f_sym : sympy Matrix or sequence of expressions, length n
        The field, in the symbols ``x`` (autonomous: no time dependence).
    x : sequence of sympy symbols, length n

    Returns
    -------
    callable ``f(t, x)``
        Accepts a state ``(n,)`` or a batch ``(m, n)`` and returns the same
        shape; constant components are broadcast.

    Examples
    --------
    >>> import sympy as sp
    >>> a, b = sp.symbols("a b")
    >>> f = lambdify_field([b, -a], [a, b])
    >>> f(0.0, np.array([[1.0, 2.0], [3.0, 4.0]])).tolist()
    [[2.0, -1.0], [4.0, -3.0]]
    """
    import sympy as sp

    comps = list(sp.Matrix(f_sym))
    syms = list(x)
    if len(comps) != len(syms):
        raise ValueError(
            f"f_sym must have one component per symbol in x ({len(syms)}); got"
            f" {len(comps)}"
        )
    num = sp.lambdify(syms, comps, "numpy")
    n = len(syms)

    def f(t: float, state: np.ndarray) -> np.ndarray:
        state = np.asarray(state, dtype=float)
        if state.shape[-1:] != (n,):
            raise DimensionError(
                f"x must have shape ({n},) or (m, {n}); got {state.shape}"
            )
        cols = num(*(state[..., i] for i in range(n)))
        return np.stack(
            [
                np.broadcast_to(np.asarray(c, dtype=float), state.shape[:-1])
                for c in cols
            ],
            axis=-1,
        )

    return f
