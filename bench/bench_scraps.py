"""ScrapPack benchmarks: automatic packing of every real set with all three blocks, strip-option latency,
and the RectPack baseline (largest gap-free rectangle). Reads ../shared/data/scraps; run by `make bench`.

Figures to beat (seed ch. 5; shared/reference/scrappack.md): average waste 3.63 % (0.75 % on real sets),
Log Cabin / Courthouse Steps 70–95 % reuse, FABSCRAP Log Cabin 789 in² vs RectPack 485 in²; the published
code needs 448 s for FABSCRAP Courthouse Steps.
"""

from __future__ import annotations

import json
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from PIL import Image

REPO = Path(__file__).resolve().parents[1]
DATA = Path(os.environ.get("ECOFAB_SCRAP_DATA", REPO.parent / "shared" / "data" / "scraps"))


def photo_sets() -> dict[str, list]:
    from ecofab.scraps.extract import extract_photo, largest_inscribed_rectangle
    from ecofab.scraps.model import Scrap

    sets = {}
    photo = DATA / "photos" / "fabric_scraps.jpg"
    if photo.is_file():
        res = extract_photo(photo.read_bytes())
        sets["photo (extracted)"] = [Scrap(f"p{i}", f"photo {i}", s.width_in, s.height_in, s.avg_rgb, s.dominant_rgb)
                                     for i, s in enumerate(res.scraps)]
    calib = DATA / "photos" / "scrap1_calib.png"
    if calib.is_file():
        ppi = max(Image.open(calib).size)  # the published segmenter's convention: the crop's longer side
        scraps = []
        for i, p in enumerate(sorted((DATA / "photos").glob("scrap1_polygon-*.png"))):
            alpha = np.asarray(Image.open(p).convert("RGBA"))[..., 3] > 0
            x, y, w, h = largest_inscribed_rectangle(alpha[::4, ::4])  # 1/4 resolution is plenty here
            rgb = np.asarray(Image.open(p).convert("RGB"))[alpha].mean(axis=0) / 255
            scraps.append(Scrap(f"q{i}", p.name, 4 * w / ppi, 4 * h / ppi, tuple(rgb), tuple(rgb)))
        sets["scrap1 polygons"] = scraps
    return sets


def load_sets() -> dict[str, list]:
    from ecofab.scraps.inventory import load_image_folder

    sets = {}
    for name in ("fabscrap", "etsy-bag"):
        if (DATA / name).is_dir():
            sets[name] = load_image_folder(DATA / name, ppi=100)
    sets.update(photo_sets())
    return sets


def largest_gap_free(rects: list[tuple[float, float, float, float]]) -> float:
    """Area of the largest axis-aligned rectangle covered entirely by ``rects`` (x, y, w, h)."""
    xs = sorted({v for x, _, w, _ in rects for v in (x, x + w)})
    ys = sorted({v for _, y, _, h in rects for v in (y, y + h)})
    cx = (np.array(xs[:-1]) + np.array(xs[1:])) / 2
    cy = (np.array(ys[:-1]) + np.array(ys[1:])) / 2
    covered = np.zeros((len(cy), len(cx)), bool)
    for x, y, w, h in rects:
        covered[np.ix_((cy > y) & (cy < y + h), (cx > x) & (cx < x + w))] = True
    widths, heights = np.diff(xs), np.diff(ys)
    best = 0.0
    for top in range(len(cy)):
        cols = np.ones(len(cx), bool)
        height = 0.0
        for bottom in range(top, len(cy)):
            cols &= covered[bottom]
            if not cols.any():
                break
            height += heights[bottom]
            run = 0.0
            for ok, w in zip(cols, widths, strict=True):
                run = run + w if ok else 0.0
                best = max(best, run * height)
    return best


