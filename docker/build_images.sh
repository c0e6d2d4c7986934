#!/usr/bin/env bash
# Builds the dds-swarm container image, also where no container registry can be reached.
#
#   docker/build_images.sh [--image NAME] [--pull] [--rebuild-base] [--mirror URI] [--quiet]
#
# 1. The base images `debian:bookworm` (builder stage) and `debian:bookworm-slim` (runtime
#    stage) are used as they are when the daemon already has them. Otherwise they are made
#    here: `bookworm` with mmdebstrap (variant minbase) from the Debian mirror this host's
#    apt uses (/etc/apt/sources.list and /etc/apt/sources.list.d/*; --mirror overrides),
#    loaded with `docker import`; `bookworm-slim` from it without manuals, docs (except
#    copyright files) and translations, now and for later installs (dpkg path-exclude), like
#    Docker's official slim image, flattened with docker export | docker import. Both keep
#    an empty /usr/share/man/man1, which OpenJDK's postinst (fastddsgen) needs.
#    --pull tries `docker pull` first (a registry is never contacted without it).
#    --rebuild-base makes the base images anew even if they exist.
# 2. The project image (default dds-swarm:latest) is built from docker/Dockerfile with
#    `docker build --network host`, so that apt-get in its RUN steps reaches the same mirror
#    through the host's network. Docker's layer cache makes a rebuild without changes take
#    seconds.
#
# Needs a running Docker daemon, and for step 1 mmdebstrap (tools/install_deps.sh --docker).
# Uses $DOCKER, else /usr/bin/docker (Debian's docker.io client), else `docker` on PATH.
# Exit status: 0 ok, 1 failure, 2 bad arguments.
set -euo pipefail
cd "$(dirname "$0")/.."

image=dds-swarm:latest
pull=0
rebuild_base=0
mirror=""
quiet=0
usage() {
  echo "usage: docker/build_images.sh [--image NAME] [--pull] [--rebuild-base] [--mirror URI] [--quiet]" >&2
  exit 2
}
while [[ $# -gt 0 ]]; do
  case "$1" in
    --image) [[ $# -ge 2 && -n "$2" ]] || usage; image=$2; shift 2 ;;
    --pull) pull=1; shift ;;
    --rebuild-base) rebuild_base=1; shift ;;
    --mirror) [[ $# -ge 2 && -n "$2" ]] || usage; mirror=$2; shift 2 ;;
    --quiet|-q) quiet=1; shift ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    *) echo "build_images: unknown argument '$1'" >&2; usage ;;
  esac
done

log() { echo "build_images: $*" >&2; }
die() { echo "build_images: error: $*" >&2; exit 1; }

if [[ -n "${DOCKER:-}" ]]; then
  docker_cli=$DOCKER
elif [[ -x /usr/bin/docker ]]; then
  docker_cli=/usr/bin/docker
else
  docker_cli=$(command -v docker) || die "no docker client (apt-get install docker.io)"
fi
"$docker_cli" info >/dev/null 2>&1 || die "no Docker daemon answers '$docker_cli info' (start dockerd)"

tmp=$(mktemp -d -t dds-swarm-images.XXXXXX)
trap 'rm -rf "$tmp"' EXIT

