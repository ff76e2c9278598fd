//! The native module of the molfocus Python package (`molfocus._molfocus`). A scene lives on
//! a thread of its own, because Bevy's app cannot move between threads; each call hands that
//! thread its work and waits with the interpreter released, so a render never holds the GIL.
//! A panic on that thread (no Vulkan device, a bug) becomes a `RuntimeError`, never a crash of
//! the interpreter.

use glam::Vec3;
use molfocus::cli::record::Watch;
use molfocus::cli::script::{self, ScriptScene};
use molfocus::headless::RenderError;
use molfocus::structure::LoadError;
use molfocus::structure::table::AtomColumns;
use pyo3::exceptions::{PyFileNotFoundError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyBytes;
use std::error::Error;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::Mutex;
use std::sync::atomic::Ordering::SeqCst;
use std::sync::mpsc::{Receiver, RecvTimeoutError, Sender, channel};
use std::thread::JoinHandle;
use std::time::Duration;

/// Why a call failed, as the Python exception it raises.
enum Failure {
    Value(String),
    NotFound(String),
    Runtime(String),
}

impl Failure {
    /// The exception for an error of molfocus: a missing file, no usable GPU, or bad input.
    fn of(error: &(dyn Error + 'static)) -> Self {
        let message = error.to_string();
        let mut cause: Option<&(dyn Error + 'static)> = Some(error);
        while let Some(e) = cause {
            if let Some(LoadError::Io { source, .. }) = e.downcast_ref::<LoadError>()
                && source.kind() == std::io::ErrorKind::NotFound
            {
                return Failure::NotFound(message);
            }
            if let Some(RenderError::NotReady(_)) = e.downcast_ref::<RenderError>() {
                return Failure::Runtime(message);
            }
            cause = e.source();
        }
        Failure::Value(message)
    }

    fn into_py(self) -> PyErr {
        match self {
            Failure::Value(m) => PyValueError::new_err(m),
            Failure::NotFound(m) => PyFileNotFoundError::new_err(m),
            Failure::Runtime(m) => PyRuntimeError::new_err(m),
        }
    }
}

type Outcome<T> = Result<T, Failure>;
type Job = Box<dyn FnOnce(&mut Option<ScriptScene>) + Send>;

fn panic_message(payload: Box<dyn std::any::Any + Send>) -> String {
    let text = payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into());
    format!(
        "molfocus's renderer stopped: {text} (is a Vulkan driver installed? Without a GPU: Mesa's lavapipe, Debian package mesa-vulkan-drivers)"
    )
}

/// Runs `work` on the scene's thread, catching a panic there.
fn guarded<T>(work: impl FnOnce() -> Outcome<T>) -> Outcome<T> {
    catch_unwind(AssertUnwindSafe(work)).unwrap_or_else(|payload| Err(Failure::Runtime(panic_message(payload))))
}

/// A scene on its own thread; the Python class `molfocus.Scene` wraps it.
#[pyclass(module = "molfocus._molfocus")]
struct NativeScene {
    /// The scene's thread's inbox; `None` once closed.
    jobs: Mutex<Option<Sender<Job>>>,
    thread: Mutex<Option<JoinHandle<()>>>,
    atoms: usize,
}

impl NativeScene {
    /// Starts the scene's thread, building the scene there.
    fn start(
        py: Python<'_>,
        build: impl FnOnce() -> Result<ScriptScene, Box<dyn Error>> + Send + 'static,
    ) -> PyResult<Self> {
        let (jobs, inbox) = channel::<Job>();
        let (built, outcome) = channel();
        let thread = std::thread::Builder::new()
            .name("molfocus-scene".into())
            .spawn(move || {
                let mut scene = None;
                let result = guarded(|| build().map_err(|e| Failure::of(e.as_ref()))).map(|s| {
                    let atoms = s.atom_count();
                    scene = Some(s);
                    atoms
                });
                let _ = built.send(result);
                for job in inbox {
                    job(&mut scene);
                }
            })
            .map_err(|e| PyRuntimeError::new_err(format!("cannot start the scene's thread: {e}")))?;
        let atoms = py
            .detach(move || outcome.recv())
            .map_err(|_| PyRuntimeError::new_err("the scene's thread stopped"))?
            .map_err(Failure::into_py)?;
        Ok(Self { jobs: Mutex::new(Some(jobs)), thread: Mutex::new(Some(thread)), atoms })
    }

    /// Hands `work` to the scene's thread, catching a panic there (which leaves the scene
    /// unusable: later calls raise); its outcome comes on the receiver.
    fn submit<T: Send + 'static>(
        &self,
        work: impl FnOnce(&mut ScriptScene) -> Result<T, Box<dyn Error>> + Send + 'static,
    ) -> PyResult<Receiver<Outcome<T>>> {
        let (done, outcome) = channel();
        let job: Job = Box::new(move |scene: &mut Option<ScriptScene>| {
            let result = match scene.as_mut() {
                Some(s) => guarded(|| work(s).map_err(|e| Failure::of(e.as_ref()))),
                None => Err(Failure::Runtime("this scene's renderer stopped after an earlier failure".into())),
            };
            if matches!(result, Err(Failure::Runtime(_))) {
                *scene = None;
            }
            let _ = done.send(result);
        });
        let jobs = self.jobs.lock().unwrap_or_else(|e| e.into_inner());
        let jobs = jobs.as_ref().ok_or_else(|| PyRuntimeError::new_err("this scene is closed"))?;
        jobs.send(job).map_err(|_| stopped())?;
        Ok(outcome)
    }

    /// Runs `work` on the scene's thread and waits for it with the interpreter released.
    fn call<T: Send + 'static>(
        &self,
        py: Python<'_>,
        work: impl FnOnce(&mut ScriptScene) -> Result<T, Box<dyn Error>> + Send + 'static,
    ) -> PyResult<T> {
        let outcome = self.submit(work)?;
        py.detach(move || outcome.recv()).map_err(|_| stopped())?.map_err(Failure::into_py)
    }

    /// [`NativeScene::call`] for a recording: while it runs, `progress(done, total)` is called
    /// with its frame counts every tenth of a second, and Ctrl-C (or any exception `progress`
    /// raises) stops it before its next frame, waits for it to clean up (nothing is left under
    /// the output's name) and raises that exception.
    fn call_watched(
        &self,
        py: Python<'_>,
        progress: Option<Py<PyAny>>,
        work: impl FnOnce(&mut ScriptScene, &Watch) -> Result<(), Box<dyn Error>> + Send + 'static,
    ) -> PyResult<()> {
        let watch = Arc::new(Watch { quiet: true, ..Watch::default() });
        let job_watch = watch.clone();
        let mut outcome = self.submit(move |scene| work(scene, &job_watch))?;
        loop {
            // The receiver goes to the detached wait and back: it may not be shared.
            let received;
            (received, outcome) = py.detach(move || (outcome.recv_timeout(Duration::from_millis(100)), outcome));
            match received {
                Ok(result) => {
                    let report =
                        progress.as_ref().map(|p| p.call1(py, (watch.done.load(SeqCst), watch.total.load(SeqCst))));
                    result.map_err(Failure::into_py)?;
                    return report.transpose().map(|_| ());
                }
                Err(RecvTimeoutError::Disconnected) => return Err(stopped()),
                Err(RecvTimeoutError::Timeout) => {}
            }
            let counts = (watch.done.load(SeqCst), watch.total.load(SeqCst));
            let interrupted = py.check_signals().and_then(|()| match &progress {
                Some(progress) => progress.call1(py, counts).map(|_| ()),
                None => Ok(()),
            });
            if let Err(interruption) = interrupted {
                watch.cancel.store(true, SeqCst);
                let _ = py.detach(move || outcome.recv());
                return Err(interruption);
            }
        }
    }
}

