"""Bad input to ``ecofab lca`` (issue 22, item 6): a broken or missing --rules / --factors file, an unknown
factor path, a bad board — each exits 2 with one line naming the file, and with --json prints one problem object
on stdout; never a traceback. And item 8: a one-sided claim reports the other direction's coverage as null."""

from __future__ import annotations

import json

import pytest

from ecofab.cli import main
from tests.lca.helpers import IOT, board_bytes


def _files(tmp_path):
    (tmp_path / IOT).write_bytes(board_bytes(IOT))
    (tmp_path / "broken.json").write_text('[{"a": ["U1"], ')
    (tmp_path / "object.json").write_text('{"a": ["U1"]}')
    (tmp_path / "latin1.json").write_bytes('["é"]'.encode("latin-1"))
    (tmp_path / "unknown_factor.json").write_text('{"factors": {"ic.no_such_thing": 1.0}}')
    (tmp_path / "negative_factor.json").write_text('{"factors": {"board.high_kg_per_m2_per_layer": -1}}')
    (tmp_path / "list.json").write_text("[1, 2]")
    (tmp_path / "bad.brd").write_text("<eagle><drawing>")


BOARD = "{t}/" + IOT
CASES = [
    (["compare", BOARD, BOARD, "--rules", "{t}/missing.json"], "--rules {t}/missing.json: no such file"),
    (["compare", BOARD, BOARD, "--rules", "{t}/broken.json"], "broken.json: not JSON: "),
    (["compare", BOARD, BOARD, "--rules", "{t}/object.json"], "object.json: give a list of rules"),
    (["compare", BOARD, BOARD, "--rules", "{t}/latin1.json"], "latin1.json: not UTF-8 text"),
    (["compare", BOARD, BOARD, "--factors", "{t}/missing.json"], "--factors {t}/missing.json: no such file"),
    (["compare", BOARD, BOARD, "--factors", "{t}/unknown_factor.json"], "no factor 'ic.no_such_thing'"),
    (["compare", BOARD, BOARD, "--factors", "{t}/negative_factor.json"], "non-negative"),
    (["compare", BOARD, BOARD, "--factors", "{t}/list.json"], "list.json: give an object"),
    (["inventory", BOARD, "--factors", "{t}/broken.json"], "broken.json: not JSON"),
    (["compare", "{t}/bad.brd", BOARD], "bad.brd"),
    (["inventory", "{t}/nothing.brd"], "nothing.brd: no such file"),
    (["compare", BOARD, BOARD, "--tolerance", "2"], "--tolerance 2: give a number between 0 and 0.5"),
    (["compare", BOARD, BOARD, "--tolerance", "ten"], "--tolerance ten: give a number"),
]


@pytest.mark.parametrize("argv, says", CASES, ids=[f"{c[0][0]} {i}" for i, c in enumerate(CASES)])
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, argv, says):
    _files(tmp_path)
    args = ["lca", *(a.format(t=tmp_path) for a in argv)]
    says = says.format(t=tmp_path)
    assert main(args) == 2
    out, err = capsys.readouterr()
    assert says in err and len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err and out == ""
    assert main([*args, "--json"]) == 2
    out, err = capsys.readouterr()
    problem = json.loads(out)
    assert problem["status"] == 422 and says in problem["detail"]


def test_a_one_sided_claim_has_no_coverage_for_the_other_side(tmp_path, capsys):
    _files(tmp_path)
    board = str(tmp_path / IOT)
    assert main(["lca", "compare", board, board, "--claim", "A>B", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["coverage_a"] is None and out["b_over_a"] is None and isinstance(out["coverage_b"], float)
    assert main(["lca", "compare", board, board, "--claim", "B>A"]) == 0
    assert "of B (A > B): not asked" in capsys.readouterr().out


def test_a_design_compared_again_is_read_from_the_cache(tmp_path, capsys, monkeypatch):
    # issue 22 item 5: parsing is most of a whole compare; a design is kept by its content's hash
    from ecofab.lca import designs

    monkeypatch.setenv("ECOFAB_DATA_DIR", str(tmp_path / "data"))
    _files(tmp_path)
    board = str(tmp_path / IOT)
    calls = []
    real = designs.parse_design
    monkeypatch.setattr(designs, "parse_design", lambda *a, **k: calls.append(a[1]) or real(*a, **k))
    assert main(["lca", "compare", board, board, "--json"]) == 0
    first = json.loads(capsys.readouterr().out)
    assert calls == [IOT]  # B is the same bytes: read from the cache A just wrote
    assert set(first["seconds"]) == {"parse", "solve", "total"}
    assert main(["lca", "compare", board, board, "--json"]) == 0
    again = json.loads(capsys.readouterr().out)
    assert calls == [IOT] and again["verdict"] == first["verdict"] == "equal"
    # a damaged cache entry is parsed again, not trusted
    for entry in (tmp_path / "data" / "cache" / "lca-designs").glob("*.json"):
        entry.write_text("{broken")
    assert main(["lca", "compare", board, board, "--json"]) == 0
    assert calls == [IOT, IOT]
    # other bytes are another design
    (tmp_path / IOT).write_bytes(board_bytes(IOT).replace(b"</eagle>", b"</eagle>\n"))
    assert main(["lca", "compare", board, board, "--json"]) == 0
    assert calls == [IOT, IOT, IOT]
    capsys.readouterr()
