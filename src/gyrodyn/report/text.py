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
            "[green]ok[/]" if ch["ok"] else "[red]FAIL[/]",
        )
    return table


def floquet_table(result: dict) -> Table:
    """Key figures of one ``gyrodyn floquet two-rotor`` analysis."""
    table = Table(title=f"{result['system']} - verdict: {result['verdict_message']}")
    table.add_column("quantity")
    table.add_column("value")
    rows = [
        ("latitude (deg)", result["latitude_deg"]),
        ("p^2 (1/s^2)", result["p2"]),
        ("nu^2 (1/s^2)", result["nu2"]),
        ("Omega0^2 (1/s^2)", result["Omega0_sq"]),
        ("in band nu^2 < Omega0^2 < p^2", result["instability_band"]["inside"]),
        ("mu", result["mu"]),
        ("omega (rad/s)", result["omega"]),
        ("A1", result["A1"]),
        ("A2", result["A2"]),
        ("|rho|", ", ".join(f"{m:.6f}" for m in result["multiplier_moduli"])),
        ("stable by (3.8)", result["stable"]),
        ("growth rate (1/s)", result["growth_rate_per_s"]),
        ("half-circulation amplification", result["half_circulation_amplification"]),
        ("det M - 1 residual", result["checks"]["det_minus_exp_int_trace"]),
        ("reciprocity residual", result["checks"]["reciprocity_residual"]),
    ]
    for k, v in rows:
        table.add_row(k, _fmt(v))
    return table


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
