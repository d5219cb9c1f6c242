//! Broadcasting numpy arguments against each other, parallel evaluation, and the conversion of
//! results and errors back to Python.

use numpy::ndarray::{ArrayD, ArrayViewD, IxDyn};
use numpy::{AllowTypeChange, IntoPyArray, PyArrayLike};
use pitted::Direction;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

/// Four float64 arrays `(theta_i, phi_i, theta_o, phi_o)`.
pub(crate) type Angles4 = (Py<PyAny>, Py<PyAny>, Py<PyAny>, Py<PyAny>);

/// Any array-like argument, converted to float64 (numpy's `asarray(x, dtype=float64)`).
pub(crate) type ArrayArg<'py> = PyArrayLike<'py, f64, IxDyn, AllowTypeChange>;

/// Elements per work item; arrays from [`PARALLEL_MIN`] elements up are evaluated in parallel.
pub(crate) const CHUNK: usize = 1024;
pub(crate) const PARALLEL_MIN: usize = 4096;

pub(crate) fn value_error(e: pitted::Error) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// One operand, broadcast to the common shape and read by flat (C-order) index.
pub(crate) enum Operand<'a> {
    Const(f64),
    Slice(&'a [f64]),
    Owned(Vec<f64>),
}

impl Operand<'_> {
    #[inline]
    pub(crate) fn at(&self, k: usize) -> f64 {
        match self {
            Operand::Const(v) => *v,
            Operand::Slice(s) => s[k],
            Operand::Owned(v) => v[k],
        }
    }
    pub(crate) fn constant(&self) -> Option<f64> {
        match self {
            Operand::Const(v) => Some(*v),
            _ => None,
        }
    }
}

/// numpy's broadcasting rule; the error names the operands (0-d ones left out) and their shapes.
pub(crate) fn broadcast_shape(shapes: &[&[usize]], names: &[&str]) -> PyResult<Vec<usize>> {
    let ndim = shapes.iter().map(|s| s.len()).max().unwrap_or(0);
    let mut out = vec![1usize; ndim];
    for s in shapes {
        for (k, &d) in s.iter().rev().enumerate() {
            let slot = &mut out[ndim - 1 - k];
            if *slot == 1 {
                *slot = d;
            } else if d != 1 && d != *slot {
                let text: Vec<String> = shapes
                    .iter()
                    .zip(names)
                    .filter(|(s, _)| !s.is_empty())
                    .map(|(s, name)| {
                        let dims: Vec<String> = s.iter().map(|d| d.to_string()).collect();
                        if dims.len() == 1 {
                            format!("{name} ({},)", dims[0])
                        } else {
                            format!("{name} ({})", dims.join(", "))
                        }
                    })
                    .collect();
                return Err(PyValueError::new_err(format!(
                    "operands could not be broadcast together: {}",
                    text.join(", ")
                )));
            }
        }
    }
    Ok(out)
}

pub(crate) fn operand<'a>(view: &'a ArrayViewD<'a, f64>, shape: &[usize]) -> Operand<'a> {
    if view.len() == 1 {
        return Operand::Const(*view.iter().next().expect("one element"));
    }
    if view.shape() == shape {
        if let Some(s) = view.as_slice() {
            return Operand::Slice(s);
        }
    }
    let b = view.broadcast(IxDyn(shape)).expect("shape checked");
    Operand::Owned(b.iter().copied().collect())
}

/// Broadcasts the views (named for errors); returns the common shape and the operands.
pub(crate) fn broadcast<'a>(
    views: &'a [ArrayViewD<'a, f64>],
    names: &[&str],
) -> PyResult<(Vec<usize>, Vec<Operand<'a>>)> {
    let shapes: Vec<&[usize]> = views.iter().map(|v| v.shape()).collect();
    let shape = broadcast_shape(&shapes, names)?;
    let ops = views.iter().map(|v| operand(v, &shape)).collect();
    Ok((shape, ops))
}