/// The error of a scene whose thread is gone.
fn stopped() -> PyErr {
    PyRuntimeError::new_err("this scene's renderer has stopped")
}

/// Little-endian f32 triples as points.
fn points(bytes: &[u8]) -> PyResult<Vec<Vec3>> {
    if !bytes.len().is_multiple_of(12) {
        return Err(PyValueError::new_err("positions: expected float32 triples"));
    }
    let value = |b: &[u8]| f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
    Ok(bytes.chunks_exact(12).map(|p| Vec3::new(value(&p[0..4]), value(&p[4..8]), value(&p[8..12]))).collect())
}

#[pymethods]
impl NativeScene {
    /// A scene of a structure file, read as `molfocus render` reads it.
    #[staticmethod]
    fn open(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        Self::start(py, move || ScriptScene::open(&path))
    }

    /// A scene of a structure handed over as columns (one entry an atom).
    #[staticmethod]
    #[pyo3(signature = (name, names, residue_names, residue_numbers, positions, insertion_codes=None, chains=None, segments=None, elements=None, b_factors=None, occupancies=None, serials=None, hetero=None))]
    fn from_columns(
        py: Python<'_>,
        name: String,
        names: Vec<String>,
        residue_names: Vec<String>,
        residue_numbers: Vec<i32>,
        positions: &[u8],
        insertion_codes: Option<Vec<String>>,
        chains: Option<Vec<String>>,
        segments: Option<Vec<String>>,
        elements: Option<Vec<String>>,
        b_factors: Option<Vec<f32>>,
        occupancies: Option<Vec<f32>>,
        serials: Option<Vec<i32>>,
        hetero: Option<Vec<bool>>,
    ) -> PyResult<Self> {
        let columns = AtomColumns {
            names,
            residue_names,
            residue_numbers,
            insertion_codes,
            chains,
            segments,
            elements,
            positions: points(positions)?,
            b_factors,
            occupancies,
            serials,
            hetero,
        };
        Self::start(py, move || ScriptScene::from_columns(&name, &columns))
    }

