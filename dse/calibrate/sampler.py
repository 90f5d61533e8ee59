"""The emcee driver: seeded streams, the ensemble sampler, the stored chain.

emcee has no ``seed=`` argument and by default reads numpy's global state;
here every random number comes from one :class:`numpy.random.SeedSequence`
made from the calibration's seed: one child seeds the Generator that places
the walkers, the other the ``RandomState`` handed to the sampler through its
documented ``random_state`` property.  The global state is never touched.

Log-probabilities are evaluated through an injected ``map_fn`` (the builtin
``map`` by default; a process pool or Dask through
:func:`dse.calibrate.executor.executor_map`): the sampler is vectorised, so
each half-ensemble is one ``map_fn`` call.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Iterable, Optional

import numpy as np

__all__ = ["Chain", "seed_streams", "run_ensemble", "make_moves", "MapFn"]

MapFn = Callable[[Callable, Iterable], Iterable]


@dataclass(frozen=True)
class Chain:
    """What the sampler produced, in the sampler's coordinates (u).

    chain_u: (steps, walkers, ndim); log_prob: (steps, walkers);
    acceptance: (walkers,) fraction of accepted proposals; start_u: (walkers, ndim).
    """
    chain_u: np.ndarray
    log_prob: np.ndarray
    acceptance: np.ndarray
    start_u: np.ndarray


def seed_streams(seed: int) -> tuple[np.random.Generator, np.random.RandomState]:
    """(Generator for the start, RandomState for emcee), both from ``seed``, independent."""
    start_seq, sampler_seq = np.random.SeedSequence(seed).spawn(2)
    return (np.random.default_rng(start_seq),
            np.random.RandomState(np.random.MT19937(sampler_seq)))


def make_moves(move: str):
    """emcee moves for ``move``: 'de' (differential evolution + snooker) or 'stretch'."""
    import emcee
    if move == "stretch":
        return emcee.moves.StretchMove()
    # DE with a 20 % share of snooker moves: 3-5x shorter autocorrelation times than the
    # stretch move on the smooth, low-dimensional posteriors of timing models.
    return [(emcee.moves.DEMove(), 0.8), (emcee.moves.DESnookerMove(), 0.2)]


class _Batch:
    """Vectorised log-probability: one map_fn call per half-ensemble."""

    def __init__(self, log_prob: Callable, map_fn: MapFn) -> None:
        """Evaluate ``log_prob`` through ``map_fn``."""
        self.log_prob = log_prob
        self.map_fn = map_fn

    def __call__(self, coords: np.ndarray) -> np.ndarray:
        """log_prob of every row of ``coords`` (walkers x ndim), as one array."""
        rows = [np.array(r, dtype=float) for r in coords]
        return np.fromiter(self.map_fn(self.log_prob, rows), dtype=float, count=len(rows))


def run_ensemble(log_prob: Callable, start_u: np.ndarray, steps: int,
                 random_state: np.random.RandomState, move: str = "de",
                 map_fn: MapFn = map,
                 progress: Optional[Callable[[int, int], None]] = None) -> Chain:
    """Run emcee's ensemble sampler for ``steps`` steps from ``start_u`` (walkers x ndim)
    with ``move`` (:func:`make_moves`), ``random_state`` its only randomness and
    ``map_fn`` evaluating ``log_prob`` on each half-ensemble.  Returns the
    :class:`Chain`.

    ``progress(done, steps)`` is called about every 5 % of the run.
    """
    import emcee
    walkers, ndim = start_u.shape
    sampler = emcee.EnsembleSampler(walkers, ndim, _Batch(log_prob, map_fn),
                                    moves=make_moves(move), vectorize=True)
    state = emcee.State(np.array(start_u, dtype=float), random_state=random_state.get_state())
    every = max(1, steps // 20)
    for i, _ in enumerate(sampler.sample(state, iterations=steps), start=1):
        if progress is not None and (i % every == 0 or i == steps):
            progress(i, steps)
    return Chain(chain_u=sampler.get_chain(), log_prob=sampler.get_log_prob(),
                 acceptance=np.asarray(sampler.acceptance_fraction, dtype=float),
                 start_u=np.array(start_u, dtype=float))
