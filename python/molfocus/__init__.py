"""molfocus from Python: molecular images and movies with object-based depth of field.

A :class:`Scene` is a structure (read from a file, or handed over from MDAnalysis or mdtraj)
with the command line's options: styles, colours, camera and lens. ``render`` returns a NumPy
image, ``save`` writes the PNG ``molfocus render`` writes, ``record`` the movie ``molfocus
record`` records. Every option reads as the command line's does: ``dof="lens-mask"`` is
``--dof lens-mask``, ``background=(0, 0, 0)`` is ``--background 0,0,0``, and trajectory frames
count from 1. Rendering is headless (Vulkan; without a GPU, Mesa's lavapipe) and releases the
GIL while it draws.

>>> import molfocus as mf
>>> scene = mf.Scene("adk.pdb")
>>> scene.style("licorice", "resid 1 to 20")
>>> scene.lens(f_number=2.8, focus="resid 141")
>>> img = scene.render(640, 360, dof="coverage")   # numpy uint8, (360, 640, 4)
"""

from __future__ import annotations

import contextlib
import os
from typing import Any, Callable, Iterable, Iterator, Literal, Optional, Sequence, overload

import numpy as np

from . import _molfocus

__all__ = ["Scene", "Image", "render_options", "record_options", "set_log_level", "DofMode", "StyleName", "LogLevel"]

#: The depth-of-field modes (``--dof``).
DofMode = Literal["off", "coverage", "reference", "lens-mask", "bevy-gaussian", "bevy-bokeh"]
#: The styles (``--style``).
StyleName = Literal["spheres", "ball-and-stick", "licorice", "cartoon", "surface", "hidden"]
#: How much of the renderer's own log (Bevy, wgpu) reaches stderr.
LogLevel = Literal["error", "warn", "info", "debug", "trace"]


def set_log_level(level: LogLevel) -> None:
    """How much of the renderer's log (Bevy's and wgpu's, such as the note that the Vulkan
    driver renders in software) reaches stderr: ``"error"`` by default, so that a notebook
    shows only what went wrong; ``"warn"`` or more to see the rest. It holds for every scene of
    the process, so it is set before the first; molfocus's own messages (what a reader
    tolerated, a molecule cut by its periodic box) are printed whatever it is."""
    _molfocus.set_log_level(level)


# A notebook's output is the figure, not the adapter's warnings.
_molfocus.set_log_level("error")


def render_options() -> list:
    """The long options of ``molfocus render`` that :meth:`Scene.render` takes, as keywords
    with ``_`` for ``-`` (``focus_distance=`` is ``--focus-distance``)."""
    return list(_molfocus.render_options())


def record_options() -> list:
    """The long options of ``molfocus record`` that :meth:`Scene.record` takes."""
    return list(_molfocus.record_options())


class Image(np.ndarray):
    """An RGBA image, ``uint8`` of shape (height, width, 4), top row first, sRGB; in Jupyter
    it shows itself."""

    def _repr_png_(self) -> bytes:
        pixels = np.ascontiguousarray(self, dtype=np.uint8)
        if pixels.ndim != 3 or pixels.shape[2] != 4:
            raise ValueError(f"an image is (height, width, 4), not {pixels.shape}")
        height, width = pixels.shape[:2]
        return _molfocus.png(width, height, pixels.tobytes())


def _text(value: Any) -> str:
    """A value as the command line spells it: numbers as Python writes them (read back
    exactly), sequences comma-separated."""
    if isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{value!r} is a switch, not a value")
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return repr(float(value))
    if isinstance(value, (str, os.PathLike)):
        return os.fspath(value)
    if isinstance(value, (Sequence, np.ndarray)):
        return ",".join(_text(v) for v in value)
    raise ValueError(f"{value!r} is not a value the command line takes")


