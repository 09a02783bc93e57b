"""vibroBed: error types the command line turns into one-line messages.

License: GPL-3.0-or-later
"""


class VibrobedError(Exception):
    """A problem with the user's input (files, options); shown without a traceback."""


class FrameTimeError(VibrobedError):
    """A lag between frames does not land on a written frame."""
