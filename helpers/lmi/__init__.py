"""State-feedback synthesis by linear matrix inequalities (cvxpy + Clarabel).

Notation of the quadcopter report::

    x' = A x + B1 u + B2 w,          u = K x
    z_inf = C1 x + D11 w + D12 u      (H-infinity channel)
    z_2   = C2 x + D22 u              (H2 channel, no feed-through from w)
    z_1   = C3 x + D31 w + D32 u      (peak-to-peak channel)

Each synthesis uses the change of variables ``X = P^{-1} > 0``, ``Y = K X``,
which makes the closed-loop matrix inequalities linear in ``(X, Y)``, and
returns ``K = Y X^{-1}``. Writing ``He(M) = M + M'`` and ``M = A X + B1 Y``:

* **H-infinity** (bounded-real lemma): minimise gamma subject to ::

      [ He(M)         B2     (C1 X + D12 Y)' ]
      [ B2'        -gamma I       D11'       ]  < 0,   X > 0.
      [ C1 X+D12 Y    D11      -gamma I      ]

  Then ``||T_{w z_inf}||_inf < gamma``.
* **H2**: minimise trace Q subject to ::

      [ He(M)  B2 ]              [ Q              C2 X + D22 Y ]
      [ B2'    -I ] < 0,         [ (C2 X+D22 Y)'  X            ] > 0.

  Then ``||T_{w z_2}||_2^2 < trace Q``; the result's ``norm`` is ``sqrt(trace Q)``.
  (The report prints the second inequality with ``< 0``, which is infeasible
  since its (2,2) block is X > 0: source errata 002-16.)
* **Peak-to-peak (L1 / star norm)**, for a fixed decay rate lam > 0: minimise
  zeta over (X, Y, mu > 0) subject to ::

      [ He(M) + lam X   B2   ]         [ lam X        0           (C3 X + D32 Y)' ]
      [ B2'           -mu I  ] < 0,    [ 0        (zeta - mu) I        D31'       ] > 0.
                                       [ C3 X+D32 Y   D31             zeta I      ]

  With ``V = x' X^{-1} x`` the first gives ``V' + lam V < mu |w|^2``, so
  ``V <= (mu/lam) sup|w|^2`` from x(0) = 0; the second gives
  ``|z|^2 <= zeta (lam V + (zeta - mu)|w|^2) <= zeta^2 sup|w|^2``. Hence
  ``sup_t |z(t)|_2 <= zeta sup_t |w(t)|_2`` (Euclidean norm at each instant).
  (The report prints the second inequality with ``< 0``: errata 002-17.)

Robust (polytopic) design: every matrix argument may be a list of vertex
matrices; a single matrix is shared by all vertices. One common ``(X, Y)`` and
one bound serve all vertices, so ``K`` is quadratically stabilising and the
bound holds at every vertex and, by convexity, on the whole polytope.

Strict inequalities: cvxpy has none, so ``M < 0`` is imposed as
``M <= -margin I`` (and ``X >= margin I``), with ``margin`` a documented
keyword (default ``1e-7``, for data of order one). Every result is gated on
the solver status, then checked without the solver, on the plant as the caller
gave it: the LMI matrices rebuilt in numpy from the returned values must be
definite with the right sign, by more than the rounding errors of the check
relative to each block's own diagonal, in the variables (X, Y) and in
closed-loop form (``A + B1 K``, ``C + D K``), and ``A + B1 K`` must be Hurwitz
at every vertex. ``optimal_inaccurate`` is accepted when this check passes (and
reported in ``status``). A gain is never returned unverified.

Units and the fallback ladder (:mod:`helpers.lmi._engine`,
:mod:`helpers.lmi._scaling`; the appendix "LMI practice"): the first solve is
the problem as given, unless the data are badly scaled (balancing scalings
spanning more than three decades, or a bound estimated from the channel's LQR
gain outside [1/32, 32]), in which case it is the plant balanced by diagonal
state and input scalings and one factor on the performance output (powers of
two), which leave every bound unchanged or scale it exactly (mapped back).
When the first solve is not certified, the ladder tries the other scaling,
tighter solver tolerances, the output rescaled by the solver's value, then
the bound fixed 1e-6 to 1e-2 above the solver's value with the margin
maximised, then with small gains. Every point that fails the check has its
gain certified alone (:mod:`._gain`: a Riccati or Lyapunov certificate
without a solver for one plant, an analysis SDP in X otherwise; for the mixed
and the pole-region designs, one certificate per bound: two Lyapunov
matrices, or gamma's X and the closed-loop poles, ``extra["certificate"]``);
an H2 result is tightened to its gain's own certified norm; the last rung for
one plant is the LQR gain of the performance channel (of the H2 channel for
the mixed design).
``extra["steps"]`` records every rung, ``extra["scaling"]`` the scalings used
and ``extra["relative_margin"]`` the margin achieved; an exception means that
no rung gave a certified design, and lists the rungs tried (``exc.steps``).

Near-optimal gains: the infimum of gamma is often approached only as X tends
to a singular matrix, so ``K = Y X^{-1}`` grows without bound (closed-loop
poles at -1e3 and beyond). Pass ``backoff=0.05`` to design 5 % above the
optimum (two solves), or ``bound=`` a level of your choice (one solve): the
level is then a constraint and the objective minimises ``kappa`` with
``|Y|_2 <= sqrt(kappa)`` and ``X >= I / kappa``, so that
``|K|_2 <= |Y|_2 |X^{-1}|_2 <= kappa^{3/2}`` stays small.

Cost: every result carries ``timings`` (construction of the cvxpy problem,
cvxpy's compilation, the solver's own time, the numpy check, total). For a
12-state plant the solver's interior-point iterations dominate; cvxpy's
compilation is a fixed cost per problem, which the sweeps
:func:`l1_lambda_sweep` (over lambda) and :func:`mixed_hinf_h2_sweep` (over
the H2 cap) pay once: they build one problem with the swept value as a
``cvxpy.Parameter`` and re-solve it. ``bench/lmi.py`` measures all of this.

References
----------
S. Boyd, L. El Ghaoui, E. Feron and V. Balakrishnan, *Linear Matrix
Inequalities in System and Control Theory*, SIAM, 1994, §5.2, §7.2 and §7.5.
C. Scherer, P. Gahinet and M. Chilali, "Multiobjective output-feedback control
via LMI optimization", *IEEE TAC* 42(7), 896–911, 1997.
M. Chilali and P. Gahinet, "H-infinity design with pole placement constraints:
an LMI approach", *IEEE TAC* 41(3), 358–367, 1996.
"""

from ._base import (
    InfeasibleError,
    LMIError,
    StabilityCertificate,
    Synthesis,
    Timings,
    VerificationError,
)
from .multi import (
    hinf_region_state_feedback,
    mixed_hinf_h2_state_feedback,
    mixed_hinf_h2_sweep,
    region_cone,
    region_contains,
    region_decay,
    region_disk,
)
from .synthesis import (
    h2_state_feedback,
    hinf_state_feedback,
    l1_lambda_sweep,
    l1_state_feedback,
    lyapunov_stability,
)

__all__ = [
    "LMIError",
    "InfeasibleError",
    "VerificationError",
    "Synthesis",
    "Timings",
    "StabilityCertificate",
    "hinf_state_feedback",
    "h2_state_feedback",
    "l1_state_feedback",
    "l1_lambda_sweep",
    "lyapunov_stability",
    "mixed_hinf_h2_state_feedback",
    "mixed_hinf_h2_sweep",
    "hinf_region_state_feedback",
    "region_decay",
    "region_disk",
    "region_cone",
    "region_contains",
]
