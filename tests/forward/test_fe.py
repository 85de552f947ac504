"""The finite-element engine's elements and sections against closed forms: one pinned
ribbon (40 mm of the paper's PET, 1.5 mm wide) pushed past its Euler load.

What these catch: the two bending inertias swapped (the ribbon buckles about its stiff
axis: the force comes out (b/t)^2 = 140 times too large), E left in GPa (1000 times too
small), a transformation that is not corotational (no post-buckled shape: the rise stays
at the imperfection), and a coarse or wrong shape (the profile against the elastica's).
"""

from __future__ import annotations

import numpy as np
import pytest

try:
    import openseespy.opensees  # noqa: F401
except (ImportError, RuntimeError) as error:  # RuntimeError: installed, its library did not load
    pytest.skip(f"the finite-element extra (pip install -e '.[fe]'; Debian: apt install libblas3 liblapack3): "
                f"{error}", allow_module_level=True)

from kiri_inverse.core.elastica import chord_ratio, ribbon
from kiri_inverse.fabrication.material import material
from kiri_inverse.forward.fe import pinned_ribbon, section

LENGTH, WIDTH = 40.0, 1.5
PET = material()
#: The out-of-plane bending stiffness E w t^3 / 12 of the ribbon (N mm^2), from the material.
EI = PET.young_modulus * 1e3 * WIDTH * PET.thickness**3 / 12.0


def elastica(k: float) -> tuple[float, float, float]:
    """Closed forms of the pinned elastica of modulus k: chord ratio, rise, end force."""
    from scipy.special import ellipk

    big_k = ellipk(k * k)
    return float(chord_ratio(k)), k * LENGTH / big_k, 4.0 * EI * big_k**2 / LENGTH**2


def test_section_puts_the_soft_bending_out_of_the_plane() -> None:
    area, young, _, torsion, soft, stiff = section(WIDTH, PET)
    assert area == pytest.approx(WIDTH * PET.thickness)
    assert young == pytest.approx(3500.0)  # N/mm^2
    assert soft == pytest.approx(WIDTH * PET.thickness**3 / 12.0)
    assert stiff / soft == pytest.approx((WIDTH / PET.thickness) ** 2)
    assert torsion == pytest.approx(WIDTH * PET.thickness**3 / 3.0 * (1 - 0.63 * PET.thickness / WIDTH))


@pytest.mark.slow
def test_pinned_ribbon_buckles_at_the_euler_load_and_follows_the_elastica() -> None:
    ratios = [0.999] + [elastica(k)[0] for k in (0.3, 0.6)]
    onset, *after = pinned_ribbon(LENGTH, WIDTH, PET, ratios, segments=80, imperfection=1e-4)
    assert onset.force == pytest.approx(np.pi**2 * EI / LENGTH**2, rel=0.01)
    for state, k in zip(after, (0.3, 0.6), strict=True):
        ratio, rise, force = elastica(k)
        assert state.chord_ratio == pytest.approx(ratio, abs=1e-9)  # imposed: a sanity check
        assert state.rise == pytest.approx(rise, rel=0.005)
        assert state.force == pytest.approx(force, rel=0.005)
        # The shape itself: every node within 0.5 % of the rise of the elastica's profile.
        _, y, w = ribbon(LENGTH, k, 201)
        profile = np.interp(state.shape[:, 0] - state.shape[0, 0], y - y[0], w)
        assert np.max(np.abs(state.shape[:, 2] - profile)) < 0.005 * rise


@pytest.mark.slow
def test_pinned_ribbon_converges_with_the_mesh() -> None:
    ratio, rise, _ = elastica(0.3)
    errors = []
    for segments in (20, 80):
        (state,) = pinned_ribbon(LENGTH, WIDTH, PET, [ratio], segments=segments, imperfection=1e-4)
        errors.append(abs(state.rise / rise - 1.0))
    assert errors[1] < errors[0] / 4  # second order: a quarter or better at four times the elements


def straight_ribbon_lowest_eigenvalue(load: float) -> float:
    """The lowest stiffness eigenvalue of the ribbon held straight (no imperfection) under
    an end load ``load`` (N) along it, pinned at both ends (as :func:`pinned_ribbon`)."""
    from kiri_inverse.forward.fe import _Model

    model = _Model()
    ops = model.ops
    tags = [model.node((x, 0.0, 0.0)) for x in np.linspace(0.0, LENGTH, 41)]
    model.chain(tags, section(WIDTH, PET))
    ops.fix(tags[0], 1, 1, 1, 1, 0, 0)
    ops.fix(tags[-1], 0, 1, 1, 1, 0, 0)
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(tags[-1], -load, 0.0, 0.0, 0.0, 0.0, 0.0)
    model.analysis()
    assert model.step(1.0)  # the straight state: nothing bends it
    (lowest,) = model.lowest_eigenvalues()
    ops.wipe()
    return float(lowest)


def test_the_stability_check_finds_a_straight_ribbon_unstable_past_its_euler_load() -> None:
    # The straight strip's tangent stiffness is K - P K_g: its lowest eigenvalue falls
    # linearly with the load and crosses zero at P_E = pi^2 EI / L^2. What it catches: no
    # geometric stiffness (a linear transformation: the eigenvalue does not move), its sign
    # (the eigenvalue rises), the stiff axis (the crossing 140 times too late).
    euler = np.pi**2 * EI / LENGTH**2
    unloaded = straight_ribbon_lowest_eigenvalue(1e-9 * euler)
    for share in (0.5, 0.9, 1.1, 1.5):
        assert straight_ribbon_lowest_eigenvalue(share * euler) / unloaded == pytest.approx(1.0 - share, abs=0.01)
