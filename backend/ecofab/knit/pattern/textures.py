"""Surface textures as charts (seed 4.1.6 implemented 20 from the stitch dictionary it cites; here are the classics
every knitter knows and ten more from the stitch dictionaries, eight of them Barbara G. Walker's). A chart is rows
of stitches read as the knitter meets them on the right side, each row from its first stitch; it repeats across and
up. Chart row ``i`` is a part's row ``i`` (a part that is cast on counts the cast-on as row 0, one worked on from
another part's stitches calls its first row row 1; a pair of short rows counts as two), so odd chart rows are the
right-side rows of a flat part. The library's charts are rotated to put a dictionary's right-side rows there: Row
``n`` of a dictionary whose Row 1 is a right-side row is chart row ``n mod height``, of one whose Row 1 is a
wrong-side row chart row ``(n − 1) mod height``. Charts are in right-side view, so a purl in the chart is a purl
bump on the public side whether the row is worked from the right or the wrong side.

The chart alphabet
------------------
``k``
    knit (a V on the right side).
``p``
    purl (a bump on the right side).
``F`` × w then ``f`` × w
    a front cable cross over 2w stitches (w = 1–4): the w stitches marked ``F`` are slipped to a cable needle and
    held in front, the w marked ``f`` are knit, then the w from the cable needle (C2wF: ``FFff`` is C4F, ``Ff``
    C2F, the left twist). The stitches marked ``F`` end up where the ``f`` were, lying on top, and the other way
    round. Every stitch of a cross is a knit on the right side.
``B`` × w then ``b`` × w
    a back cross the same way, the ``B`` stitches held behind (C2wB: ``BBbb`` is C4B, ``Bb`` C2B, the right twist).

A cross is whole inside one row of the repeat: ``FFff`` and ``FfFf`` (two C2F) are crosses, ``FFf``, ``Ffff`` and a
row ending in ``F`` are not. Where the repeat meets the edge of a patch so that a cross would not fit, its stitches
are knit plain (a cross never spans two patches, nor the start of a round).

Sources. Walker: Barbara G. Walker, *A Treasury of Knitting Patterns* (Charles Scribner's Sons, 1968; Schoolhouse
Press reprint 1998), chapter 2 "Simple knit-purl combinations" and chapter 3 "Ribbings"; page numbers are that
book's. The dictionary's rows are turned into right-side view: a wrong-side row read backwards with knit and purl
swapped.
"""

from __future__ import annotations

__all__ = ["CROSS_SIDE", "MAX_CROSS", "TEXTURES", "TextureError", "chart", "crosses", "parse_chart", "stitch_kind"]


class TextureError(ValueError):
    """A chart that cannot be knit as given (a row of the wrong width, an unknown letter, a broken cross)."""


#: the most stitches of one half of a cross (a C8): what one cable needle holds in a hand knitter's usual cables
MAX_CROSS = 4
#: the first half's letter → where its stitches are held (and so lie): in front or behind
CROSS_SIDE = {"F": "front", "B": "back"}
_HALF = {"F": "f", "B": "b"}
_LETTERS = {"k", "p", "F", "f", "B", "b"}

# rope cables: a 4-stitch stockinette cable between p2 on reverse stockinette (a rib-like panel of 8, so the
# repeats leave p4 between cables), crossed every 6th row: the plain cable of every dictionary's cable chapter
# (Walker 1968's among them; how many rows between crossings varies from book to book), C4F/C4B as The Harmony
# Guides abbreviate them. Rows 1 and 3 (RS): p2, k4, p2; rows 2, 4 and 6: k2, p4, k2; row 5: p2, C4F (or C4B), p2.
_ROPE_F = ("ppkkkkpp", "ppkkkkpp", "ppkkkkpp", "ppkkkkpp", "ppkkkkpp", "ppFFffpp")
_ROPE_B = tuple(r.replace("FFff", "BBbb") for r in _ROPE_F)

