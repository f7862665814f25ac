"""A result's quantities declared once as data, and its serializations generated from them.

A result class lists what it exports as :class:`Quantity` rows (name, units, long name,
dims, how to get the value), either in a class-level table (for derived values) or on its
dataclass fields with :func:`quantity`. The generic functions build from that one
declaration:

* :func:`to_dataset`: an ``xarray.Dataset`` whose variables carry ``units`` and
  ``long_name`` (CF); flag variables (``flags=`` an enum) carry ``flag_values`` and
  ``flag_meanings`` and, per CF, no ``units`` unless the declaration gives them;
* :func:`to_json`: a JSON-ready ``dict`` (name -> number, list or str);
* :func:`repr_lines`: aligned ``label = value units`` lines of a summary.

Classes whose outputs are structured differently (nested JSON, summary statistics) keep
that structure; these functions serve the common part. Imports only numpy (and xarray,
inside :func:`to_dataset`): the lowest layer of gyrodyn.
"""

from __future__ import annotations

import dataclasses
import enum
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = [
    "Quantity",
    "attributes",
    "quantities_of",
    "quantity",
    "repr_lines",
    "to_dataset",
    "to_json",
    "variables",
]

#: The key of a :class:`Quantity` in a dataclass field's ``metadata``.
METADATA_KEY = "gyrodyn.quantity"


@dataclass(frozen=True)
class Quantity:
    """One exported quantity of a result: its name, units, meaning, dims and value.

    Attributes
    ----------
    name : str
        Variable name in the dataset, key in the JSON dict.
    units : str or None
        UDUNITS string (``"1"`` for a dimensionless number); ``None`` writes no ``units``
        attribute (CF flag variables).
    long_name : str
        CF ``long_name``: what the number is, with its source equation.
    dims : tuple of str and Ellipsis
        Dimension names of the variable; ``...`` stands for the caller's batch dims
        (``(..., "multiplier")``); ``()`` is a scalar.
    getter : callable or None
        ``getter(obj)`` gives the value; ``None`` reads ``obj.<name>`` (or ``obj[name]`` of
        a mapping).
    flags : enum type or None
        For a variable of codes (indices into the enum): adds CF ``flag_values``
        ``[0, 1, ...]`` and ``flag_meanings`` (the members' names).
    label : str or None
        Text of its line in :func:`repr_lines`; ``None`` leaves it out of the repr.
    fmt : str
        Format spec of the value in :func:`repr_lines`.
    """

    name: str
    units: str | None
    long_name: str
    dims: tuple = ()
    getter: Callable[[Any], Any] | None = None
    flags: type[enum.Enum] | None = None
    label: str | None = None
    fmt: str = ".6g"

    def value(self, obj: Any) -> Any:
        """The value of this quantity in ``obj``.

        Parameters
        ----------
        obj : object or mapping
            The result (or a dict of its numbers).

        Returns
        -------
        object
            ``getter(obj)``, else the attribute (or key) ``name`` of ``obj``.
        """
        if self.getter is not None:
            return self.getter(obj)
        if isinstance(obj, Mapping):
            return obj[self.name]
        return getattr(obj, self.name)

    def dims_for(self, batch_dims: Sequence[str] = ()) -> tuple[str, ...]:
        """The variable's dims with ``...`` replaced by ``batch_dims``.

        Parameters
        ----------
        batch_dims : sequence of str
            Names of the batch axes of the result.

        Returns
        -------
        tuple of str
        """
        out: list[str] = []
        for d in self.dims:
            out.extend(batch_dims if d is Ellipsis else (d,))
        return tuple(out)


def quantity(
    units: str | None,
    long_name: str,
    *,
    dims: tuple = (),
    flags: type[enum.Enum] | None = None,
    label: str | None = None,
    fmt: str = ".6g",
    name: str | None = None,
    **field_kwargs: Any,
) -> Any:
    """A dataclass field that declares an exported quantity (see :func:`quantities_of`).

    Parameters
    ----------
    units, long_name, dims, flags, label, fmt
        As in :class:`Quantity`.
    name : str, optional
        Exported name; the field's name if omitted.
    **field_kwargs
        Passed on to :func:`dataclasses.field` (``default=`` etc.).

    Returns
    -------
    dataclasses.Field
        With the :class:`Quantity` (its name filled in later) in its ``metadata``.
    """
    q = Quantity(name or "", units, long_name, dims, None, flags, label, fmt)
    metadata = {**field_kwargs.pop("metadata", {}), METADATA_KEY: q}
    return dataclasses.field(metadata=metadata, **field_kwargs)


