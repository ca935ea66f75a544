"""Sweep axes, their points and the cases they make (slosh_cli/sweep/spec.py): ranges and
lists, keys checked against the schema, every combination validated with its values named,
seeds, the case hash."""

from __future__ import annotations

import pytest

from slosh_cli.errors import SloshInputError
from slosh_cli.sweep.spec import (
    build_cases,
    case_hash,
    load_sweep_file,
    make_spec,
    parse_set,
    range_values,
)
from tests.sweep.cases import write_ship, write_tank


def test_ranges_include_the_stop_and_keep_the_type():
    assert parse_set("simulation.seed=1:5:1").values == (1, 2, 3, 4, 5)
    assert parse_set("tanks.0.fill=0.1:0.3:0.1").values == (0.1, 0.2, 0.3)
    assert parse_set("tanks.0.fill=0.5:0.2:-0.15").values == (0.5, 0.35, 0.2)
    assert parse_set("x.y=0:1:0.3").values == (0.0, 0.3, 0.6, 0.9)  # 1 is off the grid
    assert range_values(2, 2, 1, "s") == (2,)


def test_lists_are_yaml_values_and_brackets_keep_their_commas():
    a = parse_set("tanks.0.position=[0, 0, 1.5],[0, 2, 1.5]")
    assert a.values == ([0, 0, 1.5], [0, 2, 1.5])
    g = parse_set(
        "tanks.0.geometry={type: sphere, radius: 6},{type: cylinder, radius: 6, height: 8}"
    )
    assert g.values[1] == {"type": "cylinder", "radius": 6, "height": 8}
    assert g.labels == ("sphere(radius=6)", "cylinder(radius=6, height=8)")
    assert parse_set("outputs.plots=true,false").values == (True, False)
    assert parse_set("tanks.0.fill=0.3").values == (0.3,)


@pytest.mark.parametrize(
    "text, words",
    [
        ("tanks.0.fill=0.1:0.5:0", ["step 0", "0.1", "0.5"]),
        ("tanks.0.fill=0.5:0.1:0.1", ["empty", "0.5:0.1:0.1"]),
        ("tanks.0.fill=a:1:0.1", ["start", "'a'", "not a number"]),
        ("tanks.0.fill=", ["no values"]),
        ("tanks.0.fill", ["KEY=start:stop:step"]),
        ("tanks..fill=1", ["not a case key"]),
        ("tanks.0.fill=0.1,,0.2", ["empty value"]),
        ("tanks.0.fill=0:1", ["three numbers"]),
    ],
)
def test_bad_axis_texts_say_why(text, words):
    with pytest.raises(SloshInputError) as e:
        parse_set(text)
    for w in words:
        assert w in str(e.value)


def test_product_and_zip():
    a, b = parse_set("a=1,2"), parse_set("b=10,20,30")
    assert make_spec([a, b]).points() == [(1, 10), (1, 20), (1, 30), (2, 10), (2, 20), (2, 30)]
    c = parse_set("c=5,6")
    assert make_spec([a, c], "zip").points() == [(1, 5), (2, 6)]
    with pytest.raises(SloshInputError, match=r"one length; got a \(2\), b \(3\)"):
        make_spec([a, b], "zip")
    with pytest.raises(SloshInputError, match="swept twice"):
        make_spec([a, parse_set("a=3")])
    with pytest.raises(SloshInputError, match="simulation.seed is swept"):
        make_spec([parse_set("simulation.seed=1,2")], seeds=3)


def test_cases_carry_their_values_and_the_combinations_are_all_there(tmp_path):
    case = write_tank(tmp_path)
    spec = make_spec(
        [parse_set("tanks.0.fill=0.3,0.5"), parse_set("tanks.0.motion.period=1.2,1.6")]
    )
    cases = build_cases(case, spec)
    got = [(c.case.tanks[0].fill, c.case.tanks[0].motion.period) for c in cases]
    assert got == [(0.3, 1.2), (0.3, 1.6), (0.5, 1.2), (0.5, 1.6)]
    assert [c.params for c in cases][1] == {"tanks.0.fill": 0.3, "tanks.0.motion.period": 1.6}
    assert len({c.hash for c in cases}) == 4
    assert "tanks.0.fill=0.3, tanks.0.motion.period=1.6" in cases[1].text
    # a section the case leaves to its defaults is created
    c2 = build_cases(case, make_spec([parse_set("simulation.output_every=1,2")]))
    assert [c.case.simulation.output_every for c in c2] == [1, 2]


