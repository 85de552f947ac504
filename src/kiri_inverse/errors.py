"""The one exception family of kiri-inverse.

Every error raised on purpose derives from :class:`KiriError`; each kind also
derives from the matching builtin, so callers can catch either. The CLI maps
each kind to its own exit code (see ``EXIT_CODES``).
"""

from __future__ import annotations

__all__ = [
    "EXIT_CODES",
    "DesignRuleError",
    "InfeasibleError",
    "KiriError",
    "MeshError",
    "OptionError",
    "OutputError",
    "TargetFileError",
]


class KiriError(Exception):
    """Base class of every error kiri-inverse raises on purpose."""


class OptionError(KiriError, ValueError):
    """An option or argument is out of range or malformed."""


class MeshError(KiriError, ValueError):
    """The target file or mesh cannot be read or used as a target."""


class TargetFileError(MeshError):
    """The target file is missing, empty, of an unknown format or cannot be parsed."""


class InfeasibleError(KiriError, ValueError):
    """The target cannot be reached by elastica ribbons (Eq. 4 has no solution)."""


class DesignRuleError(KiriError, ValueError):
    """The sheet breaks a design rule of the laser or the material."""


class OutputError(KiriError, OSError):
    """An output file cannot be written where it was asked to go."""


#: Exit code of the CLI for each error kind (1 is an unexpected failure).
#: The first matching kind wins, so subclasses come before their bases.
EXIT_CODES: dict[type[KiriError], int] = {
    OptionError: 2,
    TargetFileError: 3,
    InfeasibleError: 4,
    OutputError: 5,
    MeshError: 6,
    DesignRuleError: 7,
}
