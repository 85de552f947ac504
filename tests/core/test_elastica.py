"""The pinned elastica against its known closed forms (MODEL.md section 2)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.special import ellipe, ellipj, ellipk
from scipy.special import ellipeinc as scipy_ellipeinc

from kiri_inverse.core.elastica import (
    chord_ratio,
    ellipeinc,
    end_angle,
    fit_elastica,
    max_modulus,
    modulus_from_chord_ratio,
    peak_curvature,
    ribbon,
    rise,
)
from kiri_inverse.core.geometry import polyline_length
from kiri_inverse.errors import InfeasibleError

MODULI = np.linspace(0.05, 0.9, 18)


@pytest.mark.parametrize("k", MODULI)
def test_ribbon_length_chord_and_rise(k):
    length = 40.0
    _, y, w = ribbon(length, k, 20001)
    assert polyline_length(np.column_stack([y, w])) == pytest.approx(length, rel=1e-6)
    assert (y[-1] - y[0]) / length == pytest.approx(2 * ellipe(k * k) / ellipk(k * k) - 1, abs=1e-9)
    assert w.max() == pytest.approx(k * length / ellipk(k * k), rel=1e-9)
    assert w[10000] == pytest.approx(rise(length, k), rel=1e-12)


@pytest.mark.parametrize("k", [0.2, 0.5, 0.8])
def test_end_angle_and_peak_curvature(k):
    length = 30.0
    s, y, w = ribbon(length, k, 40001)
    angle = np.arctan2(w[1] - w[0], y[1] - y[0])
    assert angle == pytest.approx(end_angle(k), abs=2e-3)
    # Curvature at the midpoint from three samples.
    h = s[1] - s[0]
    i = len(s) // 2
    ddw = (w[i + 1] - 2 * w[i] + w[i - 1]) / h**2
    assert -ddw == pytest.approx(peak_curvature(length, k), rel=1e-4)


def test_scipy_ellipeinc_trap_is_avoided():
    """MODEL.md: at m ~ 0.54 scipy's ellipeinc made a 40 mm ribbon 66 mm long."""
    m = 0.54
    _, y, w = ribbon(40.0, np.sqrt(m), 4001)
    assert polyline_length(np.column_stack([y, w])) == pytest.approx(40.0, rel=1e-6)
    phi = np.linspace(-np.pi / 2, np.pi / 2, 101)
    np.testing.assert_allclose(ellipeinc(phi, 0.3), scipy_ellipeinc(phi, 0.3), atol=1e-12)
    assert float(ellipeinc(np.pi / 2, m)) == pytest.approx(ellipe(m), abs=1e-14)


@pytest.mark.parametrize("k", [0.0, 1e-6, 0.05, 0.3, 0.6, 0.85, 0.9, 0.99])
def test_ribbon_series_against_the_jacobi_functions(k):
    """The shape's nome series against an independent evaluation: scipy's Jacobi functions
    (``cn`` and the amplitude) and Carlson's form of ``E(phi | m)``. A nome made from ``K / K'``
    instead of ``K' / K``, a sign in a denominator, the odd powers' half or too few terms near
    the largest modulus (eight: 7e-8 mm at k = 0.9) are each far beyond 1e-14 of the length."""
    length, samples = 40.0, 201
    s, y, w = ribbon(length, k, samples)
    m = k * k
    lam = 2.0 * ellipk(m) / length
    _, cn, _, phase = ellipj(lam * s, m)
    tolerance = 1e-14 * length
    np.testing.assert_allclose(y, (2.0 / lam) * ellipeinc(phase, m) - s, rtol=0, atol=tolerance)
    np.testing.assert_allclose(w[1:-1], ((2.0 * k / lam) * cn)[1:-1], rtol=0, atol=tolerance)


def test_chord_ratio_inverse_and_range():
    assert max_modulus() == pytest.approx(0.9089, abs=1e-4)
    assert float(chord_ratio(max_modulus())) == pytest.approx(0.0, abs=1e-12)
    for r in [0.05, 0.3, 0.7, 0.99]:
        assert float(chord_ratio(modulus_from_chord_ratio(r))) == pytest.approx(r, abs=1e-12)
    for bad in [0.0, 1.0, -0.2, 1.3]:
        with pytest.raises(InfeasibleError):
            modulus_from_chord_ratio(bad)


def test_fit_recovers_an_elastica_in_a_tilted_plane():
    k, length = 0.62, 50.0
    _, y, w = ribbon(length, k, 301)
    # Put it in a plane through the chord tilted by 35 degrees, somewhere in space.
    a = np.radians(35.0)
    points = np.column_stack([w * np.cos(a), y, w * np.sin(a)]) + [3.0, -2.0, 1.0]
    fit = fit_elastica(points)
    assert fit.k == pytest.approx(k, abs=1e-4)
    assert fit.k_fit == pytest.approx(k, abs=1e-3)
    assert fit.fit_rms < 1e-3
    assert fit.rms < 1e-3
    assert fit.m == pytest.approx(fit.k**2)


def test_fit_refuses_a_straight_geodesic():
    points = np.column_stack([np.zeros(5), np.linspace(-10, 10, 5), np.zeros(5)])
    with pytest.raises(InfeasibleError, match="no longer than its chord"):
        fit_elastica(points)