def rectpack_baseline(scraps) -> dict:
    """Smallest single bin (aspect 1–2, area grown 1 % a step) holding every full-size scrap."""
    import rectpack

    total = sum(s.area_in2 for s in scraps)
    k = 100  # 1/100 inch integer units
    for grow in range(0, 200):
        area = total * (1.01 ** grow)
        for aspect in (1.0, 1.25, 1.5, 1.75, 2.0):
            w, h = (area * aspect) ** 0.5, (area / aspect) ** 0.5
            packer = rectpack.newPacker(rotation=True, pack_algo=rectpack.MaxRectsBssf,
                                        sort_algo=rectpack.SORT_AREA)
            for i, s in enumerate(scraps):
                packer.add_rect(round(s.width_in * k), round(s.height_in * k), rid=i)
            packer.add_bin(round(w * k), round(h * k))
            packer.pack()
            placed = packer.rect_list()
            if len(placed) == len(scraps):
                rects = [(x / k, y / k, rw / k, rh / k) for _, x, y, rw, rh, _ in placed]
                return {"bin_in2": round(w * h, 1), "gap_free_in2": round(largest_gap_free(rects), 1)}
    return {"bin_in2": None, "gap_free_in2": None}


#: the original on this machine kind (shared/reference/scrappack.md §14.1): reused %, wasted %, wall s per run;
#: Rail Fence at its 8 in UI default (FABSCRAP 11 of 12 strips) and at the server's fallback start
ORIGINAL = {
    ("fabscrap", "log-cabin"): (81.24, 1.17, 477), ("fabscrap", "courthouse-steps"): (85.59, 0.78, 448),
    ("fabscrap", "rail-fence"): (43.33, 1.01, 255), ("fabscrap", "rail-fence (searched start)"): (55.62, 1.11, 367),
    ("etsy-bag", "log-cabin"): (89.48, 1.79, 1296), ("etsy-bag", "courthouse-steps"): (92.61, 1.80, 1078),
    ("etsy-bag", "rail-fence"): (9.30, 0.07, 363), ("etsy-bag", "rail-fence (searched start)"): (9.88, 0.08, 295),
}


def auto_runs(sets: dict[str, list]) -> list[dict]:
    """The automatic mode with the product's defaults (a work budget of AUTO_MAX_SOLVES solves per step), its CPU
    time and whether the block is whole. Issue 21 goals: an automatic Log Cabin or Courthouse run < 3 CPU s and
    waste ≤ 2 % on every real set; Rail Fence whole by default (the searched start). The original on this machine
    kind (../shared/reference/scrappack.md §14.1): FABSCRAP Log Cabin 81.2 % reused / 1.17 % wasted, Courthouse
    85.6 / 0.78, Rail Fence at 8 in 11 of 12 strips 43.3 / 1.01; Etsy bag Log Cabin 89.5 / 1.79, Courthouse
    92.6 / 1.80, Rail Fence 12 strips 9.3 / 0.07; 255–1296 s wall per run."""
    from ecofab.scraps.session import PackingSession, SessionSettings, rail_fence_survey

    rows = []
    for name, scraps in sets.items():
        for strategy in ("log-cabin", "courthouse-steps", "rail-fence", "rail-fence (searched start)"):
            t0, c0 = time.perf_counter(), time.process_time()
            tries = None
            if strategy.startswith("rail-fence ("):
                tries, session = rail_fence_survey(scraps, SessionSettings(strategy="rail-fence"))
            else:
                session = PackingSession(scraps, SessionSettings(strategy=strategy))
                session.auto_complete()
            m = session.metrics()
            rows.append({"set": name, "strategy": strategy, "scraps": len(scraps), **m,
                         "start_length_in": session.settings.start_length_in,
                         "finished_area_in2": round(m["finished_width_in"] * m["finished_height_in"], 1),
                         "seconds": round(time.perf_counter() - t0, 1),
                         "cpu_s": round(time.process_time() - c0, 1),
                         "tries": [t.__dict__ for t in tries] if tries else None})
            print(f"  {name:18} {strategy:28} {m['strips']:3d} strips{' (whole)' if m['complete'] else '        '}  "
                  f"reused {m['reused_pct']:5.1f}%  wasted {m['wasted_pct']:4.2f}%  unused {m['unused_pct']:5.1f}%  "
                  f"{m['width_in']:6.2f} × {m['height_in']:6.2f} in  {rows[-1]['seconds']:6.1f} s "
                  f"({rows[-1]['cpu_s']:.1f} CPU s)"
                  + (f"  (start {session.settings.start_length_in:g} in)" if "rail" in strategy else ""), flush=True)
            if (name, strategy) in ORIGINAL:
                reused, wasted, wall = ORIGINAL[name, strategy]
                print(f"  {'':18} {'  the original':28} reused {reused:5.1f}%  wasted {wasted:4.2f}%  {wall} s wall",
                      flush=True)
    return rows


