"""A traced boundary set as JSON (display units) and as an xarray Dataset (NetCDF).

The Dataset holds every curve's points along one dimension ``point`` with the curve's index
``curve`` per point (ragged arrays, CF's contiguous form), so that it reads back with plain
NetCDF tools; per-curve variables lie along ``curve``, tongues along ``tongue``.
"""

from __future__ import annotations

import json

import numpy as np

__all__ = ["to_dict", "to_xarray"]


def _num(x) -> float | None:
    x = float(x)
    return x if np.isfinite(x) else None


def _tongue_widths(bset, tongue) -> list[dict]:
    P = bset.problem
    out = []
    for line, ta, tb in tongue.crossings:
        ln = bset.lines[line]
        ua, va = ln.points(np.array([ta]))
        ub, vb = ln.points(np.array([tb]))
        xa, ya = P.to_display(ua, va)
        xb, yb = P.to_display(ub, vb)
        if ln.varies == "v":
            out.append({"at": {P.x[0]: _num(xa[0])}, "from": _num(ya[0]), "to": _num(yb[0]),
                        "width": _num(abs(yb[0] - ya[0])), "along": P.y[0]})  # fmt: skip
        else:
            out.append({"at": {P.y[0]: _num(ya[0])}, "from": _num(xa[0]), "to": _num(xb[0]),
                        "width": _num(abs(xb[0] - xa[0])), "along": P.x[0]})  # fmt: skip
    return out


def to_dict(bset) -> dict:
    """``curves``, ``tongues``, ``regions`` (one interior point each, with its validated
    verdict under certification), ``resonances``, ``touches``, ``tips``, ``crossings``,
    ``timings`` and the plane, in the parameters' display units."""
    P = bset.problem
    xname, yname = P.x[0], P.y[0]
    curves = []
    for i, c in enumerate(bset.curves):
        x, y = P.to_display(c.u, c.v)
        entry = {
            "index": i,
            "kind": c.kind.label,
            "meaning": c.kind.value,
            "points": [[_num(a), _num(b)] for a, b in zip(x, y, strict=True)],
            "stability_boundary": [bool(f) for f in c.stability],
            "traced": [bool(np.isfinite(a)) for a in c.accuracy],
            "ends": [e.name.lower() for e in c.ends],
            "closed": bool(c.closed),
            "position_error": None
            if c.accuracy is None
            else {
                xname: _num(
                    np.nanmax(c.accuracy)
                    * abs(P.x_parameter.to_display(P.x[2]) - P.x_parameter.to_display(P.x[1]))
                ),
                yname: _num(
                    np.nanmax(c.accuracy)
                    * abs(P.y_parameter.to_display(P.y[2]) - P.y_parameter.to_display(P.y[1]))
                ),
            },
            "certified": None if c.certified is None else bool(np.all(c.certified)),
            "certified_points": None if c.certified is None else int(np.sum(c.certified)),
            "widest_enclosure": None,
        }
        if c.enclosure is not None and c.certified is not None and np.any(c.certified):
            e = c.enclosure[c.certified]
            xs = P.x_parameter.to_display(e[:, 1]) - P.x_parameter.to_display(e[:, 0])
            ys = P.y_parameter.to_display(e[:, 3]) - P.y_parameter.to_display(e[:, 2])
            entry["widest_enclosure"] = {xname: _num(np.max(np.abs(xs))),
                                         yname: _num(np.max(np.abs(ys)))}  # fmt: skip
        curves.append(entry)
    tongues = []
    for tg in bset.tongues:
        item = {"label": tg.label, "curves": tg.curves,
                "kinds": sorted({bset.curves[c].kind.label for c in tg.curves}),
                "tip": None, "widths": _tongue_widths(bset, tg)}  # fmt: skip
        if tg.resonance is not None:
            r = tg.resonance
            x, y = P.to_display(np.array([r.u]), np.array([r.v]))
            item["tip"] = {xname: _num(x[0]), yname: _num(y[0]), "order": r.order}
        tongues.append(item)
    resonances = []
    for r in bset.resonances:
        x, y = P.to_display(np.array([r.u]), np.array([r.v]))
        resonances.append({"label": r.label, "kind": r.kind.label, "order": r.order,
                           "edge": r.edge, xname: _num(x[0]), yname: _num(y[0])})  # fmt: skip
    touches = []
    for t in bset.touches:
        x, y = P.to_display(np.array([t.u]), np.array([t.v]))
        touches.append({"kind": P.kinds[t.kind].label, xname: _num(x[0]), yname: _num(y[0]),
                        "depth": _num(t.depth), "uncertainty": _num(t.uncertainty)})  # fmt: skip

    def pt(u, v):
        x, y = P.to_display(np.array([u]), np.array([v]))
        return {xname: _num(x[0]), yname: _num(y[0])}

    regions = []
    for rg in bset.regions:
        item = {"verdict": "unstable" if rg.unstable else "stable",
                "bounded_by": rg.bounded_by, "point": pt(rg.u, rg.v), "certificate": None}  # fmt: skip
        if rg.certificate is not None:
            c = rg.certificate
            confirms = (c.verdict.value == "disproved") if rg.unstable else (
                c.verdict.value == "proved")  # fmt: skip
            item["certificate"] = {"verdict": c.verdict.value, "property": c.property,
                                   "reason": c.reason, "confirms": confirms}  # fmt: skip
        regions.append(item)

    return {
        "plane": P.describe(),
        "structure": P.structure.describe(),
        "curves": curves,
        "tongues": tongues,
        "regions": regions,
        "resonances": resonances,
        "touches": touches,
        "tips": [{**pt(u, v), "curves": [i, j]} for u, v, i, j in bset.tips],
        "crossings": [{**pt(u, v), "curves": [i, j]} for u, v, i, j in bset.crossings],
        "timings": {k: round(v, 4) for k, v in bset.timings.items()},
    }


