"""Every size a user controls has a stated cap, refused with 422 saying the limit (issue 17 item 1), and lists
are summaries: they read columns, not whole documents."""

from __future__ import annotations

import io

import pytest

from ecofab.lca.compare import MAX_RULES
from ecofab.lca.designs import MAX_PARTS
from ecofab.scraps.scrap_set import MAX_SCRAPS

BOM_HEAD = "reference,footprint,quantity\n"


def _bom(client, text, name="bom.csv"):
    return client.post("/api/lca/designs", data={"file": (io.BytesIO(text.encode()), name)},
                       content_type="multipart/form-data")


@pytest.mark.parametrize("quantity", ["100000000", "1e400", "inf", "nan", "-3", "0", "2.5"])
def test_a_bom_quantity_beyond_the_cap_or_not_a_count_is_refused_at_once(client, quantity):
    # a 47-byte BOM with a quantity of 10⁸ once grew a worker to 5.6 GB
    r = _bom(client, BOM_HEAD + f"R1,0603,{quantity}\n")
    body = r.get_json()
    assert r.status_code == 422 and body["line"] == 2 and str(MAX_PARTS) in body["detail"]


def test_a_bom_with_more_parts_than_the_cap_is_refused_naming_the_line(client):
    rows = "".join(f"R{i},0603,1\n" for i in range(MAX_PARTS + 5))
    r = _bom(client, BOM_HEAD + rows)
    assert r.status_code == 422 and r.get_json()["line"] == MAX_PARTS + 2
    ok = _bom(client, BOM_HEAD + "R1,0603,3\nC1,0402,2\n")
    assert ok.status_code == 201 and len(ok.get_json()["components"]) == 5


def test_the_design_list_reads_columns_not_documents(client):
    made = _bom(client, BOM_HEAD + "R1,0603,3\nC1,0402,2\n").get_json()
    from ecofab.api.context import runtime
    from ecofab.store.models import LcaDesignRecord

    # the stored document made unreadable for a list: the list must not need it
    with client.application.app_context(), runtime().db.session() as s:
        s.get(LcaDesignRecord, made["id"]).data = {"broken": True}
    listed = {d["id"]: d for d in client.get("/api/lca/designs").get_json()}
    assert listed[made["id"]]["parts"] == 5 and listed[made["id"]]["format"] == "bom"


def test_a_comparison_holds_at_most_the_rule_cap(client):
    a = _bom(client, BOM_HEAD + "R1,0603,3\n", "a.csv").get_json()["id"]
    b = _bom(client, BOM_HEAD + "R1,0603,2\n", "b.csv").get_json()["id"]
    rule = {"a": [{"part": "R1.1"}], "b": [{"part": "R1.1"}], "op": ">="}
    r = client.post("/api/lca/comparisons", json={"design_a": a, "design_b": b, "rules": [rule] * (MAX_RULES + 1)})
    assert r.status_code == 422 and "rules" in r.get_json()["errors"]


