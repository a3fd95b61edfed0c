"""The parameter schema: parsing, validation and conversion, as users meet them."""

from __future__ import annotations

import math

import pytest
from shaderplay.color import srgb_to_linear
from shaderplay.errors import ParamError
from shaderplay.params import Bool, Color, Enum, Float, Int, Schema, Vec

SCHEMA = Schema([
    Color("brick_color", (1.0, 0.3, 0.2)),
    Vec("brick_size", (0.3, 0.15), min=0.01, max=1.0),
    Float("shininess", 16.0, min=1.0, max=512.0, soft_max=128.0, log=True),
    Int("octaves", 4, min=1, max=10),
    Bool("antialias", True),
    Enum("kind", "value", ("value", "gradient", "simplex")),
], owner="effect 'test'")


@pytest.mark.parametrize("text,expected", [
    ("brick_size=0.3,0.15", (0.3, 0.15)),
    ("brick_size=0.2 0.1", (0.2, 0.1)),
    ("brick_color=#ff4d33", (1.0, 0x4d / 255, 0x33 / 255)),
    ("brick_color=1,0.3,0.2", (1.0, 0.3, 0.2)),
    ("shininess=64", 64.0),
    ("octaves=6", 6),
    ("antialias=off", False),
    ("antialias=1", True),
    ("kind=simplex", "simplex"),
])
def test_cli_syntax(text, expected):
    pid = text.split("=")[0]
    assert SCHEMA.parse_assignments([text])[pid] == pytest.approx(expected) \
        if not isinstance(expected, str | bool) else SCHEMA.parse_assignments([text])[pid] == expected


@pytest.mark.parametrize("text,needle", [
    ("nope=1", "has no parameter 'nope'; its parameters are: brick_color, brick_size"),
    ("brick_size", "not of the form ID=VALUE"),
    ("brick_size=2,2", "out of range; expected 2 numbers in [0.01, 1]"),
    ("brick_size=0.1", "has 1 components"),
    ("shininess=nan", "is not finite"),
    ("shininess=inf", "is not finite"),
    ("shininess=0.5", "out of range; expected a number in [1, 512]"),
    ("octaves=2.5", "is not an integer"),
    ("octaves=11", "out of range"),
    ("antialias=maybe", "is not a boolean"),
    ("kind=perlin", "expected one of value, gradient, simplex"),
    ("brick_color=#12345", "is not a colour"),
    ("brick_color=#11223344", "has an alpha component"),
    ("brick_color=red", "is not a colour"),
])
def test_bad_values_name_parameter_value_and_range(text, needle):
    with pytest.raises(ParamError) as e:
        SCHEMA.parse_assignments([text])
    assert needle in str(e.value)


def test_preset_values_are_validated_against_the_hard_range():
    assert SCHEMA.validate({"shininess": 300.0}) == {"shininess": 300.0}  # beyond soft max
    with pytest.raises(ParamError, match="shininess"):
        SCHEMA.validate({"shininess": 1000.0})
    with pytest.raises(ParamError, match="is not a number"):
        SCHEMA.validate({"octaves": "4"})
    with pytest.raises(ParamError, match="is not a number"):
        SCHEMA.validate({"shininess": True})


def test_format_parses_back():
    for p in SCHEMA:
        assert p.parse(p.format(p.default)) == p.default


def test_uniform_values_linearise_colours_and_index_enums():
    u = SCHEMA.uniforms(SCHEMA.defaults() | {"kind": "simplex", "antialias": False})
    assert u["u_brick_color"] == pytest.approx((1.0, srgb_to_linear(0.3), srgb_to_linear(0.2)))
    assert u["u_kind"] == 2 and u["u_antialias"] == 0 and u["u_brick_size"] == (0.3, 0.15)


def test_clamp_to_hard_range():
    assert SCHEMA["shininess"].clamp(9999.0) == 512.0
    assert SCHEMA["brick_size"].clamp((5.0, -1.0)) == (1.0, 0.01)
    assert SCHEMA["octaves"].clamp(0) == 1


def test_soft_range_defaults_to_hard_range():
    p = SCHEMA["brick_size"]
    assert (p.soft_min, p.soft_max) == (0.01, 1.0)
    assert SCHEMA["shininess"].soft_max == 128.0


def test_declaration_errors_are_programming_errors():
    with pytest.raises(ParamError):
        Float("x", 5.0, min=0.0, max=1.0)          # default out of its own range
    with pytest.raises(ValueError):
        Float("BadName", 0.5)
    with pytest.raises(ValueError):
        Float("x", 0.5, min=0.0, max=1.0, log=True)  # log needs min > 0
    with pytest.raises(ValueError):
        Schema([Float("x", 0.5), Float("x", 0.2)])


def test_diff_from_defaults():
    vals = SCHEMA.defaults() | {"octaves": 7}
    assert SCHEMA.diff_from_defaults(vals) == {"octaves": 7}


def test_check_program_warns_about_missing_and_mistyped_uniforms():
    active = {"u_brick_color": "vec3", "u_brick_size": "vec3", "u_shininess": "float",
              "u_octaves": "int", "u_antialias": "int"}
    warnings = SCHEMA.check_program(active)
    assert any("'brick_size' is vec2 but uniform 'u_brick_size' is vec3" in w for w in warnings)
    assert any("'kind' has no active uniform 'u_kind'" in w for w in warnings)
    assert len(warnings) == 2


def test_schema_json_round_trip_has_every_field():
    j = SCHEMA.to_json()
    assert [d["id"] for d in j] == list(SCHEMA.params)
    assert j[2]["log"] is True and j[5]["choices"] == ["value", "gradient", "simplex"]
    assert not math.isnan(j[2]["soft_max"])


def test_a_range_upside_down_is_named_as_such():
    """QA: min > max was reported as 'default 0.5 is out of range ... in [1, 0]', and
    soft_min > soft_max was accepted (a slider that drags backwards)."""
    import pytest
    from shaderplay.params import Float

    with pytest.raises(ValueError, match=r"'w': min 1 is above max 0"):
        Float("w", 0.5, min=1, max=0)
    with pytest.raises(ValueError, match=r"'w': soft_min 0.8 is above soft_max 0.2"):
        Float("w", 0.5, min=0, max=1, soft_min=0.8, soft_max=0.2)
