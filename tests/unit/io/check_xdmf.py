#!/usr/bin/python3
"""Checks the XDMF + HDF5 output of io_sample_writer the way ParaView will read it.

For every .xmf in OUTDIR:
  * the XML is well-formed (xml.etree);
  * every Format="HDF" DataItem names an existing .h5 file and dataset whose shape equals the
    DataItem's Dimensions; JOIN functions have the children's dims plus a trailing 3;
  * structured grids: topology node dims = cell-attribute dims + 1;
  * values agree with the analytic fields of io_sample_writer.cpp evaluated at the cell centres /
    points computed from the geometry written in the .xmf itself (catches z-y-x order mix-ups
    between the writer and the XDMF description).
No .tmp files may remain. Exit status 1 with a list of failures otherwise.
"""
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import numpy as np

failures = []


def fail(msg):
    failures.append(msg)


def dims_of(item):
    return tuple(int(d) for d in item.get("Dimensions").split())


def hdf_array(item, xmf_dir, h5_cache):
    ref = item.text.strip()
    file_part, _, dataset = ref.partition(":")
    path = (xmf_dir / file_part).resolve()
    if not path.exists():
        fail(f"{ref}: file {path} missing")
        return None
    if path not in h5_cache:
        h5_cache[path] = h5py.File(path, "r")
    f = h5_cache[path]
    if dataset not in f:
        fail(f"{ref}: dataset {dataset} missing")
        return None
    data = f[dataset][()]
    if data.shape != dims_of(item):
        fail(f"{ref}: shape {data.shape} != Dimensions {dims_of(item)}")
        return None
    want_int = item.get("NumberType") == "Int"
    if want_int != np.issubdtype(data.dtype, np.integer):
        fail(f"{ref}: NumberType {item.get('NumberType')} but dtype {data.dtype}")
    return data


def xml_array(item):
    return np.array([float(v) for v in item.text.split()])


def data_of(item, xmf_dir, h5_cache):
    """Evaluates a DataItem (HDF, XML or JOIN function) to a numpy array."""
    if item.get("ItemType") == "Function":
        parts = [data_of(c, xmf_dir, h5_cache) for c in item.findall("DataItem")]
        if any(p is None for p in parts):
            return None
        if item.get("Function").replace(" ", "") != "JOIN($0,$1,$2)" or len(parts) != 3:
            fail(f"unsupported function {item.get('Function')}")
            return None
        joined = np.stack(parts, axis=-1)
        if joined.shape != dims_of(item):
            fail(f"JOIN dims {dims_of(item)} != children {joined.shape}")
        return joined
    if item.get("Format") == "HDF":
        return hdf_array(item, xmf_dir, h5_cache)
    return xml_array(item)


def grid_time(grid, parent_time):
    t = grid.find("Time")
    return float(t.get("Value")) if t is not None else parent_time


def check_close(name, got, want, tol=1e-12):
    if got is None:
        return
    err = np.max(np.abs(np.asarray(got) - np.asarray(want))) if np.size(want) else 0.0
    if not err <= tol:
        fail(f"{name}: max |error| {err:.3e} > {tol}")


