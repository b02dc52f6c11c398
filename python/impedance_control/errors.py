"""Exceptions raised by :mod:`impedance`.

Every exception derives from :class:`ImpedanceError` and from the built-in exception a caller
would expect (``ValueError`` for bad values, ``TypeError`` for wrong types,
``FileNotFoundError`` for missing files), so ``except ValueError`` keeps working.
"""

from __future__ import annotations

from pathlib import Path
from typing import Optional

__all__ = [
    "ImpedanceError",
    "ShapeError",
    "DtypeError",
    "NonFiniteError",
    "ParameterError",
    "UnstableGainsError",
    "SingularError",
    "UrdfError",
    "MissingFileError",
    "DivergedError",
    "LogError",
    "RobotError",
    "TruncatedLogWarning",
    "RunHealthWarning",
]


class ImpedanceError(Exception):
    """Base class of every error raised by the impedance toolkit."""


class ShapeError(ImpedanceError, ValueError):
    """An array has the wrong shape; the message names the argument and the expected shape."""


class DtypeError(ImpedanceError, TypeError):
    """An argument is not made of real numbers (complex, object, string, ... arrays)."""


class NonFiniteError(ImpedanceError, ValueError):
    """An input contains NaN or infinity (controllers instead return a flagged safe torque
    unless their limits say ``non_finite="error"``)."""


class ParameterError(ImpedanceError, ValueError):
    """A parameter is out of range, unknown, or inconsistent with the model."""


class UnstableGainsError(ParameterError):
    """Gains that the sampled loop cannot run stably at the given time step."""


class SingularError(ImpedanceError, ValueError):
    """A singular matrix (mass matrix, Jacobian without damping) where an inverse is needed."""


class UrdfError(ImpedanceError, ValueError):
    """A URDF that cannot be parsed or turned into a model (syntax, loops, joint types)."""


class MissingFileError(ImpedanceError, FileNotFoundError):
    """A file that does not exist (URDF, log)."""


class DivergedError(ImpedanceError, RuntimeError):
    """A simulation blew up (non-finite or runaway state); its log, if any, is finalised and
    kept: ``log_path`` (set by :func:`impedance_control.run`) is where it is, ``None`` without a log."""

    log_path: "Optional[Path]" = None


class LogError(ImpedanceError, OSError):
    """An MCAP log could not be written or read."""


class RobotError(ImpedanceError, RuntimeError):
    """A robot refused, aborted or lost a run, or its state broke a limit. ``fault`` says which
    (``"connection"``, ``"connection_lost"``, ``"refused"``, ``"reflex"``,
    ``"limit_exceeded"``, ``"protocol"``); the message is what the robot or its client said."""

    fault: str = ""

    def __init__(self, message: str = "", fault: str = "") -> None:
        super().__init__(message)
        self.fault = fault


class TruncatedLogWarning(UserWarning):
    """A log that ends early (its run was killed): what it holds up to its last complete
    chunk was read; the message says how many messages were recovered."""


class RunHealthWarning(UserWarning):
    """A run whose metrics need care: most control periods commanded an effort limit (the
    metrics' ``"health"`` entry has the numbers; ``impedance run --strict`` makes it an error)."""
