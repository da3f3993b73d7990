#!/usr/bin/env bash
# Transport integration cases: run_case.sh CASE BIN_DIR MPIEXEC
# Each case starts the test coupler and echo participants under mpirun (MPMD or separately with
# ompi-server) and checks exit statuses, messages and how fast failures are noticed.
set -u
CASE=$1
BIN=$2
MPIRUN=${3:-mpirun}
export OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
DIR=$(mktemp -d /tmp/fsi-transport-XXXXXX)
EP=ipc://$DIR/control.sock
TOKEN=tok-$$
SERVER_PID=
cleanup() {
  # Our own children only, by pid: leftover launches (after a failure or a ctest timeout),
  # then ompi-server; SIGKILL after 5 s (Open MPI's mpirun can hang in its teardown after an
  # abnormal exit and then ignores SIGTERM), so the wait below is bounded.
  local f pids=()
  for f in "$DIR"/*.pid; do
    [ -f "$f" ] && [ ! -f "${f%.pid}.end" ] && pids+=("$(cat "$f")")
  done
  [ -n "$SERVER_PID" ] && pids+=("$SERVER_PID")
  if [ ${#pids[@]} -gt 0 ]; then
    kill "${pids[@]}" 2>/dev/null
    for _ in $(seq 50); do kill -0 "${pids[@]}" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "${pids[@]}" 2>/dev/null
  fi
  wait 2>/dev/null
  [ -n "${KEEP:-}" ] || rm -rf "$DIR"
}
trap cleanup EXIT
trap 'exit 1' INT TERM
fail() { echo "FAIL ($CASE): $*"; for f in "$DIR"/*.out; do [ -f "$f" ] && { echo "--- $f"; cat "$f"; }; done; exit 1; }
now() { date +%s.%N; }
# seconds between two `now` stamps, as an integer-compared float check: lt A B LIMIT
within() {
  awk -v a="$1" -v b="$2" -v l="$3" 'BEGIN { printf "noticed after %.2f s (limit %g s)\n", b - a, l; exit !((b - a) <= l) }'
}

COUPLER_ONE="$BIN/transport_echo_coupler --fsi-token=$TOKEN --windows=6 --points=12"
COUPLER="$COUPLER_ONE --participants=a,b"
ECHO="$BIN/transport_echo_participant"

start_server() {
  ompi-server --no-daemonize -r "$DIR/uri" &
  SERVER_PID=$!
  for _ in $(seq 50); do [ -s "$DIR/uri" ] && return 0; sleep 0.1; done
  fail "ompi-server did not start"
}
MS() { echo "$MPIRUN --oversubscribe --ompi-server file:$DIR/uri"; }

# Runs a separately launched program in the background; records its exit status and end time.
bg_run() {  # name command...
  local name=$1; shift
  (
    "$@" > "$DIR/$name.out" 2>&1 &
    echo $! > "$DIR/$name.pid"
    wait $!
    echo $? > "$DIR/$name.rc"
    now > "$DIR/$name.end"
  ) &
}
wait_for() {  # name timeout_s
  for _ in $(seq $(( $2 * 10 ))); do [ -f "$DIR/$1.end" ] && return 0; sleep 0.1; done
  fail "$1 still running after $2 s"
}
rc() { cat "$DIR/$1.rc"; }
endt() { cat "$DIR/$1.end"; }

case "$CASE" in
  mpmd)
    timeout -k 5 40 $MPIRUN --oversubscribe -np 1 $COUPLER --fsi-endpoint=$EP --implicit --vary=0 \
      --checkpoint-dir=$DIR : -np 1 $ECHO --fsi-name=a --mode=replicated \
      : -np 2 $ECHO --fsi-name=b --mode=by-id --points=12 > "$DIR/all.out" 2>&1
    status=$?
    [ $status -eq 0 ] || fail "mpirun exited $status"
    grep -q "0 failed checks" "$DIR/all.out" || fail "coupler checks failed"
    grep -q "mpmd launch" "$DIR/all.out" || fail "not an MPMD launch"
    [ -s "$DIR/a.ckpt" ] && [ -s "$DIR/b.ckpt" ] || fail "checkpoint files missing"
    ;;
  separate)
    start_server
    bg_run coupler $(MS) -np 1 $COUPLER --fsi-endpoint=$EP --vary --checkpoint-dir=$DIR
    bg_run a $(MS) -np 1 $ECHO --fsi-endpoint=$EP --fsi-token=$TOKEN --fsi-name=a
    bg_run b $(MS) -np 2 $ECHO --fsi-endpoint=$EP --fsi-token=$TOKEN --fsi-name=b
    wait_for coupler 40; wait_for a 10; wait_for b 10
    [ "$(rc coupler)" = 0 ] && [ "$(rc a)" = 0 ] && [ "$(rc b)" = 0 ] || fail "non-zero exit"
    grep -q "0 failed checks" "$DIR/coupler.out" || fail "coupler checks failed"
    grep -q "separate launch" "$DIR/coupler.out" || fail "not a separate launch"
    ;;
  kill_participant_mpmd|kill_coupler_mpmd)
    if [ "$CASE" = kill_coupler_mpmd ]; then CDIE=--die-at-window=3; BDIE=; else CDIE=; BDIE=--die-at-window=3; fi
    t0=$(now)
    timeout -k 5 30 $MPIRUN --oversubscribe -np 1 $COUPLER --fsi-endpoint=$EP --windows=100000 $CDIE \
      : -np 1 $ECHO --fsi-name=a : -np 2 $ECHO --fsi-name=b $BDIE > "$DIR/all.out" 2>&1
    status=$?
    t1=$(now)
    # (a hang ends by the timeout: 124, or 137 after -k, which is also mpirun's status for a rank
    # killed by SIGKILL; the 10 s limit below tells them apart)
    [ $status -ne 0 ] && [ $status -ne 124 ] || fail "mpirun exited $status (expected a failure, not a hang)"
    within "$t0" "$t1" 10 || fail "took more than 10 s"
    grep -qi "signal 9\|killed\|died or hangs\|process ended" "$DIR/all.out" || fail "no clear message"
    ;;
  kill_participant_separate)
    start_server
    bg_run coupler $(MS) -np 1 $COUPLER --fsi-endpoint=$EP --windows=100000
    bg_run a $(MS) -np 1 $ECHO --fsi-endpoint=$EP --fsi-token=$TOKEN --fsi-name=a
    bg_run b $(MS) -np 2 $ECHO --fsi-endpoint=$EP --fsi-token=$TOKEN --fsi-name=b --die-at-window=3
    wait_for b 30; wait_for coupler 15; wait_for a 15
    [ "$(rc coupler)" != 0 ] || fail "coupler exited 0 after a participant died"
    within "$(endt b)" "$(endt coupler)" 10 || fail "coupler took more than 10 s to notice"
    grep -q "participant 'b'.*died" "$DIR/coupler.out" || fail "coupler message does not name 'b'"
    [ "$(rc a)" != 0 ] || fail "participant a exited 0"
    within "$(endt b)" "$(endt a)" 10 || fail "participant a took more than 10 s"
    ;;
  hang_participant_separate)
    # b's rank 0 stops (SIGSTOP): still connected, but silent. The coupler must give up after
    # its peer timeout and exit non-zero within 10 s; the others follow. The timeout is 4 s
    # here (default 6 s) to leave margin for mpirun's teardown on a loaded machine.
    start_server
    bg_run coupler $(MS) -np 1 $COUPLER --fsi-endpoint=$EP --windows=100000 --fsi-peer-timeout=4
    bg_run a $(MS) -np 1 $ECHO --fsi-endpoint=$EP --fsi-token=$TOKEN --fsi-name=a
    bg_run b $(MS) -np 2 $ECHO --fsi-endpoint=$EP --fsi-token=$TOKEN --fsi-name=b \
      --hang-at-window=3 --pid-file="$DIR/hung.id"
    for _ in $(seq 300); do [ -s "$DIR/hung.id" ] && break; sleep 0.1; done
    [ -s "$DIR/hung.id" ] || fail "b did not hang"
    t_hang=$(now)
    wait_for coupler 15; wait_for a 15
    kill -KILL "$(cat "$DIR/hung.id")" 2>/dev/null
    wait_for b 15
    [ "$(rc coupler)" != 0 ] || fail "coupler exited 0 after a participant hung"
    within "$t_hang" "$(endt coupler)" 10 || fail "coupler took more than 10 s to notice"
    grep -q "participant 'b' died or hangs: no message for" "$DIR/coupler.out" || fail "no clear message naming 'b'"
    [ "$(rc a)" != 0 ] || fail "participant a exited 0"
    ;;
  blow_up_separate)
    # b answers Advance with Error(KIND_BLOW_UP): the coupler stops the run naming b and the
    # reason, tells a, and everyone exits non-zero.
    start_server
    bg_run coupler $(MS) -np 1 $COUPLER --fsi-endpoint=$EP --windows=100000
    bg_run a $(MS) -np 1 $ECHO --fsi-endpoint=$EP --fsi-token=$TOKEN --fsi-name=a
    bg_run b $(MS) -np 2 $ECHO --fsi-endpoint=$EP --fsi-token=$TOKEN --fsi-name=b --blow-up-at-window=3
    wait_for coupler 30; wait_for a 15; wait_for b 15
    [ "$(rc coupler)" != 0 ] && [ "$(rc a)" != 0 ] && [ "$(rc b)" != 0 ] || fail "a zero exit status"
    grep -q "blow-up: participant 'b' failed: NaN in field 'echo' at window 3" "$DIR/coupler.out" ||
      fail "coupler message does not name b and the blow-up"
    grep -q "the coupler stops" "$DIR/a.out" || fail "a was not told why the run stopped"
    ;;
  kill_coupler_separate)
    start_server
    bg_run coupler $(MS) -np 1 $COUPLER --fsi-endpoint=$EP --windows=100000 --die-at-window=3
    bg_run a $(MS) -np 1 $ECHO --fsi-endpoint=$EP --fsi-token=$TOKEN --fsi-name=a
    bg_run b $(MS) -np 2 $ECHO --fsi-endpoint=$EP --fsi-token=$TOKEN --fsi-name=b
    wait_for coupler 30; wait_for a 15; wait_for b 15
    for p in a b; do
      [ "$(rc $p)" != 0 ] || fail "participant $p exited 0 after the coupler died"
      within "$(endt coupler)" "$(endt $p)" 10 || fail "participant $p took more than 10 s"
      grep -q "the coupler died or hangs" "$DIR/$p.out" || fail "participant $p message does not name the coupler"
    done
    ;;
  bad_hello)
    start_server
    bg_run coupler $(MS) -np 1 $COUPLER_ONE --participants=a --fsi-endpoint=$EP
    for what in version token garbage name; do
      "$BIN/transport_bad_peer" "$EP" $what "$TOKEN" > "$DIR/bad_$what.out" 2>&1 ||
        fail "bad peer '$what' was not rejected"
    done
    # A real participant with the wrong token is refused and exits non-zero.
    timeout -k 5 20 $(MS) -np 1 $ECHO --fsi-endpoint=$EP --fsi-token=wrong --fsi-name=a > "$DIR/wrong.out" 2>&1 &&
      fail "participant with a wrong token exited 0"
    grep -q "refused" "$DIR/wrong.out" || fail "no 'refused' message for the wrong token"
    # The run continues: a valid participant registers and the run completes.
    bg_run a $(MS) -np 1 $ECHO --fsi-endpoint=$EP --fsi-token=$TOKEN --fsi-name=a
    wait_for coupler 30; wait_for a 10
    [ "$(rc coupler)" = 0 ] && [ "$(rc a)" = 0 ] || fail "run did not complete after the bad peers"
    [ "$(grep -c refused "$DIR/coupler.out")" -ge 5 ] || fail "coupler did not log each refusal"
    ;;
  standalone)
    # No coupler and no endpoint: the participant runs on its own and says so.
    env -u FSI_ENDPOINT timeout -k 5 30 $MPIRUN --oversubscribe -np 2 $ECHO --fsi-name=a > "$DIR/all.out" 2>&1 ||
      fail "standalone participant exited non-zero"
    grep -q "standalone" "$DIR/all.out" || fail "participant did not report standalone mode"
    ;;
  *) fail "unknown case" ;;
esac
echo "PASS ($CASE)"
for f in "$DIR"/*.out; do echo "--- $(basename "$f")"; tail -n 5 "$f"; done
