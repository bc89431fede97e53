"""FabHaL as a plain Python library: real loops and conditionals, the same program as the text form."""

from pathlib import Path

import pytest

from ecofab.hacks import dsl
from ecofab.hacks.dsl import Assembly, Environment, Frame
from ecofab.hacks.fabhal import parse_program

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "hacks"


def mug_hanger(hooks: int) -> Assembly:
    a = Assembly("mugs")
    env = Environment({"rod": dsl.Rod({"length": 500, "radius": 2})}, name="ENV_start")
    a.start_with(env.rod, Frame([0, 0, 200], [90, 0, 90]))
    hang_from = env.rod
    for i in range(hooks):  # a chain of S-hooks, the first hung by its lower hook as in the gallery
        hook = dsl.DoubleHook(name=f"hook{i + 1}")
        a.connect(hook.hook2 if i == 0 else hook.hook1, hang_from)
        hang_from = hook.hook1 if i == 0 else hook.hook2
    mug = Environment({"mug": dsl.Mug()}, name="ENV_end")
    a.connect(mug.hook, hang_from)
    a.end_with(mug.hook, Frame([0, 0, 50], [-35, 0, -90]))
    return a


def test_a_python_built_family_reads_as_fabhal_and_solves():
    a = mug_hanger(3)
    program = a.program()
    assert program.ok and [p.get("type") for p in program.parts] == [None, "DoubleHook", "DoubleHook",
                                                                       "DoubleHook", "Mug"]
    # the text form is FabHaL the web service accepts, and reads back to the same JSON form
    again = parse_program(a.text())
    assert again.to_dict()["connections"] == program.to_dict()["connections"]
    r = a.solve(relax=False)
    assert r.success and r.target_error_mm < 0.5  # the gallery's mug hanger: 0.3 mm is its optimum
    assert len(mug_hanger(2).program().parts) == 4


def test_parametric_parts_and_bad_primitives_in_python():
    tb = dsl.ParamTurnbuckle({"extended_length": 25.135})
    assert tb.hook1.ref.endswith(".hook1")
    with pytest.raises(AttributeError, match="has no primitive 'hook9'"):
        _ = dsl.Hanger().hook9
    with pytest.raises(AttributeError, match="no attribute 'Noodle'"):
        _ = dsl.Noodle


def test_the_text_form_accepts_the_seeds_closing_solve_call():
    text = (EXAMPLES / "demo.fabhal").read_text() + "ASSEMBLY_demo.solve()\n"
    assert parse_program(text).ok
    from ecofab.hacks.fabhal import FabHalError

    with pytest.raises(FabHalError, match="solve\\(\\) takes no arguments"):
        parse_program(text.replace("solve()", "solve(10)"))
