"""The emulator's thread pool: kept for the process, replaced in a forked child, serial
inside its own threads."""

from __future__ import annotations

from dse.config import load_machine
from dse.config.scene import SceneConfig


def _small_emulator():
    from dse.render.emulator import MachineEmulator
    from dse.render.volumes import synthetic_volume
    scene = SceneConfig.model_validate({
        "camera": {"eye": [60.0, -45.0, 30.0], "look_at": [15.5, 15.5, 15.5]},
        "volume": {"synthetic": "blobs", "size": 32},
        "transfer": {"color": [[0, 0, 0, 0], [255, 1, 1, 1]],
                     "opacity": [[0, 0.0], [30, 0.0], [255, 0.3]]}}, strict=False)
    cfg = load_machine(None, [("volume.n", 32), ("screen.width", 48), ("screen.height", 40)])
    return MachineEmulator(cfg, scene, synthetic_volume(scene.volume), threads=2)


def _render_sum_in_child(queue):
    queue.put(float(_small_emulator().render().rgb.sum()))


def test_the_kept_render_threads_survive_a_fork_and_a_render_from_inside_them():
    # The thread pool lives for the process: a forked child (fork start method) must not
    # wait on its parent's threads, and a render run inside a pool thread runs serially.
    import multiprocessing
    from dse.render.emulator import _pool
    em = _small_emulator()
    want = float(em.render().rgb.sum())
    assert want > 0
    assert _pool(2).submit(lambda: float(em.render().rgb.sum())).result(timeout=60) == want
    ctx = multiprocessing.get_context("fork")
    queue = ctx.Queue()
    child = ctx.Process(target=_render_sum_in_child, args=(queue,))
    child.start()
    child.join(120)
    assert child.exitcode == 0
    assert queue.get(timeout=10) == want
