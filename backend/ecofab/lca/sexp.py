"""A fast S-expression reader for KiCad files: nested lists of :class:`Symbol`, ``str`` (quoted), ``int`` and
``float`` — the shape sexpdata gives, which ``parse_kicad`` was written against.

sexpdata reads a character at a time in Python: 1.2–2.5 s for a 2 MB board, most of an ``ecofab lca compare``.
One regular expression finds every token here (the scanning runs in C), about ten times faster. sexpdata stays the
reference the tests compare this reader with.
"""

from __future__ import annotations

import re
from typing import Any

__all__ = ["MAX_DEPTH", "SexpError", "Symbol", "read_board", "read_sexp"]

#: the deepest nesting read: KiCad writes about 7 (a footprint's property's effects' font's size); a file nested
#: 10⁶ deep took 8–15 s of a web thread before anything refused it
MAX_DEPTH = 100


class SexpError(ValueError):
    """Broken S-expressions: the message says where."""


class Symbol(str):
    """A bare (unquoted) atom: a keyword such as ``footprint`` or ``yes``."""

    __slots__ = ()

    def __repr__(self) -> str:
        return f"Symbol({str(self)!r})"


# one token: "(" | ")" | a quoted string (backslash escapes) | a bare atom
_TOKEN = re.compile(r'"(?:[^"\\]|\\.)*"|[()]|[^\s()"]+', re.S)
_ESCAPE = re.compile(r"\\(.)", re.S)
_QUOTED = re.compile(r'"(?:[^"\\]|\\.)*"', re.S)
_ESCAPED = {"n": "\n", "t": "\t", "r": "\r"}
_NEVER_A_NUMBER = frozenset("abcdefghjklmopqrstuvwxyzABCDEFGHJKLMOPQRSTUVWXYZ_*:/#&@!?$%^~|<>=,;'`[]{}")


def _atom(text: str) -> Any:
    # as sexpdata: an atom Python reads as a number is one ("1_000", "-inf" too); a leading letter other than
    # those of inf / nan cannot be
    if text[0] not in _NEVER_A_NUMBER:
        try:
            return int(text)
        except ValueError:
            try:
                return float(text)
            except ValueError:
                pass
    return Symbol(text)


def _unescape(quoted: str) -> str:
    return _ESCAPE.sub(lambda m: _ESCAPED.get(m.group(1), m.group(1)), quoted)


def read_sexp(text: str) -> list[Any]:
    """The first S-expression of a text as nested lists.

    Parameters
    ----------
    text : str

    Returns
    -------
    list
        Nested lists of :class:`Symbol`, ``str`` (quoted), ``int`` and ``float``.

    Raises
    ------
    SexpError
        With the line, when a parenthesis or quote is missing or something follows the expression.
    """
    tokens = _TOKEN.findall(text)
    # a quote the pattern could not pair is skipped by findall: every quote of the text must be in a token
    if sum(t.count('"') for t in tokens if t[0] == '"') != text.count('"'):
        raise SexpError(f"an unclosed quote after line {_line_of_last_quote(text)}")
    stack: list[list[Any]] = [[]]
    top = stack[0]
    for k, tok in enumerate(tokens):
        c = tok[0]
        if c == "(":
            if len(stack) > MAX_DEPTH:
                raise SexpError(f"nested more than {MAX_DEPTH} deep at line {_line(text, tokens, k)}; a KiCad board "
                                "is under 10 deep")
            top = []
            stack.append(top)
        elif c == ")":
            if len(stack) == 1:
                raise SexpError(f"an unmatched ')' at line {_line(text, tokens, k)}")
            node = stack.pop()
            top = stack[-1]
            top.append(node)
            if len(stack) == 1 and k + 1 < len(tokens):
                raise SexpError(f"text after the end of the expression at line {_line(text, tokens, k + 1)}")
        elif c == '"':
            body = tok[1:-1]
            top.append(_unescape(body) if "\\" in body else body)
        else:
            top.append(_atom(tok))
    if len(stack) > 1:
        raise SexpError(f"{len(stack) - 1} parenthesis(es) not closed by the end of the file (truncated?)")
    if not stack[0]:
        raise SexpError("no S-expression in the file")
    return stack[0][0]


#: a top-level item of a board: KiCad writes each on its own line, indented once (two spaces, or a tab since KiCad 7)
_TOP_ITEM = re.compile(r"\n([ \t]+)\(([A-Za-z_]+)")


def read_board(text: str, skip: frozenset[str]) -> list[Any]:
    """A board's expression without the top-level items that an inventory never reads.

    The items are found by KiCad's layout (one per line at the first child's indentation); each kept item is read
    alone, so an item cut wrongly fails to read. Anything unexpected — a file laid out otherwise, a skipped item
    whose parentheses or quotes do not balance — falls back to reading the whole text, which is never wrong.

    Parameters
    ----------
    text : str
        A ``.kicad_pcb`` file.
    skip : frozenset of str
        Heads of the top-level items to leave out (tracks, vias, zones: most of a board's text).

    Returns
    -------
    list
        What :func:`read_sexp` gives, less those items.
    """
    first = _TOP_ITEM.search(text)
    end = text.rstrip().rfind(")")
    if first is None or end < 0:
        return read_sexp(text)
    indent = re.escape(first.group(1))
    starts = [m.start() + 1 for m in re.finditer(rf"\n{indent}\(", text)]
    try:
        root = read_sexp(text[:starts[0]] + ")")
        for k, start in enumerate(starts):
            stop = starts[k + 1] if k + 1 < len(starts) else end
            span = text[start:stop]
            head = re.match(r"[ \t]*\(([A-Za-z_]+)", span)
            if head is not None and head.group(1) in skip:
                # not read, but checked: its parentheses balance once its strings (escapes and all) are taken out
                bare = _QUOTED.sub("", span)
                if '"' in bare or bare.count("(") != bare.count(")"):
                    return read_sexp(text)
                continue
            root.append(read_sexp(span))
    except SexpError:
        return read_sexp(text)
    if text[end + 1:].strip():
        return read_sexp(text)  # raises: something follows the board
    return root


def _line(text: str, tokens: list[str], k: int) -> int:
    """The line of token ``k`` (only for an error message: found again by scanning)."""
    for n, m in enumerate(_TOKEN.finditer(text)):
        if n == k:
            return text.count("\n", 0, m.start()) + 1
    return text.count("\n") + 1


def _line_of_last_quote(text: str) -> int:
    return text.count("\n", 0, text.rfind('"')) + 1
