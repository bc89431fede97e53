"""``ecofab lca inventory`` and ``ecofab lca compare`` as a user runs them."""

import json
import subprocess
import sys

from tests.lca.helpers import IOT, LEONARDO, MKR_FOX, UNO_WIFI, board_bytes
from tests.lca.test_case_study import LEONARDO_VS_MKR


def run(*args):
    return subprocess.run([sys.executable, "-m", "ecofab.cli", "lca", *args], capture_output=True, text=True,
                          timeout=120)


def write(tmp_path, name):
    path = tmp_path / name
    path.write_bytes(board_bytes(name))
    return str(path)


def test_inventory_json_has_the_documented_keys(tmp_path):
    proc = run("inventory", write(tmp_path, IOT), "--json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["board"] == {"width_mm": 25.0, "height_mm": 25.0, "area_mm2": 625.0, "copper_layers": 2,
                            "thickness_mm": None}
    assert len([c for c in out["components"] if not c["excluded"]]) == 16
    assert out["counts_by_class"]["ic"] == 2 and out["counts_by_class"]["capacitor"] == 9


def test_inventory_prints_a_table(tmp_path):
    proc = run("inventory", write(tmp_path, IOT))
    assert proc.returncode == 0 and "NRF52832" in proc.stdout and "footprint estimate" in proc.stdout


def test_compare_proves_the_case_study_pair_and_takes_rules(tmp_path):
    proc = run("compare", write(tmp_path, UNO_WIFI), write(tmp_path, LEONARDO), "--json")
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)  # nothing but the JSON: the solver's banner went nowhere
    assert "Running HiGHS" not in proc.stdout + proc.stderr
    assert out["verdict"] == "A>B" and out["coverage_b"] == 1.0 and out["unmatched_b"] == []
    assert {"edges", "seconds", "unmatched_a"} <= set(out)
    rules = tmp_path / "rules.json"
    rules.write_text(json.dumps(LEONARDO_VS_MKR))
    ruled = run("compare", write(tmp_path, LEONARDO), write(tmp_path, MKR_FOX), "--rules", str(rules), "--json")
    assert ruled.returncode == 0, ruled.stderr
    assert [r["id"] for r in json.loads(ruled.stdout)["rules"]] == ["mcu"]
    text = run("compare", write(tmp_path, LEONARDO), write(tmp_path, MKR_FOX))
    assert text.returncode == 0 and "Undecided" in text.stdout and "→" in text.stdout
    assert "Running HiGHS" not in text.stdout + text.stderr  # the terminal shows the answer, not the solver's banner


def test_a_bad_file_is_a_clear_error(tmp_path):
    bad = tmp_path / "broken.brd"
    bad.write_text("<eagle><drawing>")
    proc = run("inventory", str(bad))
    assert proc.returncode != 0 and "broken.brd" in proc.stderr and "broken at line" in proc.stderr


def test_compare_takes_a_tolerance_and_says_how_the_parts_were_counted(tmp_path):
    a, b = write(tmp_path, UNO_WIFI), write(tmp_path, LEONARDO)
    out = json.loads(run("compare", a, b, "--json", "--tolerance", "0.2").stdout)
    assert out["tolerance"] == 0.2
    from ecofab.lca.heuristics import TOLERANCE

    assert json.loads(run("compare", a, b, "--json").stdout)["tolerance"] == TOLERANCE
    text = run("compare", a, b).stdout
    assert "B: 47 parts in the inventory" in text and f"tolerance {TOLERANCE:g}" in text
