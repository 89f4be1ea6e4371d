"""The public names of :mod:`helpers.lmi`, in a module that does not import cvxpy.

:mod:`helpers.lmi` exports exactly these (its ``__all__``), and ``helpers``
re-exports them lazily: importing cvxpy takes over a second, so the package
loads :mod:`helpers.lmi` only when one of these names is first used.
"""

LMI_NAMES: tuple[str, ...] = (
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
)
