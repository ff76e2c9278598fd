"""molfocus from Python against the command line: the same scene gives the same bytes."""

import math
import os
import pathlib
import re
import subprocess
import sys

import numpy as np
import pytest

import molfocus as mf
from conftest import DATA, cli

PDB = DATA / "adk_open.pdb"
DCD = DATA / "adk_dims.dcd"
# The standard view of the README's comparisons, small.
VIEW = dict(eye=(-3.7, 9.6, 134.3), target=(-3.7, 9.6, 14.3), fov=40)
VIEW_ARGS = ["--eye", "-3.7,9.6,134.3", "--target", "-3.7,9.6,14.3", "--fov", "40"]
SIZE = (160, 90)


def standard_scene(scene: mf.Scene) -> mf.Scene:
    return scene.camera(**VIEW).lens(focus_distance=120, aperture=10)


def cli_png(tmp_path: pathlib.Path, name: str, *args: str) -> bytes:
    out = tmp_path / f"{name}.png"
    cli("render", str(PDB), "-o", str(out), "--width", str(SIZE[0]), "--height", str(SIZE[1]), *VIEW_ARGS,
        "--focus-distance", "120", "--aperture", "10", *args)
    return out.read_bytes()


@pytest.mark.parametrize("dof", ["off", "coverage", "reference", "lens-mask", "bevy-gaussian", "bevy-bokeh"])
def test_every_mode_saves_the_png_render_writes_and_render_returns_its_pixels(tmp_path, dof):
    scene = standard_scene(mf.Scene(PDB))
    options = dict(dof=dof, supersample=2, samples=16 if dof in ("reference", "lens-mask") else None)
    scene.save(tmp_path / "python.png", *SIZE, **options)
    args = ["--dof", dof, "--supersample", "2"] + (["--samples", "16"] if options["samples"] else [])
    expected = cli_png(tmp_path, dof, *args)
    assert (tmp_path / "python.png").read_bytes() == expected
    image = scene.render(*SIZE, **options)
    assert isinstance(image, mf.Image) and image.shape == (SIZE[1], SIZE[0], 4) and image.dtype == np.uint8
    assert image._repr_png_() == expected


def test_one_scene_renders_each_mode_as_a_new_one_does(tmp_path):
    """The kept renderer, reconfigured from mode to mode and back, draws what a fresh one draws."""
    scene = standard_scene(mf.Scene(PDB)).style("licorice").color("chain")
    first = scene.render(*SIZE, dof="coverage", shading="flat")
    for dof in ["lens-mask", "reference", "off", "coverage"]:
        image = scene.render(*SIZE, dof=dof, shading="flat", samples=8 if dof in ("reference", "lens-mask") else None)
        fresh = standard_scene(mf.Scene(PDB)).style("licorice").color("chain").render(
            *SIZE, dof=dof, shading="flat", samples=8 if dof in ("reference", "lens-mask") else None)
        assert np.array_equal(image, fresh), dof
    assert np.array_equal(scene.render(*SIZE, dof="coverage", shading="flat"), first)


def test_styles_colours_focus_and_background_read_as_the_command_line_reads_them(tmp_path):
    scene = standard_scene(mf.Scene(PDB))
    scene.style("licorice").style("spheres", "resid 1 to 20").color("residue")
    scene.lens(f_number=2.8, focus="resid 141")
    scene.save(tmp_path / "python.png", *SIZE, dof="coverage", background=(20, 30, 40), supersample=1, ao="on")
    out = tmp_path / "cli.png"
    cli("render", str(PDB), "-o", str(out), "--width", str(SIZE[0]), "--height", str(SIZE[1]), *VIEW_ARGS,
        "--style", "licorice", "--style", "spheres:resid 1 to 20", "--color", "residue", "--f-number", "2.8",
        "--focus", "resid 141", "--dof", "coverage", "--background", "20,30,40", "--supersample", "1", "--ao", "on")
    assert (tmp_path / "python.png").read_bytes() == out.read_bytes()


def long_options(help_text: str) -> set:
    """The long options a `--help` text defines (its option lines, not its prose)."""
    return set(re.findall(r"^\s*(?:-\w, )?--([a-z0-9-]+)", help_text, flags=re.MULTILINE)) - {"help"}


