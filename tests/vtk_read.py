"""Read mixdem's ParaView output with VTK's own readers and check the arrays are there.

Usage: python3 tests/vtk_read.py RUN_DIR. Prints one line per file read; exits 1 on a
missing file or array, 2 if the vtk package is not installed.
"""
import sys
from pathlib import Path

try:
    import vtk
except ImportError:
    print("the vtk package is not installed: python3 -m pip install vtk")
    sys.exit(2)

vtk_dir = Path(sys.argv[1]) / "vtk"
frames = sorted(vtk_dir.glob("particles_*.vtp"))
if not frames:
    print(f"no particles_*.vtp in {vtk_dir}")
    sys.exit(1)
for f in frames:
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(str(f))
    r.Update()
    out = r.GetOutput()
    n = out.GetNumberOfPoints()
    pd = out.GetPointData()
    for name, comps in [("radius_m", 1), ("velocity_m_s", 3), ("species", 1), ("id", 1)]:
        a = pd.GetArray(name)
        if a is None or a.GetNumberOfTuples() != n or a.GetNumberOfComponents() != comps:
            print(f"{f}: array {name} missing or of the wrong size")
            sys.exit(1)
    if n == 0 or out.GetNumberOfVerts() != n:
        print(f"{f}: {n} points, {out.GetNumberOfVerts()} vertex cells")
        sys.exit(1)
    print(f"{f.name}: {n} grains, radius range {pd.GetArray('radius_m').GetRange()}")
for stem in ["particles", "walls"]:
    pvd = vtk_dir / f"{stem}.pvd"
    if stem == "walls" and not pvd.exists():
        continue
    r = vtk.vtkPVDReader() if hasattr(vtk, "vtkPVDReader") else None
    if r is None:
        # the collection format is plain XML: check every file it names is there
        import xml.etree.ElementTree as ET
        names = [d.get("file") for d in ET.parse(pvd).getroot().iter("DataSet")]
        missing = [n for n in names if not (vtk_dir / n).exists()]
        if missing or len(names) != len(frames):
            print(f"{pvd}: names {len(names)} files, missing {missing}")
            sys.exit(1)
        print(f"{pvd.name}: {len(names)} frames")
walls = sorted(vtk_dir.glob("walls_*.vtp"))
for f in walls:
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(str(f))
    r.Update()
    out = r.GetOutput()
    if out.GetNumberOfPolys() == 0 or out.GetCellData().GetArray("wall") is None:
        print(f"{f}: no triangles or no wall array")
        sys.exit(1)
    print(f"{f.name}: {out.GetNumberOfPolys()} triangles")