def test_a_scrap_set_holds_at_most_the_scrap_cap(client):
    sid = client.post("/api/scraps/sets", json={"name": "stash"}).get_json()["id"]
    rows = "name,width_in,height_in\n" + "".join(f"p{i},3,4\n" for i in range(MAX_SCRAPS + 1))
    r = client.post(f"/api/scraps/sets/{sid}/csv", data={"file": (io.BytesIO(rows.encode()), "sizes.csv")},
                    content_type="multipart/form-data")
    assert r.status_code == 422 and str(MAX_SCRAPS) in r.get_json()["detail"]
    half = "name,width_in,height_in\n" + "".join(f"p{i},3,4\n" for i in range(MAX_SCRAPS // 2 + 1))
    for _ in range(2):
        r = client.post(f"/api/scraps/sets/{sid}/csv", data={"file": (io.BytesIO(half.encode()), "sizes.csv")},
                        content_type="multipart/form-data")
    assert r.status_code == 422 and "at most" in r.get_json()["detail"]
    assert client.get("/api/scraps/sets").get_json()[0]["scraps"] == MAX_SCRAPS // 2 + 1


# --- smaller inputs (issue 34 item 6) ---------------------------------------------------------------------------

def _gunicorn_chunked(raw: bytes):
    """``wsgi.input`` as gunicorn gives it for a chunked body: its own reader over ``raw``."""
    from gunicorn.http.body import Body, ChunkedReader
    from gunicorn.http.unreader import IterUnreader

    class Request:  # what ChunkedReader reads of gunicorn's request: the trailers it collects
        trailers: list = []

    return Body(ChunkedReader(Request(), IterUnreader([raw])))


def _werkzeug_chunked(raw: bytes):
    """``wsgi.input`` as Werkzeug's development server gives it for a chunked body."""
    from werkzeug.serving import DechunkedInput

    return DechunkedInput(io.BytesIO(raw))


@pytest.mark.parametrize("server", [_gunicorn_chunked, _werkzeug_chunked])
@pytest.mark.parametrize("path, content_type", [("/api/scraps/sets", "application/json"),
                                                ("/api/files", "multipart/form-data; boundary=x")])
def test_a_chunked_body_with_a_bad_chunk_size_is_a_400_problem(client, server, path, content_type):
    environ = {"wsgi.input": server(b"zz\r\n{}\r\n0\r\n\r\n"), "wsgi.input_terminated": True}
    r = client.post(path, headers={"Transfer-Encoding": "chunked", "Content-Type": content_type},
                    environ_overrides=environ)
    assert r.status_code == 400 and r.mimetype == "application/problem+json", r.get_data(as_text=True)
    assert "could not be read" in r.get_json()["detail"]
    # the same readers with a well-formed body are served
    ok = client.post("/api/scraps/sets", headers={"Transfer-Encoding": "chunked", "Content-Type": "application/json"},
                     environ_overrides={"wsgi.input": server(b'11\r\n{"name": "stash"}\r\n0\r\n\r\n'),
                                        "wsgi.input_terminated": True})
    assert ok.status_code == 201, ok.get_json()


def _parts(n: int, boundary: str = "x") -> bytes:
    return b"".join(f"--{boundary}\r\nContent-Disposition: form-data; name=\"f{i}\"\r\n\r\nv\r\n".encode()
                    for i in range(n)) + f"--{boundary}--\r\n".encode()


def test_more_multipart_parts_than_the_limit_is_a_413_that_says_so(client, app):
    limit = app.config["MAX_FORM_PARTS"]
    assert limit == 1000  # Flask's default, the one the issue met
    r = client.post("/api/files", data=_parts(limit + 1), content_type="multipart/form-data; boundary=x")
    body = r.get_json()
    assert r.status_code == 413 and body["code"] == "too_many_parts", body
    assert f"more than {limit} parts" in body["detail"] and "MB" not in body["detail"]
    # at the limit: the form is read (and refused for what it lacks, a file)
    at = client.post("/api/files", data=_parts(limit), content_type="multipart/form-data; boundary=x")
    assert at.status_code == 422 and "file" in at.get_json()["errors"]


def test_a_form_field_over_the_memory_limit_and_a_body_over_the_upload_limit_say_which(client, tmp_path):
    big_field = (b"--x\r\nContent-Disposition: form-data; name=\"note\"\r\n\r\n" + b"a" * 600_000 + b"\r\n--x--\r\n")
    r = client.post("/api/files", data=big_field, content_type="multipart/form-data; boundary=x")
    assert r.status_code == 413 and r.get_json()["code"] == "form_field_too_large", r.get_json()
    assert "as a file" in r.get_json()["detail"]
    # a body over the upload cap (10 kB here, with 64 kB of room for the framing) is still said to be that
    from ecofab.app import create_app
    from ecofab.runtime import build_runtime
    from tests.conftest import make_settings

    rt = build_runtime(make_settings(tmp_path / "small", queue_url="memory://", max_upload_bytes=10 * 1024))
    try:
        small = create_app(runtime=rt).test_client()
        r = small.post("/api/files", data={"file": (io.BytesIO(b"x" * 200_000), "big.csv")},
                       content_type="multipart/form-data")
        body = r.get_json()
        assert r.status_code == 413 and body["code"] == "request_entity_too_large", body
        assert "larger than the 10 kB" in body["detail"]
    finally:
        rt.close()


def _deep_board(depth: int) -> bytes:
    return (b'(kicad_pcb (version 20221018) (generator pcbnew)\n  (general (thickness 1.6))\n  '
            + b"(a " * depth + b")" * depth + b"\n)\n")


def test_a_kicad_board_nested_a_million_deep_is_refused_with_its_name_and_line(client):
    from ecofab.lca.sexp import MAX_DEPTH

    r = client.post("/api/lca/designs", data={"file": (io.BytesIO(_deep_board(10**6)), "deep.kicad_pcb")},
                    content_type="multipart/form-data")
    body = r.get_json()
    assert r.status_code == 422, body
    assert body["detail"].startswith("deep.kicad_pcb:") and f"nested more than {MAX_DEPTH} deep at line 3" in \
        body["detail"]
    # the reader stops where the depth passes the cap, whatever follows: the same answer just over the cap as 10⁶ over
    just_over = client.post("/api/lca/designs", data={"file": (io.BytesIO(_deep_board(MAX_DEPTH + 1)), "d.kicad_pcb")},
                            content_type="multipart/form-data")
    assert just_over.status_code == 422 and "nested more than" in just_over.get_json()["detail"]


def test_the_sexp_depth_cap_counts_every_open_parenthesis():
    from ecofab.lca.sexp import MAX_DEPTH, SexpError, read_sexp

    # the root is depth 1: MAX_DEPTH lists in all are read, one more is refused
    inside = read_sexp("(" * MAX_DEPTH + ")" * MAX_DEPTH)
    depth = 1
    while inside:
        inside, depth = inside[0], depth + 1
    assert depth == MAX_DEPTH
    with pytest.raises(SexpError, match="at line 2"):
        read_sexp("(x\n" + "(" * MAX_DEPTH + ")" * MAX_DEPTH + ")")


@pytest.mark.parametrize("stroke, field", [
    ({"points": "abc"}, "points"),
    ({"points": [[0, 0, 0]]}, "points"),  # one point is not a line
    ({"points": [[0, 0], [1, 1]]}, "points"),  # not x, y, z
    ({"points": [[0, 0, 0], [1, 1, 1]], "direction": "sideways"}, "direction"),
    ({"points": [[0, 0, 0], [1, 1, 1]], "hard": "yes"}, "hard"),
    ({"points": [[0, 0, 0], [1, 1, 1]], "colour": "red"}, "colour"),
])
def test_a_stroke_of_the_wrong_shape_is_a_422_naming_its_field(client, stroke, field):
    mesh = client.post("/api/knit/fixture-meshes", json={"name": "tube"}).get_json()["mesh"]["id"]
    r = client.post(f"/api/knit/meshes/{mesh}/rules/check", json={"grid_cm": 2.0, "rules": [], "strokes": [stroke]})
    body = r.get_json()
    assert r.status_code == 422 and field in body["errors"]["strokes"]["0"], body
    fine = client.post(f"/api/knit/meshes/{mesh}/rules/check",
                       json={"grid_cm": 2.0, "rules": [], "strokes": [{"points": [[0, 0, 0], [1, 1, 1]]}]})
    assert fine.status_code != 422 or "strokes" not in fine.get_json().get("errors", {})


def test_the_schemas_line_cap_is_the_cores():
    from ecofab.knit.mesh.seams import MAX_SEAM_POINTS
    from ecofab.knit.schemas import MAX_LINE_POINTS

    assert MAX_LINE_POINTS == MAX_SEAM_POINTS