def quantities_of(cls: type) -> tuple[Quantity, ...]:
    """The quantities declared on the fields of a dataclass with :func:`quantity`.

    Parameters
    ----------
    cls : type
        A dataclass (or an instance of one).

    Returns
    -------
    tuple of Quantity
        In field order; each reads its field, and one declared without ``name`` takes the
        field's name.
    """
    out = []
    for f in dataclasses.fields(cls):
        q = f.metadata.get(METADATA_KEY)
        if q is None:
            continue
        getter = q.getter or (lambda obj, a=f.name: getattr(obj, a))
        out.append(dataclasses.replace(q, name=q.name or f.name, getter=getter))
    return tuple(out)


def attributes(q: Quantity) -> dict[str, Any]:
    """The CF attributes of a quantity's variable.

    Parameters
    ----------
    q : Quantity

    Returns
    -------
    dict
        ``units`` (unless ``None``), ``long_name``, and for a flag variable
        ``flag_values`` and ``flag_meanings``, in this order.
    """
    attrs: dict[str, Any] = {} if q.units is None else {"units": q.units}
    attrs["long_name"] = q.long_name
    if q.flags is not None:
        members = list(q.flags)
        attrs["flag_values"] = list(range(len(members)))
        attrs["flag_meanings"] = " ".join(m.name for m in members)
    return attrs


def variables(
    obj: Any, quantities: Iterable[Quantity], *, batch_dims: Sequence[str] = ()
) -> dict[str, tuple[tuple[str, ...], Any, dict[str, Any]]]:
    """``{name: (dims, values, attrs)}`` of the quantities, the input of ``xarray.Dataset``.

    Parameters
    ----------
    obj : object or mapping
        The result the values are read from.
    quantities : iterable of Quantity
    batch_dims : sequence of str
        Replace ``...`` in the quantities' dims.

    Returns
    -------
    dict
        In the order of ``quantities``.
    """
    return {q.name: (q.dims_for(batch_dims), q.value(obj), attributes(q)) for q in quantities}


def to_dataset(
    obj: Any,
    quantities: Iterable[Quantity],
    *,
    batch_dims: Sequence[str] = (),
    coords: Iterable[Quantity] = (),
    attrs: Mapping[str, Any] | None = None,
):
    """An ``xarray.Dataset`` of the quantities of ``obj``, each with its CF attributes.

    Parameters
    ----------
    obj : object or mapping
    quantities : iterable of Quantity
        The data variables, in order.
    batch_dims : sequence of str
        Replace ``...`` in the dims.
    coords : iterable of Quantity
        Coordinate variables (same declaration).
    attrs : mapping, optional
        Global attributes of the dataset.

    Returns
    -------
    xarray.Dataset
    """
    import xarray as xr

    return xr.Dataset(
        variables(obj, quantities, batch_dims=batch_dims),
        coords=variables(obj, coords, batch_dims=batch_dims) or None,
        attrs=dict(attrs) if attrs is not None else None,
    )


def _jsonable(value: Any) -> Any:
    """Numbers, arrays and enums as JSON types: complex as ``[re, im]``, arrays as lists."""
    if isinstance(value, enum.Enum):
        return value.name
    if isinstance(value, (str, bool, type(None))):
        return value
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    a = np.asarray(value)
    if a.ndim:
        return [_jsonable(v) for v in a]
    item = a.item()
    if isinstance(item, complex):
        return [float(item.real), float(item.imag)]
    if isinstance(item, (bool, np.bool_)):
        return bool(item)
    if isinstance(item, int):
        return int(item)
    if isinstance(item, float):
        return float(item)
    return item


def to_json(obj: Any, quantities: Iterable[Quantity]) -> dict[str, Any]:
    """The quantities of ``obj`` as a JSON-ready ``dict``.

    Parameters
    ----------
    obj : object or mapping
    quantities : iterable of Quantity

    Returns
    -------
    dict
        ``{name: value}`` in the order of ``quantities``: arrays as (nested) lists,
        complex numbers as ``[re, im]``, enum members by name, NumPy scalars as Python
        numbers.
    """
    return {q.name: _jsonable(q.value(obj)) for q in quantities}


def repr_lines(
    obj: Any,
    quantities: Iterable[Quantity],
    *,
    width: int = 0,
    sep: str = ": ",
    indent: str = "  ",
) -> list[str]:
    """Summary lines ``label = value units`` of the quantities that have a ``label``.

    Parameters
    ----------
    obj : object or mapping
    quantities : iterable of Quantity
        Those with ``label=None`` are skipped.
    width : int
        Labels are left-justified to this width (aligned ``=``).
    sep : str
        Between label and value.
    indent : str
        Before each line.

    Returns
    -------
    list of str
        ``f"{indent}{label:<width}{sep}{value:fmt} {units}"``, the units left out where
        ``None`` or ``"1"``.
    """
    lines = []
    for q in quantities:
        if q.label is None:
            continue
        unit = "" if q.units in (None, "1") else f" {q.units}"
        lines.append(f"{indent}{q.label:<{width}}{sep}{q.value(obj):{q.fmt}}{unit}")
    return lines