def test_every_option_of_render_and_record_is_a_keyword():
    # The files render writes are the image and its depth, which Python returns instead.
    assert long_options(cli("render", "--help").stdout) - {"output", "depth"} == set(mf.render_options())
    assert long_options(cli("record", "--help").stdout) == set(mf.record_options())
    assert {"dof", "frame", "supersample", "background", "samples", "style", "ao"} <= set(mf.render_options())


def test_a_trajectory_frame_counts_from_one_as_on_the_command_line(tmp_path):
    scene = standard_scene(mf.Scene(PDB, trajectory=DCD))
    scene.save(tmp_path / "python.png", *SIZE, frame=40, supersample=1)
    expected = cli_png(tmp_path, "frame", "--traj", str(DCD), "--frame", "40", "--supersample", "1")
    assert (tmp_path / "python.png").read_bytes() == expected
    # frame= shows the frame whatever the scene's positions are.
    scene.positions = scene.positions + 1.0
    scene.save(tmp_path / "again.png", *SIZE, frame=40, supersample=1)
    assert (tmp_path / "again.png").read_bytes() == expected


def test_positions_of_frame_k_render_as_that_frame(tmp_path):
    mda = pytest.importorskip("MDAnalysis")
    universe = mda.Universe(str(PDB), str(DCD))
    scene = standard_scene(mf.Scene(PDB))
    first, original = scene.render(*SIZE, supersample=1), scene.positions
    for k in (2, 57, 98):
        universe.trajectory[k - 1]
        scene.positions = universe.atoms.positions
        assert np.allclose(scene.positions, universe.atoms.positions)
        scene.save(tmp_path / "python.png", *SIZE, supersample=1)
        expected = cli_png(tmp_path, f"frame{k}", "--traj", str(DCD), "--frame", str(k), "--supersample", "1")
        assert (tmp_path / "python.png").read_bytes() == expected, k
    scene.positions = original
    assert np.array_equal(scene.render(*SIZE, supersample=1), first)


def test_a_scene_from_mdanalysis_renders_as_the_scene_from_its_file():
    mda = pytest.importorskip("MDAnalysis")
    for path in (PDB, DATA / "adk_oplsaa.gro"):
        universe = mda.Universe(str(path))
        from_file = standard_scene(mf.Scene(path)).color("chain").render(*SIZE, supersample=1)
        handed = standard_scene(mf.Scene.from_mdanalysis(universe)).color("chain").render(*SIZE, supersample=1)
        assert np.array_equal(handed, from_file), path.name
    # An AtomGroup is a scene of its atoms.
    protein = mda.Universe(str(PDB)).select_atoms("protein and name CA")
    assert mf.Scene.from_mdanalysis(protein).atom_count == len(protein)


def test_a_scene_from_mdtraj_renders_as_the_scene_from_its_file():
    """mdtraj keeps positions in float32 nm, so they come back within 4e-6 Å of the file's,
    not to the bit: the two scenes render alike once they hold the same points."""
    md = pytest.importorskip("mdtraj")
    trajectory = md.load_pdb(str(PDB), standard_names=False)
    from_file, handed = mf.Scene(PDB), mf.Scene.from_mdtraj(trajectory)
    assert handed.atom_count == from_file.atom_count
    assert np.abs(handed.positions - from_file.positions).max() < 1e-5
    from_file.positions = handed.positions
    expected = standard_scene(from_file).color("chain").render(*SIZE, supersample=1)
    assert np.array_equal(standard_scene(handed).color("chain").render(*SIZE, supersample=1), expected)
    # The topology's own elements, as mdtraj guessed them (calcium alpha carbons), differ.
    guessed = standard_scene(mf.Scene.from_mdtraj(trajectory, elements="topology"))
    assert not np.array_equal(guessed.color("chain").render(*SIZE, supersample=1), expected)
    with pytest.raises(ValueError, match="frames 1 to 1"):
        mf.Scene.from_mdtraj(trajectory, frame=2)


def test_a_recorded_movie_has_the_frames_record_writes(tmp_path):
    scene = mf.Scene(PDB).lens(focus="resid 141", f_number=2.8)
    scene.record(tmp_path / "py%03d.png", turntable=90, seconds=1, fps=4, width=SIZE[0], height=SIZE[1],
                 frames="1..3", supersample=1)
    cli("record", str(PDB), "-o", str(tmp_path / "cli%03d.png"), "--turntable", "90", "--seconds", "1", "--fps", "4",
        "--width", str(SIZE[0]), "--height", str(SIZE[1]), "--frames", "1..3", "--supersample", "1", "--focus", "resid 141", "--f-number", "2.8")
    for k in (1, 2):
        assert (tmp_path / f"py{k:03d}.png").read_bytes() == (tmp_path / f"cli{k:03d}.png").read_bytes()
    assert not (tmp_path / "py000.png").exists()


