"""ltgad: the project's conventions, LTGAD dataset I/O and the walker simulator, from Rust.

Every convention (walker frame, 112x112 occupancy raster, 7x7x6 label grid, gait codes, mirror)
is implemented once in Rust and reached from Python only through these functions, so training,
runtime and simulator agree to the millimetre.
"""

from ltgad._ltgad import (
    DEFAULT_BOX,
    GAIT_STATES,
    GRID_CELLS,
    GRID_VALUES,
    RASTER_SIZE,
    THESIS_SHIFTS,
    VALUES_PER_CELL,
    DatasetError,
    LabelError,
    LtgadError,
    Recording,
    SimulationError,
    cells_to_centers,
    centers_to_cells,
    decode_labels,
    encode_labels,
    mirror,
    rasterize,
    read_recording,
    shift,
    shift_keeps_inside,
    simulate,
    write_recording,
)

__all__ = [
    "DEFAULT_BOX",
    "GAIT_STATES",
    "GRID_CELLS",
    "GRID_VALUES",
    "RASTER_SIZE",
    "THESIS_SHIFTS",
    "VALUES_PER_CELL",
    "DatasetError",
    "LabelError",
    "LtgadError",
    "Recording",
    "SimulationError",
    "cells_to_centers",
    "centers_to_cells",
    "decode_labels",
    "encode_labels",
    "mirror",
    "rasterize",
    "read_recording",
    "shift",
    "shift_keeps_inside",
    "simulate",
    "write_recording",
]
