"""One colour per controller kind, for every figure of the suite.

A fixed mapping (the Okabe-Ito colour-blind-safe palette), so the RHONN is the same blue
in the comparison, the tracking figures and anywhere else; a kind the suite does not
ship (a user's controller) gets a colour from the rest of the palette, chosen from its
name (:func:`zlib.crc32`), so it too is the same in every figure and every run. Plain
hex strings: usable by matplotlib and convertible for Rerun (:func:`rgb`).
"""

from __future__ import annotations

import zlib

__all__ = ["CONTROLLER_COLORS", "ORACLE", "color", "rgb"]

#: the shipped kinds (rhonn_mj.control.registry): kind -> "#rrggbb"
CONTROLLER_COLORS = {
    "rhonn": "#0072B2",  # blue
    "adrc": "#E69F00",  # orange
    "pid": "#009E73",  # bluish green
    "hgo_fl": "#CC79A7",  # reddish purple
    "computed_torque": "#555555",  # grey: the oracle, a reference, not a competitor
}
ORACLE = CONTROLLER_COLORS["computed_torque"]
_SPARE = ("#D55E00", "#56B4E9", "#8C6D1F", "#000000")


def color(kind: str) -> str:
    """The colour of controller ``kind`` (``"#rrggbb"``), the same in every figure."""
    if kind in CONTROLLER_COLORS:
        return CONTROLLER_COLORS[kind]
    return _SPARE[zlib.crc32(kind.encode()) % len(_SPARE)]


def rgb(kind: str) -> tuple[int, int, int]:
    """:func:`color` as an (r, g, b) tuple of 0-255 ints (Rerun's form)."""
    h = color(kind).lstrip("#")
    return int(h[0:2], 16), int(h[2:4], 16), int(h[4:6], 16)
