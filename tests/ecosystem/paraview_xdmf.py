# Run by pvpython (tests/ecosystem/test_paraview.sh): opens a run's snap_*.xmf and
# series.xmf with ParaView's own XDMF 3 reader and compares what it reads with the HDF5
# files themselves (read with h5py): the particle count, the arrays, their values bit
# for bit, and the time steps of the temporal collection. Prints TAP.
# usage: pvpython paraview_xdmf.py RUN_DIR
import glob
import os
import sys

from tap import check, done  # tests/ecosystem/tap.py, beside this file

import h5py
import numpy as np
from paraview import servermanager as sm
from paraview import simple
from vtk.numpy_interface import dataset_adapter as dsa

run = sys.argv[1]


ARRAYS = ["Velocities", "Spins", "Masses", "Radii", "ParticleIDs", "ClumpIDs"]


def compare(data, h5path, label):
    """The reader's points and point arrays against the HDF5 file's datasets."""
    with h5py.File(h5path, "r") as f:
        npart = int(f["Header"].attrs["N"])
        d = dsa.WrapDataObject(data)
        check(data.GetNumberOfPoints() == npart, "%s: %d points = Header N %d"
              % (label, data.GetNumberOfPoints(), npart))
        check(np.array_equal(np.asarray(d.Points), f["Coordinates"][...]),
              "%s: points = Coordinates, bit for bit" % label)
        for name in ARRAYS:
            a = d.PointData[name]
            got = None if a is None or isinstance(a, dsa.VTKNoneArray) else np.asarray(a)
            want = f[name][...]
            same = got is not None and got.shape == want.shape and np.array_equal(got, want)
            check(same, "%s: array %s %s = the HDF5 dataset" % (label, name, want.shape))


snaps = sorted(glob.glob(os.path.join(run, "snap_*.xmf")))
check(len(snaps) >= 2, "the run has %d snapshots" % len(snaps))
for xmf in snaps:
    reader = simple.Xdmf3ReaderS(FileName=[xmf])
    reader.UpdatePipeline()
    compare(sm.Fetch(reader), xmf[:-4] + ".h5", os.path.basename(xmf))

reader = simple.Xdmf3ReaderS(FileName=[os.path.join(run, "series.xmf")])
reader.UpdatePipelineInformation()
times = list(reader.TimestepValues)
want = []
for xmf in snaps:
    with h5py.File(xmf[:-4] + ".h5", "r") as f:
        want.append(float(f["Header"].attrs["Time"]))
check(times == want, "series.xmf: %d time steps = the snapshots' Header Time" % len(times))
last = snaps[-1]
with h5py.File(snaps[0][:-4] + ".h5", "r") as f0, h5py.File(last[:-4] + ".h5", "r") as f1:
    check(not np.array_equal(f0["Velocities"][...], f1["Velocities"][...]),
          "the first and last snapshots differ (the time step read below is the last)")
reader.UpdatePipeline(want[-1])
compare(sm.Fetch(reader), last[:-4] + ".h5", "series.xmf at t = %g s" % want[-1])
done()
