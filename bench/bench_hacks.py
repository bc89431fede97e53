"""FabHacks benchmark: the fourteen gallery programs (examples/hacks/*.fabhal), each solved 5 times (seeds
0–4): parts, loops, parameters, median full solve time, how many of the 5 succeeded and reached the designed
pose within 1 mm / 3°, the designed (step 1) and relaxed (step 2) target errors of the median run, beside the
paper's Table A.5 times (mean full solve on an M1). Goal: every gallery example under 1 s, the reading nook
under 30 s. Also the quick reject time and a program search."""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
# Table A.5 of the seed (average full solve, s, MacBook Pro M1)
PAPER_S = {"demo": 9.997, "toothbrush_holder": 15.551, "charger_holder": 2.014, "soap_bottle_holder": 26.937,
           "mug_hanger": 5.188, "bird_feeder": 45.734, "paper_towel_holder": 20.479, "diaper_caddy": 50.839,
           "bathroom_basket": 28.151, "clip_light_1": 30.820, "clip_light_2": 28.293, "clip_light_3": 19.182,
           "clip_light_4": 18.685, "reading_nook": 742.279}


def main() -> int:
    from ecofab.console import stdout_to_stderr
    from ecofab.hacks.fabhal import parse_program
    from ecofab.hacks.kinematics import Kinematics
    from ecofab.hacks.solve import solve

    print("FabHacks: full solve (step 1 + gravity relaxation), 5 seeds; errors of the median-time run")
    print(f"{'program':<20} {'parts':>5} {'loops':>5} {'DoFs':>5} {'median s':>8} {'paper s':>8} {'speed-up':>8} "
          f"{'ok/5':>4} {'loop mm':>8} {'designed mm/deg':>16} {'worst of 5':>15} {'relaxed mm/deg':>15}")
    for path in sorted((REPO / "examples" / "hacks").glob("*.fabhal")):
        program = parse_program(path.read_text())
        runs = []
        for seed in range(5):
            k = Kinematics(program)
            with stdout_to_stderr():
                t = time.perf_counter()
                result = solve(k, seed=seed)
                runs.append((time.perf_counter() - t, result))
        runs.sort(key=lambda r: r[0])
        median_s, result = runs[2]
        good = sum(1 for _, r in runs if r.success)
        worst = max(runs, key=lambda r: r[1].designed_error_mm + r[1].designed_error_deg)[1]
        loops = sum(1 for e in k.edges if e.loop)
        paper = PAPER_S.get(path.stem, float("nan"))
        print(f"{path.stem:<20} {len(program.parts):>5} {loops:>5} {len(k.dofs):>5} {median_s:>8.2f} {paper:>8.1f} "
              f"{paper / median_s:>7.0f}x {good:>4} {result.max_residual_mm:>8.1e} "
              f"{result.designed_error_mm:>8.3f}/{result.designed_error_deg:<7.2f} "
              f"{worst.designed_error_mm:>7.3f}/{worst.designed_error_deg:<7.2f} "
              f"{result.target_error_mm:>7.1f}/{result.target_error_deg:<7.1f}", flush=True)
    from ecofab.hacks.quick_reject import quick_reject

    bridge = """a = Assembly()
env = Environment({"feeder": BirdFeederEnv()})
a.start_with(env, Frame([0, 0, 0], [0, 0, 0]))
d1 = DoubleHook()
a.connect(d1.hook1, env.hook1)
a.connect(d1.hook2, env.hook2)
"""
    k = Kinematics(parse_program(bridge))
    times = []
    for _ in range(5):
        t = time.perf_counter()
        rejected = quick_reject(k)
        times.append(time.perf_counter() - t)
    print(f"quick reject of a loop that cannot close (a double hook across 605 mm): "
          f"{'rejected' if rejected else 'NOT rejected'} in {1000 * statistics.median(times):.1f} ms (goal < 50 ms)")
    from ecofab.hacks.services import search_programs

    text = (REPO / "examples" / "hacks" / "search" / "clip_lights.fabhal").read_text()
    params = {"N": [3, 4], "EXT": [4.57, 25.135, 43.415], "RING": ["RingXS", "RingS", "RingM", "RingL"]}
    with stdout_to_stderr():
        out = search_programs(text, params, 4, lambda f, m: None)
    best = out["variants"][0]
    print(f"program search, clip-light family (2 chain lengths × 3 extensions × 4 rings = {out['count']} variants): "
          f"{out['seconds']:.1f} s, {out['solved']} solved; best {best['parameters']} at "
          f"{best['designed_error_mm']:.3f} mm / {best['designed_error_deg']:.3f}°")
    return 0


if __name__ == "__main__":
    sys.exit(main())
