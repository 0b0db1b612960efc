#!/usr/bin/env bash
# One capture shared out from the command line: folio-sim run --shard I/N for every share and
# folio-table merge of the shards, and mpirun -np 2 and -np 3 folio-sim run (when folio-sim was
# built with MPI), each give the table of one process byte for byte and its report's numbers;
# shares given wrongly are refused by name; with capture.sampling "sobol" too.
#   cli_shard_test.sh FOLIO_SIM FOLIO_TABLE SOURCE_DIR [MPIRUN]
set -u
sim=$1; table=$2; src=$3; mpirun=${4:-}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails+1)); }
# The two clear walls under a coating captured from both sides at 60 000 rays per incidence
# (15 blocks of one chunk per incidence and side).
sed 's/"rays_per_incidence": 20000/"rays_per_incidence": 60000/' \
  "$src/tests/data/models/two-walls-coated.model.json" > "$tmp/two.json"
"$sim" run "$tmp/two.json" -o "$tmp/one.gbrdf" --report "$tmp/one.json" --threads 2 --quiet || fail "one process"
same_report() { /usr/bin/python3 "$src/tests/support/same_report.py" "$1" "$2"; }

for n in 2 3; do
  shards=()
  for i in $(seq "$n"); do
    "$sim" run "$tmp/two.json" -o "$tmp/s$i-of-$n.fshard" --shard "$i/$n" --threads 1 --quiet || fail "shard $i/$n"
    shards+=("$tmp/s$i-of-$n.fshard")
  done
  "$table" merge "${shards[@]}" -o "$tmp/merged$n.gbrdf" --report "$tmp/merged$n.json" >/dev/null || fail "merge of $n"
  cmp -s "$tmp/one.gbrdf" "$tmp/merged$n.gbrdf" && echo "$n shards merged: the table of one process" \
    || fail "$n shards merged: the table differs from one process's"
  same_report "$tmp/one.json" "$tmp/merged$n.json" || fail "$n shards merged: the report differs"
done

# Quasi-random rays: the shards carry the batch sums the standard errors come from.
sed 's/"max_depth": 4}/"max_depth": 4, "sampling": "sobol"}/' "$tmp/two.json" > "$tmp/sobol.json"
"$sim" run "$tmp/sobol.json" -o "$tmp/sobol-one.gbrdf" --report "$tmp/sobol-one.json" --threads 2 --quiet || fail "sobol, one process"
for i in 1 2; do
  "$sim" run "$tmp/sobol.json" -o "$tmp/sobol$i.fshard" --shard "$i/2" --threads 1 --quiet || fail "sobol shard $i/2"
done
"$table" merge "$tmp/sobol1.fshard" "$tmp/sobol2.fshard" -o "$tmp/sobol-merged.gbrdf" --report "$tmp/sobol-merged.json" \
  >/dev/null || fail "sobol merge"
cmp -s "$tmp/sobol-one.gbrdf" "$tmp/sobol-merged.gbrdf" && echo "sobol, 2 shards merged: the table of one process" \
  || fail "sobol, 2 shards merged: the table differs from one process's"
same_report "$tmp/sobol-one.json" "$tmp/sobol-merged.json" || fail "sobol, 2 shards merged: the report differs"
cmp -s "$tmp/one.gbrdf" "$tmp/sobol-one.gbrdf" && fail "sobol sampling gave the random table"

if [[ -n $mpirun ]]; then
  # CI runs as root, which Open MPI refuses unless told.
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  for n in 2 3; do
    "$mpirun" --oversubscribe -np "$n" "$sim" run "$tmp/two.json" -o "$tmp/mpi$n.gbrdf" --report "$tmp/mpi$n.json" \
      --quiet 2>"$tmp/mpi.err" || fail "mpirun -np $n: $(cat "$tmp/mpi.err")"
    cmp -s "$tmp/one.gbrdf" "$tmp/mpi$n.gbrdf" && echo "mpirun -np $n: the table of one process" \
      || fail "mpirun -np $n: the table differs from one process's"
    same_report "$tmp/one.json" "$tmp/mpi$n.json" || fail "mpirun -np $n: the report differs"
    /usr/bin/python3 -c "import json,sys; assert json.load(open(sys.argv[1]))['ranks'] == int(sys.argv[2])" \
      "$tmp/mpi$n.json" "$n" || fail "mpirun -np $n: the report does not say ranks $n"
  done
  "$mpirun" --oversubscribe -np 2 "$sim" run "$tmp/two.json" -o "$tmp/x.gbrdf" --shard 1/2 --quiet 2>"$tmp/err"
  grep -q "under mpirun leave it out" "$tmp/err" || fail "mpirun with --shard: $(cat "$tmp/err")"
else
  echo "(folio-sim built without MPI: mpirun runs not tested)"
fi

expect() {  # expect FRAGMENT TOOL ARGS...: exit 1 naming the fragment
  local fragment=$1; shift
  "$@" >/dev/null 2>"$tmp/err"; local code=$?
  [[ $code == 1 ]] && grep -qF -- "$fragment" "$tmp/err" || fail "$* -> exit $code, $(cat "$tmp/err") (expected '$fragment')"
}
expect "--shard: expected I/N with 1 <= I <= N" "$sim" run "$tmp/two.json" -o "$tmp/x.fshard" --shard 0/3 --quiet
expect "--shard captures a share of a table: give -o" "$sim" run "$tmp/two.json" --shard 1/3 --quiet
expect "--checkpoint is for a capture in one process" "$sim" run "$tmp/two.json" -o "$tmp/x.fshard" --shard 1/2 --checkpoint "$tmp/ck.bin" --quiet
expect "share 2 of 3 is missing" "$table" merge "$tmp/s1-of-3.fshard" "$tmp/s3-of-3.fshard" -o "$tmp/x.gbrdf"
expect "is given twice" "$table" merge "$tmp/s1-of-3.fshard" "$tmp/s1-of-3.fshard" "$tmp/s2-of-3.fshard" -o "$tmp/x.gbrdf"
expect "not a share of the capture of" "$table" merge "$tmp/s1-of-3.fshard" "$tmp/s2-of-2.fshard" "$tmp/s3-of-3.fshard" -o "$tmp/x.gbrdf"
expect "not both" "$table" merge "$tmp/s1-of-2.fshard" "$tmp/one.gbrdf" -o "$tmp/x.gbrdf"
"$sim" run "$tmp/two.json" -o "$tmp/s2-seed5.fshard" --shard 2/2 --seed 5 --threads 1 --quiet
expect "the shard is of another seed (5, the first shard 1)" "$table" merge "$tmp/s1-of-2.fshard" "$tmp/s2-seed5.fshard" -o "$tmp/x.gbrdf"
[[ ! -e $tmp/x.gbrdf ]] || fail "a refused merge left a table"
echo "$fails failed"
[[ $fails == 0 ]]
