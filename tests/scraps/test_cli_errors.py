"""Bad input to the ScrapPack commands (issue 21, item 10): exit 2 with one clear line naming the file (and line),
and with --json one problem object on stdout — never a traceback."""

from __future__ import annotations

import json

import pytest
from PIL import Image

from ecofab.cli import main


def _files(tmp_path):
    (tmp_path / "negative.csv").write_text("name,width_in,height_in\na,-3,4\nb,5,5\n")
    (tmp_path / "empty").mkdir()
    (tmp_path / "fake").mkdir()
    (tmp_path / "fake" / "a.png").write_text("not a picture")
    (tmp_path / "one").mkdir()
    Image.new("RGB", (1, 1), (200, 10, 10)).save(tmp_path / "one" / "one.png")
    (tmp_path / "notes.json").write_text('{"hello": 1}')


CASES = [
    (["scraps", "auto", "--set", "{t}/negative.csv"], "negative.csv line 2: sizes must be between 0 and 200"),
    (["scraps", "auto", "--set", "{t}/empty"], "no .png or .jpg scrap images found"),
    (["scraps", "auto", "--set", "{t}/fake", "--ppi", "50"], "a.png: not a readable image"),
    (["scraps", "auto", "--set", "{t}/one", "--ppi", "50"], "no scrap is larger than its seam allowances"),
    (["scraps", "extract", "{t}/missing.jpg"], "missing.jpg: no such file"),
    (["scraps", "pdf", "{t}/negative.csv"], "negative.csv: not a saved session"),
    (["scraps", "pdf", "{t}/notes.json"], "notes.json: not a saved session"),
    (["scraps", "pdf", "{t}/gone.json"], "gone.json: no such file"),
]


@pytest.mark.parametrize("argv, says", CASES, ids=[" ".join(c[0][:2]) + f" {i}" for i, c in enumerate(CASES)])
def test_bad_input_is_one_line_and_exit_2(tmp_path, capsys, argv, says):
    _files(tmp_path)
    args = [a.format(t=tmp_path) for a in argv]
    assert main(args) == 2
    out, err = capsys.readouterr()
    assert says in err and len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err and "BytesIO" not in err
    assert main([*args, "--json"]) == 2
    out, err = capsys.readouterr()
    problem = json.loads(out)
    assert problem["status"] == 422 and says in problem["detail"]


@pytest.mark.parametrize("flag, value, says", [
    ("--start-length", "abc", "'abc' is not a number of inches"),
    ("--start-length", "0.5", "give a start length from 1 to 100"),
    ("--seam-allowance", "3", "give a seam allowance from 0 to 2.54"),
    ("--time-budget", "nan", "give a time budget from 0.1 to 3600"),
    ("--ppi", "-1", "give pixels per inch from 1 to 10000"),
])
def test_out_of_range_numbers_are_refused_before_any_work(tmp_path, capsys, flag, value, says):
    # `--start-length abc` was a ValueError traceback
    _files(tmp_path)
    with pytest.raises(SystemExit) as stop:
        main(["scraps", "auto", "--set", str(tmp_path / "negative.csv"), "--strategy", "rail-fence", flag, value])
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert says in err and "Traceback" not in err
