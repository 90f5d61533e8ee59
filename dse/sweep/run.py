"""Running a sweep: validate every point, then evaluate what is not stored yet.

1. **Plan.**  The sweep file is loaded and every candidate point expanded and
   validated, in order, into the store's ``plan`` table (one transaction).  A
   bad point stops everything here, before any point runs; a store created
   for this run is then removed again.
2. **Run.**  Planned points whose hash is not in ``points`` are read a page at
   a time, grouped into chunks and sent to the executor; at most
   ``executor.capacity`` chunks are in flight, so memory does not grow with
   the sweep.  Each outcome is committed in its own transaction as soon as
   its chunk returns.  Chunks are sized to about ``CHUNK_TARGET_S`` of work
   from the measured time per point.
3. **Lost workers.**  If a chunk fails because its worker died (not because
   a point raised: that is a ``failed`` row), its points are retried one per
   chunk; a point that kills its worker again is stored as failed.

Killing the process at any moment loses only uncommitted outcomes; a rerun
plans the same points and runs exactly the ones missing.
"""

from __future__ import annotations

from contextlib import contextmanager

import json
import shutil
import time
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

from .. import __version__
from ..io.provenance import git_revision
from ..errors import InputError
from .executors import Executor, WorkerLost, make_executor
from .point import ChunkContext, Outcome, evaluate_chunk
from .progress import Progress
from .spec import SweepSpec, load_sweep, plan_points
from .store import DB_NAME, FIXED_COLUMNS, Store

__all__ = ["run_sweep", "SweepSummary", "SweepInterrupted", "default_out_dir", "choose_executor",
           "plan", "plan_row", "store_row", "discard_store", "storage_errors", "CHUNK_TARGET_S",
           "MAX_CHUNK"]

CHUNK_TARGET_S = 0.1
MAX_CHUNK = 256


class SweepInterrupted(KeyboardInterrupt):
    """Ctrl-C during a sweep; its message says how many points are stored."""


@dataclass
class SweepSummary:
    """What a run did, and what the store holds now."""
    name: str
    db_path: Path
    executor: str
    candidates: int = 0          # design points x scenes
    dropped: int = 0             # by constraints
    duplicates: int = 0          # same config hash as an earlier point
    planned: int = 0             # distinct points of the sweep
    already_stored: int = 0      # skipped: stored by an earlier run
    retried: int = 0             # failed rows of earlier runs evaluated again (retry_failed)
    ran: int = 0                 # evaluated by this run
    failed_now: int = 0          # of those, failed
    stored_done: int = 0         # whole table
    stored_failed: int = 0
    wall_s: float = 0.0
    plan_s: float = 0.0          # of which: expanding, validating and writing the plan
    first_failures: list = field(default_factory=list)

    @property
    def complete(self) -> bool:
        """True when every planned point is stored (done or failed)."""
        return self.stored_done + self.stored_failed == self.planned


def default_out_dir(sweep_path: str | Path) -> Path:
    """``out/<sweep file stem>`` under the current folder."""
    return Path("out") / Path(sweep_path).stem


def plan_row(p) -> tuple:
    """A :class:`dse.sweep.spec.PlannedPoint` as the store's plan row: (index, hash,
    scene index, seed, config JSON, values JSON)."""
    return (p.index, p.config_hash, p.scene_index, p.seed, p.config_json,
            json.dumps(p.values, allow_nan=False))


def discard_store(store: Store, out_dir: Path, dir_existed: bool) -> None:
    """Remove a store this run created (the sweep was refused before it ran)."""
    store.close()
    for suffix in ("", "-wal", "-shm"):
        p = Path(str(store.path) + suffix)
        if p.exists():
            p.unlink()
    if not dir_existed:
        shutil.rmtree(out_dir, ignore_errors=True)


def _planned_rows(spec: SweepSpec, bar: Progress):
    """The plan rows of every kept point, in index order, advancing ``bar``."""
    for p in plan_points(spec):
        bar.update(p.index + 1)
        yield plan_row(p)


