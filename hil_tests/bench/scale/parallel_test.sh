#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# parallel_test.sh DOCK_BENCH SET N [campaign options]: the campaign's N shards through GNU
# parallel, locally (2 at a time) and - where an sshd can be started (root, openssh-server) -
# over ssh to a host list, here one sshd of the test's own on 127.0.0.1 with a throw-away key;
# each merged set must equal the unsharded run byte for byte. A shard that fails is re-run
# with parallel's --resume-failed from its job log. Exit 77 (skip) only without GNU parallel.
set -euo pipefail
DB=$1 SET=$2 N=$3
shift 3
HERE="$(cd "$(dirname "$0")" && pwd)"
command -v parallel > /dev/null || { echo "SKIP: GNU parallel not installed (Debian: parallel)"; exit 77; }
T=$(mktemp -d "${TMPDIR:-/tmp}/airdock-parallel.XXXXXX")
SSHD_PID=
cleanup() {
  [[ -n "$SSHD_PID" ]] && kill "$SSHD_PID" 2> /dev/null || true
  rm -rf "$T"
}
trap cleanup EXIT
DB=$(readlink -f "$DB")
OPTS=("$@")

"$DB" campaign "$SET" "${OPTS[@]}" --jobs 2 --out "$T/whole" > "$T/whole.log"
tail -1 "$T/whole.log"

# Local: 2 shards at a time, one thread each; a job log so that failures can be resumed.
# Shard 2 is made to fail first (its --out is a file), then --resume-failed re-runs only it.
touch "$T/local-shard-2"
set +e
parallel --will-cite -j 2 --joblog "$T/local.joblog" \
  "$DB" campaign "$SET" "${OPTS[@]}" --jobs 1 --shard {}/"$N" --out "$T/local-shard-{}" \
  ::: $(seq "$N") > "$T/local.log" 2>&1
rc=$?
set -e
[[ $rc -eq 1 ]] || { echo "FAIL: parallel with one failing shard exited $rc, not 1"; cat "$T/local.log"; exit 1; }
if "$DB" merge "$T"/local-shard-* --out "$T/local" --no-plots > /dev/null 2> "$T/local.err"; then
  echo "FAIL: merge of an incomplete set succeeded"; exit 1
fi
rm -f "$T/local-shard-2"
parallel --will-cite -j 2 --joblog "$T/local.joblog" --resume-failed \
  "$DB" campaign "$SET" "${OPTS[@]}" --jobs 1 --shard {}/"$N" --out "$T/local-shard-{}" \
  ::: $(seq "$N") > "$T/local.log" 2>&1
"$DB" progress "$T"/local-shard-*
"$DB" merge "$T"/local-shard-* --out "$T/local" > /dev/null
"$HERE/compare_dirs.sh" "$T/whole" "$T/local"
echo "PASS: GNU parallel, local"

# Over ssh: needs root (an sshd of our own) and openssh-server; otherwise said and skipped.
SSHD=$(command -v sshd || echo /usr/sbin/sshd)
if [[ $(id -u) -ne 0 ]]; then
  echo "ssh part not run: not root (an sshd of the test's own needs root)"
elif [[ ! -x "$SSHD" ]] || ! command -v ssh > /dev/null || ! command -v ssh-keygen > /dev/null; then
  echo "ssh part not run: openssh-server / openssh-client not installed"
else
  port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
  ssh-keygen -q -t ed25519 -N '' -f "$T/host_key"
  ssh-keygen -q -t ed25519 -N '' -f "$T/user_key"
  cp "$T/user_key.pub" "$T/authorized_keys"
  chmod 600 "$T/authorized_keys"
  mkdir -p /run/sshd
  cat > "$T/sshd_config" << CONF
ListenAddress 127.0.0.1
Port $port
HostKey $T/host_key
AuthorizedKeysFile $T/authorized_keys
PidFile $T/sshd.pid
PermitRootLogin prohibit-password
PasswordAuthentication no
KbdInteractiveAuthentication no
UsePAM no
StrictModes no
CONF
  "$SSHD" -D -e -f "$T/sshd_config" 2> "$T/sshd.log" &
  SSHD_PID=$!
  SSH="ssh -F none -p $port -i $T/user_key -o BatchMode=yes -o StrictHostKeyChecking=no -o UserKnownHostsFile=/dev/null -o LogLevel=ERROR"
  for ((i = 0; i < 50; i++)); do
    $SSH root@127.0.0.1 true 2> /dev/null && break
    sleep 0.2
  done
  $SSH root@127.0.0.1 true || { echo "FAIL: our sshd on 127.0.0.1:$port does not answer"; cat "$T/sshd.log"; exit 1; }
  # The host list: 2 job slots on this "host"; a real cluster lists its nodes (docs/scale.md).
  echo "2/root@127.0.0.1" > "$T/hosts"
  parallel --will-cite --ssh "$SSH" --sshloginfile "$T/hosts" \
    "$DB" campaign "$SET" "${OPTS[@]}" --jobs 1 --shard {}/"$N" --out "$T/ssh-shard-{}" \
    ::: $(seq "$N") > "$T/ssh.log" 2>&1 || { cat "$T/ssh.log"; exit 1; }
  "$DB" merge "$T"/ssh-shard-* --out "$T/ssh" > /dev/null
  "$HERE/compare_dirs.sh" "$T/whole" "$T/ssh"
  grep -q "host" "$T/ssh-shard-1/shard.txt"
  echo "PASS: GNU parallel over ssh (sshd on 127.0.0.1:$port)"
fi
