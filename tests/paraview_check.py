# paraview_check.py -- opens a run's grains.pvd and bonds.pvd with ParaView's
# own reader (PVDReader) and checks every time step of the series against the
# run's other outputs.  Run by tools/test_paraview.sh (make test-paraview) as
#     pvbatch3.11 --force-offscreen-rendering tests/paraview_check.py RUN_DIR
# Exit status 0 when every check holds; each failure is printed.
#
# Checks, at every time step of both collections:
#   - the collections list the same times, the reader's TimestepValues;
#   - each step is vtkPolyData with summary.json's grain count as points
#     (one vertex each; bonds: one line per bond, bonds_initial of them,
#     point ids in range);
#   - the arrays, with their components and one tuple per point / cell, and
#     FieldData TimeValue equal to the step's time, the legends as strings;
#   - values: at the frames listed in snapshots.csv, the points and the
#     arrays dx_m, dy_m, radius_m, layer equal the columns of snap_NAME.csv
#     (to its 9 printed digits): ParaView reads what pst wrote, with the
#     markers' sign of dy; bond states are codes 0..4 and a bond has a break
#     time exactly when it is broken;
# (Reading only: Debian's ParaView renders through X, which a headless
# machine does not have.)
import csv
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

from paraview.simple import PVDReader
from paraview import servermanager

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL: " + what)


def listed(pvd):
    root = ET.parse(pvd).getroot()
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


def arrays(data):
    return {data.GetArray(k).GetName(): data.GetArray(k) for k in range(data.GetNumberOfArrays())}


def field_strings(d):
    fd = d.GetFieldData()
    out = {}
    for k in range(fd.GetNumberOfArrays()):
        a = fd.GetAbstractArray(k)
        if a.GetClassName() == "vtkStringArray" and a.GetNumberOfValues() == 1:
            out[a.GetName()] = a.GetValue(0)
        elif a.GetNumberOfTuples() == 1:
            out[a.GetName()] = a.GetTuple1(0)
    return out


def close(a, b):
    return abs(a - b) <= 1e-8 * max(1.0, abs(b)) + 1e-12


GRAIN_ARRAYS = {"id": 1, "radius_m": 1, "layer": 1, "velocity_m_s": 3, "angular_velocity_rad_s": 1, "dx_m": 1,
                "dy_m": 1, "love_stress_pa": 6}
BOND_ARRAYS = {"state": 1, "kind": 1, "normal_force_n": 1, "shear_force_n": 1, "moment_n_m": 1, "break_time_s": 1}
LEGENDS = ("units", "dy_sign", "layer_codes", "bond_state_codes", "bond_kind_codes")


def check_grains(d, t, n, snap, half_dt):
    where = "grains t = %g" % t
    check(d.GetClassName() == "vtkPolyData", where + ": not polydata")
    check(d.GetNumberOfPoints() == n and d.GetNumberOfVerts() == n, where + ": %d points, %d vertices, want %d"
          % (d.GetNumberOfPoints(), d.GetNumberOfVerts(), n))
    pa = arrays(d.GetPointData())
    for name, nc in GRAIN_ARRAYS.items():
        a = pa.get(name)
        check(a is not None and a.GetNumberOfComponents() == nc and a.GetNumberOfTuples() == n,
              where + ": array %s" % name)
    st = pa.get("love_stress_pa")
    if st is not None:
        check([st.GetComponentName(c) for c in range(6)] == ["XX", "YY", "ZZ", "XY", "YZ", "XZ"], where + ": tensor names")
        check(all(st.GetComponent(q, c) == 0.0 for q in range(n) for c in (2, 4, 5)), where + ": out-of-plane stress")
    fs = field_strings(d)
    # the state's own time: within half a step of the listed time
    check(abs(fs.get("TimeValue", float("nan")) - t) <= half_dt, where + ": TimeValue %s" % fs.get("TimeValue"))
    for key in LEGENDS:
        check(isinstance(fs.get(key), str) and len(fs[key]) > 10, where + ": legend " + key)
    check("toward the substratum" in fs.get("dy_sign", ""), where + ": dy sign stated")
    if snap is None:
        return 0
    check(len(snap) == n, where + ": snapshot has %d rows" % len(snap))
    pts = d.GetPoints()
    bad = 0
    for q, row in enumerate(snap[:n]):
        x, y, z = pts.GetPoint(q)
        ok = close(x, float(row["x_m"])) and close(y, float(row["y_m"])) and z == 0.0
        ok = ok and close(pa["dx_m"].GetValue(q), float(row["dx_m"])) and close(pa["dy_m"].GetValue(q), float(row["dy_m"]))
        ok = ok and close(pa["radius_m"].GetValue(q), float(row["r_m"])) and pa["layer"].GetValue(q) == int(row["layer"])
        bad += not ok
    check(bad == 0, where + ": %d grains differ from the snapshot" % bad)
    return 1