def test_frame_points_the_camera_at_a_selection():
    scene = mf.Scene(PDB).style("spheres").frame("resid 141")
    image = scene.render(*SIZE, supersample=1)
    # The residue's atoms fill the middle of the view.
    centre = image[SIZE[1] // 2 - 5: SIZE[1] // 2 + 5, SIZE[0] // 2 - 5: SIZE[0] // 2 + 5, :3]
    assert centre.max() > 0


def covered(image) -> np.ndarray:
    return image[..., :3].max(axis=2) > 0


def test_a_turntable_of_a_trajectory_turns_about_its_first_frame(tmp_path):
    """The XTC mdtraj writes of adk_dims.dcd sits elsewhere than adk_open.pdb: the turntable
    frames its first frame, as render(frame=1) does, and keeps the molecule in every frame."""
    pil = pytest.importorskip("PIL.Image")  # Pillow comes with MDAnalysis (matplotlib)
    xtc = DATA / "writers" / "adk_dims_mdtraj.xtc"
    scene = mf.Scene(PDB, trajectory=xtc).style("spheres")
    size = dict(width=320, height=180)
    still = scene.render(**size, frame=1, dof="off", ao="off", supersample=1)
    scene.record(tmp_path / "turn%02d.png", turntable=60, seconds=1, fps=4, dof="off", ao="off", supersample=1, **size)
    frames = [np.asarray(pil.open(tmp_path / f"turn{k:02d}.png")) for k in range(4)]
    first, expected = covered(frames[0]), covered(still)
    assert (first & expected).sum() / (first | expected).sum() >= 0.98
    for image in frames:
        mask = covered(image)
        assert not (mask[0].any() or mask[-1].any() or mask[:, 0].any() or mask[:, -1].any())


def test_frame_of_a_trajectory_frame_aims_where_that_frame_puts_the_atoms():
    mda = pytest.importorskip("MDAnalysis")
    universe = mda.Universe(str(PDB), str(DCD))
    universe.trajectory[39]
    centroid = universe.select_atoms("resid 141").positions.astype(np.float64).mean(axis=0)
    scene = mf.Scene(PDB, trajectory=DCD).frame("resid 141", frame=40)
    assert np.allclose(scene._options["target"], centroid, atol=1e-3)
    # Without frame=, the topology's atoms.
    universe.trajectory.close()
    topology = mda.Universe(str(PDB)).select_atoms("resid 141").positions.astype(np.float64).mean(axis=0)
    assert np.allclose(mf.Scene(PDB, trajectory=DCD).frame("resid 141")._options["target"], topology, atol=1e-3)
    with pytest.raises(ValueError, match="frames 1 to 98"):
        mf.Scene(PDB, trajectory=DCD).frame("resid 141", frame=99)


def test_pbc_shows_molecules_whole_as_mdanalysis_unwrap_writes_them():
    # adk_oplsaa.gro's protein is cut by its box; MDAnalysis's unwrap of it (tests/data/pbc).
    gro, whole = DATA / "adk_oplsaa.gro", DATA / "pbc" / "adk_oplsaa_whole.gro.xz"
    options = dict(style="spheres:protein", ao="off", dof="off", supersample=1)
    scene = mf.Scene(gro, pbc="whole").frame("protein")
    reference = mf.Scene(whole).frame("protein")
    assert np.allclose(scene._options["target"], reference._options["target"], atol=1e-2)
    assert np.allclose(scene._options["eye"], reference._options["eye"], atol=1e-2)
    covered = lambda image: np.asarray(image)[..., :3].max(axis=2) > 0
    shown, wanted = covered(scene.render(*SIZE, **options)), covered(reference.render(*SIZE, **options))
    assert (shown & wanted).sum() / (shown | wanted).sum() >= 0.99
    # As read, the cut protein spans the box: its framing is farther out.
    as_read = mf.Scene(gro).frame("protein")
    assert np.linalg.norm(np.subtract(as_read._options["eye"], as_read._options["target"])) > 1.2 * np.linalg.norm(
        np.subtract(reference._options["eye"], reference._options["target"]))
    assert "pbc" in mf.render_options() and "pbc" in mf.record_options()
    with pytest.raises(ValueError, match="--pbc wrap"):
        mf.Scene(gro, pbc="wrap").render(*SIZE)


def test_bad_input_raises_and_never_crashes(tmp_path):
    with pytest.raises(FileNotFoundError, match="missing.pdb"):
        mf.Scene(tmp_path / "missing.pdb")
    bad = tmp_path / "bad.pdb"
    bad.write_text("ATOM      1  CA  ALA A   1      xx.000  0.000  0.000\n")
    with pytest.raises(ValueError, match="bad.pdb"):
        mf.Scene(bad)
    scene = mf.Scene(PDB)
    with pytest.raises(ValueError, match=r"shape \(3341, 3\)"):
        scene.positions = np.zeros((10, 3))
    with pytest.raises(ValueError, match="not a finite point"):
        scene.positions = np.full((scene.atom_count, 3), math.nan)
    with pytest.raises(ValueError, match="no option 'focus_depth'"):
        scene.render(*SIZE, focus_depth=3)
    with pytest.raises(ValueError, match="unicorn"):
        scene.style("unicorn").render(*SIZE)
    scene = mf.Scene(PDB)
    with pytest.raises(ValueError, match="frame"):
        scene.render(*SIZE, dof="off", frame=0)
    with pytest.raises(ValueError):
        scene.render(*SIZE, dof="blurry")
    with pytest.raises(ValueError, match="image size"):
        scene.render(0, 10)
    with pytest.raises(ValueError, match="selects no atoms|resname NOPE"):
        scene.lens(focus="resname NOPE").render(*SIZE)
    with pytest.raises(ValueError, match="positions must have shape"):
        mf.Scene._from_columns("x", np.zeros((2, 2)), names=["CA", "CA"], residue_names=["ALA"] * 2,
                               residue_numbers=[1, 2])
    with pytest.raises(ValueError, match="residue numbers has 1 entries for 2 atoms"):
        mf.Scene._from_columns("x", np.zeros((2, 3)), names=["CA", "CA"], residue_names=["ALA"] * 2,
                               residue_numbers=[1])
    # The scene still renders after all of that.
    assert mf.Scene(PDB).render(*SIZE, supersample=1).shape == (SIZE[1], SIZE[0], 4)


def test_no_vulkan_device_is_a_runtime_error_not_a_crash(tmp_path):
    """Without a Vulkan driver (here: a loader pointed at none) rendering raises RuntimeError
    and the interpreter goes on."""
    script = (
        "import molfocus as mf\n"
        f"scene = mf.Scene({str(PDB)!r})\n"
        "try:\n    scene.render(32, 32)\nexcept RuntimeError as e:\n    print('raised:', e)\n"
        "print('alive')\n"
    )
    env = {**os.environ, "VK_ICD_FILENAMES": str(tmp_path / "no-driver.json")}
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=env, cwd=tmp_path,
                         timeout=300)
    assert run.returncode == 0, run.stderr
    assert "raised: molfocus's renderer stopped" in run.stdout and "Vulkan" in run.stdout
    assert run.stdout.rstrip().endswith("alive")


