"""Reproductions of the three papers: every published number beside ours, with its check."""

from gyrodyn.reproduce import koshlyakov1959, kuzmina1985, merkin1961
from gyrodyn.reproduce.checks import Check
from gyrodyn.reproduce.figures import Figure
from gyrodyn.reproduce.koshlyakov1959 import reproduce_koshlyakov1959
from gyrodyn.reproduce.kuzmina1985 import reproduce_kuzmina1985
from gyrodyn.reproduce.merkin1961 import reproduce_merkin1961

PAPERS = {
    "merkin1961": reproduce_merkin1961,
    "koshlyakov1959": reproduce_koshlyakov1959,
    "kuzmina1985": reproduce_kuzmina1985,
}

#: The figures of each paper's page (see :class:`Figure`).
FIGURES = {
    "merkin1961": merkin1961.FIGURES,
    "koshlyakov1959": koshlyakov1959.FIGURES,
    "kuzmina1985": kuzmina1985.FIGURES,
}

__all__ = [
    "FIGURES",
    "PAPERS",
    "Check",
    "Figure",
    "reproduce_koshlyakov1959",
    "reproduce_kuzmina1985",
    "reproduce_merkin1961",
]