# --- the Debian mirror -------------------------------------------------------------------
# Prints one-line apt sources ("deb URI SUITE COMPONENTS") for bookworm, taken from this
# host's apt configuration: every enabled `deb` entry whose suite is bookworm or the host's
# own release (or one of their -updates / -security suites), re-pointed at bookworm.
host_sources() {
  local codename=""
  if [[ -r /etc/os-release ]]; then
    codename=$(. /etc/os-release && echo "${VERSION_CODENAME:-}")
  fi
  local files=()
  [[ -f /etc/apt/sources.list ]] && files+=(/etc/apt/sources.list)
  for f in /etc/apt/sources.list.d/*.list /etc/apt/sources.list.d/*.sources; do
    [[ -f "$f" ]] && files+=("$f")
  done
  [[ ${#files[@]} -gt 0 ]] || return 0
  awk -v codename="$codename" '
    function emit(types, uris, suites, comps,   nt, nu, ns, t, u, s, i, j, k, base, rest) {
      nt = split(types, T, /[ \t]+/); nu = split(uris, U, /[ \t]+/); ns = split(suites, S, /[ \t]+/)
      ok = 0
      for (i = 1; i <= nt; i++) if (T[i] == "deb") ok = 1
      if (!ok) return
      for (j = 1; j <= nu; j++) for (k = 1; k <= ns; k++) {
        if (U[j] == "" || S[k] == "") continue
        base = S[k]; sub(/-.*/, "", base); rest = substr(S[k], length(base) + 1)
        if (base != "bookworm" && (codename == "" || base != codename)) continue
        if (rest != "" && rest != "-updates" && rest != "-security") continue
        line = "deb " U[j] " bookworm" rest " " (comps == "" ? "main" : comps)
        if (!(line in seen)) { seen[line] = 1; print line }
      }
    }
    function flush() {
      if (types != "" && enabled != "no") emit(types, uris, suites, comps)
      types = ""; uris = ""; suites = ""; comps = ""; enabled = ""
    }
    FILENAME ~ /\.sources$/ {
      if (FNR == 1) flush()
      if ($0 ~ /^[ \t]*#/) next
      if ($0 ~ /^[ \t]*$/) { flush(); next }
      if ($0 ~ /^[ \t]/) next  # continuation lines (e.g. an inline key) are not needed
      key = tolower($0); sub(/:.*/, "", key); val = $0; sub(/^[^:]*:[ \t]*/, "", val)
      if (key == "types") types = val
      else if (key == "uris") uris = val
      else if (key == "suites") suites = val
      else if (key == "components") comps = val
      else if (key == "enabled") enabled = tolower(val)
      next
    }
    {
      flush()
      line = $0; sub(/#.*/, "", line)
      n = split(line, F, /[ \t]+/)
      i = 1; while (i <= n && F[i] == "") i++
      if (F[i] != "deb") next
      i++
      if (F[i] ~ /^\[/) { while (i <= n && F[i] !~ /\]$/) i++; i++ }  # [options]
      uri = F[i]; suite = F[i + 1]; comps = ""
      for (j = i + 2; j <= n; j++) if (F[j] != "") comps = comps (comps == "" ? "" : " ") F[j]
      emit("deb", uri, suite, comps); comps = ""
    }
    END { flush() }
  ' "${files[@]}"
}

sources_file=$tmp/sources.list
if [[ -n "$mirror" ]]; then
  printf 'deb %s bookworm main\ndeb %s bookworm-updates main\n' "$mirror" "$mirror" >"$sources_file"
else
  host_sources >"$sources_file"
  if [[ ! -s "$sources_file" ]]; then
    log "WARNING: no bookworm entry in this host's apt sources; using http://deb.debian.org"
    printf '%s\n' "deb http://deb.debian.org/debian bookworm main" \
      "deb http://deb.debian.org/debian bookworm-updates main" \
      "deb http://deb.debian.org/debian-security bookworm-security main" >"$sources_file"
  fi
fi

# --- the base images ---------------------------------------------------------------------
have_image() { "$docker_cli" image inspect "$1" >/dev/null 2>&1; }

make_full() {  # make_full TAG: minbase bookworm from the mirror
  local tag=$1
  command -v mmdebstrap >/dev/null || die "$tag is missing and mmdebstrap is not installed (apt-get install mmdebstrap uidmap)"
  local opts=(--variant=minbase --format=tar --skip=output/mknod)
  [[ $quiet -eq 1 ]] && opts+=(--quiet)
  # Like Docker's images: no package lists or apt caches in the image; /usr/share/man/man1
  # exists (OpenJDK's postinst, pulled in by fastddsgen, fails without it).
  opts+=(--customize-hook='rm -rf "$1"/var/lib/apt/lists/* "$1"/var/cache/apt/*.bin')
  opts+=(--customize-hook='mkdir -p "$1"/usr/share/man/man1')
  local mirrors=() line
  while IFS= read -r line; do mirrors+=("$line"); done <"$sources_file"
  log "making $tag with mmdebstrap from $(awk '{print $2}' "$sources_file" | sort -u | paste -sd' ')"
  local start=$SECONDS
  mmdebstrap "${opts[@]}" bookworm "$tmp/bookworm.tar" "${mirrors[@]}" \
    || die "mmdebstrap failed for $tag (is the Debian mirror reachable? see above)"
  "$docker_cli" import \
    --change 'CMD ["bash"]' \
    --change 'ENV LANG=C.UTF-8' \
    --change 'LABEL org.dds-swarm.base=mmdebstrap' \
    "$tmp/bookworm.tar" "$tag" >/dev/null || die "docker import of $tag failed"
  rm -f "$tmp/bookworm.tar"
  log "$tag made in $((SECONDS - start)) s"
}

make_slim() {  # make_slim TAG FROM: FROM without manuals, docs (but copyright) and translations
  local tag=$1 from=$2
  log "making $tag from $from (docs, manuals and translations removed, flattened)"
  local start=$SECONDS name="dds-swarm-slim-$$"
  # What Docker's official slim images do: dpkg keeps these paths out of every later
  # install, and the files already there are removed. Run in a container with no network,
  # then exported (one flat layer, so the removed files take no space).
  local script='set -e
cat >/etc/dpkg/dpkg.cfg.d/docker-slim <<EOF
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/info/*
path-exclude /usr/share/locale/*
path-exclude /usr/share/lintian/*
path-exclude /usr/share/linda/*
path-exclude /usr/share/groff/*
EOF
find /usr/share/doc -mindepth 1 ! -type d ! -name copyright -delete
find /usr/share/doc -mindepth 1 -type d -empty -delete
rm -rf /usr/share/man/* /usr/share/info/* /usr/share/locale/* /usr/share/lintian/* /usr/share/linda/* /usr/share/groff/*
mkdir -p /usr/share/man/man1
rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin'
  "$docker_cli" rm -f "$name" >/dev/null 2>&1 || true
  "$docker_cli" run --name "$name" --network none --user 0 "$from" sh -c "$script" >&2 \
    || { "$docker_cli" rm -f "$name" >/dev/null 2>&1; die "slimming $from failed"; }
  "$docker_cli" export "$name" | "$docker_cli" import \
    --change 'CMD ["bash"]' \
    --change 'ENV LANG=C.UTF-8' \
    --change 'LABEL org.dds-swarm.base=mmdebstrap-slim' \
    - "$tag" >/dev/null
  local rc=$?
  "$docker_cli" rm -f "$name" >/dev/null 2>&1 || true
  [[ $rc -eq 0 ]] || die "docker export | docker import of $tag failed"
  log "$tag made in $((SECONDS - start)) s"
}

try_pull() {  # try_pull TAG: 0 if pulled
  [[ $pull -eq 1 ]] || return 1
  log "$1: trying docker pull"
  if timeout 300 "$docker_cli" pull "$1" >&2; then return 0; fi
  log "$1: cannot be pulled; making it locally"
  return 1
}

full=debian:bookworm
slim=debian:bookworm-slim
made_full=0
if [[ $rebuild_base -eq 1 ]] || ! have_image "$full"; then
  try_pull "$full" || { make_full "$full"; made_full=1; }
else
  [[ $quiet -eq 1 ]] || log "$full: present, reused"
fi
# A slim image made from an older bookworm is made anew with it.
if [[ $rebuild_base -eq 1 || $made_full -eq 1 ]] || ! have_image "$slim"; then
  try_pull "$slim" || make_slim "$slim" "$full"
else
  [[ $quiet -eq 1 ]] || log "$slim: present, reused"
fi

# --- the project image -------------------------------------------------------------------
build_opts=(--network host -f docker/Dockerfile -t "$image")
[[ $quiet -eq 1 ]] && build_opts+=(--quiet)
start=$SECONDS
log "building $image (docker build --network host)"
"$docker_cli" build "${build_opts[@]}" . >&2 || die "docker build of $image failed"
log "$image built in $((SECONDS - start)) s ($("$docker_cli" image inspect -f '{{.Size}}' "$image" | awk '{printf "%.0f MB", $1 / 1e6}'))"
