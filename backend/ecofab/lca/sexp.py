"""A fast S-expression reader for KiCad files: nested lists of :class:`Symbol`, ``str`` (quoted), ``int`` and
``float`` — the shape sexpdata gives, which ``parse_kicad`` was written against.

sexpdata reads a character at a time in Python: 1.2–2.5 s for a 2 MB board, most of an ``ecofab lca compare``.
One regular expression finds every token here (the scanning runs in C), about ten times faster. sexpdata stays the
reference the tests compare this reader with.
"""

from __future__ import annotations

import re
from typing import Any

__all__ = ["SexpError", "Symbol", "read_sexp"]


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
    """The first S-expression of ``text`` as nested lists. Raises :class:`SexpError` (with the line) when a
    parenthesis or quote is missing or something follows the expression."""
    tokens = _TOKEN.findall(text)
    # a quote the pattern could not pair is skipped by findall: every quote of the text must be in a token
    if sum(t.count('"') for t in tokens if t[0] == '"') != text.count('"'):
        raise SexpError(f"an unclosed quote after line {_line_of_last_quote(text)}")
    stack: list[list[Any]] = [[]]
    top = stack[0]
    for k, tok in enumerate(tokens):
        c = tok[0]
        if c == "(":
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


def _line(text: str, tokens: list[str], k: int) -> int:
    """The line of token ``k`` (only for an error message: found again by scanning)."""
    for n, m in enumerate(_TOKEN.finditer(text)):
        if n == k:
            return text.count("\n", 0, m.start()) + 1
    return text.count("\n") + 1


def _line_of_last_quote(text: str) -> int:
    return text.count("\n", 0, text.rfind('"')) + 1
