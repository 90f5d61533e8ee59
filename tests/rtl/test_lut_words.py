"""The twin's c/alpha tables, computed by its own code from the transfer function
(``lut.lut_contents``): against the emulator's tables, by hand, and a table error in
either shows in the twin-against-emulator image."""

from __future__ import annotations

import numpy as np
import pytest

from dse.config.scene import TransferCfg
from dse.rtl.lut import lut_contents
from dse.rtl.sim import simulate_frame


def _emulator_words(emu, bits: int) -> np.ndarray:
    """The emulator's own tables (its LUT words) as ``bits``-bit VCP words, as its compiled
    loop makes them (float64 floor(x s + 1/2))."""
    _n, _dd, _la, lev_kq, lev_aq = emu._levels
    vals = np.concatenate([lev_kq, lev_aq[:, :, None]], axis=2)
    return np.floor(np.clip(vals, 0.0, 1.0) * ((1 << bits) - 1) + 0.5).astype(np.int64)


@pytest.mark.parametrize("scene_name", ["rtl-parallel", "rtl-blobs", "blobs", "frog",
                                        "marschner-lobb"])
@pytest.mark.parametrize("lut_bits, vcp_bits, levels", [(8, 8, 4), (6, 10, 2), (12, 9, 3),
                                                         (16, 16, 4)])
def test_twin_tables_equal_the_emulators(twin, scenes_dir, scene_name, lut_bits, vcp_bits,
                                         levels):
    from dse.config import load_machine, load_scene
    from dse.render.emulator import MachineEmulator
    from dse.render.volumes import Volume
    scene = load_scene(scenes_dir / f"{scene_name}.yaml")
    cfg = load_machine(None, [("lut.output_bits", lut_bits), ("vcp.datapath_bits", vcp_bits),
                              ("lut.delta_d_levels", levels), ("volume.n", 4)])
    emu = MachineEmulator(cfg, scene, Volume(np.zeros((4, 4, 4), dtype=np.uint8)))
    mine = np.asarray(lut_contents(scene.transfer, levels, lut_bits, vcp_bits))
    assert mine.shape == (levels, 256, 4)
    assert np.array_equal(mine, _emulator_words(emu, vcp_bits))


def test_tables_by_hand():
    # One table (Delta-d = (1 + sqrt 3) / 2 = 1.3660), opacity 0.5 and colour (1, 0.5, 0):
    # alpha' = 0.5^1.3660 = 0.38773, K = c (1 - alpha') = (0.61227, 0.30613, 0); 4-bit LUT
    # words (x 15): alpha' 5.816 -> 6, K 9.184 -> 9, 4.592 -> 5, 0; into 8-bit VCP words
    # round(w 255 / 15) = 17 w: 102, 153, 85, 0.
    t = TransferCfg(color=((0, 1, 0.5, 0),), opacity=((0, 0.5),))
    tab = lut_contents(t, 1, 4, 8)
    assert tab[0][0] == (153, 85, 0, 102) and tab[0][255] == (153, 85, 0, 102)
    # Premultiplied: K = c Delta-d = (1.366, 0.683, 0) -> saturated 15, 10.245 -> 10, 0.
    tp = TransferCfg(color=((0, 1, 0.5, 0),), opacity=((0, 0.5),), k_mode="premultiplied")
    assert lut_contents(tp, 1, 4, 8)[0][7] == (255, 170, 0, 102)
    # Piecewise linear between (0, 0) and (200, 1), held past 200: opacity 1 gives
    # alpha' = 0 and K = c; at 100, opacity 0.5 as above.
    tl = TransferCfg(color=((0, 1, 1, 1),), opacity=((0, 0.0), (200, 1.0)))
    tab = lut_contents(tl, 1, 4, 8)
    assert tab[0][0] == (0, 0, 0, 255) and tab[0][230] == (255, 255, 255, 0)
    assert tab[0][100] == (153, 153, 153, 102)


def _twin_image_diff(twin, monkeypatch, break_twin=False, break_emulator=False) -> int:
    """Largest word difference twin - emulator on rtl-blobs at n = 8, 10 x 10, with the
    K0 of the most frequent visible voxel value's entry wrong by half the word range in the twin's
    tables (``break_twin``) or the emulator's (``break_emulator``)."""
    import dse.rtl.lut as lut_mod
    over = [("volume.n", 8), ("screen.width", 10), ("screen.height", 10)]
    _cfg, _scene, _path, emu0, _p = twin("rtl-blobs", over)
    # The most frequent value that is not fully transparent (the emulator skips those).
    data = np.asarray(emu0.data)
    vals, counts = np.unique(data[_p.lut[0, data, 3] < _p.scale], return_counts=True)
    v = int(vals[np.argmax(counts)])
    if break_twin:
        good = lut_mod.lut_contents

        def bad(*args):
            tab = [list(map(list, t)) for t in good(*args)]
            for t in tab:
                t[v][0] = (t[v][0] + 128) % 256
            return tab
        monkeypatch.setattr(lut_mod, "lut_contents", bad)
    cfg, scene, path, emu, p = twin("rtl-blobs", over)
    if break_emulator:
        lev_kq = emu._levels[3]
        lev_kq[:, v, 0] = np.mod(np.rint(lev_kq[:, v, 0] * 255) + 128, 256) / 255
    frame = simulate_frame(p)
    words = np.rint(emu.render().rgb * p.scale).astype(np.int64)
    return int(np.max(np.abs(frame.image_words - words)))


def test_a_table_error_in_either_shows_as_an_image_difference(twin, monkeypatch):
    assert _twin_image_diff(twin, monkeypatch) == 0
    assert _twin_image_diff(twin, monkeypatch, break_emulator=True) > 0
    assert _twin_image_diff(twin, monkeypatch, break_twin=True) > 0
