#!/usr/bin/python3
"""Opens the io_sample_writer series with ParaView's own XDMF readers (legacy "XDMF Reader" and
"Xdmf3 Reader") and checks what ParaView sees against the analytic fields of
io_sample_writer.cpp: time steps, point/cell counts, bounds, array names, components and ranges.

Usage: check_paraview.py SAMPLE_DIR   (needs Debian's python3-paraview)
"""
import math
import sys
from pathlib import Path

from paraview import simple

failures = []


def expect(cond, msg):
    if not cond:
        failures.append(msg)


def close(a, b, tol=1e-9):
    return all(abs(x - y) <= tol for x, y in zip(a, b)) and len(a) == len(b)


def open_reader(kind, path):
    # Xdmf3 needs an absolute path (it joins a bare file name with the .h5 name).
    if kind == "XDMFReader":
        return simple.XDMFReader(FileNames=[str(path)])
    return simple.Xdmf3ReaderS(FileName=[str(path)])


def arrays(reader):
    out = {}
    for group in (reader.CellData, reader.PointData):
        for a in group:
            out[a.Name] = (a.GetNumberOfComponents(), a.GetRange(-1), a.GetRange(0))
    return out


def check_fluid(kind, path):
    r = open_reader(kind, path)
    r.UpdatePipelineInformation()
    times = list(r.TimestepValues)
    expect(close(times, [0.0, 0.25]), f"{kind} fluid: time steps {times}")
    t = 0.25
    r.UpdatePipeline(t)
    info = r.GetDataInformation()
    # 6 x 5 x 4 cells, origin (-0.5, 0, 1), spacing (0.25, 0.2, 0.5).
    expect(info.GetNumberOfCells() == 120 and info.GetNumberOfPoints() == 210,
           f"{kind} fluid: {info.GetNumberOfCells()} cells, {info.GetNumberOfPoints()} points")
    expect(close(info.GetBounds(), (-0.5, 1.0, 0.0, 1.0, 1.0, 3.0)),
           f"{kind} fluid: bounds {info.GetBounds()}")
    a = arrays(r)
    xc = (-0.375, 0.875)  # first/last cell centres
    yc = (0.1, 0.9)
    zc = (1.25, 2.75)
    p_range = (xc[0] + 2 * yc[0] + 3 * zc[0] + t, xc[1] + 2 * yc[1] + 3 * zc[1] + t)
    expect("p" in a and a["p"][0] == 1 and close(a["p"][1], p_range),
           f"{kind} fluid: p {a.get('p')} expected range {p_range}")
    # velocity = (x, y, z): component 0 spans the x centres; the largest magnitude is at the
    # far corner cell.
    vmag_max = math.hypot(xc[1], yc[1], zc[1])
    expect("velocity" in a and a["velocity"][0] == 3 and close(a["velocity"][2], xc)
           and abs(a["velocity"][1][1] - vmag_max) < 1e-9,
           f"{kind} fluid: velocity {a.get('velocity')}")
    simple.Delete(r)


def check_solid(kind, path):
    r = open_reader(kind, path)
    r.UpdatePipelineInformation()
    times = list(r.TimestepValues)
    expect(close(times, [0.0, 0.25]), f"{kind} solid: time steps {times}")
    t = 0.25
    r.UpdatePipeline(t)
    info = r.GetDataInformation()
    n = 13  # 5 + 8 points from the 2 ranks
    expect(info.GetNumberOfPoints() == n and info.GetNumberOfCells() == n,
           f"{kind} solid: {info.GetNumberOfPoints()} points, {info.GetNumberOfCells()} cells "
           "(expected one vertex cell per point)")
    s = [0.3 * i + t for i in range(n)]
    pos = [(math.cos(v), math.sin(v), 0.1 * v) for v in s]
    bounds = []
    for c in range(3):
        bounds += [min(p[c] for p in pos), max(p[c] for p in pos)]
    expect(close(info.GetBounds(), bounds), f"{kind} solid: bounds {info.GetBounds()}")
    a = arrays(r)
    rr = [math.sqrt(x * x + y * y + z * z) for x, y, z in pos]
    expect("r" in a and close(a["r"][1], (min(rr), max(rr))), f"{kind} solid: r {a.get('r')}")
    expect("id" in a and close(a["id"][1], (7, 7 + n - 1)), f"{kind} solid: id {a.get('id')}")
    expect("velocity" in a and a["velocity"][0] == 3, f"{kind} solid: velocity {a.get('velocity')}")
    simple.Delete(r)


def main():
    sample = Path(sys.argv[1]).resolve()
    for kind in ("XDMFReader", "Xdmf3ReaderS"):
        check_fluid(kind, sample / "fluid.xmf")
        check_solid(kind, sample / "solid.xmf")
    if failures:
        print("FAILED:\n" + "\n".join(failures))
        return 1
    print("ParaView (XDMFReader, Xdmf3ReaderS) reads the series as expected")
    return 0


if __name__ == "__main__":
    sys.exit(main())
