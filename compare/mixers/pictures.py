"""docs/NAME.png: the snapshot of each run three quarters through it, scaled to 320 px;
docs/NAME_power.png: its power curve (the walls' power and the dissipation), 480 px wide.

Usage: python3 compare/mixers/pictures.py RUNS_DIR DOCS_DIR (needs Pillow).
"""
import sys
from pathlib import Path

from PIL import Image

runs, docs = Path(sys.argv[1]), Path(sys.argv[2])
docs.mkdir(exist_ok=True)
for d in sorted(p for p in runs.iterdir() if p.is_dir()):
    shots = sorted((d / "png").glob("snapshot_*.png"))
    if not shots:
        continue
    # three quarters through the run: the mixing under way
    pick = shots[min(len(shots) - 1, (3 * len(shots)) // 4)]
    Image.open(pick).resize((320, 320), Image.LANCZOS).save(docs / f"{d.name}.png", optimize=True)
    print(f"{docs / d.name}.png from {pick.name}")
    power = d / "png" / "power.png"
    if power.exists():
        im = Image.open(power)
        w, h = im.size
        im.resize((480, round(480 * h / w)), Image.LANCZOS).save(
            docs / f"{d.name}_power.png", optimize=True
        )
