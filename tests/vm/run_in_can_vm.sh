#!/bin/bash
# SPDX-License-Identifier: Apache-2.0
# Runs a shell command inside a small qemu VM whose (Debian) kernel has SocketCAN, with vcan0 up.
#
#   tests/vm/run_in_can_vm.sh [--cache DIR] [--share DIR] [--timeout S] -- COMMAND...
#
# This host's kernel has no AF_CAN (docs/can.md, PLATFORM.md "CAN (SocketCAN)"). The script
# downloads (never installs) the linux-image package that linux-image-amd64 depends on, unpacks
# it, runs depmod, and builds a busybox-static initramfs; all of that is cached under --cache
# (default build/host-sim/can-vm) and reused. The VM mounts the host's /usr read-only and the
# --share folder (default: this checkout) read-write at the same path over 9p, loads can,
# can-raw and vcan, creates vcan0, then runs COMMAND in a chroot onto the shared /usr (so host
# binaries run unchanged), as root, in the caller's working directory.
# qemu's exit code does not carry COMMAND's: init prints "EDGEPOSE_VM_EXIT=<rc>" and powers off;
# this script finds the marker and exits with that rc (125: VM failed, no marker; 124: timeout;
# 77: kernel package or qemu not obtainable, so callers can skip with the reason).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root_dir="$(cd "$here/../.." && pwd)"
cache="$root_dir/build/host-sim/can-vm"
share="$root_dir"
timeout_s=300
while [[ $# -gt 0 ]]; do
  case "$1" in
    --cache) cache="$2"; shift 2 ;;
    --share) share="$(cd "$2" && pwd)"; shift 2 ;;
    --timeout) timeout_s="$2"; shift 2 ;;
    --) shift; break ;;
    *) echo "run_in_can_vm: unknown option '$1' (usage: [--cache DIR] [--share DIR] [--timeout S] -- COMMAND...)" >&2; exit 2 ;;
  esac
