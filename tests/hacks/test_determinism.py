"""One program, one seed, one answer: in every run, in every process, with one BLAS thread or two."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from ecofab.hacks.fabhal import parse_program
from ecofab.hacks.kinematics import Kinematics
from ecofab.hacks.solve import solve

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "hacks"
ROOT = Path(__file__).resolve().parents[2]


def _solve_in_a_process(name: str, threads: int) -> dict:
    env = {**os.environ, "OPENBLAS_NUM_THREADS": str(threads), "OMP_NUM_THREADS": str(threads)}
    out = subprocess.run([sys.executable, "-m", "ecofab.cli", "hacks", "solve", str(EXAMPLES / f"{name}.fabhal"),
                          "--json", "--seed", "2"], capture_output=True, text=True, env=env, cwd=ROOT, timeout=600)
    assert out.returncode in (0, 1), out.stderr
    data = json.loads(out.stdout)
    data.pop("seconds")
    return data


@pytest.mark.parametrize("name", ["paper_towel_holder", "demo"])
def test_two_processes_print_the_same_result(name):
    # the paper-towel holder is the program whose answer changed between runs before (SciPy's MINPACK)
    first, second = _solve_in_a_process(name, 1), _solve_in_a_process(name, 1)
    assert first == second and first["verdict"] == "reached"
    # two BLAS threads: the verdict is the same (bits may differ where BLAS sums in another order)
    assert _solve_in_a_process(name, 2)["verdict"] == "reached"


def test_repeated_solves_in_one_process_agree_bit_for_bit():
    text = (EXAMPLES / "paper_towel_holder.fabhal").read_text()
    answers = {solve(Kinematics(parse_program(text)), seed=1).x.tobytes() for _ in range(4)}
    assert len(answers) == 1