def test_a_movie_along_a_camera_path_of_a_handed_over_universe_has_the_frames_record_writes(tmp_path):
    """A path file playing the DCD, recorded from an MDAnalysis scene, against `record` of the
    files themselves."""
    mda = pytest.importorskip("MDAnalysis")
    path = tmp_path / "fly.ron"
    path.write_text(
        "(version: 1, keyframes: [\n"
        "  (time: 0, eye: (-3.7, 9.6, 160), target: (-3.7, 9.6, 14.3), focus: Residues(\"120-160\"), aperture: 10,"
        " frame: 1),\n"
        "  (time: 1, eye: (40, 9.6, 120), target: (-3.7, 9.6, 14.3), focus: Distance(110), frame: 20),\n"
        "])\n")
    # The scene's lens is a turntable's; the path's keyframes hold their own.
    scene = mf.Scene.from_mdanalysis(mda.Universe(str(PDB))).lens(focus="resid 141", f_number=2)
    scene.record(tmp_path / "py%03d.png", path=path, traj=DCD, fps=4, width=SIZE[0], height=SIZE[1],
                 supersample=1)
    cli("record", str(path), "--structure", str(PDB), "--traj", str(DCD), "-o", str(tmp_path / "cli%03d.png"),
        "--fps", "4", "--width", str(SIZE[0]), "--height", str(SIZE[1]), "--supersample", "1")
    frames = sorted(tmp_path.glob("cli*.png"))
    assert len(frames) == 4
    for frame in frames:
        assert (tmp_path / frame.name.replace("cli", "py")).read_bytes() == frame.read_bytes(), frame.name
    # Frames differ from one another: the camera and the trajectory move.
    assert len({f.read_bytes() for f in frames}) == 4