def plan(spec: SweepSpec, out_dir: Path, summary: SweepSummary, progress: bool = False) -> Store:
    """Open (or create) the store in ``out_dir`` and write the validated plan of ``spec``
    (step 1), filling the plan's counts into ``summary``; returns the open Store.

    A store of another sweep, or a bad point, raises InputError; a store this call
    created is then removed again.
    """
    dir_existed = out_dir.exists()
    store = Store.open(out_dir)
    bar = Progress(spec.candidates, enabled=progress, what="candidates validated")
    try:
        store.check_identity(spec.identity)
        offered, kept = store.write_plan(_planned_rows(spec, bar))
    except BaseException:
        bar.close()
        if store.created:
            discard_store(store, out_dir, dir_existed)
        else:
            store.close()
        raise
    bar.close()
    store.set_meta({"identity": spec.identity, "name": spec.config.name,
                    "sweep_file": spec.source, "value_columns": json.dumps(spec.value_keys),
                    "fidelity": spec.fidelity, "outputs": ",".join(spec.outputs),
                    "planned_points": kept, "tool_version": __version__,
                    "git_revision": git_revision() or "unknown"})
    summary.candidates = spec.candidates
    summary.dropped = spec.candidates - offered
    summary.duplicates = offered - kept
    summary.planned = kept
    return store


def store_row(spec: SweepSpec, planned: tuple, outcome: Outcome) -> dict:
    """The ``points`` row of one evaluated point: the fixed columns, the point's
    swept and derived values, then its metrics (a metric named like a fixed
    column is stored as ``metric_NAME``)."""
    index, config_hash, scene_index, seed, config_json, values_json = planned
    metrics = dict(outcome.metrics)
    row = {"point_index": index, "config_hash": config_hash, "status": outcome.status,
           "frame_time_s": metrics.pop("frame_time_s", None),
           "scene": spec.scenes[scene_index].name, "scene_index": scene_index,
           "fidelity": spec.fidelity, "outputs": ",".join(spec.outputs), "seed": seed,
           "error": outcome.error, "wall_s": outcome.wall_s, "tool_version": __version__,
           "config_json": config_json}
    row.update(json.loads(values_json))
    for k, v in metrics.items():
        row[f"metric_{k}" if k in FIXED_COLUMNS else k] = v
    return row


class _Runner:
    """Step 2: keep the executor fed, store outcomes as they come back."""

    def __init__(self, spec: SweepSpec, store: Store, executor: Executor,
                 progress: Progress, summary: SweepSummary) -> None:
        """A runner over the store's pending points; chunks start at 16 points for
        the analytic tier (1 otherwise) and adapt to the measured time per point."""
        self.spec, self.store, self.ex = spec, store, executor
        self.progress, self.summary = progress, summary
        self.ctx = ChunkContext(spec.fidelity, spec.outputs, spec.scenes)
        self.source = store.pending()
        self.retry: deque = deque()      # plan rows to run one per chunk (lost workers)
        self.inflight: dict = {}         # future -> (plan rows, executor generation)
        self.generation = 0
        self.chunk = 1 if spec.fidelity != "analytic" else 16
        self.per_point_s: Optional[float] = None

    def _next_chunk(self) -> list:
        """The next chunk's plan rows: one retried point alone, else up to ``chunk``
        pending points in index order."""
        if self.retry:
            return [self.retry.popleft()]
        rows = []
        for row in self.source:
            rows.append(row)
            if len(rows) >= self.chunk:
                break
        return rows

    def _fill(self) -> None:
        """Submit chunks until ``capacity`` are in flight or nothing is pending."""
        while len(self.inflight) < self.ex.capacity:
            rows = self._next_chunk()
            if not rows:
                return
            fut = self.ex.submit(evaluate_chunk, self.ctx, [r[:5] for r in rows])
            self.inflight[fut] = (rows, self.generation)

    def _store(self, planned: tuple, outcome: Outcome) -> None:
        """Commit one point's row and count it."""
        self.store.add_point(store_row(self.spec, planned, outcome))
        self.summary.ran += 1
        if outcome.status == "failed":
            self.summary.failed_now += 1

    def _adapt(self, outcomes: list[Outcome]) -> None:
        """Size the next chunks to about CHUNK_TARGET_S of work (at most MAX_CHUNK
        points) from a moving mean of the time per point."""
        mean = sum(o.wall_s for o in outcomes) / len(outcomes)
        self.per_point_s = mean if self.per_point_s is None else \
            0.7 * self.per_point_s + 0.3 * mean
        want = CHUNK_TARGET_S / max(self.per_point_s, 1e-7)
        self.chunk = int(min(MAX_CHUNK, max(1, want)))

    def _lost(self, rows: list, generation: int, exc: WorkerLost) -> None:
        """A chunk whose worker died: restart the executor once per generation, retry
        its points one per chunk; a point that was alone is stored as failed."""
        if generation == self.generation:
            self.ex.restart()
            self.generation += 1
        if len(rows) > 1:
            self.retry.extend(rows)
            return
        (index, config_hash, *_rest) = rows[0]
        self._store(rows[0], Outcome(index, config_hash, "failed", {},
                                     f"WorkerLost: {exc} while evaluating this point alone", 0.0))

    def run(self) -> None:
        """Run until no chunk is pending or in flight."""
        self._fill()
        while self.inflight:
            done, _ = self.ex.wait(set(self.inflight))
            # Store in index order within a batch of finished chunks (tidier, same table).
            for fut in sorted(done, key=lambda f: self.inflight[f][0][0][0]):
                rows, generation = self.inflight.pop(fut)
                try:
                    outcomes = self.ex.result(fut)
                except WorkerLost as exc:
                    self._lost(rows, generation, exc)
                    continue
                for planned, outcome in zip(rows, outcomes):
                    self._store(planned, outcome)
                self._adapt(outcomes)
            self.progress.update(self.summary.ran, self.summary.failed_now)
            self._fill()


