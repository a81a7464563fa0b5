"""Render a LuxCore .cfg with pyluxcore in this process and save the linear RGB film as .npy.

Run as a script in a subprocess (`python tests/support/luxcore_render.py CFG OUT.npy [W H SPP]`): pyluxcore
2.11.2 aborts at interpreter exit after a render, so the script ends with os._exit. The film is read
with GetOutputFloat(RGB), which fills the buffer bottom row first (measured with pyluxcore 2.11.2), and flipped to run
top to bottom like Mitsuba's images. Relative names in the cfg are resolved from its folder.

Tests render through `render_luxcore` and skip with `needs_luxcore` when pyluxcore is absent (checked with find_spec,
without importing it into the test process)."""
from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
HAVE_LUXCORE = importlib.util.find_spec("pyluxcore") is not None
needs_luxcore = pytest.mark.skipif(not HAVE_LUXCORE, reason="pyluxcore is not installed")


def render_luxcore(cfg: Path, out: Path, width: int = 32, height: int = 24, spp: int = 1):
    """Render `cfg` with pyluxcore (one session, halted at `spp`) and return the linear RGB image, top row first."""
    import numpy as np

    proc = subprocess.run([sys.executable, str(HERE / "luxcore_render.py"), str(cfg), str(out), str(width),
                           str(height), str(spp)], capture_output=True, text=True, timeout=600)
    if proc.returncode != 0:
        lines = [ln for ln in proc.stderr.splitlines() if ln.startswith("luxcore_render:")] or proc.stderr.splitlines()[-3:]
        raise AssertionError(f"LuxCore failed on {cfg}: {' '.join(lines)}")
    return np.load(out)


def main(argv: list[str]) -> int:
    import numpy as np
    import pyluxcore

    cfg, out = argv[0], argv[1]
    width, height, spp = (int(argv[2]), int(argv[3]), int(argv[4])) if len(argv) >= 5 else (32, 24, 1)
    os.chdir(os.path.dirname(os.path.abspath(cfg)))
    pyluxcore.Init(lambda msg: None)
    props = pyluxcore.Properties(os.path.basename(cfg))
    props.Set(pyluxcore.Property("film.width", width))
    props.Set(pyluxcore.Property("film.height", height))
    props.Set(pyluxcore.Property("batch.haltspp", spp))
    props.Set(pyluxcore.Property("batch.halttime", 120))
    props.Set(pyluxcore.Property("renderengine.type", "PATHCPU"))
    props.Set(pyluxcore.Property("sampler.type", "SOBOL"))
    config = pyluxcore.RenderConfig(props)
    session = pyluxcore.RenderSession(config)
    session.Start()
    t0 = time.time()
    while not session.HasDone():
        time.sleep(0.02)
        session.UpdateStats()
        if time.time() - t0 > 300:
            break
    session.Stop()
    film = session.GetFilm()
    buf = np.zeros(width * height * 3, dtype=np.float32)
    film.GetOutputFloat(pyluxcore.FilmOutputType.RGB, buf)
    img = buf.reshape(height, width, 3)[::-1].copy()
    np.save(out, img)
    return 0

if __name__ == "__main__":
    try:
        code = main(sys.argv[1:])
    except Exception as exc:  # noqa: BLE001 - reported to the parent process as one line
        sys.stderr.write(f"luxcore_render: {type(exc).__name__}: {exc}\n")
        sys.stderr.flush()
        os._exit(1)
    sys.stdout.flush()
    os._exit(code)
