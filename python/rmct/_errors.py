"""Exceptions of the rmct package (raised by the Rust extension, defined here)."""

from __future__ import annotations

from typing import Optional

__all__ = ["DesignError", "RunError"]


class DesignError(ValueError):
    """Bad input: a design or study file, a ``set`` override, an argument value.

    ``str(e)`` is the message the ``studies`` command line prints (after ``error:``).

    Attributes:
        message: the command line's message.
        file: the file concerned (design, study, torque or propeller table), when known.
        line: the 1-based line in ``file``, when known.
        key: the dotted key (``motor.resistance_ohm``), the table column or the argument
            (``alpha_deg``) concerned, when known.
    """

    def __init__(
        self,
        message: str,
        file: Optional[str] = None,
        line: Optional[int] = None,
        key: Optional[str] = None,
    ) -> None:
        super().__init__(message)
        self.message = message
        self.file = file
        self.line = line
        self.key = key


class RunError(RuntimeError):
    """A run failed for a reason other than its input: an output directory that cannot be
    written or is locked by another run, a model failure outside a study row.

    Attributes:
        message: the command line's message.
        file: the file or directory concerned, when known.
    """

    def __init__(self, message: str, file: Optional[str] = None) -> None:
        super().__init__(message)
        self.message = message
        self.file = file
