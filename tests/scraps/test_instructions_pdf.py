"""The sewing-instructions PDF of a big design stays small and quick to print: its pictures are JPEGs resampled to
print resolution at their printed size, and the file is kept per design version (issue 21, item 2)."""

import io
import zlib
from pathlib import Path

import numpy as np
import pypdf
import pytest
from PIL import Image

from ecofab.scraps import instructions
from ecofab.scraps.inventory import parse_size_csv
from ecofab.scraps.session import PackingSession, SessionSettings

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "scraps"
MB = 1_000_000


def _noise_photos(px_per_in: float = 100.0):
    """A photo crop per scrap at 100 px per inch, of noise: the worst case for any image encoder (a real fabric
    compresses better), so a size limit that holds here holds for photographs."""
    def image_for(scrap):
        rng = np.random.default_rng(zlib.crc32(scrap.id.encode()))
        w, h = (max(1, round(v * px_per_in)) for v in (scrap.width_in, scrap.height_in))
        return Image.fromarray(rng.integers(0, 256, (h, w, 3), dtype=np.uint8))
    return image_for


@pytest.fixture(scope="module")
def big_design():
    # the Etsy bag's 80 scraps, 20 Log Cabin strips by a work budget (solves), not a time budget
    scraps = parse_size_csv((FIXTURES / "etsy_bag_sizes.csv").read_text())
    session = PackingSession(scraps, SessionSettings(strategy="log-cabin"))
    session.auto_complete(max_steps=20, time_budget_s=3600, max_options=5, max_solves=50)
    assert session.state.step == 20
    return session


def test_a_twenty_strip_design_with_photos_prints_in_under_two_megabytes(big_design):
    pdf = instructions.instructions_pdf(big_design, image_for=_noise_photos())
    print(f"\n20-strip PDF with noise photos: {len(pdf) / MB:.2f} MB")
    assert len(pdf) <= 2 * MB
    reader = pypdf.PdfReader(io.BytesIO(pdf))
    text = "\n".join(p.extract_text() for p in reader.pages)
    for k in range(1, 21):
        assert f"Step {k}:" in text
    assert "Step 21:" not in text and "Supplies" in text and "Finished" in text
    pictures = 0
    for page in reader.pages:
        xobjects = page["/Resources"].get("/XObject") or {}
        for ref in xobjects.values():
            img = ref.get_object()
            if img.get("/Subtype") != "/Image":
                continue
            filters = img["/Filter"]
            assert "/DCTDecode" in (filters if isinstance(filters, list) else [filters])  # embedded as JPEG
            # never more pixels than the largest printed picture (6.5 × 5.5 in) needs at print resolution
            assert img["/Width"] <= 6.5 * instructions.PRINT_DPI + 1
            assert img["/Height"] <= 5.5 * instructions.PRINT_DPI + 1
            pictures += 1
    assert pictures >= 20  # a patchwork picture per step (and the fabric swatches)


def test_the_pdf_is_built_once_per_design_version_and_answers_304_when_unchanged(app, client, monkeypatch):
    built = []
    real = instructions.instructions_pdf

    def counting(*args, **kwargs):
        built.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(instructions, "instructions_pdf", counting)
    set_id = client.post("/api/scraps/sets", json={"name": "bag"}).get_json()["id"]
    csv = (FIXTURES / "etsy_bag_sizes.csv").read_bytes()
    assert client.post(f"/api/scraps/sets/{set_id}/csv", data={"file": (io.BytesIO(csv), "sizes.csv")},
                       content_type="multipart/form-data").status_code == 201
    sid = client.post("/api/scraps/sessions", json={"set_id": set_id, "strategy": "log-cabin"}).get_json()["id"]
    job = client.post(f"/api/scraps/sessions/{sid}/options", json={"max_options": 3})
    options = client.get(job.headers["Location"] + "/result").get_json()["result"]
    assert client.post(f"/api/scraps/sessions/{sid}/place", json={"option": options["options"][0]}).status_code == 200
    url = f"/api/scraps/sessions/{sid}/instructions.pdf"
    first = client.get(url)
    again = client.get(url)
    assert first.status_code == again.status_code == 200 and first.data == again.data and len(built) == 1
    tag = first.headers["ETag"]
    assert client.get(url, headers={"If-None-Match": tag}).status_code == 304 and len(built) == 1
    # a change to the design is a new version: built again, with another tag
    assert client.post(f"/api/scraps/sessions/{sid}/undo").status_code == 200
    changed = client.get(url, headers={"If-None-Match": tag})
    assert changed.status_code == 200 and changed.headers["ETag"] != tag and len(built) == 2