def option_latency(scraps, n: int = 20) -> dict:
    from ecofab.scraps.strip_options import OptionRequest, strip_options

    times, counts, cut = [], [], 0
    targets = np.linspace(4.0, 30.0, n)
    for t in targets:
        t0 = time.perf_counter()
        res = strip_options(scraps, OptionRequest(target_in=float(t), max_options=30, time_budget_s=2.0))
        times.append(time.perf_counter() - t0)
        counts.append(len(res.options))
        cut += res.budget_exhausted
    q = statistics.quantiles(times, n=20, method="inclusive")
    return {"fabrics": len(scraps), "requests": n, "p50_s": round(statistics.median(times), 3),
            "p95_s": round(q[18], 3), "mean_options": round(float(np.mean(counts)), 1), "budget_cut": cut}


def pdf_rows() -> list[dict]:
    """Issue 21 item 2: the sewing-instructions PDF of a 20-strip Log Cabin with the set's own scrap photos
    (20 strips by a work budget), its size and build time (the build before the change: 21 strips, 29.6 MB,
    116 s on a loaded machine, 38 s idle for a 10-strip one)."""
    from ecofab.scraps.instructions import instructions_pdf
    from ecofab.scraps.inventory import load_image_folder
    from ecofab.scraps.session import PackingSession, SessionSettings

    rows = []
    for name in ("fabscrap", "etsy-bag"):
        folder = DATA / name
        if not folder.is_dir():
            continue
        scraps = load_image_folder(folder, ppi=100)
        session = PackingSession(scraps, SessionSettings(strategy="log-cabin"))
        session.auto_complete(max_steps=20)  # the product's work budget
        files = {p.name: p for p in folder.iterdir()}

        def image_for(scrap, files=files):
            return Image.open(files[scrap.name]) if scrap.name in files else None

        t0, c0 = time.perf_counter(), time.process_time()
        pdf = instructions_pdf(session, image_for=image_for)
        row = {"set": name, "strips": session.state.step, "mb": round(len(pdf) / 1e6, 2),
               "seconds": round(time.perf_counter() - t0, 2), "cpu_s": round(time.process_time() - c0, 2)}
        rows.append(row)
        print(f"  {name:10} {row['strips']} strips: {row['mb']} MB in {row['seconds']} s ({row['cpu_s']} CPU s) "
              "(goal ≤ 2 MB, ≤ 3 s for 20 strips)", flush=True)
    return rows


