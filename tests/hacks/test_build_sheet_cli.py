"""``ecofab hacks solve PROGRAM --sheet out.pdf`` (issue 32): the build sheet written beside the solve, and a path that
cannot be written refused before any solving. One solve (the charger holder, the smallest gallery program)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from pypdf import PdfReader

PROGRAM = Path(__file__).resolve().parents[2] / "backend" / "ecofab" / "hacks" / "gallery" / "charger_holder.fabhal"
RUN = [sys.executable, "-m", "ecofab.cli", "hacks", "solve", str(PROGRAM), "--starts", "4"]


def test_solve_writes_the_build_sheet(tmp_path):
    out = tmp_path / "sheet.pdf"
    done = subprocess.run([*RUN, "--sheet", str(out)], capture_output=True, text=True, timeout=300)
    assert done.returncode in (0, 1), done.stderr
    assert out.is_file(), done.stdout + done.stderr
    assert f"build sheet: {out}" in done.stdout
    reader = PdfReader(out)
    # the program makes three connections: three steps, three pictures
    assert sum(len(page.images) for page in reader.pages) == 3
    assert "binder clip" in " ".join(page.extract_text() for page in reader.pages)


def test_a_sheet_path_that_cannot_be_written_is_refused_in_one_line_before_solving(tmp_path):
    for bad in (tmp_path / "no-such-folder" / "sheet.pdf", tmp_path):
        done = subprocess.run([*RUN, "--sheet", str(bad)], capture_output=True, text=True, timeout=120)
        assert done.returncode == 2
        assert done.stdout == ""  # nothing solved
        lines = done.stderr.strip().splitlines()
        assert len(lines) == 1 and str(bad) in lines[0], done.stderr
    assert list(tmp_path.iterdir()) == []  # and nothing left behind
