"""Connector primitives: frames at the published defaults, analytic derivatives against finite differences."""

import numpy as np
import pytest

from ecofab.hacks.primitives import PrimitiveError, make_primitive
from ecofab.hacks.transforms import euler_xyz, frame, matrix_to_euler_xyz

KINDS = [
    ("Rod", {"length": 500, "radius": 10}), ("RodCtl", {"length": 100, "radius": 1.2}),
    ("Hook", {"arc_radius": 20, "arc_angle": 180, "thickness": 3.1}),
    ("HookFlex", {"arc_radius": 11.6, "arc_angle": 270, "thickness": 2}),
    ("Ring", {"arc_radius": 14.82, "thickness": 4.5}), ("RingFlex", {"arc_radius": 345.75, "thickness": 11.5}),
    ("RingCtl", {"arc_radius": 3.6, "thickness": 0.6}),
    ("Clip", {"width": 19, "height": 11, "thickness": 0.1, "dist": 8.2, "open_gap": 3.5}),
    ("Tube", {"inner_radius": 8.5, "thickness": 1.5, "length": 387}),
    ("TubeCtl", {"inner_radius": 21, "thickness": 29, "length": 279.4}),
    ("Edge", {"width": 100, "length": 200, "height": 1.5}), ("Surface", {"width": 400, "length": 400}),
    ("Hemisphere", {"radius": 8.5}),
]


@pytest.mark.parametrize("kind,shape", KINDS)
def test_derivatives_match_finite_differences(kind, shape):
    p = make_primitive(kind, shape)
    rng = np.random.default_rng(len(kind))
    for _ in range(5):
        q = np.array([rng.uniform(d.lo, d.hi) for d in p.dofs()])
        _, d = p.connector(q)
        for k in range(len(q)):
            h = 1e-6 * max(1.0, p.dofs()[k].hi - p.dofs()[k].lo)
            up, down = q.copy(), q.copy()
            up[k] += h
            down[k] -= h
            fd = (p.connector(up)[0] - p.connector(down)[0]) / (2 * h)
            assert np.allclose(d[k], fd, atol=1e-6 * max(1.0, np.abs(fd).max())), (kind, k)


@pytest.mark.parametrize("kind,shape", KINDS)
def test_connector_frames_are_rigid(kind, shape):
    c, _ = make_primitive(kind, shape).connector()
    r = c[:3, :3]
    assert np.allclose(r.T @ r, np.eye(3), atol=1e-12) and np.isclose(np.linalg.det(r), 1.0)


def test_frames_at_the_defaults_are_where_the_reference_puts_them():
    # a hemisphere's default is its pole (0, 0, -R); a hook's the middle of its arc on the inner side
    c, _ = make_primitive("Hemisphere", {"radius": 9}).connector()
    assert np.allclose(c[:3, 3], [0, 0, -9])
    c, _ = make_primitive("Hook", {"arc_radius": 20, "arc_angle": 180, "thickness": 3}).connector()
    assert np.allclose(c[:3, 3], [0, -17, 0], atol=1e-9)  # theta 90: rho (sin, cos) -> (-17, 0)
    c, _ = make_primitive("Rod", {"length": 500, "radius": 10}).connector([1.0, 90.0])
    assert np.allclose(c[:3, 3], [0, 10, 250])  # the rod's end, on its surface
    c, _ = make_primitive("Surface", {"width": 400, "length": 300}).connector([0.0, 1.0, 0.0])
    assert np.allclose(c[:3, 3], [150, 200, 0.05])


def test_dofs_carry_their_bounds_and_kinds():
    closed_rod = make_primitive("Rod", {"length": 390, "radius": 3.5}, is_open=False)
    assert [d.kind for d in closed_rod.dofs()] == ["clamped", "clamped"]
    assert closed_rod.dofs()[0].spacing
    ring = make_primitive("RingFlex", {"arc_radius": 10, "thickness": 1})
    # a tilt ends on a stop, it never slides off (the published code's "fell off" for tilts, ref §8 item 10)
    assert [(d.name, d.kind) for d in ring.dofs()] == [("theta", "unbounded"), ("phi", "clamped")]
    open_rod = make_primitive("Rod", {"length": 500, "radius": 5})
    assert [d.kind for d in open_rod.dofs()] == ["open", "open"]
    full = make_primitive("Hook", {"arc_radius": 5, "arc_angle": 360, "thickness": 1})
    assert full.dofs()[0].kind == "unbounded"
    assert make_primitive("Surface", {"width": 1, "length": 1}).closed
    assert make_primitive("Clip", {"width": 1, "height": 1, "thickness": 1, "dist": 1, "open_gap": 1}).single_connection


def test_bad_shapes_are_refused_with_the_missing_names():
    with pytest.raises(PrimitiveError, match="needs radius"):
        make_primitive("Rod", {"length": 10})
    with pytest.raises(PrimitiveError, match="unknown primitive type"):
        make_primitive("Noodle", {})
    with pytest.raises(PrimitiveError, match="no 'Flex' variant"):
        make_primitive("RodFlex", {"length": 1, "radius": 1})


def test_frames_and_euler_angles_round_trip():
    rng = np.random.default_rng(3)
    for _ in range(20):
        a, b, c = rng.uniform(-179, 179), rng.uniform(-89, 89), rng.uniform(-179, 179)
        assert np.allclose(matrix_to_euler_xyz(euler_xyz(a, b, c)), (a, b, c), atol=1e-9)
    m = frame([1, 2, 3], [90, 0, 90])
    assert np.allclose(m[:3, 3], [1, 2, 3]) and np.allclose(m[:3, :3] @ [0, 0, 1], [1, 0, 0], atol=1e-12)


@pytest.mark.parametrize("kind,shape", [("Rod", {"length": 300, "radius": 5}),
                                        ("Hook", {"arc_radius": 20, "arc_angle": 200, "thickness": 2}),
                                        ("HookFlex", {"arc_radius": 20, "arc_angle": 200, "thickness": 2}),
                                        ("Ring", {"arc_radius": 20, "thickness": 2}),
                                        ("RingFlex", {"arc_radius": 20, "thickness": 2}),
                                        ("RodCtl", {"length": 300, "radius": 5}),
                                        ("RingCtl", {"arc_radius": 20, "thickness": 2}),
                                        ("Clip", {"width": 19, "height": 11, "thickness": 0.1, "dist": 8.2,
                                                  "open_gap": 3.5}),
                                        ("Tube", {"inner_radius": 8.5, "thickness": 1.5, "length": 387}),
                                        ("TubeCtl", {"inner_radius": 21, "thickness": 29, "length": 279}),
                                        ("Edge", {"width": 100, "length": 200, "height": 1.5}),
                                        ("Surface", {"width": 400, "length": 300}),
                                        ("Hemisphere", {"radius": 8.5})])
def test_closed_form_connectors_equal_the_product_rule_chain(kind, shape):
    prim = make_primitive(kind, shape)
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = np.array([d.lo + (d.hi - d.lo) * rng.random() for d in prim.dofs()])
        fast, dfast = prim.connector(q)
        slow, dslow = prim.chain_connector(q)
        assert np.allclose(fast, slow, atol=1e-12) and np.allclose(dfast, dslow, atol=1e-12)
