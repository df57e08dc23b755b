#!/usr/bin/env python3
"""Reads the ParaView output of a `sipdem run` with VTK's own readers (python3-vtk9)
and checks it against the run's other files: every frame has one polygon cell per
particle in the bed with the named arrays, walls.vtp holds the four walls, the field
images integrate to the bed's solid area, and series.csv carries orifice_voidage.

usage: check_vtk.py RUN_DIR PARTICLE_COUNT SIDES AREA
"""
import csv
import math
import os
import sys
import xml.etree.ElementTree as ET

from vtkmodules.vtkIOXML import vtkXMLImageDataReader, vtkXMLPolyDataReader
from vtkmodules.util.numpy_support import vtk_to_numpy

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def read(reader_type, path):
    r = reader_type()
    r.SetFileName(path)
    r.Update()
    check(r.GetErrorCode() == 0, f"{path}: VTK reader error {r.GetErrorCode()}")
    return r.GetOutput()


def field(data, name):
    a = data.GetFieldData().GetArray(name)
    check(a is not None, f"missing field data {name}")
    return a.GetTuple(0) if a is not None else None


def pvd_files(path):
    root = ET.parse(path).getroot()
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


def main():
    run, count, sides, area = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
    exits = [float(row["t"]) for row in csv.DictReader(open(os.path.join(run, "discharge.csv")))][1:]
    frames = pvd_files(os.path.join(run, "particles.pvd"))
    check(len(frames) >= 3, f"only {len(frames)} frames")
    cell_arrays = {"id": 1, "sides": 1, "layer": 1, "velocity": 3, "angular_velocity": 1, "speed": 1,
                   "coordination": 1}
    for k, (t, name) in enumerate(frames):
        p = read(vtkXMLPolyDataReader, os.path.join(run, name))
        n = p.GetNumberOfPolys()
        check(n == p.GetNumberOfCells(), f"{name}: cells other than polygons")
        t_open = field(p, "TimeValue")[0] - field(p, "time_since_opening")[0]
        discharged = int(field(p, "discharged")[0])
        check(abs(field(p, "TimeValue")[0] - t) < 1e-6, f"{name}: TimeValue differs from particles.pvd")
        check(n == count - discharged, f"{name}: {n} polygons but {count} - {discharged} particles in the bed")
        if field(p, "time_since_opening")[0] >= 0:
            since = t - t_open
            lo = sum(1 for e in exits if e < since - 2e-6)
            hi = sum(1 for e in exits if e <= since + 2e-6)
            check(lo <= discharged <= hi, f"{name}: discharged {discharged}, discharge.csv has {lo}..{hi} by then")
        if k == 0:
            check(n == count, f"first frame has {n} polygons, expected all {count}")
        for a, comps in cell_arrays.items():
            arr = p.GetCellData().GetArray(a)
            check(arr is not None and arr.GetNumberOfComponents() == comps and arr.GetNumberOfTuples() == n,
                  f"{name}: cell array {a} missing or of the wrong shape")
        if n > 0:
            offsets = vtk_to_numpy(p.GetPolys().GetOffsetsArray())
            check(all(b - a == sides for a, b in zip(offsets[:-1], offsets[1:])), f"{name}: not all {sides}-gons")
            z = vtk_to_numpy(p.GetCellData().GetArray("coordination"))
            check(z.min() >= 0 and z.max() <= 12, f"{name}: coordination numbers out of range")

    # Sub-spheres of the last frame belong to the particles of that frame.
    last_t, last_name = frames[-1]
    p = read(vtkXMLPolyDataReader, os.path.join(run, last_name))
    subs_files = pvd_files(os.path.join(run, "subspheres.pvd"))
    check(len(subs_files) == len(frames), "subspheres.pvd and particles.pvd differ in length")
    s = read(vtkXMLPolyDataReader, os.path.join(run, subs_files[-1][1]))
    for a in ("radius", "host"):
        check(s.GetPointData().GetArray(a) is not None, f"sub-spheres lack point array {a}")
    if p.GetNumberOfPolys() > 0:
        hosts = set(vtk_to_numpy(s.GetPointData().GetArray("host")).tolist())
        ids = set(vtk_to_numpy(p.GetCellData().GetArray("id")).tolist())
        check(hosts == ids, "sub-sphere host ids differ from the frame's particle ids")

    walls = read(vtkXMLPolyDataReader, os.path.join(run, "walls.vtp"))
    check(walls.GetNumberOfLines() == 4, f"walls.vtp has {walls.GetNumberOfLines()} lines, expected 4")

    # A field image: its solid area is the bed's area, to rounding.
    p0 = read(vtkXMLPolyDataReader, os.path.join(run, frames[1][1]))
    img = read(vtkXMLImageDataReader, os.path.join(run, pvd_files(os.path.join(run, "fields.pvd"))[1][1]))
    sp = img.GetSpacing()
    solid = vtk_to_numpy(img.GetCellData().GetArray("solid_fraction"))
    voidage = vtk_to_numpy(img.GetCellData().GetArray("voidage"))
    check(img.GetNumberOfCells() == len(solid), "solid_fraction is not a cell array")
    bed_area = p0.GetNumberOfPolys() * area
    check(abs(solid.sum() * sp[0] * sp[1] - bed_area) < 1e-9 * bed_area, "field solid area differs from the bed's")
    check(abs((solid + voidage - 1).max()) < 1e-12, "voidage is not 1 - solid fraction")
    for a, comps in {"velocity": 3, "speed": 1, "temperature": 1}.items():
        arr = img.GetCellData().GetArray(a)
        check(arr is not None and arr.GetNumberOfComponents() == comps, f"field array {a} missing")
    mean = os.path.join(run, "fields_mean.vti")
    check(os.path.exists(mean), "no fields_mean.vti")
    if os.path.exists(mean):
        m = read(vtkXMLImageDataReader, mean)
        check(field(m, "frames_averaged")[0] >= 1, "fields_mean.vti averages no frame")
        ms = vtk_to_numpy(m.GetCellData().GetArray("solid_fraction"))
        check(0 <= ms.min() and ms.max() <= 1 + 1e-9, "mean solid fraction outside [0, 1]")

    rows = list(csv.DictReader(open(os.path.join(run, "series.csv"))))
    check("orifice_voidage" in rows[0], "series.csv has no orifice_voidage column")
    ov = [float(r["orifice_voidage"]) for r in rows]
    check(all(0 <= v <= 1 for v in ov), "orifice_voidage outside [0, 1]")
    settled = [float(r["orifice_voidage"]) for r in rows if r["phase"] == "settle"]
    if settled:
        print(f"orifice voidage of the settled bed: {settled[-1]:.3f}")

    print(f"{len(frames)} frames checked, last at t = {last_t:.3f} s")
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