    /// The number of atoms.
    #[getter]
    fn atom_count(&self) -> usize {
        self.atoms
    }

    /// The positions as little-endian float32 triples, Å.
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let positions = self.call(py, |scene| Ok(scene.positions()))?;
        let bytes: Vec<u8> = positions.iter().flat_map(|p| p.to_array()).flat_map(f32::to_le_bytes).collect();
        Ok(PyBytes::new(py, &bytes))
    }

    /// Ends the scene: its renderer and Vulkan device are let go and its thread stops (after
    /// the call in hand, if any). Later calls raise; closing twice does nothing.
    fn close(&self, py: Python<'_>) {
        drop(self.jobs.lock().unwrap_or_else(|e| e.into_inner()).take());
        if let Some(thread) = self.thread.lock().unwrap_or_else(|e| e.into_inner()).take() {
            let _ = py.detach(move || thread.join());
        }
    }

    /// Moves every atom (little-endian float32 triples, Å).
    fn set_positions(&self, py: Python<'_>, positions: &[u8]) -> PyResult<()> {
        let positions = points(positions)?;
        self.call(py, move |scene| scene.set_positions(&positions))
    }

    /// The eye and target framing a selection, where the atoms are now or at a trajectory
    /// frame (from 1), shown as `pbc` (`--pbc`'s words) shows them.
    #[pyo3(signature = (selection, fov, trajectory=None, frame=None, pbc=None))]
    fn framing(
        &self,
        py: Python<'_>,
        selection: String,
        fov: f32,
        trajectory: Option<PathBuf>,
        frame: Option<i64>,
        pbc: Option<String>,
    ) -> PyResult<([f32; 3], [f32; 3])> {
        let (eye, target) = self.call(py, move |scene| {
            let pbc = pbc.as_deref().unwrap_or("off").parse().map_err(|e: String| e)?;
            scene.framing(&selection, fov, trajectory.as_deref(), frame, &pbc)
        })?;
        Ok((eye.to_array(), target.to_array()))
    }

    /// An image, as `molfocus render` with these options draws it: (width, height, RGBA bytes).
    fn render<'py>(&self, py: Python<'py>, options: Vec<String>) -> PyResult<(u32, u32, Bound<'py, PyBytes>)> {
        let frame = self.call(py, move |scene| scene.render(&options))?;
        Ok((frame.width, frame.height, PyBytes::new(py, &frame.rgba)))
    }

    /// The image of `render` and the sharp frame's view depth `molfocus render --depth` writes:
    /// (width, height, RGBA bytes, little-endian float32 depths, Å, NaN where nothing is drawn).
    fn render_with_depth<'py>(
        &self,
        py: Python<'py>,
        options: Vec<String>,
    ) -> PyResult<(u32, u32, Bound<'py, PyBytes>, Bound<'py, PyBytes>)> {
        let (frame, depth) = self.call(py, move |scene| scene.render_with_depth(&options))?;
        let depth: Vec<u8> = depth.iter().flat_map(|d| d.to_le_bytes()).collect();
        Ok((frame.width, frame.height, PyBytes::new(py, &frame.rgba), PyBytes::new(py, &depth)))
    }

    /// The image as `molfocus render -o PATH` writes it; `progress(done, total)` hears of the
    /// reference's lens samples as they are drawn, and Ctrl-C stops it between them, before
    /// anything is written.
    #[pyo3(signature = (path, options, progress=None))]
    fn save(&self, py: Python<'_>, path: PathBuf, options: Vec<String>, progress: Option<Py<PyAny>>) -> PyResult<()> {
        self.call_watched(py, progress, move |scene, watch| {
            let frame = scene.render_watched(&options, watch)?;
            molfocus::cli::io::save_png(&frame.to_image(), &path)
        })
    }

    /// For `python/bench.py`: the seconds of `frames` renders by a renderer made as `molfocus
    /// render` makes its one.
    fn command_line_frame_times(&self, py: Python<'_>, options: Vec<String>, frames: usize) -> PyResult<Vec<f64>> {
        let times = self.call(py, move |scene| scene.command_line_frame_times(&options, frames))?;
        Ok(times.iter().map(|t| t.as_secs_f64()).collect())
    }

    /// A movie, as `molfocus record` with these options records it; `progress(done, total)`
    /// hears of its frames, and Ctrl-C stops it.
    #[pyo3(signature = (input, options, progress=None))]
    fn record(&self, py: Python<'_>, input: String, options: Vec<String>, progress: Option<Py<PyAny>>) -> PyResult<()> {
        self.call_watched(py, progress, move |scene, watch| scene.record(&input, &options, watch))
    }

    /// The frames a movie of these `record` options has, all shards together.
    fn frame_count(&self, py: Python<'_>, input: String, options: Vec<String>) -> PyResult<usize> {
        self.call(py, move |scene| scene.frame_count(&input, &options))
    }

    /// The structure file the scene was read from, if any.
    #[getter]
    fn path(&self, py: Python<'_>) -> PyResult<Option<PathBuf>> {
        self.call(py, |scene| Ok(scene.path().cloned()))
    }
}