def test_a_scene_closes_and_serves_as_a_context_manager():
    with mf.Scene(PDB) as scene:
        assert scene.render(*SIZE, supersample=1).shape == (SIZE[1], SIZE[0], 4)
    with pytest.raises(RuntimeError, match="closed"):
        scene.render(*SIZE)
    scene.close()  # twice: nothing


def test_repr_names_the_file_atoms_styles_and_camera():
    scene = mf.Scene(PDB, trajectory=DCD).style("licorice", "resid 1 to 20").color("chain")
    text = repr(scene)
    for part in ["'adk_open.pdb'", "3341 atoms", "trajectory='adk_dims.dcd'", "licorice:resid 1 to 20",
                 "camera=framed", "color='chain'"]:
        assert part in text, text
    assert "camera=(eye=(1.0, 2.0, 3.0)" in repr(scene.camera(eye=(1, 2, 3), target=(0, 0, 0)))


def test_a_bad_style_raises_where_it_is_given():
    scene = mf.Scene(PDB)
    with pytest.raises(ValueError, match="resname XYZ and"):
        scene.style("licorice", "resname XYZ and")
    with pytest.raises(ValueError, match="unicorn"):
        scene.style("unicorn")
    assert "licorice" not in repr(scene), "a refused style is not kept"


def test_a_transparent_background_is_the_images_alpha(tmp_path):
    scene = standard_scene(mf.Scene(PDB))
    img = np.asarray(scene.render(*SIZE, dof="coverage", background="transparent"))
    assert img[0, 0, 3] == 0 and img[..., 3].max() == 255
    assert ((img[..., 3] > 10) & (img[..., 3] < 245)).sum() > 50, "blurred edges are partly transparent"
    out = tmp_path / "transparent.png"
    scene.save(out, *SIZE, progress=False, dof="coverage", background="transparent")
    assert out.read_bytes() == cli_png(tmp_path, "cli", "--dof", "coverage", "--background", "transparent")


def test_depth_is_the_view_depth_render_depth_writes(tmp_path):
    scene = standard_scene(mf.Scene(PDB)).style("licorice")
    image, depth = scene.render(*SIZE, depth=True, dof="coverage", background="transparent", supersample=1)
    assert depth.dtype == np.float32 and depth.shape == (SIZE[1], SIZE[0])
    out, npy = tmp_path / "cli.png", tmp_path / "cli.npy"
    cli("render", str(PDB), "-o", str(out), "--depth", str(npy), "--width", str(SIZE[0]), "--height", str(SIZE[1]),
        *VIEW_ARGS, "--focus-distance", "120", "--aperture", "10", "--style", "licorice", "--dof", "coverage",
        "--background", "transparent", "--supersample", "1")
    np.testing.assert_array_equal(np.load(npy), depth)
    # The sharp frame's depth, not the blurred image's: NaN exactly where the sharp frame is
    # empty.
    sharp = scene.render(*SIZE, background="transparent", supersample=1)
    assert np.array_equal(np.isnan(depth), sharp[..., 3] == 0)
    assert ((image[..., 3] > 0) & np.isnan(depth)).sum() > 50, "the blur reaches past the sharp silhouette"
    assert np.nanmin(depth) > 80 and np.nanmax(depth) < 160


def test_outlines_and_the_illustrative_look_read_as_the_command_line_reads_them(tmp_path):
    scene = standard_scene(mf.Scene(PDB))
    out = tmp_path / "outlined.png"
    scene.save(out, *SIZE, progress=False, dof="coverage", outline=True, outline_width=2, outline_color=(200, 0, 0))
    assert out.read_bytes() == cli_png(tmp_path, "cli", "--dof", "coverage", "--outline", "--outline-width", "2",
                                       "--outline-color", "200,0,0")
    look = scene.render(*SIZE, look="illustrative")
    assert tuple(look[0, 0]) == (255, 255, 255, 255), "the look's white background"
    assert not np.array_equal(look, scene.render(*SIZE, background=(255, 255, 255), shading="flat"))


