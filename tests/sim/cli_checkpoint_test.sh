#!/usr/bin/env bash
# folio-sim run --checkpoint / --resume: a two-sided capture killed (SIGKILL) at a random moment
# of its main pass, or stopped by SIGTERM (in the main pass or the pilot), and resumed gives the uninterrupted run's table byte
# for byte and its report's numbers, with a fixed ray count and with capture.stop_when "median";
# checkpoints of another seed, ray seed, ray count, model or a damaged one are refused by name.
set -u
sim=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails+1)); }
# The two clear walls under a coating captured from both sides, at two wavelengths and 80 000
# rays per incidence (20 chunks a side and incidence).
sed 's/"wavelengths_nm": \[550\]/"wavelengths_nm": [550, 650]/; s/"rays_per_incidence": 20000/"rays_per_incidence": 80000/' \
  "$src/tests/data/models/two-walls-coated.model.json" > "$tmp/two.json"
"$sim" run "$tmp/two.json" -o "$tmp/full.gbrdf" --report "$tmp/full.json" --threads 2 --quiet || fail "uninterrupted run"

same_report() {  # same_report A.json B.json: the same R, T and rays per incidence on both sides
  /usr/bin/python3 "$src/tests/support/same_report.py" "$1" "$2"
}

# SIGKILL at random moments once the first checkpoint exists (every 0.05 s): whatever the moment,
# the resumed run must be the uninterrupted one.
RANDOM=17
for attempt in 1 2 3; do
  rm -f "$tmp/ck.bin"
  "$sim" run "$tmp/two.json" -o "$tmp/part.gbrdf" --threads 2 --quiet --checkpoint "$tmp/ck.bin" --checkpoint-every 0.05 &
  pid=$!
  for _ in $(seq 600); do [[ -f $tmp/ck.bin ]] && break; sleep 0.05; done
  sleep "$((RANDOM % 5)).$((RANDOM % 10))"  # anywhere in the front or the back
  kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
  [[ -f $tmp/ck.bin ]] || { fail "attempt $attempt: no checkpoint written"; continue; }
  rm -f "$tmp/resumed.json"
  "$sim" run "$tmp/two.json" -o "$tmp/resumed.gbrdf" --report "$tmp/resumed.json" --threads 1 --quiet --resume "$tmp/ck.bin" \
    2>"$tmp/resume.err" || { fail "attempt $attempt: resume: $(cat "$tmp/resume.err")"; continue; }
  cmp -s "$tmp/full.gbrdf" "$tmp/resumed.gbrdf" || fail "attempt $attempt: the resumed table differs from the uninterrupted one"
  same_report "$tmp/full.json" "$tmp/resumed.json" || fail "attempt $attempt: the resumed report differs"
  /usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1]))['resumed']; print('killed and resumed at', r)" "$tmp/resumed.json"
  # Resumed in a main pass, the pilot's refined domes come from the checkpoint, not a new pilot.
  /usr/bin/python3 -c "
import json, sys
r = json.load(open(sys.argv[1]))['resumed']
assert r['pilot'] == ('from the checkpoint' if r['items'] > 0 or r['side'] == 'front' else 'traced again'), r
" "$tmp/resumed.json" || fail "attempt $attempt: the resumed run traced its pilot again"
done

# Killed between the sides: the only checkpoint is the one written when the front finished.
rm -f "$tmp/ck.bin"
"$sim" run "$tmp/two.json" -o "$tmp/part.gbrdf" --threads 2 --quiet --checkpoint "$tmp/ck.bin" --checkpoint-every 1000 &
pid=$!
for _ in $(seq 600); do [[ -f $tmp/ck.bin ]] && break; sleep 0.05; done
kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
"$sim" run "$tmp/two.json" -o "$tmp/resumed.gbrdf" --threads 2 --quiet --resume "$tmp/ck.bin" 2>"$tmp/resume.err" \
  || fail "resume from the front's checkpoint: $(cat "$tmp/resume.err")"
