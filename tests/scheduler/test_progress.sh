#!/usr/bin/env bash
# rubble run's ETA: none before a job of this run has finished (a first heartbeat alone
# extrapolates wildly), one on every line after that, and none but the end line once
# everything is done. Two slow fake jobs on one worker, progress as JSON lines.
. "$(dirname "$0")/lib.sh"
export FAKE_STEPS=8 FAKE_STEP_MS=100 RUBBLE_PROGRESS_EVERY=0.1
spec eta "1.2, 1.6" "3" > e.json
check "init" "$RUBBLE" init e.json --db e.db
"$RUBBLE" run --db e.db --workers 1 --worker "$FAKE_WORKER" --json 2> progress.jsonl > /dev/null
eq "run exits 0" "$?" 0
grep '"type":"progress"' progress.jsonl > p.jsonl
field() { sed -n "s/.*\"$1\":\\(-\\{0,1\\}[0-9.]*\\).*/\\1/p"; }
paste -d' ' <(field done < p.jsonl) <(field failed < p.jsonl) <(field eta_s < p.jsonl) > dfe.txt
check "progress lines while the first job runs" grep -q '^0 0 ' dfe.txt
eq "no ETA before the first job has finished" "$(awk '$1 + $2 == 0 && $3 != -1' dfe.txt | wc -l)" 0
check "progress lines after it" grep -q '^1 0 ' dfe.txt
eq "an ETA on every line after it" "$(awk '$1 + $2 > 0 && $3 < 0' dfe.txt | wc -l)" 0
finish