def check_bonds(d, t, n, nb):
    where = "bonds t = %g" % t
    check(d.GetClassName() == "vtkPolyData", where + ": not polydata")
    check(d.GetNumberOfPoints() == n and d.GetNumberOfLines() == nb, where + ": %d points, %d lines, want %d, %d"
          % (d.GetNumberOfPoints(), d.GetNumberOfLines(), n, nb))
    ca = arrays(d.GetCellData())
    for name, nc in BOND_ARRAYS.items():
        a = ca.get(name)
        check(a is not None and a.GetNumberOfComponents() == nc and a.GetNumberOfTuples() == nb,
              where + ": array %s" % name)
    if any(ca.get(k) is None for k in BOND_ARRAYS):
        return
    lines = d.GetLines()
    ids = lines.GetConnectivityArray()
    check(ids.GetNumberOfTuples() == 2 * nb and all(0 <= ids.GetValue(k) < n for k in range(2 * nb)),
          where + ": point ids")
    state, kind, tb = ca["state"], ca["kind"], ca["break_time_s"]
    bad = sum(1 for k in range(nb) if not (0 <= state.GetValue(k) <= 4 and 0 <= kind.GetValue(k) <= 2
                                           and (state.GetValue(k) == 0) == math.isnan(tb.GetValue(k))
                                           and (math.isnan(tb.GetValue(k)) or tb.GetValue(k) <= t + 1e-9)))
    check(bad == 0, where + ": %d bonds with a bad state, kind or break time" % bad)


def main(run):
    summary = json.load(open(os.path.join(run, "summary.json")))
    n, nb = summary["particles"], summary["bonds_initial"]
    snaps = {}
    with open(os.path.join(run, "snapshots.csv")) as f:
        for row in csv.DictReader(f):
            with open(os.path.join(run, "snap_%s.csv" % row["name"])) as g:
                snaps[row["name"]] = list(csv.DictReader(g))
    g_list, b_list = listed(os.path.join(run, "grains.pvd")), listed(os.path.join(run, "bonds.pvd"))
    check([t for t, _ in g_list] == [t for t, _ in b_list], "the two collections list different times")
    grains = PVDReader(FileName=os.path.join(run, "grains.pvd"))
    bonds = PVDReader(FileName=os.path.join(run, "bonds.pvd"))
    check(len(grains.TimestepValues) == len(g_list) and all(close(a, b) for a, b in zip(grains.TimestepValues,
          [t for t, _ in g_list])), "PVDReader times %s, listed %s" % (list(grains.TimestepValues), g_list))
    matched = 0
    for t, name in g_list:
        grains.UpdatePipeline(t)
        stem = name[len("grains_"):-len(".vtp")]
        matched += check_grains(servermanager.Fetch(grains), t, n, snaps.get(stem), 0.5 * summary["dt_s"])
        bonds.UpdatePipeline(t)
        check_bonds(servermanager.Fetch(bonds), t, n, nb)
    check(matched == len(snaps), "%d of %d snapshot frames found in the series" % (matched, len(snaps)))
    print("paraview_check: %d time steps of %d grains and %d bonds read with PVDReader, %d compared with the "
          "snapshots, %d failures" % (len(g_list), n, nb, matched, len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
