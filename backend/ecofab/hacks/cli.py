"""``ecofab hacks …``: check or solve a FabHaL program."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

__all__ = ["register"]


def _text(path: str) -> str:
    p = Path(path)
    if not p.is_file():
        raise SystemExit(f"ecofab hacks: {path}: no such file")
    return p.read_text()


def cmd_check(args: argparse.Namespace) -> int:
    from ..errors import ApiError
    from .services import check_program

    try:
        view = check_program(_text(args.program))
    except ApiError as exc:
        raise SystemExit(f"ecofab hacks: {args.program}: {exc.detail}") from None
    if args.json:
        json.dump(view, sys.stdout, indent=2)
        print()
    else:
        print(f"{args.program}: {len(view['parts'])} parts, {len(view['connections'])} connections, "
              f"{view.get('dofs', '?')} parameters, {view.get('loops', '?')} loops")
        for d in view["diagnostics"]:
            where = f"line {d['line']}: " if d.get("line") else ""
            print(f"  {d['severity']}: {where}{d['message']}")
        print("ok" if view["ok"] else "not ok")
    return 0 if view["ok"] else 1


def cmd_solve(args: argparse.Namespace) -> int:
    from ..console import stdout_to_stderr
    from ..jobs.errors import JobInputError
    from .services import solve_program

    try:
        with stdout_to_stderr():
            out = solve_program(_text(args.program), args.starts, not args.no_relax, lambda f, m: None)
    except JobInputError as exc:
        raise SystemExit(f"ecofab hacks: {args.program}: {exc}") from None
    if args.json:
        json.dump({k: out[k] for k in ("success", "message", "max_residual_mm", "target_error_mm",
                                        "target_error_deg", "designed_error_mm", "designed_error_deg", "fell_off",
                                        "parts", "seconds", "dofs", "loops")},
                  sys.stdout, indent=2)
        print()
    else:
        print(f"{args.program}: {out['message']}; largest loop residual {out['max_residual_mm']:.2e} mm; target off "
              f"by {out['designed_error_mm']:.3f} mm / {out['designed_error_deg']:.3f}° as designed, "
              f"{out['target_error_mm']:.3f} mm / {out['target_error_deg']:.3f}° under gravity; {out['seconds']:.2f} s")
    return 0 if out["success"] else 1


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
    from ..console import stdout_to_stderr
    from ..errors import ValidationFailed
    from .services import search_programs

    try:
        with stdout_to_stderr():
            out = search_programs(_text(args.program), dict(args.param), args.starts, lambda f, m: None)
    except ValidationFailed as exc:
        raise SystemExit(f"ecofab hacks: {args.program}: {exc}") from None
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
    v.add_argument("--starts", type=int, default=8)
    v.add_argument("--no-relax", action="store_true", help="skip the gravity relaxation (step 2)")
    v.add_argument("--json", action="store_true")
    v.set_defaults(func=cmd_solve)
    f = s.add_parser("search", help="solve a family of programs and rank the variants by target error")
    f.add_argument("program", help="a .fabhal file that uses the parameter names without defining them")
    f.add_argument("--param", action="append", type=_values, required=True, metavar="NAME=v1,v2",
                   help="values of one parameter (repeat for each); every combination is solved")
    f.add_argument("--starts", type=int, default=4)
    f.add_argument("--json", action="store_true")
    f.set_defaults(func=cmd_search)
