#!/usr/bin/env bash
# The newcomer's first run (README "Quick start", docs/performance.md "The newcomer's first
# run"): builds a bare Debian 12 (debootstrap --variant=minbase, nothing else installed),
# puts a fresh clone of this repository in it and times the README's two commands there,
# as root, exactly as a newcomer types them:
#   bash scripts/main-job.sh   then   bash scripts/test.sh   (default)
# or only test.sh (`--runs test`: CI's situation, a fresh machine that runs the tests).
#
# Usage (root): bench/fresh_debian_first_run.sh [--runs "main-job test"] [--keep]
#                   [--root DIR] [--logs DIR] [--repo DIR]
#   --root  the chroot (default /work/chroot/bookworm; created if absent, reused if a
#           previous run finished debootstrap there, the clone inside is always fresh)
#   --logs  where the logs go, outside the chroot (default /tmp/frode-first-run-<time>):
#           <run>.log (every output line prefixed with seconds since the run started),
#           <run>.time (/usr/bin/time -v of the whole process tree), summary.txt, out/
#   --repo  the repository to clone (default: the one holding this script; its checked-out
#           branch is cloned, so commit first)
#   --keep  keep the chroot afterwards (default: deleted, it is ~2.5 GB)
# The mounts (/proc, /sys, /dev, /dev/pts, /dev/shm) are removed by a trap on every exit path.
# ccache is off by construction: it is not installed in the chroot. Needs network access
# to the Debian mirror (the same URIs as the host's apt sources).
set -euo pipefail

runs="main-job test"
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
keep=0
root=/work/chroot/bookworm
logs="/tmp/frode-first-run-$(date -u +%Y%m%dT%H%M%SZ)"
mirror=http://deb.debian.org/debian
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --keep) keep=1; shift ;;
    --root) root="$2"; shift 2 ;;
    --logs) logs="$2"; shift 2 ;;
    --repo) repo="$2"; shift 2 ;;
    *) echo "fresh_debian_first_run: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
if [ "$(id -u)" -ne 0 ]; then
  echo "fresh_debian_first_run: must run as root (debootstrap, mount, chroot)" >&2
  exit 2
fi
for tool in debootstrap git /usr/bin/time; do
  command -v "$tool" >/dev/null || {
    echo "fresh_debian_first_run: '$tool' is missing (apt-get install debootstrap git time)" >&2
    exit 2
  }
done
mkdir -p "$logs"
summary="$logs/summary.txt"

unmount_all() {
  local m
  for m in dev/shm dev/pts dev sys proc; do
    if mountpoint -q "$root/$m"; then umount -l "$root/$m" || true; fi
  done
}
cleanup() {
  unmount_all
  if [ "$keep" -eq 0 ] && [ -d "$root" ]; then
    unmount_all
    if mount | grep -q " $root/"; then
      echo "fresh_debian_first_run: mounts left under $root, not deleting it" >&2
    else
      rm -rf --one-file-system "$root"
    fi
  fi
}
trap cleanup EXIT

note() { echo "$*" | tee -a "$summary"; }

# Prefixes every line with the seconds since $1 (bash's clock, no fork per line).
stamp() {
  local start_us="${1/./}" line us
  while IFS= read -r line; do
    us=$(( ${EPOCHREALTIME/./} - start_us ))
    printf '%6d.%d %s\n' $(( us / 1000000 )) $(( us / 100000 % 10 )) "$line"
  done
}
bc_sub() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", a - b }'; }

in_chroot() {
  chroot "$root" /usr/bin/env -i HOME=/root TERM=dumb \
    PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin "$@"
}

create_chroot() {
  if [ -f "$root/.frode-debootstrap-done" ]; then
    note "chroot: reusing $root"
    return
  fi
  rm -rf --one-file-system "$root"
  mkdir -p "$root"
  local t0=$EPOCHREALTIME
  debootstrap --variant=minbase bookworm "$root" "$mirror" >"$logs/debootstrap.log" 2>&1
  note "chroot: debootstrap minbase bookworm took $(bc_sub "$EPOCHREALTIME" "$t0") s," \
    "$(du -sh --one-file-system "$root" | cut -f1)"
  # The host's apt sources (bookworm, bookworm-updates, bookworm-security), as a fresh
  # installation from the netinst image has them.
  rm -f "$root/etc/apt/sources.list"
  cp /etc/apt/sources.list.d/debian.sources "$root/etc/apt/sources.list.d/"
  touch "$root/.frode-debootstrap-done"
}