done
[[ $# -gt 0 ]] || { echo "run_in_can_vm: no command given (usage: ... -- COMMAND...)" >&2; exit 2; }
command -v qemu-system-x86_64 >/dev/null || { echo "run_in_can_vm: SKIP: qemu-system-x86_64 not installed (apt-get install qemu-system-x86)"; exit 77; }
busybox="$(command -v busybox || true)"
if [[ -z "$busybox" ]] || ! file -L "$busybox" | grep -q 'statically linked'; then
  echo "run_in_can_vm: SKIP: no static busybox (apt-get install busybox-static)"; exit 77
fi
mkdir -p "$cache"
cache="$(cd "$cache" && pwd)"

# 1. The kernel: the image package linux-image-amd64 depends on, unpacked and depmod'ed once.
if [[ ! -f "$cache/kernel.ok" ]]; then
  pkg="$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/ {print $2; exit}')"
  [[ -n "$pkg" ]] || { echo "run_in_can_vm: SKIP: apt-cache knows no linux-image-amd64 dependency (apt-get update?)"; exit 77; }
  rm -rf "$cache/kernel" && mkdir -p "$cache/kernel"
  ( cd "$cache/kernel" && apt-get download "$pkg" >/dev/null 2>&1 ) || { echo "run_in_can_vm: SKIP: apt-get download $pkg failed (no Debian archive?)"; exit 77; }
  dpkg-deb -x "$cache/kernel/"*.deb "$cache/kernel/root"
  rm -f "$cache/kernel/"*.deb
  version="$(ls "$cache/kernel/root/lib/modules")"
  # kmod's depmod when installed, else busybox's applet (same modules.dep format).
  if command -v depmod >/dev/null; then depmod -b "$cache/kernel/root" "$version"; else "$busybox" depmod -b "$cache/kernel/root" "$version"; fi
  echo "$version" > "$cache/kernel.ok"
fi
version="$(cat "$cache/kernel.ok")"
kroot="$cache/kernel/root"
vmlinuz="$kroot/boot/vmlinuz-$version"

# 2. The initramfs: static busybox, the modules below with their dependencies, and /init.
modules=(virtio_pci 9pnet_virtio 9p can can-raw vcan)
if [[ ! -f "$cache/initramfs.cpio.gz" || "$here/run_in_can_vm.sh" -nt "$cache/initramfs.cpio.gz" ]]; then
  ird="$cache/initramfs"
  rm -rf "$ird" && mkdir -p "$ird"/{bin,proc,sys,dev,newroot,lib/modules/"$version"}
  cp "$busybox" "$ird/bin/busybox"
  mdir="$kroot/lib/modules/$version"
  # modules.dep lists each module's full dependency set ("kernel/a.ko: kernel/b.ko ...").
  for m in "${modules[@]}"; do
    line="$(grep -E "/${m//-/[-_]}\.ko(\.[a-z]+)?:" "$mdir/modules.dep" || true)"
    [[ -n "$line" ]] || { echo "run_in_can_vm: module $m not in $mdir/modules.dep" >&2; exit 125; }
    for f in ${line//:/}; do
      mkdir -p "$ird/lib/modules/$version/$(dirname "$f")"
      cp "$mdir/$f" "$ird/lib/modules/$version/$f"
    done
  done
  cp "$mdir"/modules.{dep,alias,symbols,builtin,order} "$ird/lib/modules/$version/" 2>/dev/null || true
  cat > "$ird/init" <<INIT
#!/bin/busybox sh
/bin/busybox --install -s /bin
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
for m in ${modules[*]}; do modprobe \$m || echo "init: modprobe \$m failed"; done
arg() { tr ' ' '\n' < /proc/cmdline | sed -n "s/^\$1=//p"; }
share=\$(arg edgepose.share); run=\$(arg edgepose.run)
r=/newroot
mount -t tmpfs tmpfs \$r
mkdir -p \$r/usr \$r/proc \$r/sys \$r/dev \$r/tmp \$r/etc \$r/root \$r/run "\$r\$share"
mount -t 9p -o trans=virtio,version=9p2000.L,ro,msize=262144 hostusr \$r/usr
mount -t 9p -o trans=virtio,version=9p2000.L,msize=262144 share "\$r\$share"
for d in bin lib lib64 sbin; do ln -s usr/\$d \$r/\$d; done
mount -t proc proc \$r/proc; mount -t sysfs sys \$r/sys; mount -o bind /dev \$r/dev
echo 'root:x:0:0:root:/root:/bin/sh' > \$r/etc/passwd; echo 'root:x:0:' > \$r/etc/group
echo '127.0.0.1 localhost' > \$r/etc/hosts
ip link set lo up
chroot \$r /usr/sbin/ip link add dev vcan0 type vcan && chroot \$r /usr/sbin/ip link set vcan0 up
chroot \$r /bin/sh "\$run"
echo "EDGEPOSE_VM_EXIT=\$?"
poweroff -f
INIT
  chmod +x "$ird/init"
  ( cd "$ird" && find . | "$busybox" cpio -o -H newc 2>/dev/null | gzip -1 ) > "$cache/initramfs.cpio.gz.tmp"
  mv "$cache/initramfs.cpio.gz.tmp" "$cache/initramfs.cpio.gz"
fi

# 3. The command, as a script on the shared folder (the kernel command line only names it).
case "$cache/" in "$share"/*) ;; *) echo "run_in_can_vm: --cache ($cache) must lie inside --share ($share)" >&2; exit 2 ;; esac
run="$cache/run-$$.sh"
{
  echo "export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin HOME=/root"
  printf 'cd %q || exit 126\n' "$PWD"
  printf '%q ' "$@"; echo
} > "$run"
log="$cache/console-$$.log"
start_ns=$(date +%s%N)
set +e
timeout "$timeout_s" qemu-system-x86_64 -accel tcg,thread=multi -cpu max -smp 2 -m 1024 -nographic -no-reboot -nic none \
  -kernel "$vmlinuz" -initrd "$cache/initramfs.cpio.gz" \
  -append "console=ttyS0 quiet loglevel=3 panic=-1 edgepose.share=$share edgepose.run=$run" \
  -virtfs local,path=/usr,mount_tag=hostusr,security_model=none,readonly=on \
  -virtfs "local,path=$share,mount_tag=share,security_model=none" \
  < /dev/null 2>&1 | tee "$log"
qemu_rc=${PIPESTATUS[0]}
set -e
rm -f "$run"
echo "run_in_can_vm: VM wall time $(( ($(date +%s%N) - start_ns) / 1000000 )) ms"
[[ $qemu_rc -eq 124 ]] && { echo "run_in_can_vm: timed out after ${timeout_s}s (console: $log)"; exit 124; }
rc="$(sed -n 's/.*EDGEPOSE_VM_EXIT=\([0-9]*\).*/\1/p' "$log" | tail -1)"
[[ -n "$rc" ]] || { echo "run_in_can_vm: no EDGEPOSE_VM_EXIT marker from the VM (qemu rc $qemu_rc; console: $log)"; exit 125; }
rm -f "$log"
exit "$rc"
