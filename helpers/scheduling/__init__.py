"""Gain scheduling of the quadcopter on its mass (chapters 18 and 19).

The pieces shared by the LPV chapter (notebook 18) and the conclusions
(notebook 19), on top of :mod:`helpers.lmi` and the quadcopter's design
pieces in :mod:`helpers.quadcopter`:

=======================  ======================================================
module                   what it holds
=======================  ======================================================
:mod:`.polytope`         the mass range and design intervals, the mass
                         polytope, robust H-infinity/H2/L1 designs over it in
                         scaled coordinates (:class:`RobustDesign`)
:mod:`.scheduler`        the switching logic with hysteresis
                         (:class:`GainScheduler`) and its playback as a gain
                         schedule (:class:`ScheduledGain`)
:mod:`.profiles`         piecewise-constant mass profiles (payload drops) with
                         their plant, feed-forward and wind
                         (:class:`MassProfile`, :data:`PAYLOAD_PROFILE`)
=======================  ======================================================

Every public name is importable from here:
``from helpers.scheduling import GainScheduler, robust_design``. Bad arguments
raise :class:`SchedulingError`, a :class:`ValueError`.
"""

from ._checks import SchedulingError
from .polytope import (
    DESIGN_OPTIONS,
    DESIGN_SCALING,
    MASS_RANGE,
    SCHEDULE_INTERVALS,
    RobustDesign,
    mass_polytope,
    robust_design,
    scaled_design,
)
from .profiles import PAYLOAD_PROFILE, MassProfile
from .scheduler import SCHEDULE_THRESHOLDS, GainScheduler, ScheduledGain

__all__ = [
    "SchedulingError",
    "MASS_RANGE",
    "SCHEDULE_INTERVALS",
    "SCHEDULE_THRESHOLDS",
    "DESIGN_SCALING",
    "DESIGN_OPTIONS",
    "mass_polytope",
    "RobustDesign",
    "scaled_design",
    "robust_design",
    "GainScheduler",
    "ScheduledGain",
    "MassProfile",
    "PAYLOAD_PROFILE",
]
