"""The one exception family of kiri-inverse.

Every error raised on purpose derives from :class:`KiriError`; each kind also
derives from the matching builtin, so callers can catch either.

Errors speak the library's terms: a parameter is named as the function takes it
(``ribbon_width``), through :func:`term`, so that a caller can show it in its own
terms instead (the command line shows ``--ribbon-width``, with :meth:`KiriError.render`):

>>> from kiri_inverse.errors import OptionError
>>> error = OptionError("must be a positive length in mm, not -1", parameter="ribbon_width")
>>> str(error)
'ribbon_width: must be a positive length in mm, not -1'
>>> error.render({"ribbon_width": "--ribbon-width"})
'--ribbon-width: must be a positive length in mm, not -1'
"""

from __future__ import annotations

import re
from collections.abc import Mapping

__all__ = [
    "DesignRuleError",
    "InfeasibleError",
    "KiriError",
    "MeshError",
    "OptionError",
    "OutputError",
    "TargetFileError",
    "term",
]

_MARK = "\x1f"
_TERM = re.compile(f"{_MARK}([^{_MARK}]+){_MARK}")


def term(parameter: str) -> str:
    """A parameter's name (or a setting, such as ``check=False``) inside an error message:
    shown as itself by ``str(error)``, and as the caller's own term by :meth:`KiriError.render`."""
    return f"{_MARK}{parameter}{_MARK}"


class KiriError(Exception):
    """Base class of every error kiri-inverse raises on purpose.

    ``parameter``, when given, is the argument the message is about; the message then
    reads ``parameter: message``.
    """

    def __init__(self, message: str, *, parameter: str | None = None) -> None:
        self.parameter = parameter
        self.template = f"{term(parameter)}: {message}" if parameter else message
        super().__init__(self.render())

    def extended(self, more: str) -> KiriError:
        """The same kind of error, about the same parameter, with ``more`` after its message."""
        error = type(self)(self.template + more)
        for name, value in vars(self).items():  # the parameter and what else the error carries
            if name != "template":
                setattr(error, name, value)
        return error

    def render(self, terms: Mapping[str, str] | None = None) -> str:
        """The message with each parameter named by ``terms`` (default: its own name)."""
        terms = terms or {}
        return _TERM.sub(lambda match: terms.get(match.group(1), match.group(1)), self.template)

    def __str__(self) -> str:
        return self.render()


class OptionError(KiriError, ValueError):
    """An option or argument is out of range or malformed."""


class MeshError(KiriError, ValueError):
    """The target file or mesh cannot be read or used as a target."""


class TargetFileError(MeshError):
    """The target file is missing, empty, of an unknown format or cannot be parsed."""


class InfeasibleError(KiriError, ValueError):
    """The target cannot be reached by elastica ribbons (Eq. 4 has no solution), or a
    strain cannot: ``reached``, for a simulation that stopped short, the strain it got to."""

    def __init__(self, message: str, *, parameter: str | None = None, reached: float | None = None) -> None:
        self.reached = reached
        super().__init__(message, parameter=parameter)


class DesignRuleError(KiriError, ValueError):
    """The sheet breaks a design rule of the laser or the material."""


class OutputError(KiriError, OSError):
    """An output file cannot be written where it was asked to go."""