def _options(known: Iterable[str], what: str, **options: Any) -> list:
    """Keyword options as command-line arguments: ``None`` and ``False`` leave an option
    out, ``True`` gives a switch, a list repeats it."""
    known = set(known)
    argv = []
    for key, value in options.items():
        flag = key.replace("_", "-")
        if flag not in known:
            raise ValueError(f"{what} has no option {key!r} (it takes: {', '.join(sorted(k.replace('-', '_') for k in known))})")
        if value is None or value is False:
            continue
        if value is True:
            argv.append("--" + flag)
            continue
        values = value if isinstance(value, list) else [value]
        for v in values:
            argv += ["--" + flag, *(map(_text, v) if isinstance(v, _Values) else [_text(v)])]
    return argv


class _Values(tuple):
    """An option's several values after one flag (``--distance SEL1 SEL2``), where a plain
    tuple is one comma-separated value (``--eye X,Y,Z``)."""


def _point(value: Any, name: str) -> tuple:
    point = np.asarray(value, dtype=np.float64)
    if point.shape != (3,) or not np.all(np.isfinite(point)):
        raise ValueError(f"{name} must be three finite numbers, not {value!r}")
    return tuple(float(v) for v in point)


@contextlib.contextmanager
def progress_bar(show: bool, name: str, unit: str = "frame") -> Iterator[Optional[Callable[[int, int], None]]]:
    """A tqdm bar (a widget in a notebook) of a movie's frames or an image's lens samples,
    yielded as the ``report(done, total)`` the native side calls; the bar opens at the first
    report with something to count. ``None`` where ``show`` is false."""
    if not show:
        yield None
        return
    bars = []

    def report(done: int, total: int) -> None:
        if not bars:
            if not total:
                return
            from tqdm.auto import tqdm

            bars.append(tqdm(total=total, unit=unit, desc=os.path.basename(name) or name))
        bar = bars[0]
        if total and bar.total != total:
            bar.total = total
        bar.update(done - bar.n)

    try:
        yield report
    finally:
        for bar in bars:
            bar.close()


