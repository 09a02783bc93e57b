"""vibroBed validation against the paper: the scenes and their runs (``driver``, the
``vibrobed-validate`` command) and the reports they write (``report``).

License: GPL-3.0-or-later
"""
