"""Binary VTK read back by meshio: the fields of a frame, its points to the bit, in raw
binary, zlib blocks and ASCII alike; and a run's VTK series."""

import numpy as np
import pytest

import shellcrack

meshio = pytest.importorskip("meshio")

BAR = "scenes/bar_bending.ron"


@pytest.fixture(scope="module")
def bent(root):
    world = shellcrack.Scene.load(root / BAR).world()
    world.step(1500)
    return world


@pytest.mark.parametrize("fmt", ["binary", "compressed", "ascii"])
def test_a_frame_reads_back_with_its_fields(bent, tmp_path, fmt):
    path = tmp_path / f"frame_{fmt}.vtu"
    bent.write_vtu(path, format=fmt)
    mesh = meshio.read(path)
    assert np.array_equal(mesh.points, bent.positions), "points to the bit"
    p = mesh.point_data
    assert np.array_equal(p["radius"], bent.radii)
    assert np.array_equal(p["displacement"], bent.displacements)
    assert np.array_equal(p["velocity"], bent.velocities)
    assert np.array_equal(p["rotation"], bent.rotations)
    assert np.abs(p["rotation"]).max() > 0.0
    lines = mesh.cells_dict["line"]
    assert np.array_equal(lines, bent.beams.astype(np.int64))
    c = {k: v[0] for k, v in mesh.cell_data.items()}
    assert np.array_equal(c["release_factor"], bent.release_factor)
    assert np.array_equal(c["axial_stress"], bent.axial_stress)
    assert np.all(c["state"] == 0) and np.all(c["crack_path"] == 0)
    # N = σ A with A = N/σ the same for beams of one section; |M| ≥ 0 and bending somewhere.
    loaded = np.abs(c["axial_stress"]) > 1e-3 * np.abs(c["axial_stress"]).max()
    assert np.all(np.sign(c["axial_force"][loaded]) == np.sign(c["axial_stress"][loaded]))
    assert np.all(c["bending_moment"] >= 0.0) and c["bending_moment"].max() > 0.0


def test_binary_is_smaller_than_ascii(bent, tmp_path):
    sizes = {}
    for fmt in ["binary", "compressed", "ascii"]:
        bent.write_vtu(tmp_path / f"{fmt}.vtu", format=fmt)
        sizes[fmt] = (tmp_path / f"{fmt}.vtu").stat().st_size
    assert sizes["compressed"] < sizes["binary"] < sizes["ascii"]
    with pytest.raises(shellcrack.InputError, match="expected"):
        bent.write_vtu(tmp_path / "x.vtu", format="xml")


def test_a_runs_series_is_binary_with_its_points_to_the_bit(root, tmp_path):
    out = tmp_path / "series"
    scene = shellcrack.Scene.load(root / BAR, set={"run": "Steps(1000)", "record.vtk_every": 500})
    scene.run(out=out, progress=False)
    frames = sorted((out / "states").glob("state_*.vtu"))
    assert [f.name for f in frames] == ["state_00000000.vtu", "state_00000500.vtu", "state_00001000.vtu"]
    assert b'format="appended"' in frames[-1].read_bytes()[:4000]
    world = scene.world()
    world.step(500)
    assert np.array_equal(meshio.read(frames[1]).points, world.positions)
    assert (out / "states.pvd").read_text().count("<DataSet") == 3


def test_the_crack_path_is_marked(root, tmp_path):
    world = shellcrack.Scene.load(root / "scenes/plate_crack.ron").world()
    path = world.crack_beams
    assert len(path) > 0
    world.write_vtu(tmp_path / "crack.vtu")
    flag = meshio.read(tmp_path / "crack.vtu").cell_data["crack_path"][0]
    assert np.array_equal(np.flatnonzero(flag), np.sort(path))
