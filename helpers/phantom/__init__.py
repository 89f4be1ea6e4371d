"""The PHANToM Premium 1.5 haptic arm (chapters 10 and 11): model, references, drawing.

============================  ================================================
module                        what it holds
============================  ================================================
:mod:`.kinematics`            parameters (with units), frames, forward and
                              inverse kinematics, Jacobian
:mod:`.dynamics`              ``D(q) q'' + C q' + G = tau`` in closed form,
                              energies, inverse dynamics, the right-hand side
:mod:`.trajectories`          the rose reference and its joint-space image
:mod:`.tracking`              what a tracking experiment measures and draws:
                              the links of the arm, error, torque and cost
                              summaries of a run
============================  ================================================

Every public name is importable from here:
``from helpers.phantom import PhantomParams, phantom``.
"""

from .dynamics import (
    phantom,
    phantom_coriolis,
    phantom_energy,
    phantom_gravity,
    phantom_inertia,
    phantom_inertia_solve,
    phantom_inverse_dynamics,
    phantom_potential,
)
from .kinematics import (
    PhantomParams,
    WorkspaceError,
    phantom_fk,
    phantom_ik,
    phantom_jacobian,
    phantom_jacobian_dot,
)
from .tracking import SampledReference, arm_points, tip_error
from .trajectories import MotionReference, phantom_joint_reference, rose_trajectory

__all__ = [
    "PhantomParams",
    "WorkspaceError",
    "MotionReference",
    "phantom",
    "phantom_fk",
    "phantom_jacobian",
    "phantom_jacobian_dot",
    "phantom_ik",
    "phantom_inertia",
    "phantom_coriolis",
    "phantom_gravity",
    "phantom_potential",
    "phantom_energy",
    "phantom_inverse_dynamics",
    "phantom_inertia_solve",
    "phantom_joint_reference",
    "rose_trajectory",
    "SampledReference",
    "arm_points",
    "tip_error",
]
