#!/usr/bin/env bash
# ParaView's own XDMF 3 reader (pvpython) opens a run's snap_*.xmf and series.xmf and
# gets the particle count, the arrays and their values of the HDF5 files
# (tests/ecosystem/paraview_xdmf.py). Skipped (77) where ParaView is not installed
# (Debian 12: apt-get install paraview).
. "$(dirname "$0")/common.sh"
command -v pvpython > /dev/null ||
  { echo "1..0 # SKIP pvpython not found (Debian 12: apt-get install paraview)"; exit 77; }
pvpython -c "import h5py" 2> /dev/null ||
  { echo "1..0 # SKIP pvpython cannot import h5py (apt-get install python3-h5py)"; exit 77; }
run_campaign
run=$(ls -d runs/*/ | head -1)
exec pvpython "$SOURCE_ROOT/tests/ecosystem/paraview_xdmf.py" "$run"