def test_labels_and_distances_draw_what_the_command_line_draws(tmp_path):
    scene = standard_scene(mf.Scene(PDB)).label("resid 25 120", "{resname}{resid}").label("resid 60")
    scene.distance("resid 30 and name CA", "resid 160 and name CA")
    assert "labels=['resid 25 120:{resname}{resid}', 'resid 60']" in repr(scene)
    out = tmp_path / "labelled.png"
    scene.save(out, *SIZE, progress=False, dof="off")
    want = cli_png(tmp_path, "cli", "--dof", "off", "--label", "resid 25 120:{resname}{resid}", "--label", "resid 60",
                   "--distance", "resid 30 and name CA", "resid 160 and name CA")
    assert out.read_bytes() == want
    plain = standard_scene(mf.Scene(PDB)).render(*SIZE, dof="off")
    labelled = scene.render(*SIZE, dof="off", label_occluded=True)
    assert (np.asarray(plain) != np.asarray(labelled)).any(axis=2).sum() > 200
    with pytest.raises(ValueError, match="unknown label field"):
        scene.label("resid 25", "{resnum}")
    with pytest.raises(ValueError, match="resid 25 andd"):
        scene.label("resid 25 andd")


def test_the_stubs_and_the_native_module_name_the_same_things():
    import ast
    import importlib.resources

    package = importlib.resources.files("molfocus")
    assert package.joinpath("py.typed").is_file()
    stub = ast.parse(package.joinpath("_molfocus.pyi").read_text())
    functions = {n.name for n in stub.body if isinstance(n, ast.FunctionDef)}
    (scene_class,) = [n for n in stub.body if isinstance(n, ast.ClassDef)]
    methods = {n.name for n in scene_class.body if isinstance(n, ast.FunctionDef)}
    native = mf._molfocus
    assert functions == {n for n in dir(native) if not n.startswith("_") and n != "NativeScene"}
    assert methods == {n for n in dir(native.NativeScene) if not n.startswith("_")}


def test_the_renderers_log_stays_out_unless_asked_for():
    script = f"import molfocus as mf; mf.Scene({str(PDB)!r}).render(64, 36, supersample=1)"
    quiet = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert quiet.returncode == 0, quiet.stderr
    assert "WARN" not in quiet.stderr and "bevy_render" not in quiet.stderr, quiet.stderr
    mf.Scene(PDB).render(16, 16, supersample=1)  # this process's log is installed
    with pytest.raises(ValueError, match="before the first scene"):
        mf.set_log_level("warn")
    with pytest.raises(ValueError, match="use error, warn"):
        mf.set_log_level("loud")


def test_info_distance_is_mdanalysis_centroid_distance_in_every_frame():
    import json

    mda = pytest.importorskip("MDAnalysis")
    first, second = "resid 141 and name CA", "resid 10 to 12 and not hydrogen"
    universe = mda.Universe(str(PDB), str(DCD))
    a, b = universe.select_atoms(first), universe.select_atoms("resid 10:12 and not name H*")
    assert len(b) > 1, "a centroid of several atoms"
    want = [float(np.linalg.norm(a.positions.astype(np.float64).mean(axis=0) - b.positions.astype(np.float64).mean(axis=0)))
            for _ in universe.trajectory]
    got = json.loads(cli("info", str(PDB), "--traj", str(DCD), "--distance", first, second, "--json").stdout)
    assert got["frames"] == list(range(1, len(want) + 1)) and len(want) == 98
    assert np.allclose(got["distance"], want, atol=0.01)
    # The structure's own positions, without a trajectory.
    universe = mda.Universe(str(PDB))
    a, b = universe.select_atoms(first), universe.select_atoms("resid 10:12 and not name H*")
    own = float(np.linalg.norm(a.positions.mean(axis=0) - b.positions.mean(axis=0)))
    got = json.loads(cli("info", str(PDB), "--distance", first, second, "--json").stdout)
    assert got["frames"] == [] and abs(got["distance"][0] - own) < 0.01
