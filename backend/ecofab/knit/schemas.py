"""Request schemas shared by the knit tool's REST resource and its job kinds: the annotations of a layout (the
rules file's content) — validated in shape here, in meaning by the core (``rules``, ``seams``, ``symmetry``)."""

from __future__ import annotations

from marshmallow import Schema, fields, validate

__all__ = ["ANNOTATION_KEYS", "AnnotationsSchema"]

#: the keys of a rules document that reach the core
ANNOTATION_KEYS = ("grid_cm", "rules", "strokes", "seams", "features", "symmetry")


class AnnotationsSchema(Schema):
    grid_cm = fields.Float(allow_none=True, validate=validate.Range(min=0.01, max=1000),
                           metadata={"description": "quad size, cm"})
    rules = fields.List(fields.Dict(), load_default=list, validate=validate.Length(max=200),
                        metadata={"description": '[{"rule": "C1"…"E6", "at": [x, y, z] cm, "spread_cm": 3, '
                                                 '"axis": [x, y, z]}]'})
    strokes = fields.List(fields.Dict(), load_default=list, validate=validate.Length(max=50),
                          metadata={"description": '[{"points": [[x, y, z], …] cm, "direction": "course" or '
                                                   '"wale", "hard": false}]'})
    seams = fields.List(fields.Dict(), load_default=list, validate=validate.Length(max=50),
                        metadata={"description": '[{"points": [[x, y, z], …] cm, "closed": false}]: cut and sewn'})
    features = fields.List(fields.Dict(), load_default=list, validate=validate.Length(max=50),
                           metadata={"description": '[{"points": [[x, y, z], …] cm, "closed": false, "seam": '
                                                    'false}]: lines the rows or columns follow'})
    symmetry = fields.Dict(allow_none=True, load_default=None,
                           metadata={"description": '{"point": [x, y, z] cm, "normal": [x, y, z]}: the other half '
                                                    "gets every annotation mirrored"})
