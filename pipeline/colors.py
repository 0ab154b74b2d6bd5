"""A marker colour from the config: a "#rrggbb" string or an [r, g, b] list of 0-255."""

from __future__ import annotations

import re
from typing import Any

HEX = re.compile(r"#([0-9a-fA-F]{6})")


def parse_color(value: Any) -> tuple[int, int, int] | None:
    """The colour as (r, g, b), None if `value` is neither form."""
    if isinstance(value, str):
        match = HEX.fullmatch(value.strip())
        return tuple(int(match[1][i:i + 2], 16) for i in (0, 2, 4)) if match else None
    if isinstance(value, list | tuple) and len(value) == 3 and all(
            isinstance(c, int) and not isinstance(c, bool) and 0 <= c <= 255 for c in value):
        return int(value[0]), int(value[1]), int(value[2])
    return None
