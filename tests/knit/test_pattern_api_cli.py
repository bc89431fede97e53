"""The knit labelling and pattern resources (/api/knit/designs, /api/knit/patterns) and CLI (label, pattern), on
the hat fixture: its layout made by the layout job and stored, then labelled, completed and turned into a pattern.
A pattern request is answered without the solver or the stitch graph (they are the job's); the labelling check
runs within a work budget and without a process-wide lock."""

from __future__ import annotations

import io
import json
import re
from concurrent.futures import ThreadPoolExecutor

import pytest
import trimesh

from ecofab.knit.mesh.fixtures import fixture
from ecofab.store.owner import SYSTEM
from tests.knit.cli_run import knit_cli
from tests.knit.test_api_cli import job_result


@pytest.fixture
def hat_layout(client):
    V, F, rules = fixture("hat")
    data = trimesh.Trimesh(V, F, process=False).export(file_type="obj").encode()
    mesh = client.post("/api/knit/meshes", data={"file": (io.BytesIO(data), "hat.obj")},
                       content_type="multipart/form-data").get_json()
    job = client.post("/api/knit/layouts", json={"mesh_id": mesh["id"], "grid_cm": 2.0, "rules": rules["rules"]})
    return job_result(client, job)["layout_id"]


def test_label_a_layout_then_generate_its_pattern(client, hat_layout):
    design = client.post("/api/knit/designs", json={"layout_id": hat_layout})
    assert design.status_code == 200, design.get_json()
    body = design.get_json()
    assert body["result"]["knittable"] and len(body["patches"]) == 5
    sides = {s["id"]: s for s in body["sides"]}
    assert all(sides[s]["other"] is not None for s in body["result"]["seams"])  # seams only between patches
    # a flat crown and the brim knit upwards: the completion seams the crown on three sides
    assert len(body["result"]["seams"]) == 3
    started = client.post("/api/knit/patterns", json={"layout_id": hat_layout, "gauge": "8x10"})
    pid = started.get_json()["id"]
    pattern = job_result(client, started)
    assert pattern["validated"] and all(p["validated"] for p in pattern["knitout"])
    # both checks, and the crown knit on from the brim's loops: one program for the one piece, nothing to sew
    assert pattern["checked"] and all(p["machine_check"]["ok"] for p in pattern["knitout"])
    (program,) = pattern["knitout"]
    assert program["runs"] == [0, 1] and pattern["machine_seams"] == []
    assert program["machine_check"]["stitches_matched"] == pattern["stitches"]
    assert len(re.findall(r"^Part \d+ \(", pattern["hand"]["text"], re.M)) == len(pattern["runs"]) == 2
    assert pattern["yarn"]["stitches"] == pattern["stitches"] > 0 and "Munden" in pattern["yarn"]["assumption"]
    k = client.get(f"/api/knit/patterns/{pid}/knitout/0.k")
    assert k.status_code == 200 and k.get_data(as_text=True).startswith(";!knitout-2")
    assert client.get(f"/api/knit/patterns/{pid}/knitout/9.k").status_code == 404
    assert client.get(f"/api/knit/patterns/{pid}/knitout/1.k").get_data() == k.get_data()  # part 1 is in it
    chart = client.get(f"/api/knit/patterns/{pid}/charts/1.svg")
    assert chart.status_code == 200 and chart.mimetype == "image/svg+xml"
    svg = chart.get_data(as_text=True)
    # one square per stitch of the part (the crown has no short rows)
    assert pattern["runs"][1]["short_rows"] == 0
    assert svg.startswith("<svg") and svg.count("<rect") == sum(pattern["runs"][1]["counts"])
    assert client.get(f"/api/knit/patterns/{pid}/charts/7.svg").status_code == 404
    pdf = client.get(f"/api/knit/patterns/{pid}/instructions.pdf")
    assert pdf.status_code == 200 and pdf.data[:5] == b"%PDF-"
    # the job kept what a person downloads: served as kept, not made again per request (two charts asked for at
    # once made the stitch graph twice in one process)
    assert client.get(f"/api/jobs/{pid}/files/instructions.pdf").data == pdf.data
    assert client.get(f"/api/jobs/{pid}/files/chart-1.svg").get_data(as_text=True) == svg