class Scene:
    """A structure and how to show it.

    ``Scene(path, trajectory=None, pbc=None)`` reads any file molfocus reads (PDB, mmCIF, GRO;
    plain, or gzip, bzip2, xz or zstd compressed); ``trajectory`` (XTC, DCD, multi-model PDB) is
    what ``frame=`` counts in. ``pbc`` shows molecules across the periodic box as ``--pbc``
    does: ``"whole"`` makes every molecule whole, ``"center:protein"`` also centres the protein
    in the box and wraps the rest around it (images, movies and :meth:`frame`; ``positions``
    stay the file's).
    """

    def __init__(self, path: "os.PathLike | str", trajectory: "Optional[os.PathLike | str]" = None,
                 pbc: Optional[str] = None):
        self._native = _molfocus.NativeScene.open(os.fspath(path))
        self._init(trajectory)
        self._source = {"path": os.path.abspath(os.fspath(path))}
        if pbc is not None:
            self._options["pbc"] = pbc

    def _init(self, trajectory) -> None:
        # Absolute, so that Dask workers started elsewhere read the same file.
        self._trajectory = None if trajectory is None else os.path.abspath(os.fspath(trajectory))
        self._styles: list = []
        self._labels: list = []
        self._distances: list = []
        self._options: dict = {}
        self._moved = False

    def _spec(self) -> dict:
        """What a Dask worker rebuilds this scene from (styles and options travel as
        ``record``'s arguments): the file it was read from (a path the workers can reach) or the
        columns it was handed, and its positions where they were set since."""
        return {**self._source, "positions": self.positions if self._moved else None}

    @classmethod
    def _from_spec(cls, spec: dict) -> "Scene":
        if "path" in spec:
            scene = cls(spec["path"])
        else:
            scene = cls._from_columns(spec["name"], spec["columns_positions"], **spec["columns"])
        if spec.get("positions") is not None:
            scene.positions = spec["positions"]
        return scene

    @classmethod
    def _from_columns(cls, name: str, positions: np.ndarray, **columns: Any) -> "Scene":
        scene = cls.__new__(cls)
        points = np.ascontiguousarray(positions, dtype=np.float32)
        if points.ndim != 2 or points.shape[1] != 3:
            raise ValueError(f"positions must have shape (N, 3), not {points.shape}")
        scene._native = _molfocus.NativeScene.from_columns(name=name, positions=points.tobytes(), **columns)
        scene._init(None)
        scene._source = {"name": name, "columns_positions": points, "columns": columns}
        return scene

    @classmethod
    def from_mdanalysis(cls, atoms: Any) -> "Scene":
        """A scene of an MDAnalysis Universe or AtomGroup at its current frame: the atoms'
        names, residues, chains (chain ids and segments), elements, B-factors, occupancies and
        positions. Residues and chains are grouped as molfocus groups them reading a file, so
        a Universe read from a file gives the scene of that file."""
        group = atoms.atoms

        def column(attribute, convert):
            try:
                values = getattr(group, attribute)
            except Exception:  # MDAnalysis raises NoDataError for a missing attribute
                return None
            return [convert(v) for v in values]

        record_types = column("record_types", str)
        segments = column("segids", str)
        # MDAnalysis names the one segment of a topology without segments "SYSTEM".
        if segments is not None and set(segments) == {"SYSTEM"}:
            segments = None
        filename = getattr(getattr(group, "universe", None), "filename", None)
        return cls._from_columns(
            os.path.basename(filename) if filename else "MDAnalysis",
            group.positions,
            names=column("names", str),
            residue_names=column("resnames", str),
            residue_numbers=column("resids", int),
            insertion_codes=column("icodes", str),
            chains=column("chainIDs", str),
            segments=segments,
            elements=column("elements", str),
            b_factors=column("tempfactors", float),
            occupancies=column("occupancies", float),
            serials=column("ids", int),
            hetero=None if record_types is None else [t == "HETATM" for t in record_types],
        )

    @classmethod
    def from_mdtraj(cls, trajectory: Any, frame: int = 1, elements: str = "names") -> "Scene":
        """A scene of an mdtraj Trajectory at ``frame`` (from 1): its topology's names,
        residues, chains, segments and serials, and the frame's positions (nm to Å).

        ``elements="names"`` (the default) infers each atom's element from its name and
        residue, as molfocus reads a file without an element column: mdtraj guesses elements
        from names alone and makes calcium of every alpha carbon (``CA``) and mercury of
        ``HG1``. ``elements="topology"`` takes the topology's (right where it read them from
        the file, a PSF or a prmtop)."""
        if elements not in ("names", "topology"):
            raise ValueError(f'elements must be "names" or "topology", not {elements!r}')
        count = trajectory.n_frames
        if not 1 <= frame <= count:
            raise ValueError(f"frame {frame}: the trajectory has frames 1 to {count}")
        atoms = list(trajectory.topology.atoms)
        positions = (trajectory.xyz[frame - 1].astype(np.float64) * 10.0).astype(np.float32)
        return cls._from_columns(
            "mdtraj",
            positions,
            names=[a.name for a in atoms],
            residue_names=[a.residue.name for a in atoms],
            residue_numbers=[int(a.residue.resSeq) for a in atoms],
            chains=[getattr(a.residue.chain, "chain_id", None) or "" for a in atoms],
            segments=[getattr(a.residue, "segment_id", "") or "" for a in atoms],
            elements=None if elements == "names" else ["" if a.element is None else a.element.symbol for a in atoms],
            serials=[int(a.serial) if a.serial is not None else i + 1 for i, a in enumerate(atoms)],
        )

    @property
    def atom_count(self) -> int:
        """The number of atoms."""
        return self._native.atom_count

    @property
    def positions(self) -> np.ndarray:
        """The atoms' positions, Å, float32 of shape (N, 3). Setting them (any array of that
        shape, e.g. ``universe.atoms.positions`` of another frame) moves the atoms."""
        return np.frombuffer(self._native.positions(), dtype=np.float32).reshape(-1, 3).copy()

    @positions.setter
    def positions(self, value: Any) -> None:
        points = np.ascontiguousarray(value, dtype=np.float32)
        if points.shape != (self.atom_count, 3):
            raise ValueError(f"positions must have shape ({self.atom_count}, 3), not {points.shape}")
        self._native.set_positions(points.tobytes())
        self._moved = True

    def style(self, name: StyleName, selection: Optional[str] = None) -> "Scene":
        """Adds a style, for every atom or for a selection in VMD's language, as ``--style
        NAME[:SELECTION]`` does (later styles win where they overlap). An unknown style or a
        selection that does not parse raises here."""
        text = name if selection is None else f"{name}:{selection}"
        _molfocus.check_style(text)
        self._styles.append(text)
        return self

    def label(self, selection: str, fmt: Optional[str] = None) -> "Scene":
        """Labels the residues of a selection (VMD's language), as ``--label SEL[:FORMAT]``
        does: ``{resname}{resid}`` at each CA by default; ``fmt`` may name ``{resname}``,
        ``{resid}``, ``{chain}``, ``{name}``, ``{index}``, ``{element}`` (the last three label
        each atom) beside free text. Labels are drawn crisp over every image and movie frame,
        following the atoms; ``label_occluded=True`` shows those the molecule hides. A
        selection that does not parse or an unknown field raises here."""
        text = selection if fmt is None else f"{selection}:{fmt}"
        _molfocus.check_label(text)
        self._labels.append(text)
        return self

    def distance(self, first: str, second: str) -> "Scene":
        """Draws the distance between two selections' centres (one atom each: the atoms') as a
        dashed line captioned with its length in Å, as ``--distance SEL1 SEL2`` does."""
        self._distances.append(_Values((first, second)))
        return self

    def close(self) -> None:
        """Lets the scene's renderer, Vulkan device and thread go; later calls raise
        ``RuntimeError``. ``with mf.Scene(path) as scene:`` closes it at the block's end."""
        self._native.close()

    def __enter__(self) -> "Scene":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    def __repr__(self) -> str:
        source = os.path.basename(self._source["path"]) if "path" in self._source else self._source["name"]
        parts = [repr(source), f"{self.atom_count} atoms"]
        if self._trajectory is not None:
            parts.append(f"trajectory={os.path.basename(self._trajectory)!r}")
        if self._styles:
            parts.append(f"styles={self._styles!r}")
        if self._labels:
            parts.append(f"labels={self._labels!r}")
        eye, target = self._options.get("eye"), self._options.get("target")
        parts.append("camera=framed" if eye is None and target is None else f"camera=(eye={eye}, target={target})")
        parts += [f"{k}={v!r}" for k, v in self._options.items() if k not in ("eye", "target", "up", "fov") and v is not None]
        return f"Scene({', '.join(parts)})"

    def color(self, scheme: "str | Sequence[int]") -> "Scene":
        """Colours by a scheme (``element``, ``chain``, ``residue``, ...) or one colour (r, g, b)."""
        self._options["color"] = scheme
        return self

    def camera(self, eye=None, target=None, up=(0.0, 1.0, 0.0), fov: Optional[float] = None) -> "Scene":
        """Places the camera (Å); what is left out is framed on the molecule."""
        self._options.update(
            eye=None if eye is None else _point(eye, "eye"),
            target=None if target is None else _point(target, "target"),
            up=_point(up, "up"),
            fov=fov,
        )
        return self

    def frame(self, selection: str, fov: Optional[float] = None, frame: Optional[int] = None) -> "Scene":
        """Points the camera at a selection's atoms, near enough that they fill the view:
        where the atoms are now, or where trajectory frame ``frame`` (from 1, as
        ``render(frame=)`` counts) puts them."""
        fov = 40.0 if fov is None else float(fov)
        frame = None if frame is None else int(frame)
        eye, target = self._native.framing(selection, fov, self._trajectory, frame, self._options.get("pbc"))
        return self.camera(eye=eye, target=target, fov=fov)

    def lens(self, f_number=None, focus: Optional[str] = None, focus_distance=None, aperture=None) -> "Scene":
        """The lens: an f-number (35 mm equivalent) or an aperture radius (Å), focused on a
        selection or at a distance (Å)."""
        self._options.update(f_number=f_number, focus=focus, focus_distance=focus_distance, aperture=aperture)
        return self

    def _argv(self, options: dict, known: Iterable[str], what: str, skip: Iterable[str] = ()) -> list:
        """The scene's options that ``what`` takes (a movie's camera is its path's or the
        turntable's) but those in ``skip``, then ``options``, each of which it must take."""
        known = list(known)
        scene = {k: v for k, v in self._options.items() if k.replace("_", "-") in known and k not in skip}
        if self._styles:
            scene["style"] = list(self._styles)
        if self._labels:
            scene["label"] = list(self._labels)
        if self._distances:
            scene["distance"] = list(self._distances)
        return _options(known, what, **{**scene, **options})

    def _render_argv(self, width: int, height: int, options: dict) -> list:
        if options.get("frame") is not None and "traj" not in options:
            options = {**options, "traj": self._trajectory}
        return self._argv({"width": width, "height": height, **options}, render_options(), "render")

    @overload
    def render(self, width: int = ..., height: int = ..., *, depth: Literal[False] = ..., **options: Any) -> Image: ...

    @overload
    def render(self, width: int = ..., height: int = ..., *, depth: Literal[True], **options: Any) -> tuple[Image, np.ndarray]: ...

    def render(self, width: int = 1280, height: int = 720, *, depth: bool = False, **options: Any) -> "Image | tuple[Image, np.ndarray]":
        """An image, as ``molfocus render`` with these options draws it (``dof``, ``frame``,
        ``supersample``, ``background``, ``samples``, ``shading``, ``ao`` and every other
        option of :func:`render_options`). Returns a :class:`Image`; with ``depth=True``,
        ``(image, depth)``: the sharp frame's view depth that ``render --depth`` writes
        (``float32`` of shape (height, width), Å along the camera's forward axis from the eye,
        NaN where nothing is drawn, at the pixels' centres, whatever the mode)."""
        argv = self._render_argv(width, height, options)
        if depth:
            w, h, rgba, z = self._native.render_with_depth(argv)
            image = np.frombuffer(rgba, dtype=np.uint8).reshape(h, w, 4).copy().view(Image)
            return image, np.frombuffer(z, dtype="<f4").reshape(h, w).astype(np.float32)
        w, h, rgba = self._native.render(argv)
        return np.frombuffer(rgba, dtype=np.uint8).reshape(h, w, 4).copy().view(Image)

    def save(self, path: "os.PathLike | str", width: int = 1280, height: int = 720, progress: bool = True,
             **options: Any) -> None:
        """Writes the PNG ``molfocus render -o PATH`` writes with these options. A reference
        image shows a progress bar of its lens samples (``progress``); Ctrl-C
        (KeyboardInterrupt) stops it between them, writing nothing."""
        with progress_bar(progress, os.fspath(path), unit="sample") as report:
            self._native.save(os.fspath(path), self._render_argv(width, height, options), report)

    def record(self, output: "os.PathLike | str", path: "Optional[os.PathLike | str]" = None,
               turntable: Optional[float] = None, client: Any = None, progress: bool = True,
               **options: Any) -> None:
        """Records a movie (.mp4, .gif, or a PNG pattern such as ``frames/%05d.png``), as
        ``molfocus record`` does, along a camera path file (its keyframes hold camera and lens)
        or turning ``turntable`` degrees (with the scene's lens: ``focus``, ``f_number`` or
        ``aperture``). Styles and colours are the scene's.

        ``client``, a ``dask.distributed.Client``, renders frame ranges on its workers (each
        with its own renderer; they read the scene's files from the same paths) and writes the
        movie here: the same frames ``record`` writes alone. ``progress`` shows a tqdm bar of
        frames done and the time left. Ctrl-C (KeyboardInterrupt) stops the movie before its
        next frame and leaves nothing under ``output``."""
        if (path is None) == (turntable is None):
            raise ValueError("record takes a camera path file (path=) or a turntable (turntable=), one of them")
        if self._trajectory is not None and "traj" not in options:
            options = {**options, "traj": self._trajectory}
        # A path's keyframes hold its lens; a turntable takes the scene's.
        skip = ("focus", "f_number", "aperture") if path is not None else ()
        argv = self._argv({"output": output, "turntable": turntable, **options}, record_options(), "record", skip)
        source = os.path.abspath(os.fspath(path)) if path is not None else "scene"
        if client is not None:
            from . import distributed

            distributed.record(self, client, source, argv, os.fspath(output), progress)
            return
        with progress_bar(progress, os.fspath(output)) as report:
            self._native.record(source, argv, report)