cmp -s "$tmp/full.gbrdf" "$tmp/resumed.gbrdf" || fail "resumed from the front's checkpoint, the table differs"

# SIGTERM: the run saves where it is, says so and exits 1; the resumed run is the uninterrupted one.
rm -f "$tmp/ck.bin"
"$sim" run "$tmp/two.json" -o "$tmp/part.gbrdf" --threads 2 --quiet --checkpoint "$tmp/ck.bin" --checkpoint-every 100 2>"$tmp/err" &
pid=$!
for _ in $(seq 600); do [[ -f $tmp/ck.bin ]] && break; sleep 0.05; done  # the front finished
sleep 0.2
kill -TERM "$pid"; wait "$pid"; code=$?
if [[ $code == 0 ]]; then
  echo "(the run finished before SIGTERM reached it)"
else
  [[ $code == 1 ]] && grep -q "interrupted: the capture so far is in $tmp/ck.bin; continue it with --resume" "$tmp/err" \
    || fail "SIGTERM: exit $code, $(cat "$tmp/err")"
fi
"$sim" run "$tmp/two.json" -o "$tmp/resumed.gbrdf" --threads 2 --quiet --resume "$tmp/ck.bin" || fail "resume after SIGTERM"
cmp -s "$tmp/full.gbrdf" "$tmp/resumed.gbrdf" || fail "after SIGTERM the resumed table differs"

# SIGTERM in the pilot (a tenth of the rays: many minutes on a large sheet) stops the run at
# once: the checkpoint holds nothing of the side, and the resumed run traces the pilot again and
# the whole main pass. One side at 1.5 million rays per incidence, so the pilot outlasts 0.5 s.
sed 's/"sides": "both", //' "$tmp/two.json" > "$tmp/one.json"
rm -f "$tmp/pk.bin"
"$sim" run "$tmp/one.json" -o "$tmp/part.gbrdf" --rays 1500000 --threads 2 --quiet --checkpoint "$tmp/pk.bin" \
  --checkpoint-every 1000 2>"$tmp/err" &
pid=$!
sleep 0.5
kill -TERM "$pid"; wait "$pid"; code=$?
[[ $code == 1 ]] && grep -q "interrupted: the capture so far is in $tmp/pk.bin; continue it with --resume" "$tmp/err" \
  || fail "SIGTERM in the pilot: exit $code, $(cat "$tmp/err")"
"$sim" run "$tmp/one.json" -o "$tmp/presumed.gbrdf" --rays 1500000 --report "$tmp/presumed.json" --threads 2 --quiet \
  --resume "$tmp/pk.bin" 2>"$tmp/resume.err" || fail "resume after SIGTERM in the pilot: $(cat "$tmp/resume.err")"
/usr/bin/python3 -c "
import json, sys
r = json.load(open(sys.argv[1]))
assert r['resumed'] == {'side': 'front', 'round_block': 0, 'items': 0, 'pilot': 'traced again'}, r['resumed']
assert all(i['rays'] == 1500000 for i in r['incidences']), [i['rays'] for i in r['incidences']]
" "$tmp/presumed.json" || fail "SIGTERM in the pilot: the checkpoint should hold nothing of the side"

