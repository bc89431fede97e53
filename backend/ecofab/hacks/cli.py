"""``ecofab hacks …``: check or solve a FabHaL program."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TextIO

from .limits import DEFAULT_SEARCH_STARTS, DEFAULT_STARTS, ESCALATED_STARTS

__all__ = ["register"]


def _text(path: str) -> str:
    from ..errors import ValidationFailed
    from .fabhal import MAX_PROGRAM_CHARS

    p = Path(path)
    if not p.is_file():
        raise ValidationFailed(f"{path}: no such file; give the path of a .fabhal program", file=path)
    if p.stat().st_size > 4 * MAX_PROGRAM_CHARS:
        raise ValidationFailed(f"{path}: {p.stat().st_size} bytes is too long for a FabHaL program "
                               f"(at most {MAX_PROGRAM_CHARS} characters)", file=path)
    try:
        return p.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise ValidationFailed(f"{path}: not a text file (UTF-8); give a .fabhal program", file=path) from None


def _in_file(path: str, exc):  # noqa: ANN001, ANN202
    """The same problem, saying which file (the message keeps its own line prefix)."""
    from ..errors import ValidationFailed

    extra = {k: v for k, v in exc.extra.items() if k != "file"}
    return ValidationFailed(f"{path}: {exc.detail}", errors=exc.errors, file=path, **extra)


def cmd_check(args: argparse.Namespace) -> int:
    from ..errors import ApiError, ValidationFailed

    text = _text(args.program)  # read before the solver's libraries are imported (start-up, issue 18)
    from .services import check_program

    try:
        view = check_program(text).to_dict()
    except ApiError as exc:
        raise _in_file(args.program, exc) from None
    errors = [d for d in view["diagnostics"] if d["severity"] == "error"]
    if errors:  # a refusal: exit 2, one line, problem+json with --json
        first = errors[0]
        where = {"line": first["line"]} if first.get("line") else {}
        prefix = f"line {first['line']}: " if first.get("line") else ""
        raise ValidationFailed(f"{args.program}: {prefix}{first['message']}", file=args.program,
                               errors={"diagnostics": [d["message"] for d in errors]}, **where)
    if args.json:
        json.dump(view, sys.stdout, indent=2)
        print()
    else:
        print(f"{args.program}: {len(view['parts'])} parts, {len(view['connections'])} connections, "
              f"{view.get('dofs', '?')} parameters, {view.get('loops', '?')} loops")
        for d in view["diagnostics"]:
            where = f"line {d['line']}: " if d.get("line") else ""  # type: ignore[assignment]
            print(f"  {d['severity']}: {where}{d['message']}")
        print("ok")
    return 0


#: what ``solve --json`` prints (the full result minus the raw parameter vector and the search history)
SOLVE_KEYS = ("success", "verdict", "shortfall", "message", "max_residual_mm", "target_error_mm",
              "target_error_deg", "designed_error_mm", "designed_error_deg", "tolerance_mm", "tolerance_deg",
              "fell_off", "falls", "forces", "total_mass_g", "parts", "starts_tried", "seconds", "dofs", "loops",
              "fix", "unfixed_error_mm", "unfixed_error_deg", "symmetry")


def _writable(path: str) -> Path:
    """``--sheet``'s path, checked before the solve (a solve can take half a minute): a file that can be written,
    left as it was found."""
    from ..errors import ValidationFailed

    p = Path(path)
    if p.is_dir():
        raise ValidationFailed(f"--sheet {path}: that is a directory; give a file name such as sheet.pdf", file=path)
    existed = p.exists()
    try:
        with p.open("ab"):
            pass
    except OSError as exc:
        raise ValidationFailed(f"--sheet {path}: cannot be written ({exc.strerror or exc})", file=path) from None
    if not existed:
        p.unlink()
    return p


def cmd_solve(args: argparse.Namespace) -> int:
    from ..console import native_stdout_silenced
    from ..errors import ApiError
    text = _text(args.program)
    sheet = _writable(args.sheet) if args.sheet else None
    from .services import solve_program  # after reading the input (start-up, issue 18)

    try:
        with native_stdout_silenced():
            out = solve_program(text, args.starts, not args.no_relax, None, seed=args.seed,
                                load_g=args.load_g).to_dict()
    except ApiError as exc:
        raise _in_file(args.program, exc) from None
    if sheet is not None:
        _write_sheet(sheet, text, out, args.load_g, sys.stderr if args.json else sys.stdout)
    if args.json:
        json.dump({k: out[k] for k in SOLVE_KEYS}, sys.stdout, indent=2)
        print()
    else:
        print(f"{args.program}: {out['message']}")
        print(f"  at rest {out['target_error_mm']:.1f} mm / {out['target_error_deg']:.1f}° from the target; "
              f"designed pose {out['designed_error_mm']:.1f} mm / {out['designed_error_deg']:.1f}°; loops within "
              f"{out['max_residual_mm']:.1e} mm; {out['total_mass_g']:.0f} g; {out['seconds']:.2f} s")
        for f in out.get("fix", []):
            print(f"  fix: {f['a']} to {f['b']} (line {f['line']})")
        for f in out["forces"]:
            print(f"  {f['a']} – {f['b']}: {f['newtons']:.2f} N")
    return 0 if out["success"] else 1


def _write_sheet(path: Path, text: str, out: dict, load_g: float | None, report: TextIO) -> None:
    """Write the build sheet of the answer ``out`` and say so on ``report`` (stderr under --json: stdout is the
    JSON); without an answer say so on stderr (the solve's exit code already says it failed)."""
    from .build_sheet import has_answer
    from .services import build_sheet_pdf

    if not has_answer(out):
        print(f"no build sheet written to {path}: there is nothing to build ({out['verdict']})", file=sys.stderr)
        return
    pdf = build_sheet_pdf(text, out, load_g=load_g)
    path.write_bytes(pdf)
    print(f"build sheet: {path} ({len(pdf) // 1024} kB)", file=report)


def _positive_int(text: str) -> int:
    from .limits import MAX_STARTS

    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if not 1 <= v <= MAX_STARTS:
        raise argparse.ArgumentTypeError(f"{v}: give 1 to {MAX_STARTS}")
    return v


def _grams(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a weight in grams") from None
    if not 0 <= v <= 100_000:
        raise argparse.ArgumentTypeError(f"{v:g} g: give 0 to 100000 grams")
    return v


def _values(text: str) -> tuple[str, list[float | str]]:
    name, sep, values = text.partition("=")
    if not sep or not name.strip() or not values.strip():
        raise argparse.ArgumentTypeError(f"{text!r}: write NAME=v1,v2,… (numbers or part class names)")

    def one(v: str) -> float | str:
        try:
            f = float(v)
        except ValueError:
            return v.strip()
        return int(f) if f.is_integer() else f

    return name.strip(), [one(v) for v in values.split(",") if v.strip()]


def cmd_search(args: argparse.Namespace) -> int:
    from ..console import native_stdout_silenced
    from ..errors import ApiError
    text = _text(args.program)
    from .services import search_programs  # after reading the input (start-up, issue 18)

    try:
        with native_stdout_silenced():
            out = search_programs(text, dict(args.param), args.starts, lambda f, m: None).to_dict()
    except ApiError as exc:
        raise _in_file(args.program, exc) from None
    if args.json:
        json.dump(out, sys.stdout, indent=2)
        print()
        return 0 if out["solved"] else 1
    print(f"{out['count']} variants, {out['solved']} solved, {out['seconds']:.1f} s; best first:")
    for v in out["variants"]:
        params = ", ".join(f"{k}={x}" for k, x in v["parameters"].items())
        if "designed_error_mm" in v:
            print(f"  {params}: {'ok' if v['success'] else 'no'}  target {v['designed_error_mm']:.2f} mm / "
                  f"{v['designed_error_deg']:.2f}°  {v['message']}")
        else:
            print(f"  {params}: no  {v['message']}")
    return 0 if out["solved"] else 1


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("hacks", help="FabHacks: check and solve FabHaL programs")
    s = p.add_subparsers(dest="hacks_command", required=True)
    c = s.add_parser("check", help="read a program and print the pre-check diagnostics")
    c.add_argument("program", help="a .fabhal file")
    c.add_argument("--json", action="store_true")
    c.set_defaults(func=cmd_check)
    v = s.add_parser("solve", help="solve a program")
    v.add_argument("program", help="a .fabhal file")
    v.add_argument("--starts", type=_positive_int, default=DEFAULT_STARTS,
                   help=f"starts of step 1 (default {DEFAULT_STARTS}; up to {ESCALATED_STARTS} are tried before a "
                        "failure is reported)")
    v.add_argument("--seed", type=int, default=0, help="seed of the start sample (one seed, one answer)")
    v.add_argument("--load-g", type=_grams, default=None, metavar="GRAMS",
                   help="what the target object weighs (default: the library's weight)")
    v.add_argument("--no-relax", action="store_true", help="skip the gravity relaxation (step 2)")
    v.add_argument("--sheet", metavar="OUT.pdf", default=None,
                   help="write the answer's build sheet (parts, steps with pictures, positions, fixes) as a PDF")
    v.add_argument("--json", action="store_true")
    v.set_defaults(func=cmd_solve)
    f = s.add_parser("search", help="solve a family of programs and rank the variants by target error")
    f.add_argument("program", help="a .fabhal file that uses the parameter names without defining them")
    f.add_argument("--param", action="append", type=_values, required=True, metavar="NAME=v1,v2",
                   help="values of one parameter (repeat for each); every combination is solved")
    f.add_argument("--starts", type=_positive_int, default=DEFAULT_SEARCH_STARTS)
    f.add_argument("--json", action="store_true")
    f.set_defaults(func=cmd_search)
