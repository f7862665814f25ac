"""Plain-text tables for the terminal (rich renderables)."""

from __future__ import annotations

from rich.table import Table


def _fmt(value, limit: int = 160, digits: int = 7) -> str:
    """Short text for a table cell; long symbolic expressions are cut (JSON keeps them whole)."""
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return f"{value:.{digits}g}"
    text = " ".join(str(value).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


#: How a check's status shows in the terminal (a misprint is not a reproduced value).
_STATUS_MARKUP = {"ok": "[green]ok[/]", "misprint": "[yellow]misprint[/]", "failed": "[red]FAIL[/]"}


def reproduction_table(result: dict) -> Table:
    """Published vs computed, one row per check, for ``gyrodyn reproduce``."""
    table = Table(title=result.get("citation", result.get("paper", "")), show_lines=False)
    for col in ("check", "eq.", "published", "computed", "rel. diff", "ok"):
        table.add_column(col, overflow="fold")
    for ch in result["checks"]:
        rd = ch.get("rel_diff")
        table.add_row(
            ch["name"],
            ch["equation"],
            _fmt(ch["published"]),
            _fmt(ch["computed"]),
            "-" if rd is None else f"{rd:.1e}",
            _STATUS_MARKUP[ch.get("status") or ("ok" if ch["ok"] else "failed")],
        )
    return table


def floquet_table(result: dict) -> Table:
    """Key figures of one ``gyrodyn floquet two-rotor`` analysis: every input it used, the
    natural periods in minutes beside p^2 and nu^2, the verdict and its checks."""
    import math

    table = Table(title=f"{result['system']} - verdict: {result['verdict_message']}")
    table.add_column("quantity")
    table.add_column("value")
    units = {"latitude": "deg", "speed": "kn", "circulation-period": "min",
             "initial-course": "deg", "Pl": "gf cm", "s": "gf cm", "2B": "gf cm s"}  # fmt: skip
    rows = [(f"{k} ({units.get(k, '')})", v) for k, v in result.get("parameters", {}).items()]
    if not rows:
        rows = [("latitude (deg)", result["latitude_deg"])]
    rows.append(("form", result["form"]))
    p2, nu2, om = result["p2"], result["nu2"], result["omega"]
    rows += [
        ("p^2 (1/s^2); spring period 2 pi/p (min)", f"{_fmt(p2)}; {_fmt(_period_min(p2))}"),
        ("nu^2 (1/s^2); Schuler period 2 pi/nu (min)", f"{_fmt(nu2)}; {_fmt(_period_min(nu2))}"),
        ("Omega0^2 (1/s^2)", result["Omega0_sq"]),
        ("in band nu^2 < Omega0^2 < p^2", result["instability_band"]["inside"]),
        ("mu = v/(R u cos phi)", result["mu"]),
        ("omega (rad/s); circulation period (min)",
         f"{_fmt(om)}; {_fmt(2 * math.pi / om / 60) if om else '-'}"),
        ("A1", result["A1"]),
        ("A2", result["A2"]),
        ("|rho|", ", ".join(f"{m:.6f}" for m in result["multiplier_moduli"])),
        ("stable by (3.8)", result["stable"]),
        ("growth rate (1/s)", result["growth_rate_per_s"]),
        ("half-circulation amplification", result["half_circulation_amplification"]),
        ("det M - 1 residual", result["checks"]["det_minus_exp_int_trace"]),
        ("reciprocity residual", result["checks"]["reciprocity_residual"]),
    ]  # fmt: skip
    kappa = result.get("tuning_ratio_2Bg_over_PlRu")
    if kappa is not None and abs(kappa - 1) > 1e-6 and result["form"] != "full":
        # explained once, in the output, instead of a warning on every run
        rows.append(
            ("tuning (2.2) 2Bg/(Pl R u)",
             f"{kappa:.6g}: the {result['form']} form is approximate to "
             f"{abs(kappa - 1):.1%}; --form full integrates the exact (1.2)")
        )  # fmt: skip
    for k, v in rows:
        table.add_row(k, v if isinstance(v, str) else _fmt(v))
    return table


def _period_min(omega_sq: float) -> float | None:
    """2 pi / sqrt(omega^2) in minutes (None unless positive)."""
    import math

    return 2 * math.pi / math.sqrt(omega_sq) / 60 if omega_sq and omega_sq > 0 else None


def truncation_table(rows: list[dict]) -> Table:
    """A1, A2 of the three forms per latitude: what the mu-truncation of (4.5) changes."""
    table = Table(title="A1, A2 by form: simplified (4.5), exact (2.3)/(3.5), full (1.2)")
    for col in (
        "latitude",
        "mu",
        "A1 simpl.",
        "A1 exact",
        "A1 full",
        "A2 simpl.",
        "A2 exact",
        "A2 full",
    ):
        table.add_column(col)
    for r in rows:
        table.add_row(
            _fmt(r["latitude_deg"]),
            f"{r['mu']:.4f}",
            *(f"{r[f'A{i}_{f}']:.6f}" for i in (1, 2) for f in ("simplified", "exact", "full")),
        )
    return table
