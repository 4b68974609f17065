"""gmi on a Dask cluster: many control vectors to synthesized files or arrays.

    from distributed import Client, LocalCluster
    import gmi.dask
    client = Client(LocalCluster(n_workers=2, threads_per_worker=1))   # or Client("tcp://host:8786")
    result = gmi.dask.synthesize("reach.gmi", C, folder="out/")      # C: (S, D)
    result.frames, result.rho, result.errors                          # (S,), (S,), S x (None | str)

The controls are cut into chunks of rows; each chunk is one task that runs Model.synthesize_many
on its worker (C++ threads, GIL released). Each worker loads the model once: a model file's path is
loaded on the worker's first task and kept (per path, size and modification time); a gmi.Model is
sent to every worker once (Client.scatter). Results stream: each chunk's BVH files, or its npz file
in a store folder, are written by the worker as soon as the chunk is done (atomically), and the
client only receives the small per-item summary. A failing item is reported in result.errors (gmi's
one-line message) without losing the others; a chunk whose task itself fails (a worker that dies)
marks its items failed with the task's error.
"""

import math
import os
import tempfile
import time

import numpy as np

from . import Error, Model

__all__ = ["synthesize", "load_store", "Result"]

# Per worker process: the models loaded from paths, and how many times a path was loaded.
_MODELS = {}
LOADS = {}


def _worker_model(model):
    """The Model of a task: itself, or the cached load of a model file's path."""
    if isinstance(model, Model):
        return model
    path = os.path.abspath(os.fspath(model))
    st = os.stat(path)
    key = (path, st.st_size, st.st_mtime_ns)
    m = _MODELS.get(key)
    if m is None:
        m = Model.load(path)
        _MODELS[key] = m
        LOADS[path] = LOADS.get(path, 0) + 1
    return m


def _write_npz_atomic(path, **arrays):
    folder = os.path.dirname(path) or "."
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".part-", suffix=".npz")
    try:
        with os.fdopen(fd, "wb") as f:
            np.savez(f, **arrays)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def _run_chunk(model, offset, controls, target, options):
    """One task: synthesize_many over the rows offset.. of the controls (n x D)."""
    m = _worker_model(model)
    C = np.asarray(controls, dtype=np.float64)
    if C.size == 0:
        C = np.empty((0, m.dimension))
    n = C.shape[0]
    kind, where, name = target
    threads = options.pop("threads", 1)
    out = {"offset": offset, "count": n}
    if kind == "folder":
        paths = [os.path.join(where, name.format(offset + i)) for i in range(n)]
        b = m.synthesize_many(C, paths=paths, errors="keep", threads=threads, **options)
        out["paths"] = paths
    else:
        b = m.synthesize_many(C, errors="keep", threads=threads, **options)
    out["frames"] = np.asarray(b.frames)
    out["rho"] = np.asarray(b.rho)
    out["errors"] = list(b.errors)
    if kind == "store":
        part = os.path.join(where, "part-{:09d}.npz".format(offset))
        arrays = {"index": np.arange(offset, offset + n), "frames": out["frames"], "rho": out["rho"],
                  "errors": np.array([e or "" for e in b.errors], dtype=str)}
        for k in ("positions", "rotations", "translations"):
            a = getattr(b, k)
            if a is not None:
                arrays[k] = a
        _write_npz_atomic(part, **arrays)
        out["part"] = part
    elif kind == "arrays":
        for k in ("positions", "rotations", "translations"):
            a = getattr(b, k)
            if a is not None:
                out[k] = a
    return out


class Result:
    """What gmi.dask.synthesize gives back for S control vectors.

    frames: (S,) int32, each motion's frame count (0: failed); rho: (S,) float64 (NaN: failed);
    errors: S entries, None or gmi's one-line message; failed: the indices that failed;
    paths: S BVH paths (folder=), parts: the npz files written (store=); positions, rotations,
    translations: (S, F, J, 3 or 4) float64 arrays padded with NaN (arrays, when asked);
    seconds: wall time; tasks: the number of tasks.
    """

    def __init__(self, count):
        self.frames = np.zeros(count, dtype=np.int32)
        self.rho = np.full(count, np.nan)
        self.errors = [None] * count
        self.paths = None
        self.parts = []
        self.positions = self.rotations = self.translations = None
        self.seconds = 0.0
        self.tasks = 0

    @property
    def failed(self):
        return [i for i, e in enumerate(self.errors) if e is not None]

    def __len__(self):
        return len(self.errors)

    def __repr__(self):
        return "<gmi.dask.Result: {} motions, {} failed, {} tasks, {:.3g} s>".format(
            len(self), len(self.failed), self.tasks, self.seconds)


