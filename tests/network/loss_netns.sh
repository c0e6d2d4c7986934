#!/usr/bin/env bash
# loss_netns.sh — runs a command in a private network namespace (its own loopback, no other
# interface: nothing can leave the machine) and PID namespace (killing this script's process
# kills everything the command started) where nftables drops PCT % of the UDP datagrams
# received, each at random and silently (input hook, `numgen random mod 100 < PCT`), as a
# lossy radio link does. Used by the loss tests (tests/network) and bench/loss.py.
#
#   tests/network/loss_netns.sh PCT COMMAND [ARG...]
#
# On exit it prints one line to stderr:
#   loss_netns: udp datagrams received R, dropped D (PCT %)
# R counts every UDP datagram that reached the input hook (the dropped ones included).
# Exit status: the command's; 77 (with the reason on stderr) when it cannot run here: not
# root, or unshare / ip / nft missing (tools/install_deps.sh installs nftables); 2 on bad
# arguments.
set -u
if [[ $# -lt 2 || ! ${1} =~ ^[0-9]+$ || ${1} -gt 100 ]]; then
  echo "usage: loss_netns.sh PCT(0..100) COMMAND [ARG...]" >&2
  exit 2
fi
if [[ $(id -u) -ne 0 ]]; then
  echo "loss_netns: needs root (unshare --net and nft); skipped" >&2
  exit 77
fi
for t in unshare ip nft; do
  command -v "$t" >/dev/null || { echo "loss_netns: $t is missing (tools/install_deps.sh); skipped" >&2; exit 77; }
done
pct=$1
shift
export LOSS_NETNS_PCT=$pct
exec unshare --net --pid --fork --kill-child bash -c '
  set -u
  ip link set lo up || { echo "loss_netns: cannot bring lo up; skipped" >&2; exit 77; }
  nft add table inet loss_netns &&
  nft add chain inet loss_netns in "{ type filter hook input priority 0; }" &&
  nft add rule inet loss_netns in meta l4proto udp counter &&
  nft add rule inet loss_netns in meta l4proto udp numgen random mod 100 lt "$LOSS_NETNS_PCT" counter drop ||
  { echo "loss_netns: could not set up nftables in the namespace; skipped" >&2; exit 77; }
  "$@"; rc=$?
  counts=$(nft list chain inet loss_netns in | grep -o "packets [0-9]*" | grep -o "[0-9]*" | tr "\n" " ")
  read -r received dropped <<< "$counts"
  echo "loss_netns: udp datagrams received ${received:-?}, dropped ${dropped:-?} ($LOSS_NETNS_PCT %)" >&2
  exit $rc' loss_netns "$@"
