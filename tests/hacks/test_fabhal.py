"""FabHaL read without executing Python: the gallery programs, the JSON form round trip, refusals with
line and column, and the connection pre-checks."""

from pathlib import Path

import pytest

from ecofab.hacks.connectivity import alignment, check_connection
from ecofab.hacks.fabhal import FabHalError, parse_program, program_from_dict, to_text
from ecofab.hacks.library import load_library, part_from_dict
from ecofab.hacks.primitives import make_primitive

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "hacks"


def _no_locations(d):
    strip = {"line", "col"}
    return {**d, "starts": [{k: v for k, v in s.items() if k not in strip} for s in d["starts"]],
            "end": {k: v for k, v in (d["end"] or {}).items() if k not in strip},
            "connections": [{k: v for k, v in c.items() if k not in strip} for c in d["connections"]],
            "diagnostics": [{k: v for k, v in x.items() if k not in strip} for x in d["diagnostics"]]}


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.fabhal")), ids=lambda p: p.stem)
def test_gallery_programs_parse_pass_the_pre_checks_and_round_trip(path):
    program = parse_program(path.read_text())
    assert program.ok, program.diagnostics
    assert program.starts and program.end and program.connections
    again = program_from_dict(program.to_dict())
    assert _no_locations(again.to_dict()) == _no_locations(program.to_dict())
    assert parse_program(to_text(program)).ok


def test_a_loop_closing_connect_is_marked():
    program = parse_program((EXAMPLES / "charger_holder.fabhal").read_text())
    closes = [c for c in program.connections if c["closes_cycle"]]
    assert [(c["a"], c["b"]) for c in closes] == [("ENV_end.rod1", "PART_binderclip.ring2")]


def test_loops_and_arithmetic_unroll():
    text = """a = Assembly()
rod = Rod({"length": 500, "radius": 10})
env = Environment({"rod": rod})
a.start_with(env.rod, Frame([0, 0, 400], [90, 0, 90]))
prev = DoubleHook()
a.connect(prev.hook1, env.rod)
for k in range(3):
    nxt = DoubleHook()
    a.connect(nxt.hook1, prev.hook2)
    prev = nxt
a.end_with(prev.hook2, Frame([0, 0, 400 - 2 * 50], [0, 0, 0]))
"""
    program = parse_program(text)
    assert len(program.parts) == 5 and len(program.connections) == 4 and program.ok
    assert program.end["frame"]["pos"] == [0, 0, 300]


@pytest.mark.parametrize("text,where,fragment", [
    ("import os\n", (1, 1), "Import statements are not part of FabHaL"),
    ("a = Assembly()\na.start_with(__import__('os'))\n", (2, 14), "not a FabHaL constructor"),
    ("x = (1).__class__\n", (1, 5), "only parts and environments have primitives"),
    ("h = Hanger()\nr = h.rodd\n", (2, 5), "Hanger has no primitive 'rodd'; it has hook1, rod, hook2, hook3"),
    ("for i in [1, 2]:\n    pass\n", (1, 10), "range"),
    ("a = Assembly()\nh = Hanger()\nd = DoubleHook()\na.connect(h.rod, d.hook1, alignment='sideways')\n", (4, 37),
     "alignment"),
    ("x = lambda: 1\n", (1, 5), "Lambda expressions are not part of FabHaL"),
    ("x = 1 +\n", (1, 8), "syntax error"),
])
def test_what_is_not_fabhal_is_refused_with_line_and_column(text, where, fragment):
    with pytest.raises(FabHalError) as exc:
        parse_program(text)
    assert fragment in str(exc.value)
    assert (exc.value.line, exc.value.col) == where


def test_pre_checks_name_parts_and_primitives():
    text = """a = Assembly()
clip = PlasticClip()
tb = Toothbrush()
hanger = Hanger()
a.start_with(hanger.rod, Frame([0, 0, 0], [0, 0, 0]))
a.connect(clip.clip, hanger.rod)
a.connect(tb.rod, clip.clip)
a.connect(tb.hemisphere, hanger.hook1)
"""
    program = parse_program(text)
    messages = [d.message for d in program.diagnostics]
    assert any("clip of clip (PlasticClip) takes one connection only" in m for m in messages)
    assert any("hemisphere" in m and "hook" in m and "do not connect" in m for m in messages)
    assert not program.ok


def test_a_lone_primitive_is_named_once_in_a_refusal():
    text = """a = Assembly()
rod = Rod({"length": 20, "radius": 30})
env = Environment({"rod": rod})
a.start_with(env.rod, Frame([0, 0, 0], [0, 0, 0]))
h = DoubleHook()
a.connect(h.hook1, env.rod)
"""
    problem = next(d.message for d in parse_program(text).diagnostics if d.severity == "error")
    assert problem.startswith("the rod (radius 30 mm) does not fit") and "rod rod" not in problem