def test_a_labelling_that_cannot_be_knit_is_explained_and_its_pattern_job_says_why(client, hat_layout):
    design = client.post("/api/knit/designs", json={"layout_id": hat_layout, "complete": False}).get_json()
    sides = design["sides"]
    # no seam anywhere: the crown (a flat patch) cannot meet the tube on all four sides
    labels = {"seams": [{"side": s["id"], "seam": False} for s in sides if s["twin"] is not None]}
    check = client.post("/api/knit/designs", json={"layout_id": hat_layout, "labels": labels})
    result = check.get_json()["result"]
    assert check.status_code == 200 and not result["knittable"] and result["explanation"]
    assert any("forbade a seam" in e for e in result["explanation"])
    # whether it is knittable is the job's first step (a solve): the job fails with the explanation
    started = client.post("/api/knit/patterns", json={"layout_id": hat_layout, "labels": labels})
    assert started.status_code == 202
    job = client.get(started.headers["Location"]).get_json()
    assert job["status"] == "failed" and job["attempts"] == 1, job
    assert "not knittable" in job["error"]["message"] and "forbade a seam" in job["error"]["message"]
    # what is refused at once: labels that do not fit the layout, a gauge that does not read, no such layout
    for path in ("/api/knit/designs", "/api/knit/patterns"):
        bad = client.post(path, json={"layout_id": hat_layout, "labels": {"patches": [{"patch": 42}]}})
        assert bad.status_code == 422 and "patches[0]" in bad.get_json()["detail"], path
        assert bad.get_json()["where"] == ["labels", "patches", 0, "patch"], path  # the entry, for a program
        assert bad.mimetype == "application/problem+json"
        assert client.post(path, json={"layout_id": "nope"}).status_code == 404
    gauge = client.post("/api/knit/patterns", json={"layout_id": hat_layout, "gauge": "lots"})
    assert gauge.status_code == 422 and "gauge" in gauge.get_json()["detail"]


def test_a_pattern_request_is_answered_without_solving_or_stitching(client, hat_layout, tmp_path, monkeypatch):
    """POST /patterns checks what is cheap (the layout, the labels, the gauge) and queues the rest: no Z3 solve and
    no stitch graph on the web thread (before, the request made the whole stitch graph, then the job again)."""
    from ecofab import app as app_module
    from ecofab.knit import pipeline
    from ecofab.runtime import build_runtime
    from tests.conftest import make_settings

    def not_here(*args, **kwargs):
        raise AssertionError("this is the job's work, not the request's")

    for name in ("check_labelling", "complete_labelling", "knit_pattern", "hand_pattern", "knitout_programs"):
        monkeypatch.setattr(pipeline, name, not_here)
    # the same data directory, with a queue that holds its jobs (no worker): the answer is the request's alone
    held = build_runtime(make_settings(tmp_path, queue_url=f"sqlite:///{tmp_path / 'held-queue.db'}"))
    try:
        web = app_module.create_app(runtime=held).test_client()
        started = web.post("/api/knit/patterns", json={"layout_id": hat_layout, "labels": {
            "patches": [{"patch": 0, "texture": "rib-2x2"}]}, "gauge": "22x30"})
        assert started.status_code == 202, started.get_json()
        assert web.get(started.headers["Location"]).get_json()["status"] == "queued"
    finally:
        held.close()


def test_a_labelling_past_the_solver_s_work_budget_is_a_422_saying_so(client, hat_layout, monkeypatch):
    from ecofab.knit.layout import labelling

    # the hat's completion takes about 84 000 of Z3's steps: within the budget with room to spare
    assert client.post("/api/knit/designs", json={"layout_id": hat_layout}).status_code == 200
    monkeypatch.setattr(labelling, "LABEL_RLIMIT", 2_000)
    for complete in (True, False):
        r = client.post("/api/knit/designs", json={"layout_id": hat_layout, "complete": complete})
        assert r.status_code == 422 and "too complex" in r.get_json()["detail"], r.get_json()
        assert "labels" in r.get_json()["errors"]


