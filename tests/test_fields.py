"""gyrodyn.fields: quantities declared once, and the dataset, JSON and repr lines from them."""

from __future__ import annotations

import enum
import json
from dataclasses import dataclass

import numpy as np
import xarray as xr

from gyrodyn.fields import (
    Quantity,
    attributes,
    quantities_of,
    quantity,
    repr_lines,
    to_dataset,
    to_json,
    variables,
)


class Code(enum.Enum):
    GOOD = "fine"
    BAD = "not fine"


# quantity() returns a dataclasses.Field, which ruff cannot see (RUF009)
@dataclass(frozen=True)
class Result:
    speed_m_s: np.ndarray = quantity("m/s", "ship speed", dims=(...,), name="speed")
    code: np.ndarray = quantity(None, "outcome", dims=(...,), flags=Code)
    rho: np.ndarray = quantity("1", "multipliers", dims=(..., "k"))
    note: str = "not exported"


RESULT = Result(np.array([1.0, 2.0]), np.array([0, 1], dtype=np.int8), np.array([[1j, 2], [3, 4]]))


def test_fields_declare_quantities_in_field_order():
    qs = quantities_of(Result)
    assert [q.name for q in qs] == ["speed", "code", "rho"]
    assert qs[0].value(RESULT) is RESULT.speed_m_s
    assert qs[2].dims_for(("point",)) == ("point", "k")


def test_cf_attributes_and_flags():
    speed, code, _ = quantities_of(Result)
    assert attributes(speed) == {"units": "m/s", "long_name": "ship speed"}
    # a flag variable: flag_values and flag_meanings, and per CF no units unless declared
    assert attributes(code) == {
        "long_name": "outcome",
        "flag_values": [0, 1],
        "flag_meanings": "GOOD BAD",
    }
    with_units = Quantity("c", "1", "outcome", flags=Code)
    assert list(attributes(with_units)) == ["units", "long_name", "flag_values", "flag_meanings"]


def test_dataset_from_the_declaration():
    qs = quantities_of(Result)
    coords = (Quantity("k", "1", "index", ("k",), lambda r: np.arange(2)),)
    ds = to_dataset(RESULT, qs, batch_dims=("point",), coords=coords, attrs={"source": "test"})
    assert list(ds.data_vars) == ["speed", "code", "rho"]
    assert ds["rho"].dims == ("point", "k") and ds["speed"].attrs["units"] == "m/s"
    assert "units" not in ds["code"].attrs and ds["code"].attrs["flag_meanings"] == "GOOD BAD"
    assert ds["k"].attrs == {"units": "1", "long_name": "index"} and ds.attrs == {"source": "test"}
    # variables() is the same content, for adding to an existing dataset
    other = xr.Dataset(variables(RESULT, qs, batch_dims=("point",)))
    xr.testing.assert_identical(other.assign_attrs(source="test"), ds.drop_vars("k"))


def test_json_and_mapping_getters():
    qs = quantities_of(Result)
    d = to_json(RESULT, qs)
    assert list(d) == ["speed", "code", "rho"]
    assert d == {"speed": [1.0, 2.0], "code": [0, 1], "rho": [[[0.0, 1.0], [2.0, 0.0]], [[3.0, 0.0], [4.0, 0.0]]]}  # fmt: skip
    assert type(d["code"][0]) is int
    json.dumps(d)  # JSON-ready
    row = Quantity("x", "s", "a number")  # no getter: the key of a mapping
    assert to_json({"x": np.float64(2.5)}, [row]) == {"x": 2.5}
    assert to_json({"x": Code.BAD, "y": True}, [row, Quantity("y", None, "y")]) == {"x": "BAD", "y": True}  # fmt: skip


def test_repr_lines():
    qs = (
        Quantity("a", "rad/s", "drift", label="drift", fmt=".3f"),
        Quantity("b", "1", "ratio", label="ratio"),
        Quantity("c", "s", "not in the repr"),
    )
    lines = repr_lines({"a": 0.5, "b": 2.0, "c": 1.0}, qs, width=6, sep=" = ")
    assert lines == ["  drift  = 0.500 rad/s", "  ratio  = 2"]