def _blocks(controls, chunk):
    """(offset, count, block) for numpy rows, a Dask array's row blocks or a Dask bag's partitions
    (block: an array or a Delayed of one)."""
    try:
        import dask.array as da
        import dask.bag as db
    except ImportError:  # pragma: no cover - dask is a dependency of this module
        da = db = None
    if da is not None and isinstance(controls, da.Array):
        if controls.ndim != 2:
            raise Error("controls: a Dask array of shape (S, D) is needed, got {} dimensions"
                        .format(controls.ndim))
        if any(math.isnan(c) for c in controls.chunks[0]):
            controls = controls.compute_chunk_sizes()
        controls = controls.rechunk({1: -1})
        blocks = controls.to_delayed()[:, 0]
        out, offset = [], 0
        for count, block in zip(controls.chunks[0], blocks):
            out.append((offset, count, block))
            offset += count
        return out, offset
    if db is not None and isinstance(controls, db.Bag):
        counts = controls.map_partitions(lambda p: [len(list(p))]).compute()
        out, offset = [], 0
        for count, part in zip(counts, controls.to_delayed()):
            out.append((offset, count, part))
            offset += count
        return out, offset
    C = np.asarray(controls, dtype=np.float64)
    if C.ndim != 2:
        raise Error("controls: has shape {}, expected (S, D): one control vector per row"
                    .format(C.shape))
    S = C.shape[0]
    return [(o, min(chunk, S - o), C[o:o + chunk]) for o in range(0, S, chunk)], S


