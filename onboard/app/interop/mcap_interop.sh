#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# airdock's MCAP files read by @mcap/core (mcap_check.js: stream reader with CRCs and record
# order, indexed reader over a file handle), compared with the CSV of the same run:
#   mcap_interop.sh flight <dock_onboard> <dock_replay> <fake_autopilot> <workdir>
#     dock_onboard live against fake_autopilot (UDP, real time, signing on with a key file and
#     the camera off): its .mcap beside the raw log matches its .csv; dock_replay --mcap rebuilds
#     the same file byte for byte; the plotting CSV has t_s and numbers only, events apart.
#   mcap_interop.sh sil <dock_bench> <dock_onboard> <scenario.yaml> <workdir>
#     dock_onboard in dock_bench serve (lock-step, docs/sil.md, geometric camera): the flight's
#     MCAP matches its CSV and holds the docked phase.
#   mcap_interop.sh bench <dock_bench> <scenario.yaml> <workdir>
#     dock_bench run --mcap: the trial's MCAP matches the trial CSV column for column.
set -u
HERE=$(cd "$(dirname "$0")" && pwd)
MODE=$1
fail() { echo "FAIL: $*"; exit 1; }
check() { node "$HERE/mcap_check.js" "$@" || fail "mcap_check $*"; }
case $MODE in
  flight)
    ONBOARD=$2 REPLAY=$3 FAKE=$4 WORK=$5
    rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK" || exit 1
    head -c 32 /dev/urandom | od -An -tx1 | tr -d ' \n' > key.hex && chmod 600 key.hex
    cat > onboard.yaml <<EOC
vehicle: {autopilot: px4, sysid: 1, compid: 1}
origin: {lat_deg: 40.82, lon_deg: -96.70, height_m: 350}
devices: {autopilot: "udp:127.0.0.1:25640", command: "udp:127.0.0.1:25741"}
loop: {rate_hz: 50, autopilot_wait_s: 2.0, heartbeat_timeout_s: 1.0}
ground_station: {key_file: key.hex, link_id: 4}
log: {dir: logs}
EOC
    "$FAKE" 25640 25680 5 > fake.txt 2>&1 &
    fake=$!
    ( for _ in $(seq 100); do grep -q "realtime" onboard.txt 2>/dev/null && break; sleep 0.05; done
      sleep 0.5; echo start > /dev/udp/127.0.0.1/25741 ) &
    "$ONBOARD" onboard.yaml --duration-s 8 > onboard.txt 2>&1
    wait $fake
    grep -q "signing on, link id 4" onboard.txt || { cat onboard.txt; fail "signing not reported on"; }
    CSV=$(ls logs/onboard-*.csv | head -1)
    [ "$(ls logs/onboard-*.csv | wc -l)" -eq 1 ] || fail "logs/onboard-*.csv is no longer one file"
    B=${CSV%.csv}
    [ -s "$B.mcap" ] || { cat onboard.txt; fail "no $B.mcap"; }
    check onboard "$B.mcap" "$CSV"
    "$REPLAY" "$B.adlog" --expect "$CSV" --mcap replay.mcap --plot replay.plot > replay.txt 2>&1 ||
      { cat replay.txt; fail "dock_replay"; }
    cat replay.txt
    cmp "$B.mcap" replay.mcap || fail "dock_replay --mcap differs from the live MCAP"
    cmp "$B.plot/signals.csv" replay.plot/signals.csv || fail "the replayed plot CSV differs"
    cmp "$B.plot/events.csv" replay.plot/events.csv || fail "the replayed events CSV differs"
    head -1 "$B.plot/signals.csv" | grep -q "^t_s,phase_code,control_code,link_code,sent," || fail "plot header"
    # Every cell of the plotting CSV is a number (or NaN); events hold the phase changes.
    awk -F, 'NR>1 { for (i = 1; i <= NF; i++) if ($i !~ /^-?([0-9.]+([eE][-+]?[0-9]+)?|NaN|Inf)$/) { print "cell " $i; bad=1 } }
             END { exit bad }' "$B.plot/signals.csv" || fail "a non-numeric cell in the plot CSV"
    # No preflight passes here (no GNSS, no gate): the start waits, nothing engages (issue 14).
    grep -q '^[0-9.]*,link,"ready"$' "$B.plot/events.csv" || fail "no link change to ready in the events"
    grep -q '^[0-9.]*,link,"engaged"$' "$B.plot/events.csv" && fail "engaged although preflight never passed"
    grep -q ',operator,"operator: start' "$B.plot/events.csv" || fail "no operator message in the events"
    # The Foxglove / Lichtblick layout parses, and its topics are ones the flight or bench write.
    node -e 'const l = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
      const known = new Set(["/scene","/follower/pose","/follower/estimate","/leader/estimate","/leader/bar",
        "/plan/aim","/plan/reference","/estimator","/planner","/mission","/gate","/world","/timesync",
        "/camera/image","/operator"]);
      const s = JSON.stringify(l.configById); let bad = 0;
      for (const m of s.matchAll(/"(\/[a-z_\/]+)/g)) if (!known.has(m[1].split(".")[0])) { console.error("layout topic " + m[1]); bad++; }
      if (!l.layout || bad) process.exit(1);' "$HERE/../../../docs/foxglove_layout.json" || fail "docs/foxglove_layout.json"
    echo "flight: live MCAP = replayed MCAP ($(wc -c < "$B.mcap") bytes), plot CSV numeric"
    ;;
  sil)
    BENCH=$2 ONBOARD=$3 SCENARIO=$4 WORK=$5
    rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK" || exit 1
    "$BENCH" serve "$SCENARIO" --base-port 25370 --camera geometric --write-config onboard.yaml \
      --config-only || fail "no config"
    "$BENCH" serve "$SCENARIO" --base-port 25370 --camera geometric --duration-s 16 > sil.txt 2>&1 &
    sil=$!
    "$ONBOARD" onboard.yaml --duration-s 15.5 > onboard.txt 2>&1 || { cat onboard.txt; fail "dock_onboard"; }
    wait $sil
    grep -q "final phase docked" onboard.txt || { cat onboard.txt; fail "not docked"; }
    CSV=$(ls logs/onboard-*.csv | head -1)
    check onboard "${CSV%.csv}.mcap" "$CSV"
    grep -q '"phase":"docked"' "${CSV%.csv}.mcap" || fail "no docked phase in the MCAP"
    ;;
  bench)
    BENCH=$2 SCENARIO=$3 WORK=$4
    rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK" || exit 1
    "$BENCH" run "$SCENARIO" --mcap --no-plots --out out > bench.txt 2>&1 || { cat bench.txt; fail "dock_bench"; }
    M=$(ls out/trials/*.mcap | head -1)
    check bench "$M" "${M%.mcap}.csv"
    N=$(basename "${M%.mcap}")
    head -1 "out/plot/$N.signals.csv" | grep -q "^t_s,phase_code,px," || fail "bench plot header"
    [ "$(ls out/trials/*.csv | wc -l)" -eq 1 ] || fail "trials/*.csv is no longer one file a trial"
    ;;
  *) echo "usage: mcap_interop.sh flight|sil|bench ..."; exit 2 ;;
esac
echo OK
