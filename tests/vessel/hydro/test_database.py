"""The committed supply80 database: loads with h5py alone, consistent and physical."""

import subprocess
import sys

import numpy as np
import pytest

from slosh_cli.errors import SloshInputError
from slosh_cli.vessel.hydro.database import builtin_path, load_database, read_database


def test_supply80_loads_without_capytaine():
    code = (
        "import sys; sys.modules['capytaine'] = None\n"
        "from slosh_cli.vessel.hydro.database import load_database\n"
        "db = load_database('supply80')\n"
        "assert db.added_mass.shape == (len(db.omega), 6, 6)\n"
        "assert 'capytaine' not in [m for m in sys.modules if sys.modules[m] is not None]\n"
        "print(db.name)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "supply80"


def test_supply80_contents():
    db = load_database("supply80")
    nw, nb = len(db.omega), len(db.heading)
    assert db.excitation_force.shape == (nw, nb, 6) and np.iscomplexobj(db.excitation_force)
    assert db.drift_force.shape == (nw, nb, 6)
    assert db.displaced_volume == pytest.approx(6000.0, rel=5e-3)  # Mitra et al. 2012, Table 2
    assert db.mass == pytest.approx(db.rho * db.displaced_volume)
    assert db.centre_of_gravity[0] == pytest.approx(db.centre_of_buoyancy[0])
    assert db.centre_of_buoyancy == pytest.approx([-2.3, 0.0, 5.6 - 3.0], abs=0.01)
    assert list(db.wind_area) == [330.0, 720.0] and list(db.current_area) == [100.0, 430.0]
    assert 1.0 < db.metacentric_height < 3.0
    for M in (db.added_mass, db.radiation_damping):
        assert np.allclose(M, np.swapaxes(M, 1, 2), atol=2e-2 * np.abs(M).max())
    assert np.all(np.diagonal(db.radiation_damping, axis1=1, axis2=2) > -1e-3 * db.mass)
    # head sea (π) pushes aft, following sea (0) forward, beam from port pushes to starboard
    ib = {round(np.rad2deg(b)): i for i, b in enumerate(db.heading)}
    hi = db.omega > 1.0
    assert np.all(db.drift_force[hi, ib[180], 0] < 0) and np.all(db.drift_force[hi, ib[0], 0] > 0)
    assert np.all(db.drift_force[hi, ib[90], 1] > 0)
    # long waves: heave force tends to −ρ g Awp (crest at CO lifts the ship: −z in body axes)
    assert db.excitation_force[0, ib[90], 2].real == pytest.approx(
        -db.rho * db.g * db.waterplane_area, rel=0.05
    )


def test_builtin_path_is_package_data():
    assert builtin_path("supply80").is_file()


def test_unknown_database_is_input_error(tmp_path):
    with pytest.raises(SloshInputError, match="neither"):
        load_database("no_such_vessel")
    bad = tmp_path / "x.h5"
    bad.write_text("not hdf5")
    with pytest.raises(SloshInputError, match="not a slosh"):
        read_database(bad)


#: the frequencies [rad/s] and headings [deg] of the committed supply80 grid that the
#: regeneration solves again (each frequency and heading is a BEM problem of its own)
REGEN_OMEGAS = (0.3, 0.7, 1.2, 1.8)
REGEN_HEADINGS = (0.0, 90.0, 180.0)


@pytest.mark.slow
def test_regenerate_supply80_reproduces_committed_file(tmp_path):
    """The committed hull input hashes to the committed file's input hash (no BEM needed), and
    ``slosh hydro``'s build on that hull, restricted to four frequencies and three headings of
    its grid (each a BEM problem of its own: the motion RAO and the drift at ω use A, B, F at
    that ω alone), reproduces the committed numbers there (numerical noise, rtol 1e-6) — a
    twentieth of the whole grid's time (which took 116 s on two cores)."""
    pytest.importorskip("capytaine")
    from pathlib import Path

    from slosh_cli.vessel.hydro.build import build, hull_digest
    from slosh_cli.vessel.hydro.schema import load_hull

    committed = load_database("supply80")
    hull = Path(__file__).resolve().parents[3] / "cases" / "hulls" / "supply80.yaml"
    text = hull.read_text()
    assert text == committed.hull_yaml
    assert hull_digest(load_hull(hull)[0], hull.parent) == committed.input_hash
    freq = "frequencies: {omega_min: 0.1, omega_max: 2.0, n: 39}"
    heads = "headings_deg: [0, 30, 60, 90, 120, 150, 180]"
    assert freq in text and heads in text
    sub = tmp_path / "supply80.yaml"
    sub.write_text(text.replace(freq, f"frequencies: {{values: {list(REGEN_OMEGAS)}}}")
                   .replace(heads, f"headings_deg: {list(REGEN_HEADINGS)}"))  # fmt: skip
    path, computed = build(sub, tmp_path / "supply80.h5")
    assert computed
    new = read_database(path)
    iw = [int(np.argmin(np.abs(committed.omega - w))) for w in REGEN_OMEGAS]
    ih = [int(np.argmin(np.abs(np.degrees(committed.heading) - h))) for h in REGEN_HEADINGS]
    assert np.allclose(committed.omega[iw], REGEN_OMEGAS, rtol=1e-12)
    assert np.allclose(np.degrees(committed.heading[ih]), REGEN_HEADINGS, atol=1e-9)
    for name in ("added_mass", "radiation_damping", "added_mass_inf", "hydrostatic_stiffness",
                 "excitation_force", "drift_force", "motion_rao"):  # fmt: skip
        a, b = getattr(new, name), getattr(committed, name)
        if name in ("added_mass", "radiation_damping"):
            b = b[iw]
        elif name in ("excitation_force", "drift_force", "motion_rao"):
            b = b[np.ix_(iw, ih)]
        assert a.shape == b.shape, (name, a.shape, b.shape)
        assert np.allclose(a, b, rtol=1e-6, atol=1e-9 * np.abs(b).max()), name


def test_a_database_path_is_taken_from_the_case_file_folder(tmp_path, monkeypatch):
    """``vessel.database: db.h5`` in a case file is the file beside the case (as motion and wave
    tables are), whatever the working directory; a name that is neither is exit 2."""
    import shutil

    from slosh_cli.config import load_case
    from slosh_cli.models.vessel import params_from_case

    folder = tmp_path / "study"
    folder.mkdir()
    shutil.copy(builtin_path("supply80"), folder / "db.h5")
    case_file = folder / "ship.yaml"
    case_file.write_text(
        "name: s\nsimulation: {duration: 1.0, dt: 0.02}\nvessel: {database: db.h5}\n"
    )
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    p = params_from_case(load_case(case_file))
    assert p.db is not None and p.db.draught == read_database(builtin_path("supply80")).draught
    assert load_database("db.h5", folder).draught == p.db.draught
    with pytest.raises(SloshInputError, match="db.h5: hydrodynamic database not found"):
        load_database("db.h5")  # not in the working directory


def test_a_database_read_again_is_a_new_copy_of_an_unchanged_file(tmp_path, monkeypatch):
    """The second read of an unchanged file comes from memory (one HDF5 read for two calls), as
    a new object: changing the first read's arrays or provenance leaves the next read as the
    file has it. A file rewritten in place is read again."""
    import shutil

    import h5py

    from slosh_cli.vessel.hydro import record

    p = tmp_path / "ship.h5"
    shutil.copy(builtin_path("supply80"), p)
    reads = []
    real = record._read_database
    monkeypatch.setattr(record, "_read_database", lambda path: reads.append(path) or real(path))
    first = read_database(p)
    m = first.added_mass.copy()
    first.added_mass[:] = 0.0
    first.provenance["database"] = "changed"
    second = read_database(p)
    assert len(reads) == 1
    np.testing.assert_array_equal(second.added_mass, m)
    assert second.provenance["database"] == str(p)
    assert second is not first and second.added_mass is not first.added_mass
    with h5py.File(p, "r+") as f:  # rewritten: another mass, another modification time
        f["added_mass"][...] = 2.0 * f["added_mass"][()]
    third = read_database(p)
    assert len(reads) == 2
    np.testing.assert_allclose(third.added_mass, 2.0 * m)
