"""Stability boundaries traced, not sampled: boundary functions of the monodromy matrix,
their zero curves followed by pseudo-arclength continuation through a parameter plane,
seeded so that tongues narrower than any grid are found, and (on request) each traced point
enclosed by an interval Newton step over the validated monodromy.

Knows no instrument: any :class:`~gyrodyn.stability.model.PeriodicModel`.
"""
