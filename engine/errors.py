"""Errors the engine raises for the user to read.

Every message names the input and the problem and says what to do; callers (the command
line, the application) show ``str(error)`` as it is, never a traceback.
"""


class ReconfigError(Exception):
    """Base of every error meant for the user."""


class GarmentError(ReconfigError):
    """A garment file cannot be used: unreadable, empty, several pieces, non-manifold..."""


class SettingsError(ReconfigError):
    """Settings that cannot work (a patch count too large for the garment, ...)."""


class DecisionError(ReconfigError):
    """The designer's decisions contradict each other (two accepted pairs share a patch)."""


class InfeasibleError(ReconfigError):
    """The matching program has no solution; the message says which patches or decisions."""


class FileFormatError(ReconfigError):
    """A design or session file of another version, or damaged."""


class Cancelled(ReconfigError):
    """The user cancelled a long step. Raised from inside the step, caught by the caller."""


class OutputError(ReconfigError):
    """An output path that cannot be written (no such folder, a file where a folder is
    expected, a read-only or special file system). Checked before any work is done."""
