"""Tests of the voyage scenario files (gyrodyn.scenarios.file).

Expected velocities are written out by hand from the navigational convention
``v_N = v cos(course)``, ``v_E = v sin(course)`` (course from North towards East, decreasing in
a turn to port), independently of the implementation.
"""

from __future__ import annotations

import math
import pickle
from pathlib import Path

import pytest

from gyrodyn.errors import InputError
from gyrodyn.scenarios import Scenario, ScenarioError, load_scenario, parse_scenario

KN = 1852.0 / 3600.0  # m/s
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
TOL = 1e-9  # m/s and m/s^2: closed forms, a few trig evaluations

START = """
[start]
latitude = "80 deg"
speed = "20 kn"
course = "0 deg"
"""


def scenario(legs: str, start: str = START, extra: str = "") -> Scenario:
    return parse_scenario(start + legs + extra)


def errors(text: str) -> ScenarioError:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text)
    return info.value


def assert_velocity(maneuver, t, speed_m_s, course_deg):
    v_n, v_e = maneuver.velocity(t)
    c = math.radians(course_deg)
    assert float(v_n) == pytest.approx(speed_m_s * math.cos(c), abs=TOL)
    assert float(v_e) == pytest.approx(speed_m_s * math.sin(c), abs=TOL)


# Leg kinds --------------------------------------------------------------------------------------
def test_straight_leg_holds_course_and_speed(tmp_path):
    path = tmp_path / "straight.toml"
    path.write_text(
        START.replace('"0 deg"', '"90 deg"') + '[[legs]]\nkind = "straight"\nduration = "30 min"\n'
    )
    s = load_scenario(path)
    assert s.source == str(path)
    assert s.name == "straight"  # the file's stem when the file gives no name
    assert s.duration_s == pytest.approx(1800.0)
    assert s.legs_summary == ("straight for 1800 s",)
    for t in (0.0, 900.0, 1800.0, 2500.0):
        assert_velocity(s.maneuver, t, 20 * KN, 90.0)
        a_n, a_e = s.maneuver.acceleration(t)
        assert float(a_n) == pytest.approx(0.0, abs=TOL)
        assert float(a_e) == pytest.approx(0.0, abs=TOL)


@pytest.mark.parametrize(("direction", "sign"), [("port", -1.0), ("starboard", 1.0)])
def test_circulation_leg(direction, sign):
    s = scenario(f'[[legs]]\nkind = "circulation"\nperiod = "4 min"\ndirection = "{direction}"\n')
    v = 20 * KN
    omega = 2 * math.pi / 240.0
    assert s.duration_s == pytest.approx(240.0)
    assert_velocity(s.maneuver, 60.0, v, sign * 90.0)  # a quarter circle
    assert_velocity(s.maneuver, 120.0, v, 180.0)
    assert_velocity(s.maneuver, 240.0, v, 0.0)  # back on the initial course
    # at t = 0 on course North: dv_E/dt = v * d(course)/dt
    a_n, a_e = s.maneuver.acceleration(0.0)
    assert float(a_n) == pytest.approx(0.0, abs=TOL)
    assert float(a_e) == pytest.approx(sign * v * omega, abs=TOL)
    assert s.legs_summary == (f"circulation to {direction}, period 240 s, 1 circle in 240 s",)


def test_fractional_circulation_then_holds_course():
    s = scenario(
        '[[legs]]\nkind = "circulation"\nperiod = "4 min"\ndirection = "port"\ncount = 0.5\n'
    )
    assert s.maneuver.duration_s == pytest.approx(120.0)
    assert_velocity(s.maneuver, 120.0, 20 * KN, 180.0)
    assert_velocity(s.maneuver, 500.0, 20 * KN, 180.0)  # holds course after the last leg
    a_n, a_e = s.maneuver.acceleration(500.0)
    assert float(a_n) == pytest.approx(0.0, abs=TOL)
    assert float(a_e) == pytest.approx(0.0, abs=TOL)


