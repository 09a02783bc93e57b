"""vibroBed: seeded symmetry breaking of the initial bed and of the inlet.

A perfectly uniform two-fluid bed on a uniform inlet has nothing to break its
lateral symmetry but round-off; a real bed never is uniform.  With a
``[perturbation]`` section the generator writes the initial solids fraction
cell by cell (alpha_init + uniform noise in the rows setFields would fill) and
the inlet velocity face by face (U times 1 + uniform noise, mean kept), from a
seed, so the same parameter file gives the same case.  A CFD-DEM case takes the
inlet noise only: its parcels settle from a lattice, with no initial field.

Cell and face order are those of blockMesh for the single block of the
template: x fastest, then y, then z (bottom faces: x fastest, then z).

License: GPL-3.0-or-later
"""
from __future__ import annotations

from typing import Any

import numpy as np


def _rng(seed: int, stream: int) -> np.random.Generator:
    # separate streams: changing one amplitude leaves the other field unchanged
    return np.random.default_rng([seed, stream])


def initial_alpha(values: dict[str, dict[str, Any]], resolved: dict[str, Any]) -> np.ndarray:
    """Solids fraction of every cell (blockMesh order)."""
    nx, ny, nz = resolved["cells"]
    bed, particles = values["bed"], values["particles"]
    amplitude = values["perturbation"]["alpha_amplitude"]
    centres_y = (np.arange(ny) + 0.5) * bed["height"] / ny
    in_bed = np.broadcast_to((centres_y < bed["h0"])[None, :, None], (nz, ny, nx))
    noise = _rng(values["perturbation"]["seed"], 0).uniform(-1.0, 1.0, (nz, ny, nx))
    ceiling = particles["alpha_max"] - 0.01  # below the over-packing branch of every model
    alpha = np.where(in_bed, np.clip(particles["alpha_init"] + amplitude * noise, 0.0, ceiling), 0.0)
    return alpha.ravel()


def inlet_weights(values: dict[str, dict[str, Any]], resolved: dict[str, Any]) -> np.ndarray:
    """Relative inlet velocity of every inlet face, mean 1."""
    nx, _, nz = resolved["cells"]
    amplitude = values["perturbation"]["inlet_amplitude"]
    weights = 1.0 + amplitude * _rng(values["perturbation"]["seed"], 1).uniform(-1.0, 1.0, nz * nx)
    return weights / weights.mean()


def context(values: dict[str, dict[str, Any]], resolved: dict[str, Any]) -> dict[str, Any]:
    """Template variables: the lists the templates write, None where the field stays uniform."""
    section = values.get("perturbation")
    if section is None:
        return {"alpha_cells": None, "inlet_weights": None}
    # a CFD-DEM case never gets here with alpha_amplitude > 0: the parameter check refuses it
    return {
        "alpha_cells": initial_alpha(values, resolved) if section["alpha_amplitude"] > 0 else None,
        "inlet_weights": inlet_weights(values, resolved) if section["inlet_amplitude"] > 0 else None,
    }