@pytest.mark.parametrize(
    "text, words",
    [
        ("tanks.0.fil=0.3", ["unknown key 'fil'", "tanks.0", "allowed keys there", "fill"]),
        ("tanks.3.fill=0.3", ["tanks has 1 item(s)", "no item 3"]),
        ("tanks.0.geometry.radius=2", ["unknown key 'radius'", "length, width, height"]),
        ("tanks.0.fill.x=1", ["is a value", "'x'"]),
        ("outputs.snapshots.0=1", ["not given in the case file", "no item 0"]),
        ("tanks.0.fill=abc", ["tanks.0.fill=abc", "tanks[0].fill", "'abc' is not allowed"]),
        ("tanks.0.fill=0.5,1.5", ["1 of the 2", "tanks.0.fill=1.5", "1.5 is not allowed"]),
        ("tanks.0.fill=true", ["tanks.0.fill=true", "not a boolean"]),
        ("simulation.dt=0.02,1.0", ["simulation.dt=1", "dt"]),
    ],
)
def test_an_invalid_key_or_combination_is_refused_with_its_values(tmp_path, text, words):
    case = write_tank(tmp_path)
    with pytest.raises(SloshInputError) as e:
        build_cases(case, make_spec([parse_set(text)]))
    for w in words:
        assert w in str(e.value), str(e.value)


def test_check_case_refusals_are_per_combination(tmp_path):
    """check_case (not the schema) refuses a time step above half the forcing period: the
    combination that does it is named."""
    case = write_tank(tmp_path)
    with pytest.raises(SloshInputError) as e:
        build_cases(case, make_spec([parse_set("tanks.0.motion.period=1.5,0.03")]))
    msg = str(e.value)
    assert "tanks.0.motion.period=0.03" in msg and "1 of the 2" in msg
    assert "tanks.0.motion.period=1.5:" not in msg


def test_seeds_vary_the_case_seed_and_need_random_input(tmp_path):
    ship = write_ship(tmp_path)
    cases = build_cases(ship, make_spec([parse_set("environment.waves.hs=1.0,2.0")], seeds=3))
    assert [(c.point, c.realisation, c.seed) for c in cases] == [
        (0, 0, 3),
        (0, 1, 4),
        (0, 2, 5),
        (1, 0, 3),
        (1, 1, 4),
        (1, 2, 5),
    ]
    assert len({c.hash for c in cases}) == 6
    with pytest.raises(SloshInputError, match="no random input"):
        build_cases(write_tank(tmp_path), make_spec([], seeds=2))


def test_the_hash_is_that_of_the_resolved_case(tmp_path):
    """Equal resolved cases have one name whatever the file says (an omitted default, 1 or
    1.0); any resolved value changes it."""
    a = write_tank(tmp_path, name="a.yaml")
    text = a.read_text().replace("    fill: 0.5\n", "").replace("dt: 0.02", "dt: 0.020")
    b = tmp_path / "b.yaml"
    b.write_text("# the same case, written otherwise\n" + text)
    ca = build_cases(a, make_spec([]))[0]
    cb = build_cases(b, make_spec([]))[0]
    assert ca.case.tanks[0].fill == cb.case.tanks[0].fill == 0.5
    assert ca.hash == cb.hash == case_hash(cb.case)
    cc = build_cases(a, make_spec([parse_set("tanks.0.fill=0.5000001")]))[0]
    assert cc.hash != ca.hash and len(cc.hash) == 16


def test_sweep_file(tmp_path):
    write_tank(tmp_path)
    p = tmp_path / "sweep.yaml"
    p.write_text(
        "case: case.yaml\nmode: zip\nseeds: 1\naxes:\n"
        "  tanks.0.fill: {start: 0.3, stop: 0.5, step: 0.2}\n"
        "  tanks.0.motion.period:\n    values: [1.2, 1.6]\n    labels: [short, long]\n"
    )
    sf = load_sweep_file(p)
    assert sf["case"] == tmp_path / "case.yaml" and sf["mode"] == "zip"
    assert [a.values for a in sf["axes"]] == [(0.3, 0.5), (1.2, 1.6)]
    assert sf["axes"][1].labels == ("short", "long")
    cases = build_cases(sf["case"], make_spec(sf["axes"], sf["mode"]))
    assert [c.labels["tanks.0.motion.period"] for c in cases] == ["short", "long"]
    p.write_text("axes:\n  tanks.0.fill: {start: 0.3, stop: 0.5}\n")
    with pytest.raises(SloshInputError, match="missing step"):
        load_sweep_file(p)
    p.write_text("axes: {tanks.0.fill: [0.3]}\nworkers: 3\n")
    with pytest.raises(SloshInputError, match="unknown key.*'workers'"):
        load_sweep_file(p)
