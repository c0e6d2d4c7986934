#!/usr/bin/env bash
# Builds the dds-swarm container image, also where no container registry can be reached.
#
#   docker/build_images.sh [--image NAME] [--pull] [--rebuild-base] [--mirror URI] [--quiet]
#
# 1. The base images `debian:bookworm` (builder stage) and `debian:bookworm-slim` (runtime
#    stage) are used as they are when the daemon already has them. Otherwise they are made
#    here with mmdebstrap from the Debian mirror this host's apt uses (/etc/apt/sources.list
#    and /etc/apt/sources.list.d/*; --mirror overrides) and loaded with `docker import`:
#    `bookworm` is a minbase system, `bookworm-slim` the same without manuals, docs (except
#    copyright files) and translations, like Docker's official slim image (with an empty
#    /usr/share/man/man1, which OpenJDK's postinst needs).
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

make_base() {  # make_base TAG slim|full
  local tag=$1 kind=$2
  command -v mmdebstrap >/dev/null || die "$tag is missing and mmdebstrap is not installed (apt-get install mmdebstrap uidmap)"
  local opts=(--variant=minbase --format=tar --skip=output/mknod)
  [[ $quiet -eq 1 ]] && opts+=(--quiet)
  # Like Docker's images: apt keeps no .deb files and no package lists in the image.
  opts+=(--customize-hook='rm -rf "$1"/var/lib/apt/lists/* "$1"/var/cache/apt/*.bin')
  if [[ $kind == slim ]]; then
    local f
    for f in '/usr/share/doc/*' '/usr/share/man/*' '/usr/share/info/*' '/usr/share/locale/*' \
             '/usr/share/lintian/*' '/usr/share/linda/*' '/usr/share/groff/*'; do
      opts+=("--dpkgopt=path-exclude=$f")
    done
    opts+=("--dpkgopt=path-include=/usr/share/doc/*/copyright")
    # OpenJDK's postinst (fastddsgen) fails without this folder.
    opts+=(--customize-hook='mkdir -p "$1"/usr/share/man/man1')
  else
    opts+=(--customize-hook='mkdir -p "$1"/usr/share/man/man1')
  fi
  log "making $tag with mmdebstrap from $(awk '{print $2}' "$sources_file" | sort -u | paste -sd' ')"
  local start=$SECONDS
  # mmdebstrap prints the sources it was given as MIRROR arguments; one argument per line.
  local mirrors=()
  while IFS= read -r line; do mirrors+=("$line"); done <"$sources_file"
  mmdebstrap "${opts[@]}" bookworm "$tmp/$kind.tar" "${mirrors[@]}" \
    || die "mmdebstrap failed for $tag (is the Debian mirror reachable? see above)"
  "$docker_cli" import \
    --change 'CMD ["bash"]' \
    --change 'ENV LANG=C.UTF-8' \
    --change "LABEL org.dds-swarm.base=mmdebstrap org.dds-swarm.variant=$kind" \
    "$tmp/$kind.tar" "$tag" >/dev/null || die "docker import of $tag failed"
  rm -f "$tmp/$kind.tar"
  log "$tag made in $((SECONDS - start)) s"
}

ensure_base() {  # ensure_base TAG slim|full
  local tag=$1 kind=$2
  if [[ $rebuild_base -eq 0 ]] && have_image "$tag"; then
    [[ $quiet -eq 1 ]] || log "$tag: present, reused"
    return
  fi
  if [[ $pull -eq 1 ]] && [[ $rebuild_base -eq 0 ]]; then
    log "$tag: trying docker pull"
    if timeout 300 "$docker_cli" pull "$tag" >&2; then return; fi
    log "$tag: cannot be pulled; making it locally"
  fi
  make_base "$tag" "$kind"
}

ensure_base debian:bookworm full
ensure_base debian:bookworm-slim slim

# --- the project image -------------------------------------------------------------------
build_opts=(--network host -f docker/Dockerfile -t "$image")
[[ $quiet -eq 1 ]] && build_opts+=(--quiet)
start=$SECONDS
log "building $image (docker build --network host)"
"$docker_cli" build "${build_opts[@]}" . >&2 || die "docker build of $image failed"
log "$image built in $((SECONDS - start)) s ($("$docker_cli" image inspect -f '{{.Size}}' "$image" | awk '{printf "%.0f MB", $1 / 1e6}'))"