def to_xarray(bset):
    """The curves as a Dataset: ``x``, ``y`` (display units), ``curve_index`` (per point),
    ``stability_boundary`` and ``certified`` per point; ``kind`` per curve."""
    import xarray as xr

    P = bset.problem
    xs, ys, cid, stab, cert = [], [], [], [], []
    for i, c in enumerate(bset.curves):
        x, y = P.to_display(c.u, c.v)
        xs.append(x)
        ys.append(y)
        cid.append(np.full(c.size, i, dtype=np.int32))
        stab.append(np.asarray(c.stability, dtype=np.int8))
        cert.append(np.full(c.size, -1, np.int8) if c.certified is None
                    else np.asarray(c.certified, dtype=np.int8))  # fmt: skip

    def cat(parts, dtype):
        return np.concatenate(parts).astype(dtype) if parts else np.zeros(0, dtype)

    px, py = P.x_parameter, P.y_parameter
    ds = xr.Dataset(
        {
            "x": ("point", cat(xs, float), {"long_name": px.name, "units": px.unit}),
            "y": ("point", cat(ys, float), {"long_name": py.name, "units": py.unit}),
            "curve_index": ("point", cat(cid, np.int32), {"long_name": "curve index of the point"}),
            "stability_boundary": (
                "point",
                cat(stab, np.int8),
                {
                    "long_name": "1 where the point separates stable from "
                    "unstable, 0 where only the kind of "
                    "instability changes"
                },
            ),
            "certified": (
                "point",
                cat(cert, np.int8),
                {"long_name": "1 proved to hold a boundary zero, 0 not proved, -1 not attempted"},
            ),
            "kind": ("curve", np.array([c.kind.label for c in bset.curves], dtype=str)),
            "curve_size": ("curve", np.array([c.size for c in bset.curves], dtype=np.int32)),
        }
    )
    ds.attrs.update(
        {
            "title": f"stability boundaries: {P.model.title}",
            "x_name": px.name,
            "y_name": py.name,
            "x_unit": px.unit,
            "y_unit": py.unit,
            "summary": json.dumps(to_dict(bset) | {"curves": len(bset.curves)}),
            "Conventions": "CF-1.8",
        }
    )
    return ds
