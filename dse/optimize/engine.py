"""The search loop: propose a round of designs, evaluate the new ones, tell the sampler.

Per workload, a proposer (:mod:`dse.optimize.proposers`: Pareto local search on
a finite grid, or an Optuna sampler) is rebuilt from this search's trial log
(:mod:`dse.optimize.log`), then rounds of ``batch`` proposals run until
``budget`` distinct design points have been evaluated for it:

1. the proposer (a pure function of the history and of a seed drawn from the
   search's seed, the workload and the round number, so a resumed search
   proposes what an uninterrupted one would) proposes ``batch`` designs;
2. each is resolved as a sweep point (derived keys, parameter constraints,
   validation) and hashed; a point this search met before, or that the store
   already holds (from a sweep or another search), is not evaluated again;
3. the others go to the executor (local processes or Dask) as sweep chunks,
   and every outcome is committed to ``points`` on its own;
4. objectives and constraint violations are computed from the stored rows and
   told to the sampler; the round's trial log is committed.

A design that is not a valid machine, or that a parameter constraint drops,
is told as failed and costs nothing of the budget (Pareto local search finds
such designs before proposing them and never proposes them); with ``screen:``
the workload is screened instead (:mod:`dse.optimize.screen`); proposals stop at
``MAX_PROPOSALS_PER_BUDGET`` x budget (a small design space may hold fewer
points than the budget).
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Optional


from ..errors import InputError
from ..sweep.executors import make_executor
from ..sweep.point import ChunkContext, evaluate_chunk
from ..sweep.run import choose_executor, discard_store, plan_row, storage_errors, store_row
from ..sweep.spec import resolve_point
from ..sweep.store import DB_NAME, Store
from . import log
from .fields import objective_value, violation
from .proposers import GridProposer, algorithm_of, make_proposer, typed
from .spec import SearchSpec, load_search

__all__ = ["run_search", "SearchSummary", "WorkloadResult", "Evaluation",
           "MAX_PROPOSALS_PER_BUDGET"]

MAX_PROPOSALS_PER_BUDGET = 20
PROGRESS_EVERY_S = 5.0


@dataclass
class Evaluation:
    """One counted evaluation of a workload, in the order the search made them."""
    point_index: int
    config_hash: str
    parameters: dict
    objectives: Optional[dict]          # None: the point failed
    violation: float                    # 0: every result constraint holds
    reused: bool                        # found in the store, not run by this search


@dataclass
class WorkloadResult:
    """One workload's part of a search: its evaluations in order, and how its
    proposals went (repeats of a point met before, constraint drops, designs that
    are not valid machines, with the first such one's message)."""
    index: int
    label: str
    scene: str
    evaluations: list = field(default_factory=list)     # of Evaluation
    proposals: int = 0
    repeats: int = 0
    invalid: int = 0
    dropped: int = 0
    first_invalid: str = ""
    algorithm: str = ""
    excluded: int = 0                   # designs met and never proposed (no point)
    screen: Optional[dict] = None       # what the screen did (screen: only)
    screened: list = field(default_factory=list)    # exact screen results on the front's side
    front_exact: bool = False


@dataclass
class SearchSummary:
    """What a search run did: per workload a :class:`WorkloadResult`, the points
    evaluated now, reused from the store, failed, and the wall time."""
    name: str
    db_path: Path
    executor: str = "none (nothing to evaluate)"
    workloads: list = field(default_factory=list)       # of WorkloadResult
    evaluated_now: int = 0
    screened_now: int = 0
    reused: int = 0
    failed_now: int = 0
    wall_s: float = 0.0


class _Search:
    """One search over its workloads, on an open store (see the module docstring)."""
    def __init__(self, spec: SearchSpec, store: Store, summary: SearchSummary,
                 executor_factory: Callable, progress: bool) -> None:
        """Prepare the search of ``spec`` on ``store``; its point numbers start at the
        first index free when the search first ran (kept in the store's meta)."""
        self.spec, self.store, self.summary = spec, store, summary
        self._make_executor = executor_factory
        self.executor = None
        self.progress = progress
        self.ctx = ChunkContext(spec.sweep.fidelity, spec.sweep.outputs, spec.sweep.scenes)
        self._last_say = time.monotonic()
        key = f"search_base_index:{spec.identity}"
        meta = store.meta()
        if key not in meta:
            store.set_meta({key: log.next_index(store.conn)})
            meta = store.meta()
        self.base = int(meta[key])
        self.offset = 0             # proposals of the workloads before this one

    # -- values of a stored row ---------------------------------------------------------
    def _judge(self, row: dict) -> tuple[Optional[list], list]:
        """(objective values or None for a failed point, constraint violations)."""
        if row["status"] != "done":
            return None, [1.0]
        try:
            vals = [objective_value(row, o.name, o.sense, self.spec.leaves)
                    for o in self.spec.objectives]
            cons = [violation(e, row, self.spec.leaves) for _, e in self.spec.result_constraints]
        except KeyError as exc:
            raise InputError(f"the result of point {row['point_index']} has no field "
                             f"{exc.args[0]} (it is not produced by the "
                             f"{row.get('tier') or row.get('fidelity')} tier)",
                             source=self.spec.source, key="objectives") from None
        except Exception as exc:   # an expression that cannot be evaluated on this result
            raise InputError(f"cannot be evaluated on point {row['point_index']}: {exc}",
                             source=self.spec.source, key="constraints") from None
        return vals, cons or [0.0]

    def _rows(self, hashes: list[str]) -> dict:
        """Stored rows by config hash, for those of ``hashes`` the store holds."""
        return log.lookup(self.store.conn, self.store.columns(), hashes)

    # -- one workload -------------------------------------------------------------------
    def run_workload(self, w) -> WorkloadResult:
        """Replay the trial log of workload ``w``, then run rounds until the budget
        is met, the proposer has nothing left to propose, or
        MAX_PROPOSALS_PER_BUDGET x budget designs were proposed."""
        spec, cfg = self.spec, self.spec.config
        names = [x.name for x in spec.workloads]
        label = w.name if names.count(w.name) == 1 else w.label
        res = WorkloadResult(w.index, label, w.name, algorithm=algorithm_of(spec))
        if cfg.screen is not None:
            from .screen import run_screen
            run_screen(self, w, res)
            return res
        proposer = make_proposer(spec, w)
        seen: dict[str, tuple] = {}          # config_hash -> (values, cons) within this search
        counted_hashes: set[str] = set()
        past = log.trials(self.store.conn, spec.identity, w.index)
        rows = self._rows(sorted({t[3] for t in past if t[3]}))
        round_no = 0
        for trial, rnd, params, h, state, counted, note in past:
            round_no = max(round_no, rnd + 1)
            vals, cons = (None, [1.0])
            if state == "complete" and h in rows:
                vals, cons = self._judge(rows[h])
                seen[h] = (vals, cons)
            proposer.replay(params, state, vals, cons)
            self._account(res, params, h, state, counted, rows, counted_hashes, note,
                          reused=None)
        cap = MAX_PROPOSALS_PER_BUDGET * cfg.budget
        while len(counted_hashes) < cfg.budget and res.proposals < cap:
            if not self._round(proposer, w, round_no, res, seen, counted_hashes):
                break
            round_no += 1
            self._say(res, force=False)
            if res.invalid == res.proposals >= max(2 * cfg.batch, 16):
                # Nothing the space proposes is a machine: a problem of the file itself.
                raise InputError(f"none of the first {res.proposals} designs proposed for "
                                 f"workload {res.label} is a valid machine; the first: "
                                 f"{res.first_invalid}", source=spec.source,
                                 key="parameters")
        res.excluded = getattr(proposer, "excluded", 0)
        if isinstance(proposer, GridProposer) and not res.proposals:
            first = proposer.first_invalid
            raise InputError(f"no design of workload {res.label} is a valid machine that "
                             "meets the parameter constraints"
                             + (f"; the first invalid one: {first}" if first else ""),
                             source=spec.source, key="parameters")
        return res

    def _account(self, res, params, h, state, counted, rows, counted_hashes, note,
                 reused) -> None:
        """Count one proposal in ``res``; a counted one adds an :class:`Evaluation`."""
        res.proposals += 1
        if state == "invalid":
            res.invalid += 1
            res.first_invalid = res.first_invalid or (note or "")
            return
        if state == "dropped":
            res.dropped += 1
            return
        if not counted:
            res.repeats += 1
            return
        row = rows.get(h)
        if row is None:
            return
        counted_hashes.add(h)
        vals, cons = self._judge(row)
        objs = None if vals is None else {
            o.name: (-v if o.sense == "max" else v) for o, v in zip(self.spec.objectives, vals)}
        res.evaluations.append(Evaluation(
            row["point_index"], h, dict(params),
            objs, 0.0 if vals is None else max(cons), bool(reused) if reused is not None
            else (note == "reused")))

    def _ask(self, proposer, w, round_no: int, want: int) -> list:
        """Ask ``want`` designs and resolve each as a sweep point of workload ``w``:
        (number, params, PlannedPoint or None, state, note) per design, state
        ``complete``, ``dropped`` (by a parameter constraint) or ``invalid`` (the note
        says why)."""
        spec = self.spec
        planned = []
        for number, params in proposer.ask(round_no, want):
            # A point's number: the search's first free number in the store (fixed when
            # the search first ran), then its proposals in order, so a resumed search
            # numbers its points as an uninterrupted one.
            index = self.base + self.offset + number
            try:
                p = resolve_point(spec.sweep, index, typed(params), w)
            except InputError as exc:
                planned.append((number, params, None, "invalid", str(exc)))
                continue
            planned.append((number, params, p, "dropped" if p is None else "complete", None))
        return planned

    def _round(self, proposer, w, round_no, res, seen, counted_hashes) -> bool:
        """One round: ask ``batch`` designs, resolve them as sweep points, evaluate the
        new ones, tell the proposer and commit the round's trial log.  False when the
        proposer proposed nothing."""
        spec, cfg = self.spec, self.spec.config
        planned = self._ask(proposer, w, round_no,
                            min(cfg.batch, cfg.budget - len(counted_hashes)))
        if not planned:
            return False
        hashes = [p.config_hash for _t, _pa, p, _s, _n in planned if p is not None]
        stored = self._rows(hashes)
        new, new_hashes = [], set()
        for _t, _pa, p, _s, _n in planned:
            if p is not None and p.config_hash not in stored and p.config_hash not in seen \
                    and p.config_hash not in new_hashes:
                new.append(p)
                new_hashes.add(p.config_hash)
        if new:
            self._evaluate(new)
            stored.update(self._rows([p.config_hash for p in new]))
        log_rows = []
        for (number, params, p, state, note) in planned:
            if p is None:
                proposer.tell(number, params, state, None, [1.0])
                log_rows.append((number, round_no, params, None, state, False,
                                 (note or "")[:500] if state == "invalid" else None))
                self._account(res, params, None, state, False, {}, counted_hashes, note, None)
                continue
            h = p.config_hash
            counted = h not in seen and h not in counted_hashes
            reused = h not in new_hashes
            vals, cons = self._judge(stored[h])
            seen[h] = (vals, cons)
            proposer.tell(number, params, "complete", vals, cons)
            note = "reused" if (counted and reused) else None
            log_rows.append((number, round_no, params, h, "complete", counted, note))
            self._account(res, params, h, "complete", counted, stored, counted_hashes, note,
                          reused)
            if counted and reused:
                self.summary.reused += 1
        log.add_round(self.store.conn, spec.identity, w.index, log_rows)
        return True

    def _evaluate(self, points, sweep=None, ctx=None, screen: bool = False) -> None:
        """Evaluate ``points`` on the executor (started on first use), in as many
        chunks as it keeps in flight, committing each outcome; ``sweep`` and ``ctx``
        (the search's own by default) give the tier; ``screen``: counted as screened."""
        if self.executor is None:
            self.executor = self._make_executor()
            self.summary.executor = self.executor.describe()
        ex = self.executor
        sweep, ctx = sweep or self.spec.sweep, ctx or self.ctx
        rows = [plan_row(p) for p in points]
        per = max(1, -(-len(rows) // max(1, ex.capacity)))
        if screen:
            per = min(per, 64)
        chunks = [rows[k:k + per] for k in range(0, len(rows), per)]
        # A plan row's first five fields are the task a worker evaluates (as in a sweep).
        futs = {ex.submit(evaluate_chunk, ctx, [r[:5] for r in c]): c for c in chunks}
        pending = set(futs)
        while pending:
            done, pending = ex.wait(pending)
            for fut in sorted(done, key=lambda f: futs[f][0][0]):
                for row, outcome in zip(futs[fut], ex.result(fut)):
                    self.store.add_point(store_row(sweep, row, outcome))
                    if screen:
                        self.summary.screened_now += 1
                    else:
                        self.summary.evaluated_now += 1
                    if outcome.status == "failed":
                        self.summary.failed_now += 1

    def _say(self, res: WorkloadResult, force: bool) -> None:
        """A progress line on stderr at most every PROGRESS_EVERY_S (``force``: now)."""
        now = time.monotonic()
        if not self.progress or (not force and now - self._last_say < PROGRESS_EVERY_S):
            return
        self._last_say = now
        print(f"search {self.spec.config.name}: workload {res.label}: "
              f"{len(res.evaluations)}/{self.spec.config.budget} evaluations "
              f"({self.summary.evaluated_now} run now, {self.summary.reused} reused), "
              f"{res.proposals} proposals", file=sys.stderr, flush=True)

    def close(self) -> None:
        """Close the executor, if one was started."""
        if self.executor is not None:
            self.executor.close()


def _meta(store: Store, spec: SearchSpec) -> None:
    """Record the search in the store's meta: its file, identity and value columns,
    and the sweep keys a sweep of this store has not set already."""
    from .. import __version__
    from ..io.provenance import git_revision
    meta = store.meta()
    cols = json.loads(meta.get("value_columns", "[]"))
    for k in spec.sweep.value_keys:
        if k not in cols:
            cols.append(k)
    info = {"search_file": spec.source, "search_identity": spec.identity,
            "search_name": spec.config.name, "value_columns": json.dumps(cols)}
    for k, v in (("name", spec.config.name), ("fidelity", spec.sweep.fidelity),
                 ("outputs", ",".join(spec.sweep.outputs)), ("tool_version", __version__),
                 ("git_revision", git_revision() or "unknown"),
                 ("planned_points", spec.config.budget * len(spec.workloads)),
                 ("sweep_file", spec.source)):
        if k not in meta:
            info[k] = v
    store.set_meta(info)


def run_search(path, out_dir, *, jobs: Optional[int] = None, scheduler: Optional[str] = None,
               progress: bool = True, spec: Optional[SearchSpec] = None) -> SearchSummary:
    """Run (or resume) the search in ``path`` (or the already loaded ``spec``); points go to
    ``out_dir/results.sqlite``, the fronts to ``front.json`` and the hypervolume history
    to ``history.json``.  Returns the :class:`SearchSummary`.

    The executor is chosen as a sweep's (:func:`dse.sweep.run.choose_executor`:
    ``scheduler``, then ``jobs``, then the file's ``executor``); results never depend
    on it.  ``progress`` prints a line on stderr every few seconds.  Raises InputError
    for a bad file or a design space without a valid machine; a store this run created
    and left empty is removed again.
    """
    from .outputs import write_outputs
    t0 = time.perf_counter()
    spec = spec or load_search(path)
    out = Path(out_dir)
    kind, source = choose_executor(spec, scheduler, jobs)
    summary = SearchSummary(spec.config.name, out / DB_NAME)
    with storage_errors(out / DB_NAME):
        dir_existed = out.exists()
        store = Store.open(out)
        try:
            log.ensure(store.conn)
            _meta(store, spec)
            search = _Search(spec, store, summary, lambda: make_executor(kind, jobs, source),
                             progress)
            try:
                for w in spec.workloads:
                    res = search.run_workload(w)
                    search._say(res, force=True)
                    search.offset += res.proposals
                    summary.workloads.append(res)
            finally:
                search.close()
        except InputError:
            if store.created and not sum(store.status_counts().values()):
                discard_store(store, out, dir_existed)    # nothing ran: leave nothing behind
            raise
        finally:
            store.close()
        write_outputs(spec, summary, out)
    summary.wall_s = time.perf_counter() - t0
    return summary