@pytest.mark.parametrize(
    ("to_course", "direction", "angle_deg"),
    [
        ("180 deg", "starboard", 180.0),
        ("180 deg", "port", -180.0),
        ("180 deg", None, 180.0),  # an exact half-turn goes to starboard
        ("270 deg", "shortest", -90.0),
        ("270 deg", "starboard", 270.0),
        ("-90 deg", "port", -90.0),
        ("30 deg", "port", -330.0),
    ],
)
def test_turn_to_course(to_course, direction, angle_deg):
    leg = f'[[legs]]\nkind = "turn"\nto_course = "{to_course}"\nrate = "1 deg/s"\n'
    if direction is not None:
        leg += f'direction = "{direction}"\n'
    s = scenario(leg)
    duration = abs(angle_deg)  # at 1 deg/s
    assert s.duration_s == pytest.approx(duration)
    assert_velocity(s.maneuver, duration / 2, 20 * KN, angle_deg / 2)
    assert_velocity(s.maneuver, duration, 20 * KN, float(to_course.split()[0]))
    assert_velocity(s.maneuver, duration + 100.0, 20 * KN, float(to_course.split()[0]))
    a_n, a_e = s.maneuver.acceleration(0.0)
    assert float(a_n) == pytest.approx(0.0, abs=TOL)
    assert float(a_e) == pytest.approx(20 * KN * math.copysign(math.radians(1.0), angle_deg))
    side = "port" if angle_deg < 0 else "starboard"
    assert s.legs_summary[0].startswith(f"turn to {side} by {abs(angle_deg):g} deg to course")


def test_turn_by_angle_with_duration():
    s = scenario('[[legs]]\nkind = "turn"\nby_angle = "-90 deg"\nduration = "3 min"\n')
    assert s.duration_s == pytest.approx(180.0)
    assert_velocity(s.maneuver, 90.0, 20 * KN, -45.0)
    assert_velocity(s.maneuver, 180.0, 20 * KN, -90.0)
    a_n, a_e = s.maneuver.acceleration(0.0)  # rate -0.5 deg/s
    assert float(a_n) == pytest.approx(0.0, abs=TOL)
    assert float(a_e) == pytest.approx(-20 * KN * math.radians(0.5))
    assert s.legs_summary == ("turn to port by 90 deg in 180 s",)


def test_to_course_is_measured_from_the_course_at_the_start_of_the_leg():
    legs = (
        '[[legs]]\nkind = "turn"\nby_angle = "-90 deg"\nrate = "1 deg/s"\n'
        '[[legs]]\nkind = "turn"\nto_course = "0 deg"\nrate = "1 deg/s"\n'
    )
    s = scenario(legs)  # on course 270 after the first leg: the shortest turn to 0 is +90
    assert s.duration_s == pytest.approx(180.0)
    assert_velocity(s.maneuver, 135.0, 20 * KN, -45.0)
    assert_velocity(s.maneuver, 180.0, 20 * KN, 0.0)


def test_speed_leg_to_speed_with_acceleration():
    s = scenario('[[legs]]\nkind = "speed"\nto_speed = "10 kn"\nacceleration = "0.05 m/s^2"\n')
    duration = 10 * KN / 0.05
    assert s.duration_s == pytest.approx(duration)
    assert_velocity(s.maneuver, duration / 2, 15 * KN, 0.0)
    assert_velocity(s.maneuver, duration, 10 * KN, 0.0)
    a_n, a_e = s.maneuver.acceleration(duration / 2)
    assert float(a_n) == pytest.approx(-0.05)
    assert float(a_e) == pytest.approx(0.0, abs=TOL)
    assert s.legs_summary == (f"speed change by -10 kn to 10 kn in {duration:.6g} s",)


def test_speed_leg_by_with_duration_on_an_easterly_course():
    start = START.replace('"0 deg"', '"90 deg"')
    s = scenario('[[legs]]\nkind = "speed"\nby = "+5 kn"\nduration = "2 min"\n', start=start)
    assert s.duration_s == pytest.approx(120.0)
    assert_velocity(s.maneuver, 60.0, 22.5 * KN, 90.0)
    a_n, a_e = s.maneuver.acceleration(60.0)
    assert float(a_n) == pytest.approx(0.0, abs=TOL)
    assert float(a_e) == pytest.approx(5 * KN / 120.0)


