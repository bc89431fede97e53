"""Property-based fuzzing of every reader a user's file or text reaches (issue 17 item 6): whatever the bytes —
random, or a real file with bytes changed, cut or inserted — a reader answers or refuses with its own error
(which the API turns into a 4xx naming the file and line), never another exception (a 500).

The example count is bounded here for `make test`; `bench/bench_fuzz.py` runs many more. `derandomize`: the same
examples every run (the property must hold for all of them; nothing here depends on a lucky seed)."""

from __future__ import annotations

import gzip
import io
import json
import warnings
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PIL import Image

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures"
#: examples per reader in `make test` (bench/bench_fuzz.py sets ECOFAB_FUZZ_EXAMPLES higher)
import os  # noqa: E402

EXAMPLES = int(os.environ.get("ECOFAB_FUZZ_EXAMPLES", "40"))
FUZZ = settings(max_examples=EXAMPLES, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


def _mutated(sample: bytes) -> st.SearchStrategy[bytes]:
    """A real file with a few bytes replaced, a stretch cut out, random bytes inserted, or cut short."""
    @st.composite
    def build(draw):
        data = bytearray(sample)
        for _ in range(draw(st.integers(1, 4))):
            if not data:
                break
            at = draw(st.integers(0, len(data) - 1))
            op = draw(st.sampled_from(["replace", "cut", "insert", "truncate"]))
            if op == "replace":
                data[at] = draw(st.integers(0, 255))
            elif op == "cut":
                del data[at: at + draw(st.integers(1, 200))]
            elif op == "insert":
                data[at:at] = draw(st.binary(min_size=1, max_size=40))
            else:
                del data[at:]
        return bytes(data)
    return build()


def _either(sample: bytes) -> st.SearchStrategy[bytes]:
    return st.one_of(_mutated(sample), st.binary(max_size=400))


# --- DeltaLCA: EAGLE, KiCad, BOM ------------------------------------------------------------------------

_EAGLE = gzip.decompress((FIXTURES / "pcb" / "arduino_IoT_temp_sensor.brd.gz").read_bytes())
_KICAD = gzip.decompress((FIXTURES / "pcb" / "olimex_ESP32-C3-DevKit-Lipo_Rev_A.kicad_pcb.gz").read_bytes())[:60_000]
_BOM = b"reference,footprint,value,quantity\nR1,0603,10k,1\nC1 C2,0402,100n,\nU1,SOIC-8,NE555,1\nJ1,USB-C,,1\n"


def _lca(data: bytes, name: str) -> None:
    from ecofab.lca.designs import parse_design
    from ecofab.lca.model import DesignFileError

    try:
        parse_design(data, name)
    except DesignFileError:
        pass


@FUZZ
@given(_either(_EAGLE))
def test_eagle_boards(data):
    _lca(data, "board.brd")


@FUZZ
@given(_either(_KICAD))
def test_kicad_boards(data):
    _lca(data, "board.kicad_pcb")


@FUZZ
@given(_either(_BOM))
def test_boms(data):
    _lca(data, "bom.csv")


# --- ScrapPack: sizes CSV, scrap images, photos ---------------------------------------------------------------

_CSV = (FIXTURES / "scraps" / "etsy_bag_sizes.csv").read_bytes()[:3000]


@FUZZ
@given(_either(_CSV))
def test_scrap_size_csvs(data):
    from ecofab.scraps.inventory import ScrapSetError, parse_size_csv

    try:
        parse_size_csv(data.decode("utf-8", errors="replace"), where="sizes.csv")
    except ScrapSetError:
        pass


def _png(w: int, h: int) -> bytes:
    buf = io.BytesIO()
    Image.fromarray((np.arange(w * h * 3) % 251).astype(np.uint8).reshape(h, w, 3)).save(buf, format="PNG")
    return buf.getvalue()


@FUZZ
@given(_either(_png(40, 30)))
def test_scrap_images(data):
    from ecofab.scraps.inventory import ScrapSetError, scrap_from_image

    try:
        scrap_from_image(data, 100.0, scrap_id="s1", name="s1.png")
    except ScrapSetError:
        pass


_PHOTO = (FIXTURES / "scraps" / "fabric_scraps_half.jpg").read_bytes()


@settings(FUZZ, max_examples=max(5, EXAMPLES // 4))  # a photo's extraction takes a moment each
@given(_mutated(_PHOTO))
def test_scrap_photos(data):
    from ecofab.scraps.extract import ExtractionError, extract_photo

    try:
        extract_photo(data)
    except ExtractionError:
        pass


# --- knit: meshes, rules documents, labels ----------------------------------------------------------------

_OBJ = (FIXTURES / "meshes" / "tube.obj").read_bytes()


@FUZZ
@given(_either(_OBJ), st.sampled_from(["mesh.obj", "mesh.off", "mesh.stl", "mesh.ply"]))
def test_meshes(data, name):
    from ecofab.knit.mesh.surface import MeshError, load_surface

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # trimesh warns on what it then refuses
        try:
            load_surface(data, name)
        except MeshError:
            pass


_json_values = st.recursive(st.none() | st.booleans() | st.floats(allow_nan=True) | st.integers() | st.text(max_size=8),
                            lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=8), inner,
                                                                                          max_size=4), max_leaves=20)


@FUZZ
@given(st.one_of(
    _json_values,
    st.fixed_dictionaries({"grid_cm": _json_values, "rules": st.lists(st.fixed_dictionaries(
        {"rule": st.sampled_from(["C1", "C2", "C3", "E1", "E2", "E3", "E4", "E5", "E6", "X9"]) | _json_values,
         "at": st.lists(st.floats(allow_nan=True), max_size=4) | _json_values}), max_size=4)})))
def test_rules_documents(doc):
    from ecofab.knit.mesh.rules import RuleError
    from ecofab.knit.pipeline import placements_of

    try:
        placements_of(doc if isinstance(doc, dict) else {"rules": doc})
    except RuleError:
        pass


@FUZZ
@given(st.dictionaries(st.sampled_from(["patches", "seams", "equal_counts", "textures", "other"]), _json_values,
                       max_size=5))
def test_labels_documents(doc):
    from ecofab.knit.layout.labelling import LabelError
    from ecofab.knit.pipeline import labelling_of

    layout = _tiny_layout()
    try:
        labelling_of(doc, layout)
    except LabelError:
        pass


_LAYOUT = None


def _tiny_layout():
    """A 2 × 2 quad sheet as one patch (built by hand: the labels reader needs a layout, not the mesher)."""
    global _LAYOUT
    if _LAYOUT is None:
        from ecofab.knit.layout.patch_grid import patch_layout

        V = [[x, y, 0.0] for y in range(3) for x in range(3)]
        Q = [[0, 1, 4, 3], [1, 2, 5, 4], [3, 4, 7, 6], [4, 5, 8, 7]]
        _LAYOUT = patch_layout({"vertices": V, "quads": Q}, {"patches": [{"id": 0, "quads": [0, 1, 2, 3]}]})
    return _LAYOUT


# --- FabHacks: FabHaL programs ----------------------------------------------------------------------------

_PROGRAM = (Path(__file__).resolve().parents[2] / "examples" / "hacks" / "demo.fabhal").read_bytes()


@FUZZ
@given(st.one_of(_mutated(_PROGRAM), st.text(max_size=300).map(str.encode)))
def test_fabhal_programs(data):
    from ecofab.hacks.fabhal import FabHalError, parse_program

    try:
        parse_program(data.decode("utf-8", errors="replace"))
    except FabHalError:
        pass


def test_a_json_rules_file_round_trips_through_the_fuzzed_reader():
    # the strategy reaches the real reader: a valid document parses
    from ecofab.knit.pipeline import placements_of

    placements, grid = placements_of(json.loads('{"grid_cm": 2, "rules": [{"rule": "C3", "at": [0, 0, 10]}]}'))
    assert len(placements) == 1 and grid == 2
