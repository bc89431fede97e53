"""marshmallow fields beyond the stock ones, for the REST schemas and the job parameters alike."""

from __future__ import annotations

from typing import Any

from marshmallow import ValidationError, fields

__all__ = ["StrictBoolean"]


class StrictBoolean(fields.Boolean):
    """Only JSON ``true`` / ``false``: 0, 1, "yes" are refused, as the OpenAPI type says."""

    def _deserialize(self, value: Any, attr: str | None, data: Any, **kwargs: Any) -> bool:
        if not isinstance(value, bool):
            raise ValidationError("Not a valid boolean: use true or false.")
        return value
