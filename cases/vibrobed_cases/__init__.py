"""vibroBed: vibrated gas-fluidized bed cases from one parameter file.

Parameter file (``params``), its schema (``schema``), the case generator (``generator``),
sweeps (``sweep``) and the ``vibrobed-case`` command (``cli``).  The closed-form physics (g,
Umf, Gamma, f_r*) is ``vibrobed.theory``.

License: GPL-3.0-or-later
"""
from .params import ParamError, Params, load, from_raw  # noqa: F401

__version__ = "0.1.0"
