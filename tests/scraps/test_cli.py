import json
import os
import subprocess
import sys

import pypdf

from ecofab.store.owner import SYSTEM
from tests.scraps.cli_run import ecofab
from tests.scraps.helpers import FABSCRAP, PHOTO


def ecofab_process(*args, cwd=None):
    """The real command line, a process of its own: for what only a process shows (file descriptor 1 holding
    nothing but the JSON object, whatever the solvers' C code prints)."""
    env = {k: v for k, v in os.environ.items() if not k.startswith("ECOFAB_")}
    return subprocess.run([sys.executable, "-m", "ecofab.cli", *args], capture_output=True, text=True, env=env,
                          cwd=cwd, timeout=300)


def test_auto_prints_the_final_metrics_as_one_json_object_then_pdf(tmp_path):
    session = tmp_path / "session.json"
    run = ecofab_process("scraps", "auto", "--set", str(FABSCRAP), "--strategy", "courthouse-steps", "--json",
                         "--save", str(session))
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)  # nothing but the JSON object on stdout (solver banners are silenced)
    for key in ("reused_pct", "wasted_pct", "unused_pct", "width_in", "height_in", "strips", "seconds"):
        assert key in out
    assert abs(out["reused_pct"] + out["wasted_pct"] + out["unused_pct"] - 100) < 0.01
    pdf = ecofab("scraps", "pdf", str(session), "--images", str(FABSCRAP), "--out", str(tmp_path / "i.pdf"), "--json")
    assert pdf.returncode == 0, pdf.stderr
    reader = pypdf.PdfReader(tmp_path / "i.pdf")
    text = "".join(p.extract_text() for p in reader.pages)
    assert json.loads(pdf.stdout)["steps"] == out["strips"] and f"Step {out['strips']}:" in text


def test_auto_reads_a_csv_of_sizes(tmp_path):
    csv = tmp_path / "sizes.csv"
    csv.write_text("name,width_in,height_in\n" + "".join(f"p{i},{3 + i % 3},{4 + i % 2}\n" for i in range(12)))
    run = ecofab("scraps", "auto", "--set", str(csv), "--strategy", "log-cabin", "--json")
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout)["strips"] >= 2


def test_extract_prints_the_calibration_and_writes_the_crops(tmp_path):
    run = ecofab("scraps", "extract", str(PHOTO), "--out", str(tmp_path / "crops"), "--json")
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    assert 50 < out["pixels_per_inch"] < 55 and len(out["scraps"]) == 4
    for s in out["scraps"]:
        assert {"width_in", "height_in", "x_in", "y_in"} <= set(s)
        assert (tmp_path / "crops" / os.path.basename(s["file"])).is_file()
    again = ecofab("scraps", "auto", "--set", str(tmp_path / "crops"), "--json")
    assert again.returncode == 0, again.stderr  # the crops folder is a scrap set (its scraps.json has the ppi)


def test_extract_without_a_square_exits_2_with_advice(tmp_path):
    from PIL import Image

    Image.new("RGB", (300, 200), (30, 30, 30)).save(tmp_path / "blank.png")
    run = ecofab("scraps", "extract", str(tmp_path / "blank.png"), "--json")
    assert run.returncode == 2 and "calibration square" in json.loads(run.stdout)["error"]


def test_pdf_of_a_session_stored_by_the_web_app(tmp_path):
    from ecofab.config import load_settings
    from ecofab.scraps import services
    from ecofab.scraps.commands import NewSession
    from ecofab.scraps.session import SessionSettings
    from ecofab.store.database import Database
    from ecofab.store.migrate import upgrade
    from ecofab.store.unit_of_work import SqlUnitOfWork

    settings = load_settings({"data_dir": tmp_path / "var"}, environ={})
    db = Database(settings.database_url)
    upgrade(db)
    uow = SqlUnitOfWork(db, owner=SYSTEM)
    set_id = services.create_set(uow, "sizes").id
    services.add_csv(uow, set_id, "name,width_in,height_in\n" + "".join(f"p{i},{3 + i % 3},{2 + i % 2}\n"
                                                                         for i in range(12)), "sizes.csv")
    session_id = services.create_session(uow, NewSession(set_id, SessionSettings(strategy="log-cabin"))).id
    db.dispose()
    run = ecofab("scraps", "pdf", session_id, "--json", env={"ECOFAB_DATA_DIR": str(tmp_path / "var")}, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / json.loads(run.stdout)["pdf"]).is_file()
