"""The tank models of models/tanks.py that their own module builds: a closed tank full of
compressible liquid through its acoustic modes (``_prepare_acoustic``), against the exact
one-dimensional acoustic response of a closed box and against the direct FE solver."""

from __future__ import annotations

import math

import h5py
import numpy as np
import pytest

import slosh_cli
from slosh_cli.config import Case, validate
from tests.runs.test_coupled_nonlinear import _fit

L, W, H = 10.0, 2.0, 2.0
C, RHO = 50.0, 1000.0  # a slow sound speed: the first acoustic mode at c π / L = 15.7 rad/s
W1 = C * math.pi / L


def _case(solver, omega, duration, dt=0.005, damping=0.02, **tank):
    A = 0.01 / omega**2  # surge displacement amplitude for an acceleration of 0.01 m/s²
    t = {"name": "t", "geometry": {"type": "rectangular", "length": L, "width": W, "height": H},
         "fill": 1.0, "liquid": {"density": RHO, "sound_speed": C}, "mesh": {"size": 0.25},
         "solver": solver, "motion": {"type": "harmonic", "dof": "surge", "amplitude": A,
                                      "period": 2 * math.pi / omega, "ramp": 0.0},
         "wall_probes": [[L / 2, 0.0, 1.0], [L / 4 - 0.1, W / 2, 1.0]], **tank}  # fmt: skip
    if damping is not None:
        t["damping"] = damping
    return validate(Case, {"name": solver, "simulation": {"duration": duration, "dt": dt},
                           "tanks": [t]})  # fmt: skip


def _amplitudes(path, omega, after):
    with h5py.File(path) as f:
        t = f["time"][:]
        p = f["tanks/t/wall_probe_pressure"][:]
        attrs = dict(f["tanks/t"].attrs)
    sel = t > after
    return np.array([_fit(t[sel], p[sel, k], omega) for k in range(p.shape[1])]), attrs


def test_closed_compressible_box_against_the_exact_acoustic_response(tmp_path):
    """A 10 × 2 × 2 m closed box full of a liquid with c = 50 m/s in harmonic surge at
    0.6 ω₁ (ω₁ = c π / L): the steady wall pressure amplitude at x = L/2 and x = L/4 − 0.1 m is
    the one-dimensional acoustic solution |P(x)| = ρ a |sin(κ x)| / (κ cos(κ L / 2)), κ = ω/c
    (∂p/∂x = −ρ a on the end walls; Kinsler et al. 2000 §10.2 standing waves in a closed pipe)
    within 1 % — 1.46 × the incompressible ρ a x at the end wall, which the
    test tells apart; ζ = 0.02 of every mode damps the start's free oscillation away (its own
    effect on the amplitude at 0.6 ω₁: 0.07 %)."""
    w = 0.6 * W1
    path = slosh_cli.run(_case("auto", w, 25.0), tmp_path / "a.h5")
    amps, attrs = _amplitudes(path, w, 15.0)
    k = w / C
    for x, got in zip((L / 2, L / 4 - 0.1), amps, strict=True):
        exact = RHO * 0.01 * abs(math.sin(k * x)) / (k * math.cos(k * L / 2))
        assert got == pytest.approx(exact, rel=0.01), (x, got, exact)
    assert amps[0] > 1.4 * RHO * 0.01 * L / 2  # not the incompressible answer
    assert attrs["solver"] == "modal"


@pytest.mark.slow
def test_consistency_acoustic_modes_against_the_direct_solver(tmp_path):
    """The same box undamped, 4 s from rest: the modal model of its acoustic modes below 1/Δt
    with the static residual of the others equals the direct sparse Newmark solver of the whole
    FE model within 1 % of the peak (the modes above the cut respond quasi-statically)."""
    w = 0.6 * W1
    out = {}
    for solver in ("auto", "direct"):
        path = slosh_cli.run(_case(solver, w, 4.0, damping=None), tmp_path / f"{solver}.h5")
        with h5py.File(path) as f:
            out[solver] = f["tanks/t/wall_probe_pressure"][:]
    a, b = out["auto"], out["direct"]
    assert np.max(np.abs(a - b)) < 0.01 * np.max(np.abs(b)), np.max(np.abs(a - b)) / np.max(
        np.abs(b)
    )


@pytest.mark.parametrize(
    ("geometry", "folded"),
    [
        ({"type": "rectangular", "length": 3.0, "width": 1.0, "height": 1.0}, True),
        ({"type": "prismatic", "length": 2.0,  # a section wider on one side: x mirror alone
          "section": [[-0.6, 0.0], [0.4, 0.0], [0.5, 1.0], [-0.6, 1.0]]}, True),
        ({"type": "cylinder", "radius": 0.5, "height": 1.0}, None),  # each harmonic its own
    ],
)  # fmt: skip
def test_the_free_surface_field_folded_by_symmetry_equals_the_whole_product(geometry, folded):
    """The free-surface field's projection of a modal run, folded by the mirror symmetry of its
    points and modes (fem.symmetry.MirrorFold) where they have it, against the whole product
    η Cᵀ computed here: to 1e-12 of the largest elevation, for random modal amplitudes."""
    from slosh_cli.models.tanks import prepare
    from slosh_cli.tank.motion import Harmonic
    from tests.tank.analytic import tank

    model = tank(geometry, 0.5, 0.1)
    run = prepare(model, Harmonic(1, 0.01, 2.0), 0.01, solver="modal")
    rng = np.random.default_rng(5)
    for P in (p["fs"] for p in run.projections):
        if folded is not None:
            assert (P.fold is not None) == folded
        eta = rng.standard_normal((17, P.eta.shape[1]))
        want = eta @ P.eta.T
        got = P.apply(eta)
        assert got.shape == want.shape
        assert np.abs(got - want).max() <= 1e-12 * np.abs(want).max()