def run_sweep(path: str | Path, out_dir: str | Path | None = None, *,
              jobs: Optional[int] = None, scheduler: Optional[str] = None,
              progress: bool = True, retry_failed: bool = False,
              spec: Optional[SweepSpec] = None) -> SweepSummary:
    """Run (or resume) the sweep in ``path``; results go to ``out_dir/results.sqlite``.

    The executor is ``scheduler`` (a dask address) if given, else local worker
    processes when ``jobs`` is given, else the file's ``executor:``, else local
    worker processes (one per core).  ``jobs=1`` runs in this process.
    ``retry_failed`` evaluates again the points stored as failed by earlier runs.
    """
    t0 = time.perf_counter()
    spec = spec or load_sweep(path)
    out = Path(out_dir) if out_dir is not None else default_out_dir(path)
    kind, source = choose_executor(spec, scheduler, jobs)
    summary = SweepSummary(name=spec.config.name, db_path=out / DB_NAME, executor=kind)
    with storage_errors(out / DB_NAME):
        return _run_planned(spec, out, summary, kind, jobs, source, progress, retry_failed, t0)


@contextmanager
def storage_errors(db: Path):
    """A results file that cannot be written (full disk, read-only folder) is a clean error.

    Every committed point stays stored (each is its own transaction), so a rerun once
    there is room resumes where this run stopped.
    """
    import sqlite3
    try:
        yield
    except (sqlite3.OperationalError, sqlite3.DatabaseError, OSError) as exc:
        if isinstance(exc, OSError) and exc.errno is None:
            raise
        what = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise InputError(f"cannot write the results: {what}", source=str(db),
                         fix="free disk space or make the folder writable (or choose another "
                             "--out); the points already stored are kept and a rerun resumes "
                             "them") from None


def _run_planned(spec, out, summary, kind, jobs, source, progress, retry_failed, t0):
    """Plan, then run the pending points (steps 1 and 2 of the module docstring);
    the summary of the run.  Ctrl-C becomes :class:`SweepInterrupted`."""
    dir_existed = out.exists()
    store = plan(spec, out, summary, progress)
    summary.plan_s = time.perf_counter() - t0
    try:
        if retry_failed:
            summary.retried = store.forget_failed()
        pending = store.pending_count()
        summary.already_stored = summary.planned - pending
        if pending:
            try:
                executor = make_executor(kind, jobs, source)
            except InputError:
                if store.created and not store.status_counts()["done"]:
                    discard_store(store, out, dir_existed)   # nothing ran: leave nothing behind
                raise
            summary.executor = executor.describe()
            bar = Progress(pending, enabled=progress)
            try:
                _Runner(spec, store, executor, bar, summary).run()
            except KeyboardInterrupt:
                bar.close()
                counts = store.status_counts()
                raise SweepInterrupted(
                    f"interrupted: {counts['done'] + counts['failed']} of {summary.planned} "
                    f"points are stored ({counts['done']} done, {counts['failed']} failed) "
                    f"in {summary.db_path}; rerun the same command to resume") from None
            finally:
                bar.close()
                executor.close()
        counts = store.status_counts()
        summary.stored_done, summary.stored_failed = counts["done"], counts["failed"]
        summary.first_failures = store.failed_points()
    finally:
        store.close()
    summary.wall_s = time.perf_counter() - t0
    return summary

def choose_executor(spec, scheduler: str | None, jobs: int | None) -> tuple[str, str]:
    """The executor a run uses and where that choice came from: ``--scheduler``, then
    ``--jobs`` (local workers), then the file's ``executor`` key (default local)."""
    if jobs is not None and jobs < 1:
        raise InputError("must be >= 1", source="--jobs", value=jobs)
    if scheduler:
        return scheduler, "--scheduler"
    if jobs is not None:
        return "local", "--jobs"
    return spec.config.executor or "local", f"{spec.source}: executor"
