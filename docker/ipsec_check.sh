#!/bin/sh
# Can this host's kernel carry Docker's encrypted overlay traffic between nodes? Docker
# encrypts VXLAN between swarm nodes with IPsec ESP in transport mode, AES-GCM
# (rfc4106(gcm(aes))); without ESP in the kernel, an encrypted overlay network is created
# and works among the containers of ONE node, but traffic between nodes is dropped.
#
#   docker/ipsec_check.sh     (root: it adds one ESP security association inside a
#                              throwaway network namespace, `unshare -n`; nothing else)
#
# Prints "ipsec_check: ESP with rfc4106(gcm(aes)): yes" (exit 0) or "... no (REASON)" (exit
# 1); exit 2 if it cannot check (not root, no unshare/ip). Run it on every node before
# deploying an encrypted stack (`swarm compose --stack`; else add --no-encrypt).
set -u
command -v unshare >/dev/null 2>&1 && command -v ip >/dev/null 2>&1 \
  || { echo "ipsec_check: needs unshare (util-linux) and ip (iproute2)" >&2; exit 2; }
[ "$(id -u)" -eq 0 ] || { echo "ipsec_check: run as root (unshare -n)" >&2; exit 2; }
key=0x0102030405060708090a0b0c0d0e0f1011121314  # 128-bit key + 32-bit salt, a dummy
if out=$(unshare -n ip xfrm state add src 192.0.2.1 dst 192.0.2.2 proto esp spi 0x100 reqid 1 \
    mode transport aead 'rfc4106(gcm(aes))' "$key" 64 2>&1); then
  echo "ipsec_check: ESP with rfc4106(gcm(aes)): yes"
  exit 0
fi
echo "ipsec_check: ESP with rfc4106(gcm(aes)): no (${out:-unknown error}; kernel $(uname -r))"
exit 1