def check_uniform_grid(grid, time, xmf_dir, h5_cache, where):
    topo = grid.find("Topology")
    geo = grid.find("Geometry")
    kind = topo.get("TopologyType")
    attrs = {a.get("Name"): a for a in grid.findall("Attribute")}
    values = {n: data_of(a.find("DataItem"), xmf_dir, h5_cache) for n, a in attrs.items()}
    if kind == "3DCoRectMesh":
        nodes = dims_of(topo)  # z y x
        origin_zyx, spacing_zyx = (xml_array(d) for d in geo.findall("DataItem"))
        cells = tuple(n - 1 for n in nodes)
        for n, a in attrs.items():
            if a.get("Center") != "Cell":
                fail(f"{where}/{n}: expected Center=Cell")
            v = values[n]
            if v is not None and v.shape[:3] != cells:
                fail(f"{where}/{n}: shape {v.shape} does not match {cells} cells")
        # Cell centres from the XDMF geometry (arrays indexed [k, j, i]).
        z, y, x = (origin_zyx[d] + (np.arange(cells[d]) + 0.5) * spacing_zyx[d] for d in range(3))
        Z, Y, X = np.meshgrid(z, y, x, indexing="ij")
        check_close(f"{where}/p", values.get("p"), X + 2 * Y + 3 * Z + time)
        vel = values.get("velocity")
        if vel is None or vel.shape != cells + (3,):
            fail(f"{where}: no cell vector 'velocity' of shape {cells + (3,)}")
        else:
            check_close(f"{where}/velocity", vel, np.stack([X, Y, Z], axis=-1))
        check_close(f"{where}/u", values.get("u"), X)
    elif kind == "Polyvertex":
        n = int(topo.get("NumberOfElements"))
        pos = data_of(geo.find("DataItem"), xmf_dir, h5_cache)
        if geo.get("GeometryType") != "XYZ" or pos is None or pos.shape != (n, 3):
            fail(f"{where}: bad point geometry")
            return
        conn = topo.find("DataItem")
        conn = data_of(conn, xmf_dir, h5_cache) if conn is not None else None
        if conn is None or not np.array_equal(conn, np.arange(n)):
            fail(f"{where}: Polyvertex connectivity must be 0..N-1 (Xdmf3 reader needs it)")
        s = 0.3 * np.arange(n) + time
        check_close(f"{where}/positions", pos, np.stack([np.cos(s), np.sin(s), 0.1 * s], axis=-1))
        check_close(f"{where}/r", values.get("r"), np.linalg.norm(pos, axis=1))
        vel = values.get("velocity")
        check_close(f"{where}/velocity", vel,
                    np.stack([-pos[:, 1], pos[:, 0], np.full(n, 0.1)], axis=-1))
        ids = values.get("id")
        if ids is not None and not np.array_equal(ids, 7 + np.arange(n)):
            fail(f"{where}/id: wrong ids")
        for name, a in attrs.items():
            if a.get("Center") != "Node":
                fail(f"{where}/{name}: expected Center=Node")
    else:
        fail(f"{where}: unexpected topology {kind}")


def walk(grid, time, xmf_dir, h5_cache, where, counts):
    time = grid_time(grid, time)
    if grid.get("GridType") == "Collection":
        kids = grid.findall("Grid")
        if grid.get("CollectionType") == "Temporal":
            counts["temporal_steps"] += len(kids)
        for k in kids:
            walk(k, time, xmf_dir, h5_cache, f"{where}/{k.get('Name')}", counts)
    else:
        if time is None:
            fail(f"{where}: no <Time>")
            time = 0.0
        counts["grids"] += 1
        check_uniform_grid(grid, time, xmf_dir, h5_cache, where)


def main():
    outdir = Path(sys.argv[1])
    xmfs = sorted(outdir.glob("*.xmf"))
    if len(xmfs) < 6:  # fluid.xmf, solid.xmf and 2 + 2 per-snapshot files
        fail(f"expected 6 .xmf files in {outdir}, found {len(xmfs)}")
    h5_cache = {}
    for xmf in xmfs:
        try:
            root = ET.parse(xmf).getroot()
        except ET.ParseError as e:
            fail(f"{xmf.name}: not well-formed XML: {e}")
            continue
        if root.tag != "Xdmf" or root.find("Domain") is None:
            fail(f"{xmf.name}: no Xdmf/Domain")
            continue
        counts = {"grids": 0, "temporal_steps": 0}
        for g in root.find("Domain").findall("Grid"):
            walk(g, None, xmf.parent, h5_cache, f"{xmf.name}:{g.get('Name')}", counts)
        if xmf.stem in ("fluid", "solid") and counts["temporal_steps"] != 2:
            fail(f"{xmf.name}: {counts['temporal_steps']} time steps, expected 2")
        print(f"{xmf.name}: {counts['grids']} grid(s) checked")
    for f in h5_cache.values():
        f.close()
    leftovers = list(outdir.glob("*.tmp*"))
    if leftovers:
        fail(f"temporary files left behind: {leftovers}")
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        return 1
    print("all XDMF references and values OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())
