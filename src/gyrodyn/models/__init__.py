"""Instrument models, one module per instrument."""