/// The names of the four direction operands, in the order [`directions`] reads them.
const DIRECTION_NAMES: [&str; 4] = ["theta_i", "phi_i", "theta_o", "phi_o"];

/// Broadcasts the four direction angles `(theta_i, phi_i, theta_o, phi_o)` (operands 0 to 3, read
/// by [`directions`]) with the named `extra` views (operands 4 on) and hands the common shape and
/// the operands to `body`: the argument handling of every function of directions.
pub(crate) fn broadcast_directions<R>(
    angles: [&ArrayArg<'_>; 4],
    extra: &[(&str, ArrayViewD<'_, f64>)],
    body: impl FnOnce(&[usize], &[Operand<'_>]) -> PyResult<R>,
) -> PyResult<R> {
    let mut views: Vec<ArrayViewD<'_, f64>> = angles.iter().map(|a| a.as_array()).collect();
    let mut names = DIRECTION_NAMES.to_vec();
    for (name, view) in extra {
        views.push(view.clone());
        names.push(name);
    }
    let (shape, ops) = broadcast(&views, &names)?;
    body(&shape, &ops)
}

/// Declares a `#[pyfunction]` of the four direction angles `(theta_i, phi_i, theta_o, phi_o)`
/// (array-likes, the first four positional arguments) followed by `$arg`s: the one declaration of
/// the direction arguments of `brdf`, `brdf_parts`, `oren_nayar` and `lambert`. The body sees the
/// angles as `$angles`, in the order [`broadcast_directions`] takes them. The attributes (docs,
/// `#[pyo3(signature = ...)]`) are passed through.
macro_rules! directions_function {
    ($(#[$attr:meta])* fn $name:ident($py:ident, $angles:ident; $($arg:ident: $ty:ty),* $(,)?)
        -> $ret:ty $body:block) => {
        #[pyfunction]
        $(#[$attr])*
        #[allow(clippy::too_many_arguments)]
        pub(crate) fn $name<'py>(
            $py: Python<'py>,
            theta_i: ArrayArg<'py>,
            phi_i: ArrayArg<'py>,
            theta_o: ArrayArg<'py>,
            phi_o: ArrayArg<'py>,
            $($arg: $ty),*
        ) -> PyResult<$ret> {
            let $angles = [&theta_i, &phi_i, &theta_o, &phi_o];
            $body
        }
    };
}
pub(crate) use directions_function;

/// How often a call that runs without the GIL looks for a signal (Ctrl-C) on the Python side.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// Arrays of at most this many elements of a deterministic model are evaluated on the calling
/// thread (see [`interruptible`]): a thread costs ~100 µs, ten exact BRDF values ~30 µs, and
/// 64 of the slowest deterministic model (the glossy one, ~13 ms) take 0.4 s.
const INLINE_CHEAP: usize = 64;

/// The `units` of [`interruptible`] for `n` elements: 1 (this thread) for up to [`INLINE_CHEAP`]
/// elements of a `cheap` (deterministic) evaluation, else `n`.
pub(crate) fn units(n: usize, cheap: bool) -> usize {
    if cheap && n <= INLINE_CHEAP {
        1
    } else {
        n
    }
}

/// Runs `work` without the GIL on a thread of its own while this thread checks for signals every
/// [`SIGNAL_POLL`]: on Ctrl-C (or any signal handler that raises) the flag passed to `work` is
/// set, `work` is waited for (it stops at its next check of the flag), and the handler's
/// exception (`KeyboardInterrupt`) is returned. Without this a long evaluation (path-traced
/// arrays, fits) ignored Ctrl-C until it had finished. `units` is how many pieces `work` checks
/// the flag between (elements, fits, bands): with no more than the threads that run them, all
/// start at once and none could be skipped, so `work` runs on this thread as before (a thread per
/// call made a scalar `brdf` 10× slower, 48 µs against 4.6).
pub(crate) fn interruptible<T, W>(py: Python<'_>, units: usize, work: W) -> PyResult<T>
where
    T: Send,
    W: FnOnce(&AtomicBool) -> T + Send,
{
    let cancel = AtomicBool::new(false);
    if units <= rayon::current_num_threads() {
        return Ok(py.detach(|| work(&cancel)));
    }
    std::thread::scope(|scope| {
        let (done, finished) = std::sync::mpsc::channel::<()>();
        // (a receiver is not Sync; the waits below run without the GIL on this thread)
        let finished = std::sync::Mutex::new(finished);
        let cancel = &cancel;
        let handle = scope.spawn(move || {
            let out = work(cancel);
            let _ = done.send(());
            out
        });
        let join = |handle: std::thread::ScopedJoinHandle<'_, T>| {
            handle
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
        };
        loop {
            let over = py.detach(|| {
                !matches!(
                    finished
                        .lock()
                        .expect("only this thread waits")
                        .recv_timeout(SIGNAL_POLL),
                    Err(std::sync::mpsc::RecvTimeoutError::Timeout)
                )
            });
            if over {
                return Ok(py.detach(|| join(handle)));
            }
            if let Err(signal) = py.check_signals() {
                cancel.store(true, Ordering::Relaxed);
                py.detach(|| join(handle));
                return Err(signal);
            }
        }
    })
}

/// Evaluates `f(state, index, out)` for every index in `0..n`, `k` outputs each, in parallel for
/// large `n`; one `state` (a model cache) per work item. Returns the outputs interleaved, or the
/// error of the smallest failing index (deterministic, whatever the scheduling). Once `cancel` is
/// set no further element starts (the result is then meaningless; [`interruptible`] drops it).
pub(crate) fn evaluate<S, M, F>(
    n: usize,
    k: usize,
    cancel: &AtomicBool,
    make: M,
    f: F,
) -> Result<Vec<f64>, pitted::Error>
where
    M: Fn() -> S + Sync,
    F: Fn(&mut S, usize, &mut [f64]) -> Result<(), pitted::Error> + Sync,
{
    let mut out = vec![0.0; n * k];
    if k == 0 || n == 0 {
        return Ok(out);
    }
    let failed = AtomicUsize::new(usize::MAX);
    let run = |c: usize, chunk: &mut [f64]| {
        let start = c * CHUNK;
        if failed.load(Ordering::Relaxed) < start {
            return;
        }
        let mut state = make();
        for (j, slot) in chunk.chunks_mut(k).enumerate() {
            if cancel.load(Ordering::Relaxed) {
                return;
            }
            if f(&mut state, start + j, slot).is_err() {
                failed.fetch_min(start + j, Ordering::Relaxed);
                return;
            }
        }
    };
    if n >= PARALLEL_MIN && rayon::current_num_threads() > 1 {
        out.par_chunks_mut(CHUNK * k)
            .enumerate()
            .for_each(|(c, chunk)| run(c, chunk));
    } else {
        out.chunks_mut(CHUNK * k)
            .enumerate()
            .for_each(|(c, chunk)| run(c, chunk));
    }
    let bad = failed.into_inner();
    if bad != usize::MAX {
        let mut state = make();
        let mut tmp = vec![0.0; k];
        return Err(match f(&mut state, bad, &mut tmp) {
            Err(e) => e,
            Ok(()) => pitted::Error::invalid("evaluation", "failed"),
        });
    }
    Ok(out)
}

/// A float64 array of `shape` from a flat C-order vector; a numpy float64 scalar for shape `()`,
/// as numpy's ufuncs return for scalar inputs.
pub(crate) fn to_numpy(py: Python<'_>, shape: &[usize], data: Vec<f64>) -> PyResult<Py<PyAny>> {
    let arr = ArrayD::from_shape_vec(IxDyn(shape), data)
        .map_err(|e| PyValueError::new_err(e.to_string()))?
        .into_pyarray(py);
    if shape.is_empty() {
        Ok(arr.as_any().get_item(PyTuple::empty(py))?.unbind())
    } else {
        Ok(arr.into_any().unbind())
    }
}

/// Splits `k` interleaved outputs into `k` arrays.
pub(crate) fn split(
    py: Python<'_>,
    shape: &[usize],
    k: usize,
    data: Vec<f64>,
) -> PyResult<Vec<Py<PyAny>>> {
    (0..k)
        .map(|j| to_numpy(py, shape, data.iter().skip(j).step_by(k).copied().collect()))
        .collect()
}

pub(crate) fn angle(x: f64, degrees: bool) -> f64 {
    if degrees {
        x.to_radians()
    } else {
        x
    }
}

/// The default 1.0 for an omitted array argument.
pub(crate) fn or_one<'py>(py: Python<'py>, a: Option<ArrayArg<'py>>) -> PyResult<ArrayArg<'py>> {
    or_scalar(py, a, 1.0)
}

/// The 0-d array `value` for an omitted array argument.
pub(crate) fn or_scalar<'py>(
    py: Python<'py>,
    a: Option<ArrayArg<'py>>,
    value: f64,
) -> PyResult<ArrayArg<'py>> {
    match a {
        Some(a) => Ok(a),
        None => value.into_pyobject(py)?.as_any().extract(),
    }
}

pub(crate) fn angle_default(deg: f64, degrees: bool) -> f64 {
    if degrees {
        deg
    } else {
        deg.to_radians()
    }
}

/// The direction towards the viewer (theta_o, phi_o), in degrees unless `degrees` is false; the
/// error names the arguments.
pub(crate) fn exitant(theta_o: f64, phi_o: f64, degrees: bool) -> Result<Direction, pitted::Error> {
    Direction::named(
        angle(theta_o, degrees),
        angle(phi_o, degrees),
        "theta_o",
        "phi_o",
    )
}

/// The directions towards the source (theta_i, phi_i) and the viewer (theta_o, phi_o), in
/// degrees unless `degrees` is false; the errors name the arguments.
pub(crate) fn direction_pair(
    theta_i: f64,
    phi_i: f64,
    theta_o: f64,
    phi_o: f64,
    degrees: bool,
) -> Result<(Direction, Direction), pitted::Error> {
    let i = Direction::named(
        angle(theta_i, degrees),
        angle(phi_i, degrees),
        "theta_i",
        "phi_i",
    )?;
    Ok((i, exitant(theta_o, phi_o, degrees)?))
}

/// [`direction_pair`] of element `j` of the direction operands 0 to 3.
pub(crate) fn directions(
    ops: &[Operand<'_>],
    j: usize,
    degrees: bool,
) -> Result<(Direction, Direction), pitted::Error> {
    let [ti, pi, to, po] = [0, 1, 2, 3].map(|k| ops[k].at(j));
    direction_pair(ti, pi, to, po, degrees)
}

/// `f(j)` for every element `j` of the broadcast `shape` (C order), in parallel for large arrays
/// with the GIL released, as a float64 array (the error of the first failing element otherwise):
/// the body of every function with one value per element; `cheap` as in [`units`].
pub(crate) fn map_elements<F>(
    py: Python<'_>,
    shape: &[usize],
    cheap: bool,
    f: F,
) -> PyResult<Py<PyAny>>
where
    F: Fn(usize) -> Result<f64, pitted::Error> + Sync,
{
    let n: usize = shape.iter().product();
    let out = interruptible(py, units(n, cheap), |cancel| {
        evaluate(
            n,
            1,
            cancel,
            || (),
            |_, j, slot| {
                slot[0] = f(j)?;
                Ok(())
            },
        )
    })?;
    to_numpy(py, shape, out.map_err(value_error)?)
}
