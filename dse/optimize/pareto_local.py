"""Pareto local search on a finite grid of designs, steered by a cheap surrogate.

The design space of a search whose parameters are all lists of choices (or whole-
number ranges) is a finite grid: a design is a tuple of level indices, one per
parameter.  :class:`ParetoLocal` proposes designs from what it was told so far
(:meth:`ParetoLocal.observe`, :meth:`ParetoLocal.exclude`) and a seed, and nothing
else, so a search replaying its trial log into a new instance proposes again exactly
what it proposed before (a resumed search is the uninterrupted one).

How it proposes a round of ``want`` designs:

1. **Start.**  Until ``start`` designs are evaluated, a space-filling sample of the
   grid (a Latin hypercube over each parameter's levels, fixed by the seed).
2. **Surrogate.**  Every objective a design does not show before evaluation (the
   frame time, an image error) is predicted by an additive model over the
   parameters' levels (ridge regression on one-hot levels, on the log scale of the
   values when they all share a sign), fitted to the evaluated designs.  Objectives
   known from the design (machine keys, the model's counts:
   :mod:`dse.optimize.known`) are used as they are.  Whether a design meets the
   result constraints is predicted by its nearest evaluated designs (a design near
   infeasible ones is taken to be infeasible), so a failed constraint steers the
   search away from that region.
3. **Candidates.**  The unevaluated grid neighbours (one parameter one level away)
   of the evaluated non-dominated designs, and a seeded sample of the rest of the
   grid; a design a parameter constraint drops, or that is not a valid machine, is
   never a candidate once met (and costs no evaluation).
4. **Choice.**  A share ``explore`` of each round goes first to classes of designs
   (equal known objectives) none of which is evaluated yet, the best predicted of each
   (the surrogate is least reliable where it has seen nothing of a class), then to
   feasible-looking neighbours of the front in seeded random order.  The rest: each
   candidate is scored by how far its predicted objectives lie beyond the current front
   (the additive epsilon indicator on the normalised log scale: positive when no
   evaluated design dominates the prediction).  The best is taken, its prediction joins
   the front (so the round spreads along it), and so on; neighbours of the front win
   ties.

Every quantity is a pure function of the observations and the seed.
"""

from __future__ import annotations

from typing import Callable, Optional, Sequence

import numpy as np

__all__ = ["ParetoLocal", "start_size"]


