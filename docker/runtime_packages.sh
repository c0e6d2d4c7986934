#!/usr/bin/env bash
# Prints the Debian packages that own the shared libraries the given executables load
# (ldd, transitively), one a line, sorted: what the runtime image must install.
#   docker/runtime_packages.sh BINARY...
# Exit 1 when a library is not found or belongs to no package (the image would not run).
set -euo pipefail
[[ $# -ge 1 ]] || { echo "usage: runtime_packages.sh BINARY..." >&2; exit 2; }
libs=$(for b in "$@"; do
  out=$(ldd "$b") || { echo "runtime_packages: ldd $b failed" >&2; exit 1; }
  if grep -q 'not found' <<<"$out"; then
    echo "runtime_packages: $b: unresolved libraries:" >&2
    grep 'not found' <<<"$out" >&2
    exit 1
  fi
  awk '$2 == "=>" && $3 ~ /^\// {print $3}' <<<"$out"
done | sort -u)
for lib in $libs; do
  # dpkg knows a file by the path its package installed it under; with merged /usr that
  # may be /lib/... or /usr/lib/..., so try the path, its canonical form and both prefixes.
  real=$(readlink -f "$lib")
  pkg=""
  for p in "$lib" "$real" "${lib#/usr}" "/usr${lib}" "${real#/usr}" "/usr${real}"; do
    if owner=$(dpkg-query -S "$p" 2>/dev/null); then
      pkg=${owner%%:*}
      break
    fi
  done
  [[ -n "$pkg" ]] || { echo "runtime_packages: no package owns $lib" >&2; exit 1; }
  # "libfoo:amd64" -> keep the architecture-qualified name apt understands.
  owner_line=${owner%%: /*}
  echo "${owner_line%%, *}"
done | sort -u
