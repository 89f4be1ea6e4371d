"""The quadcopter in × configuration: model, design channels, scenarios, PID,
simulation.

One subpackage, one file per concern; every public name is importable from
here (``from helpers.quadcopter import linearize_hover``, or
``import helpers.quadcopter as quad``):

==================  ==========================================================
module              what it holds
==================  ==========================================================
:mod:`.model`       Newton–Euler model (frames, rotor numbering, errata),
                    parameters with units, mixer, hover, its linearization
:mod:`.rotors`      rotor speeds from inputs and back, rotor limits, saturation
:mod:`.channels`    performance channels of the LMI designs (Bryson's rule),
                    closed-loop norms of a gain (with :mod:`helpers.norms`)
:mod:`.scenarios`   the gust scenarios of the source's §4.2
:mod:`.simulation`  state feedback on the nonlinear model (gain schedules,
                    breakpoints, stacked plants and winds)
:mod:`.response`    the simulated response both simulations return
:mod:`.pid`         the cascaded PID of chapter 13
:mod:`.metrics`     figures of merit of a simulated response
==================  ==========================================================

Data flow: :func:`linearize_hover` -> an LMI design (:mod:`helpers.lmi`) with
:func:`performance_channels` -> :func:`simulate_state_feedback` in a
:func:`gust_scenario` -> :func:`response_metrics` and :func:`closed_loop_norms`.
"""

from .channels import (
    PERFORMANCE_OUTPUTS,
    ClosedLoopNorms,
    PerformanceChannels,
    closed_loop_norms,
    performance_channels,
)
from .metrics import (
    RESPONSE_METRIC_UNITS,
    ResponseMetrics,
    response_metrics,
)
from .model import (
    INPUT_NAMES,
    INPUT_UNITS,
    STATE_NAMES,
    STATE_UNITS,
    HoverLinearization,
    QuadInputError,
    QuadParams,
    hover_input,
    hover_state,
    linearize_hover,
    mixer,
    quadcopter,
    rotation_matrix,
)
from .pid import (
    PIDGains,
    pid_closed_loop,
    pid_law,
    simulate_pid,
)
from .response import ClosedLoopResponse
from .rotors import (
    rotor_inputs,
    rotor_speed_limit,
    rotor_speeds,
    rotor_speeds_squared,
    saturate_rotors,
)
from .scenarios import (
    PID_INITIAL_STATE,
    SCENARIOS,
    GustScenario,
    gust_scenario,
)
from .simulation import GainSchedule, simulate_state_feedback

__all__ = [
    "QuadParams",
    "QuadInputError",
    "STATE_NAMES",
    "STATE_UNITS",
    "INPUT_NAMES",
    "INPUT_UNITS",
    "rotation_matrix",
    "quadcopter",
    "mixer",
    "hover_state",
    "hover_input",
    "HoverLinearization",
    "linearize_hover",
    "rotor_inputs",
    "rotor_speeds_squared",
    "rotor_speeds",
    "rotor_speed_limit",
    "saturate_rotors",
    "PERFORMANCE_OUTPUTS",
    "PerformanceChannels",
    "performance_channels",
    "ClosedLoopNorms",
    "closed_loop_norms",
    "PID_INITIAL_STATE",
    "SCENARIOS",
    "GustScenario",
    "gust_scenario",
    "GainSchedule",
    "ClosedLoopResponse",
    "simulate_state_feedback",
    "PIDGains",
    "pid_law",
    "pid_closed_loop",
    "simulate_pid",
    "RESPONSE_METRIC_UNITS",
    "ResponseMetrics",
    "response_metrics",
]
