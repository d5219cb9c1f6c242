"""Helpers shared by the Mitsuba plugin's tests (test_mitsuba.py, test_mitsuba_glossy.py); Mitsuba
is imported only inside the functions that need it, so that the tests can skip without it."""

from __future__ import annotations

import math


def sph(theta: float, phi: float) -> list:
    """The unit vector at polar angle ``theta`` and azimuth ``phi`` (degrees), z up."""
    t, p = math.radians(theta), math.radians(phi)
    return [math.sin(t) * math.cos(p), math.sin(t) * math.sin(p), math.cos(t)]


def assert_chi2_at_incidences(xml: str, label) -> None:
    """Mitsuba's own χ² test of the registered ``"pitted"`` plugin's sample() against its pdf(),
    with the parameters ``xml``, at θi ∈ {0°, 45°, 80°}; ``label`` names the case on failure."""
    from mitsuba.chi2 import BSDFAdapter, ChiSquareTest, SphericalDomain

    for ti in (0.0, 45.0, 80.0):
        sample_func, pdf_func = BSDFAdapter("pitted", xml, wi=sph(ti, 0.0))
        chi2 = ChiSquareTest(domain=SphericalDomain(), sample_func=sample_func,
                             pdf_func=pdf_func, sample_dim=3)
        assert chi2.run(), (label, ti, chi2.messages)