def test_labelling_checks_run_side_by_side_with_the_answers_they_give_alone(client, hat_layout):
    """Z3 is used from several web threads at once (each check in a context of its own, no process-wide lock):
    every answer is the one the same check gives alone."""
    from ecofab.api.context import runtime
    from ecofab.knit import pattern_services, services

    with client.application.app_context():
        layout = services.load_layout(runtime().uow(SYSTEM), hat_layout)
    sides = pattern_services.design_view(layout, {}, False).sides
    seamless = {"seams": [{"side": s.id, "seam": False} for s in sides if s.twin is not None]}  # unsat
    asks = [({"patches": [{"patch": p, "orientation": o}]}, complete)
            for p in range(5) for o in ("N", "E", "S", "W") for complete in (True, False)]
    asks += [({**seamless, "patches": [{"patch": p, "shaping": "incdec"}]}, True) for p in range(5)]

    def answer(ask):
        labels, complete = ask
        r = pattern_services.design_view(layout, labels, complete).to_dict()["result"]
        return r["knittable"], r["seams"], r["explanation"], r["labels"]

    alone = [answer(a) for a in asks]
    with ThreadPoolExecutor(4) as pool:
        together = list(pool.map(answer, asks * 2))
    assert together == alone * 2
    assert any(k for k, *_ in alone) and not all(k for k, *_ in alone)  # both answers are among them


def test_cli_label_and_pattern(tmp_path):
    assert knit_cli("fixture", "tube", "--out", str(tmp_path)).returncode == 0
    knit_cli("layout", str(tmp_path / "tube.obj"), "--rules", str(tmp_path / "tube.rules.json"))
    label = knit_cli("label", str(tmp_path / "tube.layout.json"), "--complete", "--json")
    assert label.returncode == 0, label.stderr
    assert json.loads(label.stdout)["result"]["knittable"]
    (tmp_path / "design.json").write_text(json.dumps({"layout": "tube.layout.json", "labels": {
        "patches": [{"patch": 0, "texture": "rib-2x2"}]}}))
    out = knit_cli("pattern", str(tmp_path / "design.json"), "--gauge", "8x10", "--out", str(tmp_path / "out"),
                   "--json")
    assert out.returncode == 0, out.stderr
    report = json.loads(out.stdout)
    assert report["validated"] and report["knitout"][0]["validated"]
    assert report["checked"] and report["knitout"][0]["machine_check"]["ok"]  # report.json says both checks
    assert (tmp_path / "out" / "part-1.k").read_text().startswith(";!knitout-2")
    assert (tmp_path / "out" / "pattern.pdf").read_bytes()[:5] == b"%PDF-"
    assert (tmp_path / "out" / "part-1.chart.svg").read_text().startswith("<svg")
    assert "k2, p2" in (tmp_path / "out" / "pattern.txt").read_text()
    missing = knit_cli("pattern", str(tmp_path / "nope.json"), "--out", str(tmp_path), "--json")
    assert missing.returncode == 2 and "no such file" in json.loads(missing.stdout)["detail"]


def test_cli_label_says_what_the_chosen_shaping_does_to_the_bend(tmp_path):
    # "Complete for me" on the elbow: short rows on the outside of the bend, and the command says so in words
    assert knit_cli("fixture", "elbow", "--out", str(tmp_path)).returncode == 0
    laid = knit_cli("layout", str(tmp_path / "elbow.obj"), "--rules", str(tmp_path / "elbow.rules.json"))
    assert laid.returncode == 0, laid.stderr
    label = knit_cli("label", str(tmp_path / "elbow.layout.json"), "--complete")
    assert label.returncode == 0, label.stderr
    assert "short-rows" in label.stdout
    assert re.search(r"bend of about \d+° becomes short rows on the outside", label.stdout), label.stdout



def test_a_cable_the_machine_cannot_rack_fails_its_job_in_words(client, hat_layout):
    # a user's 3-over-3 cable (C6F) on the hat's rounds: its halves are 6 needles apart in half gauge and the
    # machine racks at most 4 — the job fails saying so (a refusal the user can act on), never a traceback
    labels = {"patches": [{"patch": p, "texture": "c6"} for p in range(4)],
              "textures": {"c6": ["kkkkkk", "kkkkkk", "kkkkkk", "FFFfff"]}}
    started = client.post("/api/knit/patterns", json={"layout_id": hat_layout, "labels": labels, "gauge": "22x30"})
    assert started.status_code == 202, started.get_json()
    job = client.get(started.headers["Location"]).get_json()
    assert job["status"] == "failed" and job["attempts"] == 1, job
    assert "rack" in job["error"]["message"] and "Traceback" not in job["error"]["message"]
    assert job["error"].get("code") != "internal", job["error"]  # a refusal of the input, not a crash