/// RGBA bytes as PNG bytes, encoded as `molfocus render` encodes them.
#[pyfunction]
fn png<'py>(py: Python<'py>, width: u32, height: u32, rgba: Vec<u8>) -> PyResult<Bound<'py, PyBytes>> {
    let png = script::png_bytes(width, height, rgba).map_err(PyValueError::new_err)?;
    Ok(PyBytes::new(py, &png))
}

/// The long options of `molfocus render` a scene's `render` takes.
#[pyfunction]
fn render_options() -> Vec<String> {
    script::render_options()
}

/// The long options of `molfocus record` a scene's `record` takes.
#[pyfunction]
fn record_options() -> Vec<String> {
    script::record_options()
}

/// Checks a `--style NAME[:SELECTION]` as the command line reads it (the name, the selection's
/// syntax), so that a script hears of a mistake where it made it.
#[pyfunction]
fn check_style(text: &str) -> PyResult<()> {
    script::check_style(text).map_err(PyValueError::new_err)
}

/// Checks a `--label SEL[:FORMAT]` as the command line reads it (the selection's syntax, the
/// format's fields).
#[pyfunction]
fn check_label(text: &str) -> PyResult<()> {
    script::check_label(text).map_err(PyValueError::new_err)
}

/// How much of the renderer's log (Bevy, wgpu) reaches stderr: `error`, `warn`, `info`,
/// `debug` or `trace`, for the scenes of this process; before its first scene.
#[pyfunction]
fn set_log_level(level: &str) -> PyResult<()> {
    molfocus::headless::set_log_level(level).map_err(PyValueError::new_err)
}

/// `molfocus join FOLDER -o OUTPUT`: the movie from a folder of finished shards.
#[pyfunction]
fn join(py: Python<'_>, folder: PathBuf, output: String) -> PyResult<()> {
    let joined = py.detach(move || script::join(&folder, &output).map_err(|e| e.to_string()));
    joined.map_err(PyValueError::new_err)
}

#[pymodule]
fn _molfocus(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<NativeScene>()?;
    module.add_function(wrap_pyfunction!(join, module)?)?;
    module.add_function(wrap_pyfunction!(check_style, module)?)?;
    module.add_function(wrap_pyfunction!(check_label, module)?)?;
    module.add_function(wrap_pyfunction!(set_log_level, module)?)?;
    module.add_function(wrap_pyfunction!(png, module)?)?;
    module.add_function(wrap_pyfunction!(render_options, module)?)?;
    module.add_function(wrap_pyfunction!(record_options, module)?)?;
    Ok(())
}
