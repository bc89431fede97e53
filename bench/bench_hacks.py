"""FabHacks benchmark: the fourteen gallery programs (examples/hacks/*.fabhal), each solved 5 times (seeds
0–4): parts, loops, parameters, median in-process CPU seconds of the full solve, the verdicts of the 5 runs,
the designed (step 1) and at-rest target errors of the median run (the verdict is judged at rest), beside the
paper's Table A.5 times (mean full solve on an M1) and the published code's median CPU seconds measured on this
machine kind (shared/reference/fabhacks.md §9.2). Then the whole-process cost of `ecofab hacks solve` and
`ecofab --help`.
Goals: every gallery example < 0.5 s median, the reading nook < 2 s, 5 of 5 reached; the demo command < 0.5 s,
--help < 0.3 s. Also the quick reject time and a program search."""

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
# the published code on this machine kind, median CPU s of 3 seeds (reference §9.2; the nook did not finish)
ORIGINAL_CPU_S = {"demo": 30.9, "toothbrush_holder": 25.4, "charger_holder": 12.2, "soap_bottle_holder": 32.5,
                  "mug_hanger": 12.2, "bird_feeder": 139.0, "paper_towel_holder": 81.4, "diaper_caddy": 500.4,
                  "bathroom_basket": 22.0, "clip_light_1": 286.0, "clip_light_2": 388.9, "clip_light_3": 39.4,
                  "clip_light_4": 136.7, "reading_nook": float("nan")}


def main() -> int:
    from ecofab.console import native_stdout_silenced as stdout_to_stderr
    from ecofab.hacks.fabhal import parse_program
    from ecofab.hacks.kinematics import Kinematics
    from ecofab.hacks.solve import solve

    print("FabHacks: full solve (step 1 + gravity relaxation), 5 seeds; errors of the median-time run")
    print(f"{'program':<20} {'parts':>5} {'loops':>5} {'DoFs':>5} {'CPU s':>7} {'paper s':>8} {'orig. CPU s':>11} "
          f"{'×':>5} {'verdicts of 5':<22} {'loop mm':>8} {'designed mm/deg':>16} {'worst of 5':>15} "
          f"{'at rest mm/deg':>15}")
    for path in sorted((REPO / "examples" / "hacks").glob("*.fabhal")):
        program = parse_program(path.read_text())
        runs = []
        for seed in range(5):
            k = Kinematics(program)
            with stdout_to_stderr():
                t = time.process_time()
                result = solve(k, seed=seed)
                runs.append((time.process_time() - t, result))
        runs.sort(key=lambda r: r[0])
        median_s, result = runs[2]
        verdicts = {}
        for _, r in runs:
            verdicts[r.verdict] = verdicts.get(r.verdict, 0) + 1
        tally = " ".join(f"{v} {n}" for v, n in sorted(verdicts.items()))
        worst = max(runs, key=lambda r: r[1].designed_error_mm + r[1].designed_error_deg)[1]
        loops = sum(1 for e in k.edges if e.loop)
        paper = PAPER_S.get(path.stem, float("nan"))
        orig = ORIGINAL_CPU_S.get(path.stem, float("nan"))
        print(f"{path.stem:<20} {len(program.parts):>5} {loops:>5} {len(k.dofs):>5} {median_s:>7.2f} {paper:>8.1f} "
              f"{orig:>11.1f} {orig / median_s:>5.0f} {tally:<22} {result.max_residual_mm:>8.1e} "
              f"{result.designed_error_mm:>8.3f}/{result.designed_error_deg:<7.2f} "
              f"{worst.designed_error_mm:>7.3f}/{worst.designed_error_deg:<7.2f} "
              f"{result.target_error_mm:>7.1f}/{result.target_error_deg:<7.1f}", flush=True)
    import resource
    import subprocess

    def whole_process(argv: list[str]) -> float:
        """CPU seconds (user + system) of a child process running the command."""
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run(argv, capture_output=True, check=False)  # the product's own thread settings
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)

    ecofab = [sys.executable, "-m", "ecofab.cli"]
    demo = [*ecofab, "hacks", "solve", str(REPO / "examples" / "hacks" / "demo.fabhal")]
    solve_s = statistics.median(whole_process(demo) for _ in range(5))
    help_s = statistics.median(whole_process([*ecofab, "--help"]) for _ in range(5))
    print(f"whole process, CPU s (median of 5): `ecofab hacks solve demo.fabhal` {solve_s:.2f} (goal < 0.5), "
          f"`ecofab --help` {help_s:.2f} (goal < 0.3)")
    from ecofab.hacks.quick_reject import quick_reject

    sys.path.insert(0, str(REPO))  # the test suite's small programs: one copy of each
    from tests.hacks.programs import BRIDGE

    k = Kinematics(parse_program(BRIDGE))
    times = []
    for _ in range(5):
        t = time.perf_counter()
        rejected = quick_reject(k)
        times.append(time.perf_counter() - t)
    print(f"quick reject of a loop that cannot close (a 29 mm double hook across the bird-feeder beam's hooks): "
          f"{'rejected' if rejected else 'NOT rejected'} in {1000 * statistics.median(times):.1f} ms (goal < 50 ms)")
    from ecofab.hacks.limits import DEFAULT_SEARCH_STARTS
    from ecofab.hacks.services import search_programs

    text = (REPO / "examples" / "hacks" / "search" / "clip_lights.fabhal").read_text()
    params = {"N": [3, 4], "EXT": [4.57, 25.135, 43.415], "RING": ["RingXS", "RingS", "RingM", "RingL"]}
    with stdout_to_stderr():
        out = search_programs(text, params, DEFAULT_SEARCH_STARTS, lambda f, m: None).to_dict()
    best = out["variants"][0]
    print(f"program search, clip-light family (2 chain lengths × 3 extensions × 4 rings = {out['count']} variants): "
          f"{out['seconds']:.1f} s, {out['solved']} solved; best {best['parameters']} at "
          f"{best['designed_error_mm']:.3f} mm / {best['designed_error_deg']:.3f}°")
    return 0


if __name__ == "__main__":
    sys.exit(main())
