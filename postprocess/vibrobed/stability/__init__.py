"""vibroBed stability suite: stiff and extreme scenes for every frictional model (``scenes``),
their table (``table``) and the ``vibrobed-stability`` command (``cli``).

License: GPL-3.0-or-later
"""
