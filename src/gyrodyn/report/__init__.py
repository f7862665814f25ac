"""Human-readable renderings of results (tables now; HTML reports later)."""

from gyrodyn.report.text import floquet_table, reproduction_table, truncation_table

__all__ = ["floquet_table", "reproduction_table", "truncation_table"]
