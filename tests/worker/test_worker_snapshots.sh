#!/usr/bin/env bash
# Snapshots as documented. h5dump reads snap_NNNN.h5 with the Header
# attributes (Time, N, units), the particle datasets (Coordinates/Velocities/Spins N x 3;
# Masses, Radii, ParticleIDs, ClumpIDs N), /Parameters and /Code; the XDMF files parse as
# XML (xmllint) and every DataItem points at a dataset that exists with the stated size;
# series.h5 has one row per output with the documented columns.
. "$(dirname "$0")/common.sh"
tiny_job snap ',"snapshot_every":200,"series_every":200' > "$T/in"
serve "$T/in" "$T/out" "$T/err" 1
D=$T/runs/snap
check "a result" [ "$("$J" count "$T/out" result)" = 1 ]
nsnap=$(ls "$D"/snap_*.h5 | wc -l)
check "several snapshots ($nsnap)" [ "$nsnap" -ge 3 ]
S=$D/snap_0001.h5
# one header dump (with filters) and one dump of the attribute values we check
H=$(h5dump -p -H "$S")
A=$(h5dump -a /Header/N -a /Coordinates/Units -a /Parameters/job -a /Code/version -a /Code/build_id "$S")
n=$("$J" get "$T/out" result n_particles)
for a in Time N Units Unit_length_in_SI Unit_mass_in_SI Unit_time_in_SI PlanetPosition; do
  check "Header attribute $a" grep -q "ATTRIBUTE \"$a\"" <<< "$H"
done
space() { # the DATASPACE line of dataset $1 in $H
  awk -v d="DATASET \"$1\"" 'index($0, d) { f = 1 } f && /DATASPACE/ { print; exit }' <<< "$H"
}
check "Header N = $n" grep -q "(0): $n\$" <<< "$(sed -n '/ATTRIBUTE "N"/,/}/p' <<< "$A")"
for d in Coordinates Velocities Spins; do
  check "$d is ($n, 3)" grep -qF "SIMPLE { ( $n, 3 ) / ( $n, 3 ) }" <<< "$(space $d)"
done
for d in Masses Radii ParticleIDs ClumpIDs; do
  check "$d is ($n)" grep -qF "SIMPLE { ( $n ) / ( $n ) }" <<< "$(space $d)"
done
check "Coordinates carry Units = m" grep -q '"m"' <<< "$(sed -n '/ATTRIBUTE "Units"/,/(0):/p' <<< "$A")"
check "shuffle + deflate on Coordinates" bash -c 'grep -q SHUFFLE <<< "$1" && grep -q DEFLATE <<< "$1"' _ "$(awk '/DATASET "Coordinates"/ { f = 1 } f && /DATASET "Masses"/ { exit } f' <<< "$H")"
check "/Parameters holds the job" grep -q 'end_after_periapse' <<< "$A"
check "/Code holds version and build id" bash -c 'grep -q "ATTRIBUTE \"version\"" <<< "$1" && grep -q "ATTRIBUTE \"build_id\"" <<< "$1"' _ "$A"
last=$(ls "$D"/snap_*.h5 | sort | tail -1)
neg=$(h5dump -A 0 -d /ClumpIDs "$last" | sed -n '/DATA {/,/}/p' | grep -oE -- '-[0-9]+' | sort -u | tr '\n' ' ')
check "final snapshot $(basename "$last") labels every particle's clump (no negative ClumpIDs: '$neg')" [ -z "$neg" ]
for x in "$D"/snap_0001.xmf "$D"/series.xmf; do
  check "$(basename "$x") is well-formed XML" xmllint --noout "$x"
done
check "series.xmf: a temporal collection of $nsnap grids" bash -c "[ \$(xmllint --xpath 'count(//Grid[@CollectionType=\"Temporal\"]/Grid)' '$D/series.xmf') = $nsnap ]"
check "Polyvertex topology" grep -q 'TopologyType="Polyvertex"' "$D/series.xmf"
# every DataItem names FILE:/DATASET; the dataset must exist with the stated first
# dimension (one header dump per file)
bad=0
declare -A hdr
while IFS= read -r item; do
  ref=${item##*>}; f=${ref%%:*}; ds=${ref#*:}; ds=${ds#/}
  dims=$(sed -n 's/.*Dimensions="\([0-9]*\).*/\1/p' <<< "$item")
  [ -n "${hdr[$f]+x}" ] || hdr[$f]=$(h5dump -H "$D/$f" 2>/dev/null)
  sp=$(awk -v d="DATASET \"$ds\"" 'index($0, d) { f = 1 } f && /DATASPACE/ { print; exit }' <<< "${hdr[$f]}")
  grep -qE "SIMPLE \{ \( $dims[ ,)]" <<< "$sp" || { echo "  bad reference: $ref ($dims)"; bad=1; }
done < <(xmllint --xpath '//DataItem' "$D/series.xmf" | sed 's#</DataItem>#\n#g' | grep DataItem)
check "every XDMF DataItem points at an existing dataset of the stated size" [ $bad -eq 0 ]
SH=$(h5dump -H "$D/series.h5")
rows=$(awk '/DATASET "Time"/ { f = 1 } f && /DATASPACE/ { print; exit }' <<< "$SH" | sed -n 's/.*SIMPLE { ( \([0-9]*\) ).*/\1/p')
check "series.h5: $rows rows, one per output ($nsnap snapshots)" [ "$rows" = "$nsnap" ]
for c in Time Distance Eps Alpha1 Alpha2 Period OmegaHat MassLR KineticEnergy; do
  check "series.h5 column $c" grep -q "DATASET \"$c\"" <<< "$SH"
done
done_tests
