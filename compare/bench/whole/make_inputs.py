#!/usr/bin/env python3
"""Writes the bed inputs of compare/bench/whole.sh from in.bed (LIGGGHTS's settled-bed
benchmark, copied here from ../shared/bench/liggghts/in.bed):

  bed_ordered.json      mixdem scenario of in.bed: its 14,079 grains (d = 10 mm) at the
                        simple-cubic lattice points i * 0.0101 m inside the block
                        0.006..0.194 x 0.006..0.194 x 0.006..0.394 m, listed as LIGGGHTS's
                        create_atoms creates them (x fastest, then y, then z), the same
                        material, contact laws (no clamp: LIGGGHTS's limitForce off), five
                        planes and dt = 5e-5 s; settle_s 0.2 + duration_s 0.2 = 8000 steps
                        (in.bed's two `run 4000`), outputs every 0.1 s, no particle frames
  bed_shuffled.json     the same grains in a shuffled order (random.Random(SEED).shuffle)
  bed_shuffled.data     the shuffled grains as a LIGGGHTS data file (atom style granular:
                        id type diameter density x y z; ids 1..N in the shuffled order)
  in.bed_shuffled       in.bed reading bed_shuffled.data in place of its create_box,
                        lattice and create_atoms; everything else as in in.bed

Run from anywhere: python3 compare/bench/whole/make_inputs.py  (the outputs are committed;
rerunning writes the same bytes). The silo's inputs are made by make_inputs.sh.
"""
import json
import random
from pathlib import Path

HERE = Path(__file__).resolve().parent
SEED = 20251218
SPACING_M = 0.0101
FILL_M = (0.006, 0.194, 0.006, 0.194, 0.006, 0.394)
DIAMETER_M = 0.01
DENSITY = 2500.0
SETTLE_STEPS, TIMED_STEPS, DT_S = 4000, 4000, 5e-5


def lattice():
    """The lattice points of in.bed, in create_atoms's order (x fastest, z slowest)."""
    def axis(lo, hi):
        # the same test as mixdem's bench::speed::bed_model: i * a inside [lo, hi]
        return [round(i * SPACING_M, 9) for i in range(101) if lo <= i * SPACING_M <= hi]

    xs, ys, zs = axis(*FILL_M[0:2]), axis(*FILL_M[2:4]), axis(*FILL_M[4:6])
    return [(x, y, z) for z in zs for y in ys for x in xs]


def scenario(name, points):
    def plane(name, point, normal):
        return {"name": name, "material": "bed", "plane": {"point_m": point, "normal": normal}}

    return {
        "version": 1,
        "name": name,
        "gravity_m_s2": [0, 0, -9.81],
        "materials": [
            {"name": "bed", "young_pa": 2.16e6, "poisson": 0.3, "density_kg_m3": DENSITY,
             "restitution": 0.5, "mu_static": 0.5, "mu_dynamic": 0.5, "mu_rolling": 0.0}
        ],
        "contact": {
            "normal": {"law": "hertz_mindlin"},
            "tangential": {"law": "mindlin"},
            "friction": {"select_by": "slip_speed", "epsilon_m_s": 1e-4},
            "rolling": {"law": "none"},
            "clamp_attractive": False,
        },
        "grains": [
            {"material": "bed",
             "explicit": [{"position_m": list(p), "diameter_m": DIAMETER_M} for p in points]}
        ],
        "walls": [
            plane("zw", [0, 0, 0], [0, 0, 1]),
            plane("xw1", [0, 0, 0], [1, 0, 0]),
            plane("xw2", [0.2, 0, 0], [-1, 0, 0]),
            plane("yw1", [0, 0, 0], [0, 1, 0]),
            plane("yw2", [0, 0.2, 0], [0, -1, 0]),
        ],
        "run": {"settle_s": SETTLE_STEPS * DT_S, "duration_s": TIMED_STEPS * DT_S, "dt_s": DT_S,
                "output_interval_s": 2000 * DT_S, "particles": False, "seed": 1},
    }


def write_scenario(path, value):
    """One top-level field a line, each material, grain and wall a line of its own."""
    c = lambda v: json.dumps(v, separators=(", ", ": "))
    out = []
    for key, v in value.items():
        if key == "grains":
            g = v[0]
            rows = ",\n".join("    " + json.dumps(e, separators=(",", ":")) for e in g["explicit"])
            out.append(f'  "grains": [{{"material": {c(g["material"])}, "explicit": [\n{rows}\n  ]}}]')
        elif isinstance(v, list) and v and isinstance(v[0], dict):
            out.append(f'  "{key}": [\n' + ",\n".join("    " + c(e) for e in v) + "\n  ]")
        else:
            out.append(f'  "{key}": {c(v)}')
    path.write_text("{\n" + ",\n".join(out) + "\n}\n")


def main():
    points = lattice()
    assert len(points) == 14079, len(points)
    shuffled = list(points)
    random.Random(SEED).shuffle(shuffled)
    for name, pts in (("bed_ordered", points), ("bed_shuffled", shuffled)):
        path = HERE / f"{name}.json"
        write_scenario(path, scenario(name, pts))

    lines = [
        f"LIGGGHTS data file of in.bed's {len(shuffled)} grains in a shuffled order "
        f"(make_inputs.py, seed {SEED})",
        "",
        f"{len(shuffled)} atoms",
        "1 atom types",
        "",
        "0 0.2 xlo xhi",
        "0 0.2 ylo yhi",
        "0 0.4 zlo zhi",
        "",
        "Atoms",
        "",
    ]
    lines += [f"{i + 1} 1 {DIAMETER_M} {DENSITY:g} {x} {y} {z}"
              for i, (x, y, z) in enumerate(shuffled)]
    (HERE / "bed_shuffled.data").write_text("\n".join(lines) + "\n")

    # in.bed with the grains read from the data file (which also sets the box)
    out = []
    for line in (HERE / "in.bed").read_text().splitlines():
        w = line.split()
        if line.startswith("#"):
            out.append("# in.bed with its grains read from bed_shuffled.data (make_inputs.py)")
        elif w[:2] in (["region", "reg"], ["lattice", "sc"], ["region", "fill"]) \
                or w[:1] in (["create_atoms"], ["set"]):
            continue
        elif w[:1] == ["create_box"]:
            out.append("read_data bed_shuffled.data")
        else:
            out.append(line)
    (HERE / "in.bed_shuffled").write_text("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
