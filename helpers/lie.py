"""Symbolic Lie derivatives and Lie brackets (sympy) for nonlinear-control derivations.

Convention (Khalil 2002, §13.2; Isidori 1995, §1.2): for vector fields f, g
and a scalar h on R^n,

    L_f h  = (∂h/∂x) f,
    [f, g] = (∂g/∂x) f − (∂f/∂x) g,

so that ``L_[f,g] h = L_f L_g h − L_g L_f h``. The other convention in use,
(∂f/∂x) g − (∂g/∂x) f, is the negative; rank tests do not depend on the sign.

References
----------
H. K. Khalil, *Nonlinear Systems*, 3rd ed., 2002, §13.2.
A. Isidori, *Nonlinear Control Systems*, 3rd ed., 1995, §1.2.
V. Jurdjevic and J. P. Quinn, "Controllability and stability", *J. Differential
Equations* 28, 381–389, 1978.
"""

from __future__ import annotations

from collections.abc import Sequence

import sympy as sp

__all__ = ["lie_derivative", "lie_bracket", "jq_conditions"]


def _as_column(name: str, v: object, n: int | None = None) -> sp.Matrix:
    M = sp.Matrix(v)
    if M.shape[1] != 1:
        M = M.T if M.shape[0] == 1 else M
    if M.shape[1] != 1:
        raise ValueError(f"{name} must be a vector (n x 1); got shape {M.shape}")
    if n is not None and M.shape[0] != n:
        raise ValueError(
            f"{name} must have {n} components (as many as x); got {M.shape[0]}"
        )
    return M


def lie_derivative(
    h: sp.Expr, f: Sequence[sp.Expr] | sp.Matrix, x: Sequence[sp.Symbol]
) -> sp.Expr:
    """``L_f h = (∂h/∂x) f``, the derivative of the scalar h(x) along the field f(x),
    simplified.

    Parameters
    ----------
    h : sympy expression
        Scalar function of ``x``.
    f : sympy Matrix or sequence, shape (n,) or (n, 1)
        Vector field.
    x : sequence of sympy symbols, length n
        The state.

    Examples
    --------
    >>> import sympy as sp
    >>> x1, x2 = sp.symbols("x1 x2")
    >>> lie_derivative((x1**2 + x2**2) / 2, [x2, -x1], [x1, x2])
    0
    """
    X = _as_column("x", x)
    F = _as_column("f", f, X.shape[0])
    if isinstance(h, sp.MatrixBase):
        raise ValueError(
            f"h must be a scalar expression; got a matrix of shape {h.shape}"
        )
    return sp.simplify((sp.Matrix([h]).jacobian(X) * F)[0])


def lie_bracket(
    f: Sequence[sp.Expr] | sp.Matrix,
    g: Sequence[sp.Expr] | sp.Matrix,
    x: Sequence[sp.Symbol],
) -> sp.Matrix:
    """``[f, g] = (∂g/∂x) f − (∂f/∂x) g`` (the Khalil/Isidori convention), simplified.

    Returns
    -------
    sympy Matrix, shape (n, 1)
    """
    X = _as_column("x", x)
    F = _as_column("f", f, X.shape[0])
    G = _as_column("g", g, X.shape[0])
    return sp.simplify(G.jacobian(X) * F - F.jacobian(X) * G)


def jq_conditions(
    V: sp.Expr,
    f0: Sequence[sp.Expr] | sp.Matrix,
    g: Sequence[sp.Expr] | sp.Matrix,
    x: Sequence[sp.Symbol],
    n: int,
) -> list[sp.Expr]:
    """The Jurdjevic–Quinn functions ``[L_g V, L_f0 L_g V, ..., L_f0^(n-1) L_g V]``.

    With ``L_f0 V ≡ 0`` and the damping feedback ``u = −α L_g V``, LaSalle's
    argument gives convergence to the set where all of them vanish; the
    design works when that set is the equilibrium alone.

    Parameters
    ----------
    V : sympy expression
        Lyapunov function (conserved by the drift f0).
    f0, g : vector fields
        Drift and input field of ``x' = f0(x) + g(x) u``.
    x : sequence of symbols
    n : int
        How many functions (n >= 1), usually the state dimension.
    """
    if not (isinstance(n, int) and n >= 1):
        raise ValueError(f"n must be a positive integer; got {n!r}")
    out = [lie_derivative(V, g, x)]
    for _ in range(n - 1):
        out.append(lie_derivative(out[-1], f0, x))
    return out
