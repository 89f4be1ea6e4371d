"""Tests of helpers.models: the pendulum's physics and its argument checks."""

import numpy as np
import pytest

from helpers.integrators import rk4
from helpers.pendulum import PendulumParams, pendulum, pendulum_energy
from helpers.simulation import closed_loop


def test_upright_is_an_equilibrium_and_linearization_matches_physics():
    p = PendulumParams(m=0.5, l=0.5, b=0.05)
    assert np.allclose(pendulum(0.0, [0.0, 0.0], 0.0, p), 0.0)
    assert np.allclose(pendulum(0.0, [np.pi, 0.0], 0.0, p), 0.0, atol=1e-12)
    eps = 1e-6
    J = np.column_stack(
        [
            (pendulum(0, e * eps, 0.0, p) - pendulum(0, -e * eps, 0.0, p)) / (2 * eps)
            for e in np.eye(2)
        ]
    )
    # theta'' = (g/l) theta - b/(m l^2) theta' + u/(m l^2) near the top
    np.testing.assert_allclose(J, [[0, 1], [p.g / p.l, -p.b / p.inertia]], rtol=1e-6)
    Bu = (pendulum(0, [0.0, 0.0], 1.0, p) - pendulum(0, [0.0, 0.0], 0.0, p))[1]
    assert Bu == pytest.approx(1 / p.inertia)


def test_energy_conserved_without_friction_and_dissipated_with_it():
    t = np.linspace(0, 5, 2001)
    x0 = np.array([[np.pi - 0.8, 0.0]])
    for b, check in (
        (0.0, lambda dE: np.abs(dE).max() < 1e-8),
        (0.05, lambda dE: np.all(np.diff(dE) <= 1e-12)),
    ):
        p = PendulumParams(b=b)
        X = rk4(closed_loop(pendulum, lambda t, x: 0.0, p), x0, t)
        E = pendulum_energy(X[:, 0], p)
        assert check(E - E[0])


def test_batch_and_bad_input():
    p = PendulumParams()
    x = np.array([[0.1, 0.0], [0.2, 0.3]])
    out = pendulum(0, x, np.array([0.0, 1.0]), p)
    assert out.shape == (2, 2)
    np.testing.assert_allclose(out[1], pendulum(0, x[1], 1.0, p))
    with pytest.raises(ValueError, match=r"x must have shape \(2,\) or \(m, 2\)"):
        pendulum(0, np.zeros(3), 0.0, p)
    for kw, msg in (
        (dict(m=0.0), "m must be positive"),
        (dict(l=-1.0), "l must be positive"),
        (dict(b=-0.1), "b must be >= 0"),
        (dict(g=np.nan), "g must be positive"),
    ):
        with pytest.raises(ValueError, match=msg):
            PendulumParams(**kw)


def test_package_exports_match_the_modules():
    # a short top level; every module's __all__ resolves; a plant package exports
    # exactly its files' names; no public name has two homes among the modules
    import importlib

    import helpers
    import helpers.lmi as lmi

    assert set(helpers.__all__) == {
        "euler",
        "rk4",
        "explicit_rk",
        "implicit_euler",
        "style",
        "DimensionError",
        "claim",
        "claims_summary",
    }
    for name in helpers.__all__:
        assert getattr(helpers, name) is not None
    files = {
        "quadcopter": (
            "model",
            "rotors",
            "channels",
            "scenarios",
            "simulation",
            "response",
            "pid",
            "metrics",
        ),
        "phantom": ("kinematics", "dynamics", "trajectories", "tracking", "figures"),
    }
    homes: dict[str, str] = {}
    for pkg, subs in files.items():
        package = importlib.import_module(f"helpers.{pkg}")
        names = []
        for sub in subs:
            mod = importlib.import_module(f"helpers.{pkg}.{sub}")
            names += mod.__all__
            for name in mod.__all__:
                assert getattr(package, name) is getattr(mod, name)
                assert homes.setdefault(name, mod.__name__) == mod.__name__
        assert sorted(package.__all__) == sorted(names)
    for m in (
        "integrators",
        "simulation",
        "norms",
        "metrics",
        "pendulum",
        "lie",
        "phase",
        "plotting",
        "animation",
        "scheduling",
        "lmi",
    ):
        mod = importlib.import_module(f"helpers.{m}")
        for name in mod.__all__:
            assert getattr(mod, name) is not None
            assert homes.setdefault(name, mod.__name__) == mod.__name__, name
    assert helpers.lmi.hinf_state_feedback is lmi.hinf_state_feedback


def test_import_helpers_does_not_load_cvxpy():
    import subprocess
    import sys

    code = "import helpers, sys; print('cvxpy' in sys.modules)"
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == "False"
