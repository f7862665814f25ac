"""Reproductions of the seed papers: every published number beside ours, with its check."""

from gyrodyn.reproduce.checks import Check
from gyrodyn.reproduce.koshlyakov1959 import reproduce_koshlyakov1959
from gyrodyn.reproduce.merkin1961 import reproduce_merkin1961

PAPERS = {"merkin1961": reproduce_merkin1961, "koshlyakov1959": reproduce_koshlyakov1959}

__all__ = ["PAPERS", "Check", "reproduce_koshlyakov1959", "reproduce_merkin1961"]