def test_repeat_and_total_duration_options():
    s = scenario(
        '[[legs]]\nkind = "circulation"\nperiod = "4 min"\ndirection = "port"\n',
        extra='[options]\nrepeat = true\nduration = "1 h"\n',
    )
    assert s.maneuver.repeat
    assert s.duration_s == pytest.approx(3600.0)
    assert float(s.maneuver.period_s) == pytest.approx(240.0)
    assert_velocity(s.maneuver, 240.0 * 7 + 60.0, 20 * KN, -90.0)


def test_name_and_description():
    s = parse_scenario('name = "Run"\ndescription = "A run."\n' + START + "[[legs]]\n"
                       'kind = "straight"\nduration = "1 min"\n')  # fmt: skip
    assert (s.name, s.description, s.source) == ("Run", "A run.", "<string>")


# Errors -----------------------------------------------------------------------------------------
def test_three_errors_are_reported_at_once(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(
        """
[start]
latitude = "95 deg"
speed = "20 kn"
course = "0 deg"
[[legs]]
kind = "straight"
duration = "30 min"
[[legs]]
kind = "turn"
to_course = "90 deg"
rate = "-1 deg/s"
[[legs]]
kind = "circulation"
period = "4 m/s"
direction = "port"
"""
    )
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    err = info.value
    assert isinstance(err, InputError)
    assert err.parameter == str(path)
    assert len(err.problems) == 3
    for key, problem in zip(
        ("start.latitude", "legs[1].rate", "legs[2].period"), err.problems, strict=True
    ):
        assert problem.startswith(f"{path}: {key}: ")
        assert "allowed:" in problem
    assert "-90 deg < latitude < 90 deg" in err.problems[0]
    lines = str(err).splitlines()
    assert len(lines) == 4
    assert lines[0] == f"{path}: 3 problems in the scenario file (legs are counted from 0):"
    copy = pickle.loads(pickle.dumps(err))
    assert copy.problems == err.problems


@pytest.mark.parametrize(
    ("section", "key", "unit"),
    [
        ("start", "latitude", "deg"),
        ("start", "speed", "meter / second"),
        ("legs", "duration", "second"),
    ],
)
def test_bare_numbers_say_which_unit_is_expected(section, key, unit):
    text = START + '[[legs]]\nkind = "straight"\nduration = "1 min"\n'
    text = text.replace(f'{key} = "', f"{key} = 12 # ", 1)
    err = errors(text)
    path = f"legs[0].{key}" if section == "legs" else f"start.{key}"
    (problem,) = err.problems
    assert f"{path}: the number 12 has no unit" in problem
    assert unit in problem


@pytest.mark.parametrize(
    ("leg", "path", "unit"),
    [
        ('kind = "turn"\nby_angle = "10 deg"\nrate = 1', "legs[0].rate", "radian / second"),
        ('kind = "turn"\nby_angle = "10"\nrate = "1 deg/s"', "legs[0].by_angle", "deg"),
        ('kind = "speed"\nby = "1 kn"\nacceleration = 0.1', "legs[0].acceleration", "meter"),
    ],
)
def test_bare_numbers_in_rates_and_angles(leg, path, unit):
    (problem,) = errors(START + "[[legs]]\n" + leg + "\n").problems
    assert f"{path}: " in problem
    assert "no unit" in problem
    assert unit in problem


def test_turn_rate_needs_an_angle_in_its_unit():
    (problem,) = errors(
        START + '[[legs]]\nkind = "turn"\nby_angle = "10 deg"\nrate = "0.01 Hz"\n'
    ).problems
    assert "legs[0].rate: '0.01 Hz' has no angle in its unit" in problem


@pytest.mark.parametrize(
    ("text", "path", "suggestion"),
    [
        ("nme = 'x'\n" + START, "nme", "name"),
        (START.replace("latitude", "latitute"), "start.latitute", "latitude"),
        (START + "[options]\nrepet = true\n", "options.repet", "repeat"),
    ],
)
def test_unknown_keys_suggest_the_closest(text, path, suggestion):
    text += '[[legs]]\nkind = "straight"\nduration = "1 min"\n'
    err = errors(text)
    hits = [p for p in err.problems if f": {path}: unknown key" in p]
    assert len(hits) == 1
    assert f"Did you mean {suggestion!r}?" in hits[0]


def test_unknown_key_in_a_leg_and_unknown_kind():
    err = errors(
        START + '[[legs]]\nkind = "circulation"\nperod = "4 min"\ndirection = "port"\n'
        '[[legs]]\nkind = "circulaton"\n'
    )
    assert any(
        "legs[0].perod: unknown key for a 'circulation' leg" in p and "'period'" in p
        for p in err.problems
    )
    assert any("legs[0].period: missing" in p for p in err.problems)
    assert any("legs[1].kind: unknown kind" in p and "'circulation'" in p for p in err.problems)
    # a key of another kind of leg is unknown here too
    err = errors(START + '[[legs]]\nkind = "straight"\nduration = "1 min"\nrate = "1 deg/s"\n')
    assert "legs[0].rate: unknown key for a 'straight' leg" in err.problems[0]


def test_toml_syntax_error_gives_the_line():
    err = errors(START + '[[legs]]\nkind = "straight"\nduration = 30 min\n')
    (problem,) = err.problems
    assert "TOML syntax" in problem
    assert "line 8" in problem
    assert 'duration = "30 min"' in problem  # the hint about quoting quantities


@pytest.mark.parametrize(
    ("leg", "path", "words"),
    [
        ('kind = "straight"\nduration = "0 s"', "legs[0].duration", "> 0"),
        ('kind = "straight"', "legs[0].duration", "missing"),
        ('kind = "circulation"\nperiod = "-4 min"\ndirection = "port"', "legs[0].period", "> 0"),
        ('kind = "circulation"\nperiod = "4 min"\ndirection = "port"\ncount = -1', "count", ""),
        ('kind = "circulation"\nperiod = "4 min"', "legs[0].direction", "missing"),
        ('kind = "turn"\nby_angle = "10 deg"\nrate = "0 deg/s"', "legs[0].rate", "> 0"),
        ('kind = "turn"\nby_angle = "1 deg"\nto_course = "9 deg"\nrate = "1 deg/s"', "", "both"),
        ('kind = "turn"\nrate = "1 deg/s"', "legs[0]:", "neither 'to_course' nor 'by_angle'"),
        ('kind = "turn"\nby_angle = "10 deg"', "legs[0]:", "neither 'rate' nor 'duration'"),
        ('kind = "turn"\nto_course = "360 deg"\nrate = "1 deg/s"', "to_course", "already on"),
        ('kind = "turn"\nby_angle = "0 deg"\nrate = "1 deg/s"', "by_angle", "zero"),
        ('kind = "turn"\nby_angle = "9 deg"\nrate = "1 deg/s"\ndirection = "port"', "", "contr"),
        ('kind = "speed"\nto_speed = "-1 kn"\nduration = "1 min"', "legs[0].to_speed", ">= 0"),
        ('kind = "speed"\nto_speed = "20 kn"\nduration = "1 min"', "to_speed", "already"),
        ('kind = "speed"\nby = "-1 kn"\nacceleration = "1 m/s^2"\nduration = "1 s"', "", "both"),
        ('kind = "speed"\nby = "1 kn"\nacceleration = "-1 m/s^2"', "acceleration", "> 0"),
        ('kind = "speed"\nby = "-25 kn"\nduration = "1 min"', "legs[0].by", "speed falls to -5 kn"),
        ('kind = "turn"\nto_course = "9 deg"\nrate = "1 deg/s"\ndirection = "lft"', "dir", "'port"),
    ],
)
def test_bad_legs(leg, path, words):
    (problem,) = errors(START + "[[legs]]\n" + leg + "\n").problems
    assert path in problem
    assert words in problem


@pytest.mark.parametrize(
    ("text", "path", "words"),
    [
        (START.replace('"20 kn"', '"-3 kn"'), "start.speed", ">= 0"),
        (START.replace('"80 deg"', '"-90 deg"'), "start.latitude", "< 90 deg"),
        (START.replace('course = "0 deg"\n', ""), "start.course", "missing"),
        (START.replace('"20 kn"', '"20 m"'), "start.speed", "dimension"),
        ("", "start", "missing"),
        (START + "[options]\nrepeat = 'yes'\n", "options.repeat", "true or false"),
        (START + "[options]\nduration = '-1 h'\n", "options.duration", "> 0"),
    ],
)
def test_bad_start_and_options(text, path, words):
    (problem,) = errors(text + '[[legs]]\nkind = "straight"\nduration = "1 min"\n').problems
    assert f": {path}: " in problem
    assert words in problem


def test_empty_or_missing_legs():
    (problem,) = errors(START).problems
    assert ": legs: missing" in problem
    (problem,) = errors("legs = []\n" + START).problems
    assert ": legs: the list of legs is empty" in problem
    (problem,) = errors(START + '[legs]\nkind = "straight"\nduration = "1 min"\n').problems
    assert "Write [[legs]], not [legs]" in problem


def test_repeat_must_close():
    err = errors(
        START + '[[legs]]\nkind = "turn"\nby_angle = "90 deg"\nrate = "1 deg/s"\n'
        "[options]\nrepeat = true\n"
    )
    (problem,) = err.problems
    assert ": options.repeat: the legs end at 20 kn on course 90 deg" in problem


def test_load_missing_file(tmp_path):
    path = tmp_path / "nowhere.toml"
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert info.value.problems[0].startswith(f"{path}: cannot read the file")


# Example files ----------------------------------------------------------------------------------
def test_example_koshlyakov1959_circulation():
    s = load_scenario(EXAMPLES / "koshlyakov1959_circulation.toml")
    m = s.maneuver
    assert m.repeat
    assert len(m.legs) == 1
    assert m.duration_s == pytest.approx(240.0)
    assert s.duration_s == pytest.approx(7200.0)
    assert float(m.latitude0_rad) == pytest.approx(math.radians(80.0))
    # Koshlyakov 1959, sect. 4: v_N = v cos(omega t), v_E = -v sin(omega t)
    v, omega = 30 * KN, 2 * math.pi / 240.0
    for t in (0.0, 37.0, 1000.0, 7199.0):
        v_n, v_e = m.velocity(t)
        assert float(v_n) == pytest.approx(v * math.cos(omega * t), abs=1e-8)
        assert float(v_e) == pytest.approx(-v * math.sin(omega * t), abs=1e-8)


def test_example_north_south_80deg_circulation():
    s = load_scenario(EXAMPLES / "north_south_80deg_circulation.toml")
    assert s.duration_s == pytest.approx(1800.0 + 240.0 + 180.0 + 1800.0)
    v = 20 * KN
    assert_velocity(s.maneuver, 900.0, v, 0.0)
    assert_velocity(s.maneuver, 1800.0 + 60.0, v, -90.0)  # a quarter circle to port
    assert_velocity(s.maneuver, 2040.0 + 90.0, v, 90.0)  # half-way through the turn South
    assert_velocity(s.maneuver, 2220.0 + 900.0, v, 180.0)
    assert s.legs_summary[2] == "turn to starboard by 180 deg to course 180 deg in 180 s"


def test_example_zigzag():
    s = load_scenario(EXAMPLES / "zigzag.toml")
    assert s.duration_s == pytest.approx(4 * (40.0 + 300.0))
    assert len(s.legs_summary) == 8
    v = 15 * KN
    assert_velocity(s.maneuver, 40.0 + 150.0, v, 40.0)
    assert_velocity(s.maneuver, 340.0 + 40.0 + 150.0, v, 0.0)
    assert_velocity(s.maneuver, s.duration_s, v, 0.0)  # ends on the initial course