def photo_rows() -> dict:
    """Issue 39: photos composed for the test (tests/scraps/photos.py: FABSCRAP crops at known sizes on a table,
    a calibration square, a known tilt): the scale found against the truth, scraps found, the worst size error."""
    sys.path.insert(0, str(REPO))
    from dataclasses import replace

    from tests.scraps.photos import FOUR, compose, tilt
    from tests.scraps.test_photo_calibration import BESIDE, BG, FAINT, _match

    from ecofab.scraps.extract import extract_photo

    out: dict = {"cases": []}

    def case(label, photo, truth, **kw):
        t0 = time.process_time()
        r = extract_photo(photo.data, **kw)
        cpu = time.process_time() - t0
        ppi = r.calibration.pixels_per_inch
        errs = []
        if r.rectified is None:  # matched by where they lie
            pairs = [(_match(r.scraps, p, ppi), p) for p in truth]
        else:  # the rectified photo has its own frame: matched by size (the layout's sizes are all different)
            got = sorted(r.scraps, key=lambda s: (s.width_in, s.height_in))
            pairs = list(zip(got, sorted(truth, key=lambda p: (p.width_in, p.height_in)), strict=False))
        for s, p in pairs:
            if s is not None:
                errs.append(max(abs(s.width_in / p.width_in - 1), abs(s.height_in / p.height_in - 1)))
        row = {"case": label, "ppi": ppi, "truth_ppi": photo.ppi, "found": len(errs), "of": len(truth),
               "worst_size_err_pct": round(100 * max(errs), 2) if errs else None, "warnings": len(r.warnings),
               "cpu_s": round(cpu, 2)}
        out["cases"].append(row)
        truth_ppi = f"truth {photo.ppi:g}" if r.rectified is None else "rectified"
        print(f"  {label:44} {ppi:7.2f} px/in ({truth_ppi}), {row['found']}/{row['of']} found, worst size "
              f"error {row['worst_size_err_pct']} %, {row['warnings']} warnings, {row['cpu_s']} CPU s", flush=True)

    four = list(FOUR)
    four[2] = replace(four[2], mean_rgb=FAINT)
    case("2880 px, 120 px/in, one scrap ΔE 8 (plain)", compose(four, bg_rgb=BG, seed=1), four)
    case("the same on a grained table", compose(four, kind="pattern", bg_rgb=BG, seed=2), four)
    for pitch, yaw in ((0, 0), (10, 0), (15, 10), (25, 5)):
        Hm, size = tilt((2880, 2160), pitch_deg=pitch, yaw_deg=yaw)
        photo = compose(BESIDE, square_in=5.0, homography=None if pitch == 0 else Hm, out_px=size, seed=3)
        case(f"5-in square, tilted {pitch}° × {yaw}°", photo, BESIDE, square_in=5.0)
    return out


def main() -> int:
    if not DATA.is_dir():
        print(f"no scrap data at {DATA}; set ECOFAB_SCRAP_DATA")
        return 0
    sys.stdout.flush()
    sets = load_sets()
    print("ScrapPack automatic mode (least-waste option at every step; the product's work budget per step):")
    rows = auto_runs(sets)
    real = [r for r in rows if r["set"] in ("fabscrap", "etsy-bag")]
    print(f"  average waste over the real-set runs: {np.mean([r['wasted_pct'] for r in real]):.2f}%")
    lat = {}
    if "etsy-bag" in sets:
        lat = option_latency(sets["etsy-bag"])
        print(f"strip options, 30 requested (issue 21 goal p50 < 0.3 s), {lat['fabrics']} fabrics, "
              f"{lat['requests']} targets 4–30 in: "
              f"p50 {lat['p50_s']} s, p95 {lat['p95_s']} s, {lat['mean_options']} options on average, "
              f"budget cut {lat['budget_cut']} of {lat['requests']}")
    print("RectPack baseline (smallest single bin holding every full-size scrap) vs our hole-free block:")
    base = {}
    for name in ("fabscrap", "etsy-bag"):
        if name not in sets:
            continue
        base[name] = rectpack_baseline(sets[name])
        ours = max((r for r in rows if r["set"] == name), key=lambda r: r["reused_in2"])
        print(f"  {name:10} RectPack bin {base[name]['bin_in2']} in², largest gap-free rectangle "
              f"{base[name]['gap_free_in2']} in²; ours ({ours['strategy']}) {ours['reused_in2']:.1f} in² of fabric "
              f"sewn hole-free ({ours['finished_area_in2']} in² finished top)")
    print("Sewing-instructions PDF with the scrap photos:")
    pdfs = pdf_rows()
    print("Photos made for the test (scale, scraps found, size error; issue 39 goals: scale within 0.5 %, sizes 2 %):")
    photos = photo_rows()
    out = REPO / "bench" / "results"
    out.mkdir(exist_ok=True)
    (out / "scraps.json").write_text(json.dumps({"auto": rows, "option_latency": lat, "rectpack": base,
                                                 "pdf": pdfs, "photos": photos}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