expect() {  # expect FRAGMENT ARGS...: exit 1 naming the fragment
  local fragment=$1; shift
  "$sim" "$@" >/dev/null 2>"$tmp/err"; local rc=$?
  if [[ $rc != 1 ]] || ! grep -qF -- "$fragment" "$tmp/err"; then fail "folio-sim $* -> exit $rc: $(cat "$tmp/err")"; fi
}
expect "the checkpoint is of another seed (1, this run 5)" run "$tmp/two.json" -o "$tmp/x.gbrdf" --quiet --resume "$tmp/ck.bin" --seed 5
expect "the checkpoint is of another ray seed (1, this run 3)" run "$tmp/two.json" -o "$tmp/x.gbrdf" --quiet --resume "$tmp/ck.bin" --ray-seed 3
expect "the checkpoint is of another ray count (80000, this run 4096)" run "$tmp/two.json" -o "$tmp/x.gbrdf" --quiet --resume "$tmp/ck.bin" --rays 4096
sed 's/"thickness_um": 5/"thickness_um": 6/' "$tmp/two.json" > "$tmp/other.json"
expect "the checkpoint is of another model" run "$tmp/other.json" -o "$tmp/x.gbrdf" --quiet --resume "$tmp/ck.bin"
expect "the checkpoint is of another capture (with a table" run "$tmp/two.json" --quiet --resume "$tmp/ck.bin"
cp "$tmp/ck.bin" "$tmp/bad.bin"; printf '\x55' | dd of="$tmp/bad.bin" bs=1 seek=40 conv=notrunc 2>/dev/null
expect "checkpoint checksum mismatch" run "$tmp/two.json" -o "$tmp/x.gbrdf" --quiet --resume "$tmp/bad.bin"
expect "not a folio-sim checkpoint" run "$tmp/two.json" -o "$tmp/x.gbrdf" --quiet --resume "$tmp/two.json"

# capture.stop_when "median": the main pass runs a block at a time and each incidence stops at its
# target (here the front's two after 69 632 and 49 152 rays, the back's 50 deg after 65 536, the
# back's 0 deg never), so a checkpoint names its round; killed anywhere and resumed, the capture
# is the uninterrupted one, the same incidences stopping after the same rays.
sed 's/"max_depth": 4}/"max_depth": 4, "stop_when": "median", "target_rel_error": 0.1}/' "$tmp/two.json" > "$tmp/adaptive.json"
"$sim" run "$tmp/adaptive.json" -o "$tmp/afull.gbrdf" --report "$tmp/afull.json" --threads 2 --quiet || fail "uninterrupted adaptive run"
/usr/bin/python3 -c "
import json, sys
r = json.load(open(sys.argv[1]))
reached = [i['reached_target_rel_error'] for s in ('incidences', 'back_incidences') for i in r[s]]
assert any(reached) and not all(reached), reached  # some stop early, one runs to the end
" "$tmp/afull.json" || fail "the adaptive capture should stop some incidences early and not others"
for attempt in 1 2 3; do
  rm -f "$tmp/ack.bin"
  "$sim" run "$tmp/adaptive.json" -o "$tmp/apart.gbrdf" --threads 2 --quiet --checkpoint "$tmp/ack.bin" --checkpoint-every 0.05 &
  pid=$!
  for _ in $(seq 600); do [[ -f $tmp/ack.bin ]] && break; sleep 0.05; done
  sleep "$((2 * attempt - 2 + RANDOM % 3)).$((RANDOM % 10))"  # later each time: the front's rounds, then the back's
  kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
  [[ -f $tmp/ack.bin ]] || { fail "adaptive attempt $attempt: no checkpoint written"; continue; }
  rm -f "$tmp/aresumed.json"
  "$sim" run "$tmp/adaptive.json" -o "$tmp/aresumed.gbrdf" --report "$tmp/aresumed.json" --threads 1 --quiet \
    --resume "$tmp/ack.bin" 2>"$tmp/resume.err" || { fail "adaptive attempt $attempt: resume: $(cat "$tmp/resume.err")"; continue; }
  cmp -s "$tmp/afull.gbrdf" "$tmp/aresumed.gbrdf" || fail "adaptive attempt $attempt: the resumed table differs"
  same_report "$tmp/afull.json" "$tmp/aresumed.json" || fail "adaptive attempt $attempt: the resumed report differs"
  /usr/bin/python3 -c "import json,sys; r=json.load(open(sys.argv[1]))['resumed']; print('adaptive: killed and resumed at', r)" "$tmp/aresumed.json"
done
echo "$fails failed"
[[ $fails == 0 ]]