mount_all() {
  cp /etc/resolv.conf "$root/etc/resolv.conf"
  mountpoint -q "$root/proc" || mount -t proc proc "$root/proc"
  mountpoint -q "$root/sys" || mount -t sysfs sys "$root/sys"
  mountpoint -q "$root/dev" || mount --bind /dev "$root/dev"
  mountpoint -q "$root/dev/pts" || mount --bind /dev/pts "$root/dev/pts"
  # Open MPI's shared-memory transport (the mpirun tests) wants a tmpfs /dev/shm, as a
  # booted Debian has; a plain bind of /dev does not carry the host's.
  mountpoint -q "$root/dev/shm" || mount -t tmpfs -o size=1g shm "$root/dev/shm"
}

# The clone is made outside (git is not in minbase and the scripts do not need it).
fresh_clone() {
  rm -rf "$root/root/frode"
  git clone -q --no-hardlinks -b "$(git -C "$repo" rev-parse --abbrev-ref HEAD)" \
    "$repo" "$root/root/frode"
  note "clone: $(git -C "$root/root/frode" log -1 --format='%h %s' | cut -c1-100)"
}

package_count() { in_chroot dpkg-query -W -f='${Status}\n' | grep -c "install ok installed"; }

# time_run <name> <script>: the README command, with the whole process tree timed.
time_run() {
  local name="$1" script="$2" before rc=0
  before=$(package_count)
  note "$name: start $(date -u +%FT%TZ), load $(cut -d' ' -f1-3 /proc/loadavg)," \
    "$before packages installed"
  local t0=$EPOCHREALTIME
  /usr/bin/time -v -o "$logs/$name.time" \
    chroot "$root" /usr/bin/env -i HOME=/root TERM=dumb \
    PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    bash -c "cd /root/frode && bash scripts/$script" 2>&1 | stamp "$t0" >"$logs/$name.log" ||
    rc=$?
  note "$name: exit $rc, end $(date -u +%FT%TZ), load $(cut -d' ' -f1-3 /proc/loadavg)," \
    "$(package_count) packages installed (+$(( $(package_count) - before )))"
  note "$name: $(grep -E 'Elapsed|User time|System time|Maximum resident' "$logs/$name.time" |
    sed 's/^\s*//' | paste -sd';')"
  grep -E 'Need to get|newly installed|After this operation' "$logs/$name.log" |
    sed "s/^/$name: /" | tee -a "$summary" || true
  stage_times "$name"
  return "$rc"
}

# The stages from the stamped log: apt (install-deps), cmake configure, build, run.
stage_times() {
  local log="$logs/$1.log"
  first() { grep -m1 -E "$1" "$log" | awk '{print $1}'; }
  local apt_end configure_end build_end
  apt_end=$(first '^ *[0-9.]+ -- The CXX compiler identification')
  configure_end=$(first '^ *[0-9.]+ -- Build files have been written')
  build_end=$(grep -E '^ *[0-9.]+ \[ *[0-9]+%\]' "$log" | tail -1 | awk '{print $1}')
  note "$1: stages (s since start): apt until ${apt_end:-?}, configured at" \
    "${configure_end:-?}, last build line at ${build_end:-?}," \
    "end $(tail -1 "$log" | awk '{print $1}')"
}

create_chroot
mount_all
fresh_clone
status=0
for run in $runs; do
  case "$run" in
    main-job) time_run main-job main-job.sh || status=$? ;;
    test) time_run test test.sh || status=$? ;;
    *) echo "fresh_debian_first_run: unknown run '$run'" >&2; exit 2 ;;
  esac
  [ "$status" -eq 0 ] || break
done
if [ -d "$root/root/frode/out" ]; then cp -r "$root/root/frode/out" "$logs/"; fi
note "logs in $logs"
exit "$status"
