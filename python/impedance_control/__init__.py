"""impedance_control: robot-arm impedance control with a Rust core.

Kinematics and dynamics that agree with Pinocchio to round-off (:class:`Model`), the spatial
springs of papers S0 and S3, the control laws of five papers (S0 :class:`CartesianImpedance`,
S1 :class:`HoganImpedance`, S2 :class:`AdmittanceFilter` + :class:`JointPid`,
S3 :class:`CooperativeImpedance`, S4 :class:`AdaptiveForceTracking`), and a Rapier simulator
(:class:`Sim`, :func:`run`) that reproduces the papers' experiments.

Conventions: numpy float64 arrays in and out (other real dtypes and sequences are converted;
every returned array is a new copy), spatial 6-vectors linear first (``[v; ω]``, ``[f; τ]``),
SI units, poses as ``(4, 4)`` homogeneous transforms. Errors derive from
:class:`ImpedanceError` (see :mod:`impedance_control.errors`).
"""

from __future__ import annotations

from . import errors
from ._impedance import (
    MAX_NV,
    AdaptiveForceTracking,
    AdmittanceFilter,
    CartesianImpedance,
    ControlOutput,
    CooperativeImpedance,
    EnergyTank,
    Franka,
    GeometricSpring,
    HoganImpedance,
    JointPid,
    Model,
    NullspacePosture,
    Payload,
    RealtimeLoop,
    SafetyLimits,
    Sim,
    SpatialSpring,
    __version__,
    check_gains,
    identify_friction,
    ready_pose,
    robots,
)
from ._result import Result, describe, gain_guidance, read_log, run, scenarios
from ._sweep import SweepTable, sweep
from .errors import (
    DivergedError,
    DtypeError,
    ImpedanceError,
    LogError,
    RobotError,
    TruncatedLogWarning,
    RunHealthWarning,
    MissingFileError,
    NonFiniteError,
    ParameterError,
    ShapeError,
    SingularError,
    UnstableGainsError,
    UrdfError,
)

__all__ = [
    "MAX_NV",
    "AdaptiveForceTracking",
    "AdmittanceFilter",
    "CartesianImpedance",
    "ControlOutput",
    "CooperativeImpedance",
    "DivergedError",
    "DtypeError",
    "EnergyTank",
    "Franka",
    "GeometricSpring",
    "HoganImpedance",
    "ImpedanceError",
    "JointPid",
    "LogError",
    "RobotError",
    "TruncatedLogWarning",
    "RunHealthWarning",
    "MissingFileError",
    "Model",
    "NonFiniteError",
    "NullspacePosture",
    "ParameterError",
    "Payload",
    "RealtimeLoop",
    "Result",
    "SafetyLimits",
    "ShapeError",
    "Sim",
    "SingularError",
    "SpatialSpring",
    "SweepTable",
    "UnstableGainsError",
    "UrdfError",
    "__version__",
    "check_gains",
    "gain_guidance",
    "identify_friction",
    "describe",
    "errors",
    "read_log",
    "ready_pose",
    "robots",
    "run",
    "scenarios",
    "sweep",
]