def synthesize(model, controls, *, folder=None, store=None, arrays=False, client=None, chunk=None,
               name="motion_{:06d}.bvh", positions=True, rotations=True, translations=False,
               threads=1, on_result=None, **options):
    """Synthesizes a motion per control vector on a Dask cluster.

    model: a model file's path (each worker loads it once; the path must be readable where the
      workers run) or a gmi.Model (sent to each worker once).
    controls: shape (S, D) array-like, a Dask array of shape (S, D), or a Dask bag of (D,)
      control vectors.
    Targets (one of them): folder= writes folder/name.format(i) BVH files (i: the row); store= a
      folder of npz files, one per chunk (part-<first row>.npz: index (s,), frames (s,), rho (s,),
      errors (s,) str, positions (s, F, J, 3), rotations (s, F, J, 4), translations when asked;
      gmi.dask.load_store reads them back); arrays=True gathers positions / rotations /
      translations into the Result (S, F, J, 3 or 4).
    client: a distributed.Client (default: the current one). chunk: rows per task (default: S
      over four tasks per worker thread, at least 1). threads: C++ threads per task (1: the
      cluster's worker threads are the parallelism). on_result(part): called on the client as
      each chunk finishes (a dict with offset, count, frames, rho, errors).
    Other keywords go to Model.synthesize_many (aim, start, heading, foot_lock, margin,
    allow_extrapolation, scale). Returns a gmi.dask.Result; failures are per item (errors).
    """
    targets = sum(x is not None and x is not False for x in (folder, store, arrays or None))
    if targets != 1:
        raise Error("gmi.dask.synthesize: give exactly one of folder=, store= or arrays=True")
    if client is None:
        from distributed import get_client
        try:
            client = get_client()
        except ValueError:
            raise Error("gmi.dask.synthesize: no Dask client (hint: distributed.Client(...) "
                        "first, or pass client=)") from None
    if folder is not None:
        folder = os.path.abspath(os.fspath(folder))
        os.makedirs(folder, exist_ok=True)
        target = ("folder", folder, name)
    elif store is not None:
        store = os.path.abspath(os.fspath(store))
        os.makedirs(store, exist_ok=True)
        target = ("store", store, None)
    else:
        target = ("arrays", None, None)
    options = dict(options, positions=positions, rotations=rotations, translations=translations,
                   threads=threads)
    if target[0] == "folder":
        for k in ("positions", "rotations", "translations"):
            options.pop(k)
    if chunk is None:
        workers = sum(client.nthreads().values()) or 1
        S_guess = getattr(controls, "shape", (None,))[0]
        chunk = max(1, math.ceil((S_guess or 1) / (4 * workers))) if S_guess else 16
    if int(chunk) < 1:
        raise Error("chunk: must be >= 1 rows per task, got {}".format(chunk))
    start = time.perf_counter()
    blocks, S = _blocks(controls, int(chunk))
    if isinstance(model, Model):
        model_ref = client.scatter(model, broadcast=True)
    else:
        model_ref = os.path.abspath(os.fspath(model))
        if not os.path.isfile(model_ref):
            raise Error("{}: no such model file".format(model_ref))

    import dask
    from distributed import as_completed
    futures, spans = [], {}
    for offset, count, block in blocks:
        if isinstance(block, np.ndarray):
            f = client.submit(_run_chunk, model_ref, offset, block, target, dict(options),
                              pure=False)
        else:
            f = client.compute(dask.delayed(_run_chunk, pure=False)(model_ref, offset, block,
                                                                   target, dict(options)))
        spans[f.key] = (offset, count)
        futures.append(f)

    result = Result(S)
    result.tasks = len(futures)
    if folder is not None:
        result.paths = [os.path.join(folder, name.format(i)) for i in range(S)]
    gathered = []
    for f in as_completed(futures):
        offset, count = spans[f.key]
        if f.status == "error":
            message = "task of rows {}..{} failed: {}".format(offset, offset + count - 1,
                                                              repr(f.exception()))
            for i in range(offset, offset + count):
                result.errors[i] = message
            continue
        part = f.result()
        f.release()
        n = part["count"]
        result.frames[offset:offset + n] = part["frames"]
        result.rho[offset:offset + n] = part["rho"]
        result.errors[offset:offset + n] = part["errors"]
        if "part" in part:
            result.parts.append(part["part"])
        if target[0] == "arrays":
            gathered.append(part)
        if on_result is not None:
            on_result(part)
    if target[0] == "arrays":
        _assemble(result, gathered, S)
    result.parts.sort()
    result.seconds = time.perf_counter() - start
    return result


def _padded(have, key, S, rows):
    """The parts' `key` arrays (motions x frames x J x W) as one (S, F, J, W) array, padded with
    NaN to the longest motion, each part's motions at the rows rows(part) gives."""
    F = max(p[key].shape[1] for p in have)
    J, W = have[0][key].shape[2:]
    out = np.full((S, F, J, W), np.nan)
    for p in have:
        out[rows(p), :p[key].shape[1]] = p[key]
    return out


def _assemble(result, parts, S):
    """Pads the chunks' arrays to the longest motion and stacks them in row order."""
    for key in ("positions", "rotations", "translations"):
        have = [p for p in parts if key in p]
        if have:
            setattr(result, key, _padded(
                have, key, S, lambda p: slice(p["offset"], p["offset"] + p[key].shape[0])))


def load_store(store):
    """The npz parts of a store folder (gmi.dask.synthesize(store=...)) as one dict of arrays in
    row order: index (S,), frames (S,), rho (S,), errors (S,) str, and positions (S, F, J, 3),
    rotations (S, F, J, 4), translations when stored, padded with NaN to the longest motion."""
    names = sorted(n for n in os.listdir(store) if n.startswith("part-") and n.endswith(".npz"))
    parts = []
    for n in names:
        with np.load(os.path.join(store, n)) as z:
            parts.append({k: z[k] for k in z.files})
    if not parts:
        raise Error("{}: no part-*.npz files (not a gmi.dask store)".format(store))
    out = {k: np.concatenate([p[k] for p in parts]) for k in ("index", "frames", "rho", "errors")}
    order = np.argsort(out["index"], kind="stable")
    out = {k: v[order] for k, v in out.items()}
    S = len(order)
    for key in ("positions", "rotations", "translations"):
        have = [p for p in parts if key in p and len(p["index"])]
        if have:
            out[key] = _padded(have, key, S, lambda p: np.searchsorted(out["index"], p["index"]))
    return out