def test_a_narrow_strip_is_flagged_and_no_trim_of_nothing_is_printed():
    # issue 21 item 3 (in part): a centre 8 × 8 in and 4 1/2 in scraps 1 1/4 or 1.28 in wide; the first strip must
    # use the 1 1/4 in one, so it is 3/4" wide once sewn (1 1/4" cut), under the 1" a sewist handles comfortably,
    # and its 1.28 in piece loses 0.03 in off its side — which rounds to nothing and must not print as 'trim 0"'
    from ecofab.scraps.model import Scrap

    grey = (0.5, 0.5, 0.5)
    scraps = [Scrap("c", "centre", 8.0, 8.0, grey, grey), Scrap("n0", "narrow 0", 4.5, 1.25, grey, grey)] + [
        Scrap(f"n{i}", f"narrow {i}", 4.5, 1.28, grey, grey) for i in range(1, 4)]
    session = PackingSession(scraps, SessionSettings(strategy="log-cabin"))
    option = session.options(max_options=1, time_budget_s=600, required_scrap_ids=["n0"]).options[0]
    assert option.thickness_in < 1.0 and len(option.pieces) == 2
    assert {p.across_in for p in option.pieces} == {1.25, 1.28}
    session.place(option)
    lines = instructions.instruction_steps(session)["steps"][0]["lines"]
    narrow = [line for line in lines if line.startswith("A narrow strip")]
    assert narrow == ['A narrow strip: 3/4" wide once sewn (1 1/4" cut) — sew it slowly and press with care.']
    assert not any('trim 0"' in line for line in lines)
    # the options list says so too (issue 21 item 3): the view of this option is flagged narrow, a 2" one is not
    from ecofab.scraps.views import OptionView

    assert OptionView.of(option).narrow is True
    wide = [Scrap("c", "centre", 8.0, 8.0, grey, grey), Scrap("w", "wide", 9.0, 2.5, grey, grey)]
    wide_option = PackingSession(wide, SessionSettings(strategy="log-cabin")).options(
        max_options=1, time_budget_s=600).options[0]
    assert wide_option.thickness_in == pytest.approx(2.0) and OptionView.of(wide_option).narrow is False


def test_pieces_have_one_label_in_the_cut_list_the_steps_and_the_diagrams(big_design):
    # issue 21 item 3: the cut list, a step's lines and its strip diagram name a piece the same way ("3b")
    data = instructions.instruction_steps(big_design)
    labels = [row["label"] for row in data["supplies"]]
    assert labels[0] == "centre" and len(set(labels)) == len(labels)  # one label per piece, none twice
    letters = "abcdefghijklmnopqrstuvwxyz"
    for step in data["steps"]:
        n = step["step"] + 1
        expected = [f"{n}{letters[k]}" for k in range(len(step["pieces"]))]
        assert step["labels"] == expected
        # each piece's line starts with its label, in sewing order
        piece_lines = [line for line in step["lines"] if line[:1].isdigit() and ". " in line]
        assert [line.split(". ", 1)[0] for line in piece_lines] == expected
        rows = [row for row in data["supplies"] if row["used_in"] == f"step {n}"]
        assert [row["label"] for row in rows] == expected and [row["scrap_id"] for row in rows] == step["pieces"]
    reader = pypdf.PdfReader(io.BytesIO(instructions.instructions_pdf(big_design)))
    pages = [p.extract_text() for p in reader.pages]
    step_three = next(t for t in pages if "Step 3: a strip for" in t)
    for label in data["steps"][2]["labels"]:  # in its lines and again on its diagram
        assert step_three.count(label) >= 2, label
    # the cut line says which side is kept; the last page shows the finished top
    assert "Keep the part below the red dashed line" in step_three
    assert "Finished" in pages[-1]
    xobjects = reader.pages[-1]["/Resources"].get("/XObject") or {}
    assert any(ref.get_object().get("/Subtype") == "/Image" for ref in xobjects.values())
