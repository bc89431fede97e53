"""marshmallow fields beyond the stock ones, for the REST schemas and the job parameters alike."""

from __future__ import annotations

from typing import Any

from marshmallow import ValidationError, fields

__all__ = ["StrictBoolean", "answer_list"]


class StrictBoolean(fields.Boolean):
    """Only JSON ``true`` / ``false``: 0, 1, "yes" are refused, as the OpenAPI type says."""

    def _deserialize(self, value: Any, attr: str | None, data: Any, **kwargs: Any) -> bool:
        if not isinstance(value, bool):
            raise ValidationError("Not a valid boolean: use true or false.")
        return value


def answer_list(item: fields.Field, description: str = "") -> fields.List:
    """A list every answer of a response schema has (required), of ``item`` — the one spelling of the
    resources' many "list of numbers / names / points" fields."""
    return fields.List(item, required=True, metadata={"description": description} if description else {})