#: name → chart rows (right-side view)
TEXTURES: dict[str, tuple[str, ...]] = {
    "stockinette": ("k",),
    "reverse-stockinette": ("p",),
    # garter: purl ridges on every other row seen from the right side (knit every row when worked flat)
    "garter": ("k", "p"),
    "rib-1x1": ("kp",),
    "rib-2x2": ("kkpp",),
    "seed": ("kp", "pk"),
    "moss": ("kp", "kp", "pk", "pk"),
    "basketweave": ("kkkkpppp", "kkkkpppp", "kkkkpppp", "ppppkkkk", "ppppkkkk", "ppppkkkk"),
    # two knit–purl motifs: a diamond and a chevron
    "diamond": ("kkkpkkkk", "kkpkpkkk", "kpkkkpkk", "pkkkkkpk", "kpkkkpkk", "kkpkpkkk"),
    "chevron": ("pkkkkkkk", "kpkkkkkp", "kkpkkkpk", "kkkpkpkk", "kkkkpkkk"),
    # Walker p. 11, Double Seed Stitch (4 sts): rows 1 and 2 *k2, p2; rows 3 and 4 *p2, k2 (Row 1 taken as RS)
    "double-seed": ("ppkk", "kkpp", "kkpp", "ppkk"),
    # Walker p. 12, Broken Rib Pattern (odd sts): row 1 (RS) k1, *p1, k1; row 2 purl
    "broken-rib": ("kk", "kp"),
    # Walker p. 12, Sand Stitch (even sts), the nubby purl side: rows 1 and 3 (WS) knit; row 2 *k1, p1;
    # row 4 *p1, k1
    "sand": ("pp", "kp", "pp", "pk"),
    # Walker p. 12, Dot Stitch or Spot Stitch (even sts), isolated purls on stockinette: rows 1 and 3 (RS) knit;
    # row 2 *k1, p1; row 4 *p1, k1
    "dot": ("pk", "kk", "kp", "kk"),
    # Walker, Elongated Rib Check (4 sts + 2; Row 1 taken as RS): rows 1, 3, 5 k2, *p2, k2; rows 2, 4, 6 p2, *k2,
    # p2; rows 7, 9, 11 p2, *k2, p2; rows 8, 10, 12 k2, *p2, k2
    "elongated-rib-check": ("ppkk",) + ("kkpp",) * 6 + ("ppkk",) * 5,
    # Walker p. 24, Diagonal Rib (8 sts + 6; Row 1 taken as RS): a 4 × 4 rib moved one stitch each row; row 1
    # k1, *p4, k4; end p4, k1; row 2 k4, *p4, k4; end p2; … row 8 p2, *k4, p4; end k4
    "diagonal-rib": ("ppppkkkk", "kppppkkk", "kkppppkk", "kkkppppk", "kkkkpppp", "pkkkkppp", "ppkkkkpp",
                     "pppkkkkp"),
    # Walker p. 40, Mistake-Stitch Ribbing (4 sts + 3): every row *k2, p2; end k2, p1 — a knit rib, a purl rib
    # and two broken ribs between them
    "mistake-rib": ("kppk", "kkpp"),
    # Walker p. 40, Baby Cable Ribbing (4 sts + 2): rows 1 and 3 (WS) k2, *p2, k2; row 2 p2, *k2, p2; row 4 p2,
    # *k2tog leaving them on the needle, knit the first again (a right twist, C2B), p2
    "baby-cable-rib": ("ppkk", "ppkk", "ppkk", "ppBb"),
    "cable-4-front": _ROPE_F,
    "cable-4-back": _ROPE_B,
}


def stitch_kind(letter: str) -> str:
    """What a chart letter looks like on the right side: ``"k"`` or ``"p"`` (every stitch of a cross is a knit)."""
    return "p" if letter == "p" else "k"


def crosses(row: str) -> list[tuple[int, int, str]]:
    """The cable crosses of one chart row: (first column, stitches in each half, ``"front"`` or ``"back"``).

    Raises :class:`TextureError` where the row's cross letters do not make whole crosses."""
    out: list[tuple[int, int, str]] = []
    i, n = 0, len(row)
    while i < n:
        c = row[i]
        if c in ("k", "p"):
            i += 1
            continue
        if c not in _HALF:
            raise TextureError(f"a cross starts with {'F' if c == 'f' else 'B' if c == 'b' else c!r} (column {i + 1})")
        w = 1
        while i + w < n and row[i + w] == c:
            w += 1
        second = row[i + w: i + 2 * w]
        # the held half is followed by the same number of its partner letter, and no more of it
        if second != _HALF[c] * w or (i + 2 * w < n and row[i + 2 * w] == _HALF[c]):
            raise TextureError(f"the cross at column {i + 1} needs {w} of {_HALF[c]!r} after its {w} of {c!r}, "
                               "whole within the row")
        if w > MAX_CROSS:
            raise TextureError(f"the cross at column {i + 1} holds {w} stitches; at most {MAX_CROSS} (a C8)")
        out.append((i, w, CROSS_SIDE[c]))
        i += 2 * w
    return out


def parse_chart(rows: list[str], name: str = "texture") -> tuple[str, ...]:
    """A user chart (rows of the chart alphabet above, all one width, at most 64 × 64) as a texture; a clear error
    if not."""
    if not rows or len(rows) > 64:
        raise TextureError(f"{name}: a chart needs 1–64 rows")
    width = len(rows[0])
    for n, row in enumerate(rows):
        if not isinstance(row, str) or not row or len(row) != width or len(row) > 64 or set(row) - _LETTERS:
            raise TextureError(f"{name}: row {n + 1} must be {width} of 'k', 'p' and the cable letters 'F', 'f', "
                               "'B', 'b' (1–64 stitches)")
        try:
            crosses(row)
        except TextureError as exc:
            raise TextureError(f"{name}: row {n + 1}: {exc}") from None
    return tuple(rows)


def chart(name: str, extra: dict[str, tuple[str, ...]] | None = None) -> tuple[str, ...]:
    """The chart of a named texture (the library's or one of ``extra``)."""
    known = {**TEXTURES, **(extra or {})}
    if name not in known:
        raise TextureError(f"no texture {name!r}; there are {', '.join(sorted(known))}")
    return known[name]
