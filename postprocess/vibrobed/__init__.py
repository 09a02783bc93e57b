"""vibroBed post-processing: frames from simulations or cameras to the paper's measures.

Modules: ``frames`` (the Frame type and pixel grid), ``readers`` (OpenFOAM VTK,
LIGGGHTS dumps, images/video), ``correlation`` (docs/physics.md §5 Pearson r), ``bubbles``
(detection, tracking, spacing), ``theory`` (docs/physics.md §4 Eqs. 1-8, Wen-Yu, Ergun),
``plots``, ``report`` and ``cli`` (the ``vibrobed`` command).

License: GPL-3.0-or-later
"""

__version__ = "0.1.0"
