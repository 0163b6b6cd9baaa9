#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# Fetches OpenCV's sample images used by the planar-target tests (graf1.png, graf3.png and the
# Oxford ground-truth homography H1to3p.xml; baboon.jpg, box.png and box_in_scene.png) from Debian's opencv-doc package into DEST_DIR.
# Idempotent: returns at once when the files are already there (the build tree caches them).
# usage: fetch_opencv_samples.sh DEST_DIR [FILE...]      exit 0: files present; 1: could not fetch
# FILE...: other members of examples/data instead of the list above (the calibration tests take
# left01..left14.jpg and left_intrinsics.yml).
set -eu
dest=${1:?usage: fetch_opencv_samples.sh DEST_DIR [FILE...]}
shift
files="graf1.png graf3.png H1to3p.xml baboon.jpg box.png box_in_scene.png"
[ $# -gt 0 ] && files="$*"
have_all() { for f in $files; do [ -s "$dest/$f" ] || return 1; done; return 0; }
mkdir -p "$dest"
have_all && exit 0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
if ! (cd "$tmp" && apt-get download opencv-doc >/dev/null 2>&1); then
  echo "fetch_opencv_samples: 'apt-get download opencv-doc' failed (no Debian archive?)" >&2
  exit 1
fi
members=""
for f in $files; do members="$members ./usr/share/doc/opencv-doc/examples/data/$f"; done
# shellcheck disable=SC2086
dpkg-deb --fsys-tarfile "$tmp"/opencv-doc_*.deb | tar -x -C "$tmp" $members
for f in $files; do cp "$tmp/usr/share/doc/opencv-doc/examples/data/$f" "$dest/$f"; done
have_all