def start_size(n_params: int, budget: int) -> int:
    """The space-filling start: enough designs to fit the additive model roughly."""
    return int(min(max(n_params + 3, budget // 8), max(budget // 3, 1)))


def _log_scale(col: np.ndarray) -> np.ndarray:
    """Values on an order-keeping log scale when they share a sign and none is 0."""
    if np.all(col > 0):
        return np.log10(col)
    if np.all(col < 0):
        return -np.log10(-col)
    return col


def _log_positions(values, n: int) -> np.ndarray:
    """Per level, the log of its value scaled to [0, 1] when every value is a positive
    number; else the level's position scaled to [0, 1]."""
    if values is not None and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                  and v > 0 for v in values) and len(values) > 1:
        x = np.log(np.asarray(values, dtype=float))
        return (x - x.min()) / (x.max() - x.min()) if x.max() > x.min() else x * 0
    return np.arange(n) / max(n - 1, 1)


def _unscale(pred: np.ndarray, col: np.ndarray) -> np.ndarray:
    """Predictions on the scale :func:`_log_scale` chose for ``col``, back to values."""
    if np.all(col > 0):
        return 10.0 ** pred
    if np.all(col < 0):
        return -(10.0 ** -pred)
    return pred


def _non_dominated(v: np.ndarray) -> np.ndarray:
    """Mask of the rows of ``v`` (minimised) that no other row dominates."""
    n = len(v)
    keep = np.ones(n, dtype=bool)
    for i in range(n):
        if not keep[i]:
            continue
        le = np.all(v <= v[i], axis=1)
        lt = np.any(v < v[i], axis=1)
        if np.any(le & lt):
            keep[i] = False
    return keep


class ParetoLocal:
    """The proposer (see the module docstring).  ``levels``: the number of levels of
    each parameter; ``n_objectives``; ``known``: design -> the known minimised
    objective values (None where unknown) or None when the design is not a point
    (dropped or invalid: then it is excluded and never proposed); ``seed``;
    ``budget``: the evaluations the search will make."""

    def __init__(self, levels: Sequence[int], n_objectives: int,
                 known: Callable[[tuple], Optional[list]], seed: int, budget: int,
                 explore: float = 0.375, pool: int = 4096,
                 predict_violation: Optional[Callable[[tuple, list], Optional[float]]] = None,
                 values: Optional[Sequence[Sequence]] = None, local_k: int = 3,
                 margin: float = 0.5) -> None:
        """A proposer with nothing observed yet.  ``predict_violation(design,
        objectives)``, when given, tells the result-constraint violation of a design
        whose minimised objectives would be ``objectives`` (None: it cannot say).
        ``values``: each parameter's level values (numbers give the model a trend)."""
        self._predict_violation = predict_violation
        self.local_k, self.margin = local_k, margin
        self.levels = [int(n) for n in levels]
        self.d = int(n_objectives)
        self._known_fn = known
        self._known: dict = {}
        self.seed, self.budget = int(seed), int(budget)
        self.explore, self.pool = explore, pool
        self.size = int(np.prod(self.levels))
        self.evaluated: dict = {}          # design -> (values or None, violation)
        self.order: list = []              # designs in the order observed
        self.excluded: set = set()
        self.start = start_size(len(self.levels), budget)
        self._start_seq: Optional[list] = None
        self._numeric = [_log_positions(values[j] if values is not None else None, n)
                         for j, n in enumerate(self.levels)]
        p = len(self.levels)
        self._ridge = np.concatenate([np.full(2 * p, 1e-3), np.full(sum(self.levels), 0.3),
                                      [1e-6]])

    # -- what it is told -----------------------------------------------------------------
    def observe(self, design: tuple, values: Optional[Sequence[float]], violation: float) -> None:
        """An evaluated design: its minimised objectives (None: the evaluation failed)
        and its result-constraint violation (0: feasible)."""
        design = tuple(int(x) for x in design)
        if design not in self.evaluated:
            self.order.append(design)
        self.evaluated[design] = (None if values is None else [float(x) for x in values],
                                  float(violation))

    def exclude(self, design: tuple) -> None:
        """A design that is no point (a parameter constraint drops it, or it is no valid
        machine): never proposed."""
        self.excluded.add(tuple(int(x) for x in design))

    def known(self, design: tuple) -> Optional[list]:
        """The known values of ``design`` (memoised); None (and excluded) when it is
        no point."""
        if design in self.excluded:
            return None
        if design not in self._known:
            k = self._known_fn(design)
            self._known[design] = k
            if k is None:
                self.excluded.add(design)
        return self._known[design]

    def _open(self, design: tuple) -> bool:
        """True when ``design`` may be proposed: not evaluated, and a point."""
        return design not in self.evaluated and self.known(design) is not None

    def run(self, evaluate: Callable[[tuple], tuple], budget: int, batch: int = 8) -> list:
        """Propose and observe in rounds of ``batch`` until ``budget`` designs are
        evaluated or nothing is left to propose; ``evaluate(design)`` gives (minimised
        objectives or None, violation).  The designs, in order."""
        got: list = []
        round_no = 0
        while len(got) < budget:
            designs = self.propose(round_no, min(batch, budget - len(got)))
            round_no += 1
            if not designs:
                break
            for des in designs:
                self.observe(des, *evaluate(des))
                got.append(des)
        return got

    # -- the start ------------------------------------------------------------------------
    def _start_sequence(self) -> list:
        """A Latin hypercube over the levels, several blocks long (fixed by the seed)."""
        if self._start_seq is None:
            rng = np.random.default_rng(np.random.SeedSequence([self.seed, 0x5EED]))
            seq = []
            for _block in range(8):
                n = self.start
                cols = []
                for lv in self.levels:
                    strata = (np.arange(n) + rng.random(n)) / n
                    cols.append(rng.permutation(np.minimum((strata * lv).astype(int), lv - 1)))
                seq += [tuple(int(c[i]) for c in cols) for i in range(n)]
            self._start_seq = seq
        return self._start_seq

    # -- proposing ------------------------------------------------------------------------
    def propose(self, round_no: int, want: int) -> list[tuple]:
        """Up to ``want`` distinct designs to evaluate next (fewer when the grid is
        exhausted)."""
        rng = np.random.default_rng(np.random.SeedSequence([self.seed, int(round_no)]))
        out: list = []
        n_ok = sum(1 for v, _ in self.evaluated.values() if v is not None)
        if n_ok < self.start:
            for des in self._start_sequence():
                if len(out) >= want:
                    break
                if des not in out and self._open(des):
                    out.append(des)
        if len(out) < want:
            out += self._guided(rng, want - len(out), set(out))
        if len(out) < want:
            out += self._random(rng, want - len(out), set(out))
        return out

    def _random(self, rng, want: int, taken: set) -> list:
        """Seeded random open designs (the whole grid scanned when it is small)."""
        out = []
        for _ in range(min(self.size, 20 * want + 64)):
            des = self._draw(rng)
            if des not in taken and self._open(des):
                out.append(des)
                taken.add(des)
                if len(out) >= want:
                    return out
        if self.size <= 200_000:
            for k in rng.permutation(self.size):
                des = self._unflat(int(k))
                if des not in taken and self._open(des):
                    out.append(des)
                    taken.add(des)
                    if len(out) >= want:
                        break
        return out

    def _draw(self, rng) -> tuple:
        """One design drawn uniformly from the grid."""
        return tuple(int(rng.integers(n)) for n in self.levels)

    def _unflat(self, k: int) -> tuple:
        """Design number ``k`` of the grid (the last parameter fastest)."""
        out = []
        for n in reversed(self.levels):
            out.append(k % n)
            k //= n
        return tuple(reversed(out))

    def _neighbours(self, des: tuple) -> list:
        """The designs one level away in one parameter."""
        out = []
        for j, n in enumerate(self.levels):
            for step in (-1, 1):
                x = des[j] + step
                if 0 <= x < n:
                    out.append(des[:j] + (x,) + des[j + 1:])
        return out

    def _candidates(self, rng, front: list, taken: set) -> tuple[list, set]:
        """(candidates, those that neighbour the front): open designs near the front,
        then the rest of a small grid or a seeded sample of a large one."""
        near = []
        for des in front:
            for nb in self._neighbours(des):
                if nb not in taken and nb not in near and self._open(nb):
                    near.append(nb)
        near_set = set(near)
        rest = []
        if self.size <= self.pool:
            for k in range(self.size):
                des = self._unflat(k)
                if des not in near_set and des not in taken and self._open(des):
                    rest.append(des)
        else:
            seen = set(near_set)
            for _ in range(self.pool):
                des = self._draw(rng)
                if des not in seen and des not in taken and self._open(des):
                    rest.append(des)
                    seen.add(des)
        return near + rest, near_set

    def _features(self, designs: list) -> np.ndarray:
        """Model rows of the designs: per parameter its level's position and the log of
        its value when the levels are positive numbers (so a level not yet evaluated is
        interpolated), one-hot levels (each level its own effect), and a constant."""
        x = np.zeros((len(designs), len(self.levels) * 2 + sum(self.levels) + 1))
        x[:, -1] = 1.0
        if not designs:
            return x
        lv = np.asarray(designs)
        offsets = len(self.levels) * 2 + np.cumsum([0] + self.levels[:-1])
        for j, n in enumerate(self.levels):
            pos = self._numeric[j][lv[:, j]]
            x[:, 2 * j] = lv[:, j] / max(n - 1, 1)
            x[:, 2 * j + 1] = pos
            x[np.arange(len(designs)), offsets[j] + lv[:, j]] = 1.0
        return x

    def _predict(self, cands: list) -> tuple[np.ndarray, np.ndarray]:
        """(predicted minimised objectives of ``cands`` on the model's scale,
        the evaluated feasible designs' objectives on the same scale)."""
        ok = [d for d in self.order if self.evaluated[d][0] is not None]
        vals = np.array([self.evaluated[d][0] for d in ok], dtype=float)
        feas = np.array([self.evaluated[d][1] == 0 for d in ok], dtype=bool)
        scaled = np.empty_like(vals)
        known_c = np.array([[np.nan if v is None else v for v in self.known(c)]
                            for c in cands], dtype=float).reshape(len(cands), self.d)
        pred = np.empty((len(cands), self.d))
        raw = np.empty((len(cands), self.d))
        x_ok, x_c = self._features(ok), self._features(cands)
        for j in range(self.d):
            col = vals[:, j]
            allv = np.concatenate([col, known_c[:, j][~np.isnan(known_c[:, j])]])
            if np.all(allv > 0) or np.all(allv < 0):
                scale = _log_scale
            else:
                scale = (lambda c: c)
            scaled[:, j] = scale(col)
            if not np.isnan(known_c[:, j]).any():
                pred[:, j] = scale(known_c[:, j])
                raw[:, j] = known_c[:, j]
                continue
            a = x_ok.T @ x_ok + np.diag(self._ridge)
            coef = np.linalg.solve(a, x_ok.T @ scaled[:, j])
            resid = scaled[:, j] - x_ok @ coef
            pred[:, j] = x_c @ coef + self._local(cands, ok, resid)
            # For the constraints, the prediction one model error towards the better
            # side: a design the model places just beyond a constraint's boundary may
            # still meet it (the front's ends often lie on that boundary).
            sigma = float(np.sqrt(np.mean(resid ** 2))) if len(resid) else 0.0
            raw[:, j] = _unscale(pred[:, j] - self.margin * sigma, col)
        return pred, scaled[feas], raw

    def _local(self, cands: list, ok: list, resid: np.ndarray, power: int = 2) -> np.ndarray:
        """The residuals of the ``local_k`` nearest evaluated designs ``ok``, averaged with
        weights 1 / distance^power (level steps, each parameter scaled to [0, 1]), per
        candidate: the model corrected where it is known to miss."""
        if not self.local_k or not len(ok):
            return np.zeros(len(cands))
        scale = np.array([max(n - 1, 1) for n in self.levels], dtype=float)
        e = np.array(ok, dtype=float) / scale
        c = np.array(cands, dtype=float) / scale
        kk = min(self.local_k, len(ok))
        out = np.empty(len(cands))
        for start in range(0, len(cands), 256):      # bounded memory on large grids
            dist = np.abs(c[start:start + 256, None, :] - e[None, :, :]).sum(axis=2)
            nearest = np.argsort(dist, axis=1, kind="stable")[:, :kk]
            w = 1.0 / (1e-9 + np.take_along_axis(dist, nearest, axis=1)) ** power
            out[start:start + 256] = (resid[nearest] * w).sum(axis=1) / w.sum(axis=1)
        return out

    def _feasible_share(self, cands: list) -> np.ndarray:
        """Per candidate, 1.0 when it is predicted to meet the result constraints, else
        0.0: the violations of the evaluated designs (a failed evaluation counts 1)
        modelled as the objectives are (additive model, corrected by the nearest
        designs' residuals) and by the nearest evaluated designs' outcomes: a candidate
        is infeasible when its predicted violation exceeds half the least violation
        seen and most of its three nearest evaluated designs (weighted by 1 / distance)
        are infeasible."""
        ev = self.order
        viol = np.array([self.evaluated[d][1] if self.evaluated[d][0] is not None else
                         max(self.evaluated[d][1], 1.0) for d in ev], dtype=float)
        if not len(ev) or not np.any(viol > 0):
            return np.ones(len(cands))
        x_ev, x_c = self._features(ev), self._features(cands)
        coef = np.linalg.solve(x_ev.T @ x_ev + np.diag(self._ridge), x_ev.T @ viol)
        pred = x_c @ coef + self._local(cands, ev, viol - x_ev @ coef)
        bad = self._local(cands, ev, (viol > 0).astype(float), power=1)
        return ((pred <= 0.5 * float(np.min(viol[viol > 0]))) | (bad < 0.5)).astype(float)

    def _uncovered(self, cands: list, share, f, p, n: int) -> list:
        """Up to ``n`` candidates from classes of designs (equal known objectives) none of
        which is evaluated yet, the best predicted first: the surrogate's guess for a
        class it has never seen is the least reliable."""
        if n <= 0 or all(v is None for v in self.known(cands[0])):
            return []
        seen = {tuple(self.known(d)) for d in self.order if self.known(d) is not None}
        eps = np.min(np.max(f[None, :, :] - p[:, None, :], axis=2), axis=1) if len(f) \
            else np.zeros(len(cands))
        out, classes = [], set()
        for k in np.argsort(-eps, kind="stable"):
            c = cands[int(k)]
            key = tuple(self.known(c))
            if key in seen or key in classes or share[int(k)] < 0.5 or eps[int(k)] < 0:
                continue
            out.append(c)
            classes.add(key)
            if len(out) >= n:
                break
        return out

    def _guided(self, rng, want: int, taken: set) -> list:
        """The surrogate-guided part of a round (steps 2-4 of the module docstring)."""
        ok = [d for d in self.order if self.evaluated[d][0] is not None]
        if len(ok) < 2:
            return []
        feas_designs = [d for d in ok if self.evaluated[d][1] == 0]
        front_designs = feas_designs
        if feas_designs:
            v = np.array([self.evaluated[d][0] for d in feas_designs])
            front_designs = [d for d, keep in zip(feas_designs, _non_dominated(v)) if keep]
        else:       # nothing feasible yet: search around the least infeasible
            front_designs = sorted(ok, key=lambda d: self.evaluated[d][1])[:4]
        cands, near = self._candidates(rng, front_designs, taken)
        if not cands:
            return []
        pred, front, raw = self._predict(cands)
        share = self._feasible_share(cands)
        if self._predict_violation is not None:
            for i, c in enumerate(cands):
                v = self._predict_violation(c, list(raw[i]))
                if v is not None:
                    share[i] = 1.0 if v <= 0 else 0.0
        lo = np.min(np.vstack([front, pred]) if len(front) else pred, axis=0)
        hi = np.max(np.vstack([front, pred]) if len(front) else pred, axis=0)
        span = np.where(hi > lo, hi - lo, 1.0)
        p = (pred - lo) / span
        f = (front - lo) / span if len(front) else np.zeros((0, self.d))
        tie = rng.random(len(cands)) * 1e-9 + np.array([1e-6 if c in near else 0.0
                                                        for c in cands])
        out: list = []
        n_explore = int(round(self.explore * want))
        cover = self._uncovered(cands, share, f, p, n_explore)
        out += cover
        near_list = [c for c, ok_ in zip(cands, share >= 0.5)
                     if c in near and ok_ and c not in cover] or \
            [c for c in cands if c in near and c not in cover]
        for k in rng.permutation(len(near_list))[:n_explore - len(cover)]:
            out.append(near_list[int(k)])
        chosen = {c for c in out}
        alive = np.array([c not in chosen for c in cands])
        for c in out:
            f = np.vstack([f, p[cands.index(c)]])
        while len(out) < want and alive.any():
            if len(f):
                eps = np.min(np.max(f[None, :, :] - p[:, None, :], axis=2), axis=1)
            else:
                eps = np.zeros(len(cands))
            score = np.where(share >= 0.5, eps, eps - 10.0) + tie
            score[~alive] = -np.inf
            k = int(np.argmax(score))
            out.append(cands[k])
            alive[k] = False
            f = np.vstack([f, p[k]])
        return out
