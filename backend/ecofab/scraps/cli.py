"""``ecofab scraps …``: extract scraps from a photo, pack a set automatically, write instructions."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

from ..console import native_stdout_silenced
from .blocks import STRATEGIES
from .constants import (
    AUTO_MAX_SOLVES,
    AUTO_STEP_TIME_CEILING_S,
    CALIBRATION_SQUARE_IN,
    DEFAULT_START_LENGTH_IN,
    DEFAULT_UNITS,
    MAX_SEAM_ALLOWANCE_IN,
    MAX_START_LENGTH_IN,
    MIN_START_LENGTH_IN,
)
from .units import UNITS

__all__ = ["register"]


def _number(what: str, lo: float, hi: float, unit: str):
    """An argparse type: a number from ``lo`` to ``hi`` (the one-line refusal names the argument's unit)."""
    def parse(text: str) -> float:
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number of {unit}") from None
        if not lo <= v <= hi:  # also refuses nan
            raise argparse.ArgumentTypeError(f"{text} {unit}: give {what} from {lo:g} to {hi:g}")
        return v
    return parse


def _start_length(text: str) -> str:
    """``auto`` or a Rail Fence start length in inches (the range a session takes)."""
    if text == "auto":
        return text
    return str(_number("a start length", MIN_START_LENGTH_IN, MAX_START_LENGTH_IN, "inches")(text))


def _load_set(path: Path, ppi: float | None):
    from .inventory import ScrapSetError

    try:
        return _read_set(path, ppi)
    except ScrapSetError as exc:  # which file, which line, what to fix: one line, exit 2
        raise SystemExit(f"ecofab scraps: {exc}") from None


def _read_set(path: Path, ppi: float | None):
    if not path.exists():
        raise SystemExit(f"ecofab scraps: {path}: no such file or folder; give a folder of scrap images or a .csv "
                         "of sizes")
    if path.is_dir():
        from .inventory import load_image_folder

        return load_image_folder(path, ppi)
    if path.suffix.lower() == ".csv":
        try:
            text = path.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise SystemExit(f"ecofab scraps: {path}: cannot be read as text ({exc})") from None
        from .inventory import parse_size_csv

        return parse_size_csv(text, where=path.name)
    raise SystemExit(f"ecofab scraps: {path} is neither a folder of scrap images nor a .csv of sizes")


def cmd_auto(args: argparse.Namespace) -> int:
    started = time.monotonic()
    search = args.start_length == "auto"
    with native_stdout_silenced():
        scraps = _load_set(Path(args.set), args.ppi)
        from .session import PackingError, PackingSession, SessionSettings, best_rail_fence
        from .units import CM_PER_IN, default_seam_allowance_in

        sa = (default_seam_allowance_in(args.units) if args.seam_allowance is None
              else args.seam_allowance / (CM_PER_IN if args.units == "cm" else 1.0))
        if sa > MAX_SEAM_ALLOWANCE_IN:
            raise SystemExit(f"ecofab scraps: a seam allowance of {args.seam_allowance:g} {args.units} is over the "
                             f"{MAX_SEAM_ALLOWANCE_IN:g} in a session takes")
        settings = SessionSettings(strategy=args.strategy, seam_allowance_in=sa, units=args.units,
                                   start_length_in=DEFAULT_START_LENGTH_IN if search else float(args.start_length))
        try:
            if search and args.strategy == "rail-fence":
                session = best_rail_fence(scraps, settings, time_budget_s=args.time_budget)
            else:
                session = PackingSession(scraps, settings)
                session.auto_complete(time_budget_s=args.time_budget)
        except PackingError as exc:  # e.g. every scrap smaller than its seam allowances (a 1 × 1 px image)
            raise SystemExit(f"ecofab scraps: {args.set}: {exc}") from None
        if args.save:
            Path(args.save).write_text(json.dumps(session.to_dict()))
    m = session.metrics()
    out: dict[str, Any] = {"set": str(args.set), "strategy": args.strategy, "scraps": len(scraps), **m,
                           "start_length_in": session.settings.start_length_in,
                           "stopped_because": session.stopped_because,
                           "seconds": round(time.monotonic() - started, 2)}
    from .units import length

    if args.json:
        out["units"] = args.units
        print(json.dumps(out))
    else:
        size = (f"{m['width_in']:.2f} × {m['height_in']:.2f} in" if args.units == "in"
                else f"{length(m['width_in'], 'cm')} × {length(m['height_in'], 'cm')}")
        print(f"{args.strategy} on {len(scraps)} scraps: {m['strips']} strips, {size}; "
              f"reused {m['reused_pct']:.1f}%, wasted {m['wasted_pct']:.2f}%, "
              f"unused {m['unused_pct']:.1f}% ({out['seconds']} s)" + (f"; saved to {args.save}" if args.save else ""))
        if session.stopped_because:
            print(f"stopped: {session.stopped_because}")
    return 0


def _points(text: str) -> list[tuple[float, float]]:
    """``x,y;x,y;x,y;x,y``: four corners in photo pixels."""
    try:
        pts = [tuple(float(v) for v in p.split(",")) for p in text.split(";")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: give four corners as x,y;x,y;x,y;x,y in photo pixels") from None
    if len(pts) != 4 or any(len(p) != 2 for p in pts):
        raise argparse.ArgumentTypeError(f"{text!r}: give four corners as x,y;x,y;x,y;x,y in photo pixels")
    return pts  # type: ignore[return-value]


def _size(text: str) -> tuple[float, float]:
    """``W,H`` inches."""
    try:
        w, h = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: give the target's width,height in inches") from None
    if not (0.25 <= w <= 200 and 0.25 <= h <= 200):
        raise argparse.ArgumentTypeError(f"{text}: give a width and height from 0.25 to 200 inches")
    return w, h


def cmd_extract(args: argparse.Namespace) -> int:
    photo = Path(args.photo)
    if not photo.is_file():
        raise SystemExit(f"ecofab scraps: {photo}: no such file; give a photo (JPEG or PNG) of scraps on a "
                         "calibration square")
    if (args.corners is None) != (args.target_in is None):
        raise SystemExit("ecofab scraps extract: give --corners and --target-in together (four corners of a target "
                         "of that width and height)")
    data = photo.read_bytes()  # read before OpenCV is imported (start-up, issue 18)
    from PIL import Image

    from .extract import ExtractionError, extract_photo

    try:
        result = extract_photo(data, square_in=args.square_in, corners=args.corners, target_in=args.target_in,
                               pixels_per_inch=args.ppi)
    except ExtractionError as exc:
        print(json.dumps({"error": str(exc)}) if args.json else f"ecofab scraps extract: {exc}",
              file=sys.stdout if args.json else sys.stderr)
        return 2
    out_dir = Path(args.out or photo.with_name(photo.stem + "_scraps"))
    out_dir.mkdir(parents=True, exist_ok=True)
    cal = result.calibration
    rectified = None
    if result.rectified is not None:  # the outlines and positions refer to it
        rectified = out_dir / "rectified.jpg"
        Image.fromarray(result.rectified).save(rectified, quality=92)
    scraps = []
    for i, s in enumerate(result.scraps):
        crop = out_dir / f"{i}.png"
        crop.write_bytes(s.crop_png)
        scraps.append({"file": str(crop), "x_in": s.x_in, "y_in": s.y_in, "width_in": s.width_in,
                       "height_in": s.height_in, "outline_area_in2": s.outline_area_in2,
                       "avg_rgb": list(s.avg_rgb), "dominant_rgb": list(s.dominant_rgb),
                       "confidence": s.confidence})
    (out_dir / "scraps.json").write_text(json.dumps({"pixels_per_inch": cal.pixels_per_inch,
                                                     "source": photo.name}))
    calibration = {"pixels_per_inch": cal.pixels_per_inch, "method": cal.method, "target_in": list(cal.target_in),
                   "corners": [list(c) for c in cal.corners], "rectified": str(rectified) if rectified else None}
    if args.json:
        print(json.dumps({"pixels_per_inch": cal.pixels_per_inch, "calibration": calibration, "scraps": scraps,
                          "warnings": result.warnings, "out": str(out_dir)}))
    else:
        how = {"square": f"the {cal.target_in[0]:g}-inch square", "corners": "the marked corners",
               "given": "given"}[cal.method]
        print(f"{photo.name}: {cal.pixels_per_inch:.1f} pixels per inch ({how}), {len(scraps)} scraps → {out_dir}")
        if rectified:
            print(f"  taken at a tilt: rectified by the target's corners ({rectified}); positions refer to it")
        for i, e in enumerate(result.scraps):
            sure = "" if e.confidence >= 0.9 else f"  (faint: {e.confidence:.0%} of it stands out, check it)"
            print(f"  {i}: {e.width_in:.2f} × {e.height_in:.2f} in at ({e.x_in:.2f}, {e.y_in:.2f}) in{sure}")
        for line in result.warnings:
            print(f"  warning: {line}")
    return 0


def cmd_pdf(args: argparse.Namespace) -> int:
    from PIL import Image

    from .instructions import instructions_pdf
    from .session import PackingSession

    source = Path(args.session)
    if source.is_file():
        try:
            session = PackingSession.from_dict(json.loads(source.read_text()))
        except (ValueError, KeyError, TypeError, AttributeError):
            # JSON that is not a saved session, or not JSON at all (a CSV, a photo)
            raise SystemExit(f"ecofab scraps pdf: {source}: not a saved session; write one with "
                             "`ecofab scraps auto --save FILE`, or give a session id of the web app") from None
    elif "/" in args.session or "." in args.session:  # a path, not an id: say so instead of asking the database
        raise SystemExit(f"ecofab scraps pdf: {source}: no such file")
    else:  # a session id of the web app, in the configured database
        from sqlalchemy.exc import SQLAlchemyError

        from ..config import load_settings
        from ..errors import ApiError
        from ..store.database import Database
        from ..store.owner import SYSTEM  # the operator's command line on the machine: any session by id
        from ..store.unit_of_work import SqlUnitOfWork
        from .services import load_session

        db = Database(load_settings().database_url)
        try:
            session = load_session(SqlUnitOfWork(db, owner=SYSTEM), args.session)[0]
        except (ApiError, SQLAlchemyError):  # no such id, or no database with sessions (never migrated)
            raise SystemExit(f"ecofab scraps pdf: {args.session} is neither a session file (scraps auto --save) "
                             "nor a session id in the database") from None
        source = Path(f"session-{args.session[:8]}.json")
    images = Path(args.images) if args.images else None

    def image_for(scrap):
        if images is None or not scrap.image or not (images / scrap.image).is_file():
            return None
        return Image.open(images / scrap.image)

    out = Path(args.out or source.with_suffix(".pdf"))
    out.write_bytes(instructions_pdf(session, image_for=image_for, units=args.units))
    print(json.dumps({"pdf": str(out), "steps": len(session.state.strips)}) if args.json else f"wrote {out}")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("scraps", help="ScrapPack: patchwork from fabric scraps")
    ssub = p.add_subparsers(dest="scraps_command", required=True, metavar="ACTION")

    a = ssub.add_parser("auto", help="pack a scrap set automatically (least waste at every step)")
    a.add_argument("--set", required=True, help="folder of cropped scrap images, or a CSV of sizes")
    a.add_argument("--strategy", choices=STRATEGIES, default="log-cabin")
    a.add_argument("--ppi", type=_number("pixels per inch", 1, 10_000, "px/in"), default=None,
                   help="pixels per inch of the images (default: scraps.json)")
    a.add_argument("--units", choices=UNITS, default=DEFAULT_UNITS,
                   help="in or cm: the seam allowance's unit, the sizes printed, the saved session's PDF (default in)")
    a.add_argument("--seam-allowance", type=_number("a seam allowance", 0, MAX_SEAM_ALLOWANCE_IN * 2.54, "in or cm"),
                   default=None,
                   help="per seam, in --units (default 1/4 in, or 0.75 cm with --units cm)")
    a.add_argument("--start-length", type=_start_length, default="auto",
                   help="Rail Fence start length, inches, or 'auto' to try "
                   "several and keep the best complete block (default auto: a fixed 8 in left some sets' blocks "
                   "unfinished)")
    a.add_argument("--time-budget", type=_number("a time budget", 0.1, 3600, "seconds"),
                   default=AUTO_STEP_TIME_CEILING_S,
                   help=f"ceiling in seconds per step (each step first stops after {AUTO_MAX_SOLVES} solves, "
                   f"so the block is the same on any machine; default {AUTO_STEP_TIME_CEILING_S:g})")
    a.add_argument("--save", help="write the session to this JSON file (for scraps pdf)")
    a.add_argument("--json", action="store_true")
    a.set_defaults(func=cmd_auto)

    e = ssub.add_parser("extract", help="find the calibration square and the scraps in a photo")
    e.add_argument("photo")
    e.add_argument("--out", help="folder for the crops (default: <photo>_scraps)")
    e.add_argument("--square-in", type=_number("the square's side", 0.25, 40, "inches"),
                   default=CALIBRATION_SQUARE_IN,
                   help="the paper square's side in inches (default 1; one a quarter of the photo across, e.g. 6, "
                   "also rectifies a photo taken at a tilt)")
    e.add_argument("--corners", type=_points, default=None,
                   help="four corners of a target in photo pixels, x,y;x,y;x,y;x,y (instead of the square)")
    e.add_argument("--target-in", type=_size, default=None, help="the marked target's width,height in inches")
    e.add_argument("--ppi", type=_number("pixels per inch", 1, 10_000, "px/in"), default=None,
                   help="the photo's scale, replacing the target's (the target still rectifies a tilt)")
    e.add_argument("--json", action="store_true")
    e.set_defaults(func=cmd_extract)

    d = ssub.add_parser("pdf", help="write the sewing instructions of a saved session")
    d.add_argument("session", help="a session id (web app) or a file written by scraps auto --save")
    d.add_argument("--images", help="folder holding the scrap images, for thumbnails")
    d.add_argument("--out")
    d.add_argument("--units", choices=UNITS, default=None, help="in or cm (default: the session's own)")
    d.add_argument("--json", action="store_true")
    d.set_defaults(func=cmd_pdf)
