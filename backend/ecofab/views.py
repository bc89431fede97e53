"""The base of every tool's typed views (``<tool>/views.py``): what a use case returns, as JSON."""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

__all__ = ["View"]


class View:
    """A dataclass view as JSON: its fields, as the resource's schema serialises them; the fields named in
    ``_optional`` are left out when they are None (the schema declares them not required)."""

    _optional: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, Any]:
        out = asdict(self)  # type: ignore[call-overload]
        for name in self._optional:
            if out[name] is None:
                del out[name]
        return out
