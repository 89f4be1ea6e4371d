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
:mod:`.figures`               chapter 11's figures, results table and the
                              animation of the arm (loads matplotlib)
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
from .figures import (
    ArmAnimation,
    RunSummary,
    TrackingRun,
    arm_animation,
    plot_dynamic_error,
    plot_eigenvalues,
    plot_paths,
    plot_prediction,
    plot_tip_errors,
    plot_torques,
    summarise_run,
    summary_table,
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
    "TrackingRun",
    "RunSummary",
    "summarise_run",
    "summary_table",
    "plot_eigenvalues",
    "plot_paths",
    "plot_tip_errors",
    "plot_dynamic_error",
    "plot_torques",
    "plot_prediction",
    "ArmAnimation",
    "arm_animation",
]
