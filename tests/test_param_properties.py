"""Property tests of the parameter parser and the CLI's value syntax: every value of every
built-in effect's parameters formats to CLI text that parses back to the same value, and any
text at all is either a valid value or one ParamError naming the parameter."""

from __future__ import annotations

import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shaderplay.errors import ParamError, UserError
from shaderplay.params import Schema
from shaderplay.registry import discover

SETTINGS = settings(max_examples=200, deadline=None, database=None,
                    suppress_health_check=[HealthCheck.too_slow])
EFFECTS = {n: c for n, c in discover(entry_points=False).load_all().items()
           if not isinstance(c, str)}
PARAMS = [(n, p) for n in sorted(EFFECTS) for p in EFFECTS[n].params]
PARAM = st.sampled_from(PARAMS)


def values_of(p):
    """A strategy for valid values of ``p`` (inside its hard range)."""
    if p.type in ("enum", "texture"):
        return st.sampled_from(list(p.choices))
    if p.type == "bool":
        return st.booleans()
    lo = -1e6 if p.min is None else p.min
    hi = 1e6 if p.max is None else p.max
    if p.type == "int":
        one = st.integers(int(math.ceil(lo)), int(math.floor(hi)))
    else:
        one = st.floats(lo, hi, allow_nan=False, allow_infinity=False)
    return st.tuples(*[one] * p.components) if p.is_vector else one


@SETTINGS
@given(data=st.data())
def test_format_then_parse_is_the_identity(data):
    """(It found that format() rounded to 6 digits: 1.390625 came back as 1.39062.)"""
    _, p = data.draw(PARAM)
    v = p.validate(data.draw(values_of(p)))
    back = p.parse(p.format(v))
    assert back == v


TEXT = st.text(alphabet=st.sampled_from(list("0123456789.,-+e #xXabcdefinftyrueaoNn \t")),
               max_size=24) | st.text(max_size=12)


@SETTINGS
@given(param=PARAM, text=TEXT)
def test_any_text_is_a_value_or_one_param_error(param, text):
    _, p = param
    try:
        v = p.parse(text)
    except ParamError as e:
        assert f"'{p.id}'" in str(e)
        return
    assert p.validate(v) == v  # what parses is valid


@SETTINGS
@given(items=st.lists(st.text(max_size=30) | st.sampled_from(
    ["brick_size=0.3,0.15", "brick_color=#ff4d33", "=", "brick_pct", "nope=1",
     "brick_size= 0.2 0.1 ", "mortar_color=1,2"]), max_size=4))
def test_cli_assignments_are_values_or_one_user_error(items):
    schema = Schema(EFFECTS["brick"].params, owner="effect 'brick'")
    try:
        out = schema.parse_assignments(items)
    except UserError as e:
        assert "\n" not in str(e)
        return
    for k, v in out.items():
        assert schema[k].validate(v) == v


@SETTINGS
@given(x=st.floats(width=32, allow_nan=False))
def test_a_widgets_float32_is_kept_as_its_shortest_decimal(x):
    """What a slider hands back (a float32) becomes the shortest decimal of the same float32:
    the shader sees the identical value, and a preset reads 0.765, not 0.7649999856948853."""
    import struct

    from shaderplay.params import float32_tidy

    y = float32_tidy(x)
    assert struct.unpack("<f", struct.pack("<f", y))[0] == x or (x == 0 and y == 0)
    digits = f"{y:.9g}".lstrip("-").split("e")[0].replace(".", "").strip("0")
    assert len(digits) <= 9
    assert float32_tidy(0.7649999856948853) == 0.765 and float32_tidy(0.1) == 0.1
    assert float32_tidy(0.123456789) == 0.123456789  # not a float32: kept as it is
    for big in (3.4025001647762064e+38, 3.4028234663852886e+38):  # found by CI: 3.403e38 and
        assert float32_tidy(big) == big or struct.pack("<f", float32_tidy(big)) == \
            struct.pack("<f", big)  # 3.4028e38 round up past the largest float32
