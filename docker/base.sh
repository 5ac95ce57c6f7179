#!/usr/bin/env bash
# The image's Debian 12 base, made from Debian's packages instead of pulled
# from a registry: debootstrap --variant=minbase into a scratch directory,
# then `podman import` (or `docker import`) of its tar as a local tag.
#   docker/base.sh ENGINE TAG MIRROR WORKDIR
# Nothing is done when TAG already exists (the base is cached; remove the
# tag to make it again).  Root is needed (debootstrap makes device nodes and
# files of other owners).
set -euo pipefail
engine=$1 tag=$2 mirror=$3 work=$4
suite=bookworm
# Everything below is removed or written under $work/rootfs: never let an
# empty argument make that a path of this machine.
if [ -z "$engine" ] || [ -z "$tag" ] || [ -z "$mirror" ] || [ -z "$work" ]; then
  echo "usage: docker/base.sh ENGINE TAG MIRROR WORKDIR" >&2
  exit 2
fi
work=$(realpath -m "$work")
case $work in
/ | /usr* | /etc* | /var | /bin* | /lib* | /sbin*) echo "docker/base.sh: refusing WORKDIR $work" >&2; exit 2 ;;
esac

if "$engine" image inspect "$tag" >/dev/null 2>&1; then
  echo "base image $tag exists (remove it to build it again)"
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "docker/base.sh: debootstrap needs root" >&2
  exit 1
fi
command -v debootstrap >/dev/null || { echo "docker/base.sh: no debootstrap (apt-get install debootstrap)" >&2; exit 1; }

root=$work/rootfs
rm -rf "$root"
mkdir -p "$work"
start=$(date +%s)
echo "debootstrap --variant=minbase $suite from $mirror"
debootstrap --variant=minbase "$suite" "$root" "$mirror" >"$work/debootstrap.log" 2>&1 || {
  tail -n 30 "$work/debootstrap.log" >&2
  exit 1
}
# The image's apt reads the same mirror, with the point and security updates
# (the security archive when it is the mirror's sibling, as on deb.debian.org).
{
  echo "deb $mirror $suite main"
  echo "deb $mirror $suite-updates main"
  case $mirror in
  */debian) echo "deb ${mirror%/debian}/debian-security $suite-security main" ;;
  esac
} >"$root/etc/apt/sources.list"
# As Debian's slim images: no documentation, man pages or translations,
# neither the root's nor those of the packages installed later.
printf 'path-exclude %s\n' '/usr/share/doc/*' '/usr/share/man/*' '/usr/share/groff/*' \
  '/usr/share/info/*' '/usr/share/lintian/*' '/usr/share/linda/*' '/usr/share/locale/*' \
  >"$root/etc/dpkg/dpkg.cfg.d/docker-slim"
echo 'path-include /usr/share/doc/*/copyright' >>"$root/etc/dpkg/dpkg.cfg.d/docker-slim"
# Nor apt's caches after each run (80 MB of pkgcache.bin and srcpkgcache.bin
# after an update), as Debian's images' docker-clean does.
cat >"$root/etc/apt/apt.conf.d/docker-clean" <<'CLEAN'
DPkg::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
APT::Update::Post-Invoke { "rm -f /var/cache/apt/archives/*.deb /var/cache/apt/archives/partial/*.deb /var/cache/apt/*.bin || true"; };
Dir::Cache::pkgcache "";
Dir::Cache::srcpkgcache "";
CLEAN
slim() {
  # Only ever inside the new root: never with an empty or missing $root.
  [ -n "$root" ] && [ -d "$root/etc/dpkg" ] && [ "$root" != / ] || exit 1
  find "$root/usr/share/doc" -mindepth 1 -type f -not -name copyright -delete
  find "$root/usr/share/doc" -mindepth 1 -type d -empty -delete
  local d
  for d in man groff info lintian linda locale; do
    [ -d "$root/usr/share/$d" ] && find "$root/usr/share/$d" -mindepth 1 -delete
  done
  return 0
}
slim
# The point and security updates that bookworm's release (debootstrap's) lacks.
chroot "$root" apt-get update -qq
DEBIAN_FRONTEND=noninteractive chroot "$root" apt-get upgrade -y -qq >"$work/upgrade.log" 2>&1 || {
  tail -n 30 "$work/upgrade.log" >&2
  exit 1
}
chroot "$root" apt-get clean
# What an image has no use for: the downloaded packages and lists, logs.
# and this machine's name and resolver, which debootstrap copied in (the
# engine gives each container its own).
rm -rf "$root"/var/cache/apt/archives/*.deb "$root"/var/lib/apt/lists/* "$root"/var/log/*.log \
  "$root"/tmp/* "$root"/debootstrap
: >"$root/etc/resolv.conf"
echo localhost >"$root/etc/hostname"
echo "importing $(du -sh "$root" | cut -f1) as $tag"
tar --numeric-owner --xattrs -C "$root" -c . |
  "$engine" import --change 'CMD ["/bin/bash"]' - "$tag" >/dev/null
rm -rf "$root"
echo "base image $tag built in $(($(date +%s) - start)) s"