def test_connectivity_table_and_dimensions():
    lib = load_library()
    rod = make_primitive("Rod", {"length": 20, "radius": 2})
    hook = make_primitive("Hook", {"arc_radius": 11.6, "arc_angle": 270, "thickness": 2}, name="hook1")
    assert check_connection(hook, rod, "DH1", "env").ok
    fat = make_primitive("Rod", {"length": 500, "radius": 12})
    assert "does not fit" in check_connection(fat, hook, "env", "DH1").reason
    used = [make_primitive("Hook", {"arc_radius": 5, "arc_angle": 200, "thickness": 4})] * 2
    v = check_connection(rod, hook, "Hanger 1", "HookEye 2", used_a=used)
    # 20 mm of rod, two 8 mm hooks on it: exactly 4 mm left for a 4 mm wire, which does not slide on
    assert not v.ok and "has only 4 mm left" in v.reason and "needs more than 4 mm" in v.reason
    closed_rod = lib["Hanger"].primitive("rod")
    ring = lib["RingS"].primitive("ring")
    assert "cannot be threaded" in check_connection(ring, closed_rod, "RingS", "Hanger").reason
    assert not check_connection(lib["Basket"].primitive("surface"), rod).ok  # rod–surface is not in the table
    # the alignment offsets: hook on rod turns 180/90 and flips about z; a surface pair flips about x
    a = alignment(rod, hook)
    assert (a[:3, :3].round(12) == [[0, 1, 0], [1, 0, 0], [0, 0, -1]]).all()
    assert (alignment(rod, hook, flip=True)[:3, :3].round(12) == [[0, -1, 0], [-1, 0, 0], [0, 0, -1]]).all()
    with pytest.raises(ValueError, match="no meaning"):
        alignment(make_primitive("Hemisphere", {"radius": 1}), make_primitive("Surface", {"width": 9, "length": 9}),
                  flip=True)


def test_the_library_has_every_part_with_its_primitives():
    lib = load_library()
    assert len(lib) == 56
    hanger = lib["Hanger"]
    assert list(hanger.primitives) == ["hook1", "rod", "hook2", "hook3"]
    assert hanger.primitive("rod").closed and hanger.primitive("hook1").dofs()[0].hi == 270
    assert hanger.pairwise_ranges[("hook1", "rod")] == (178.1, 272.9)
    assert lib["DoubleHook"].primitive("hook1").kind_name == "HookFlex"
    custom = part_from_dict({"name": "Peg", "prims": [{"var": "rod", "type": "Rod", "params": {"length": 30,
                                                                                               "radius": 3},
                                                       "pos": [0, 0, 0], "rot": [0, 0, 0]}]})
    assert custom.primitive("rod").shape["length"] == 30


def test_several_fixed_environments_are_kept():
    program = parse_program((EXAMPLES / "mug_hanger.fabhal").read_text())
    assert [s["ref"] for s in program.starts] == ["ENV_start.rod", "ENV_wall.wall"]


@pytest.mark.parametrize("text,fragment", [
    ("x = 10**10**10\n", "larger than 1e+09"),  # once froze a web worker computing a 10-billion-digit integer
    ("x = 10**400\n", "larger than 1e+09"),
    ("x = 1e308 * 10\n", "larger than 1e+09"),
    ("x = 1" + "0" * 400 + "\n", "larger than 1e+09"),  # a literal too large for a float
    ("x = (-8) ** 0.5\n", "not a real number"),
    ("x = 1 / 0\n", "division by zero"),
    ("x = " + "-" * 30_000 + "1\n", "nests too deeply"),
    ("x = " + "+".join(["1"] * 20_000) + "\n", "nest"),
    ("x = " + "[" * 150 + "1" + "]" * 150 + "\n", "nested more than 100 deep"),
])
def test_numbers_and_nesting_are_bounded(text, fragment):
    with pytest.raises(FabHalError, match=fragment.replace("+", r"\+")):
        parse_program(text)


def test_arithmetic_stays_exact_for_ordinary_numbers():
    program = parse_program("a = Assembly()\nx = 2**10 + 7 // 2 - 3 % 2\n")
    assert program is not None  # 1024 + 3 - 1, as floats: nothing lost below 1e9
    from ecofab.hacks.fabhal import _Interpreter
    from ecofab.hacks.library import load_library

    interpreter = _Interpreter(load_library())
    import ast

    interpreter.run(ast.parse("x = 2**10 + 7 // 2 - 3 % 2\ny = 999999999.0\n"))
    assert interpreter.env["x"] == 1026.0 and interpreter.env["y"] == 999_999_999.0
