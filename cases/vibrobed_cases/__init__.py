"""vibroBed: vibrated gas-fluidized bed cases from one parameter file.

Parameter file (``params``), its schema (``schema``), closed-form physics
(``physics``), the case generator (``generator``), sweeps (``sweep``) and the
``vibrobed-case`` command (``cli``).

License: GPL-3.0-or-later
"""
from .params import ParamError, Params, load, from_raw  # noqa: F401

__version__ = "0.1.0"
