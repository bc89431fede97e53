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
                                        "target_error_deg", "fell_off", "parts", "seconds", "dofs", "loops")},
                  sys.stdout, indent=2)
        print()
    else:
        print(f"{args.program}: {out['message']}; largest loop residual {out['max_residual_mm']:.2e} mm, target "
              f"off by {out['target_error_mm']:.3f} mm / {out['target_error_deg']:.3f}°, {out['seconds']:.2f} s")
    return 0 if out["success"] else 1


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
