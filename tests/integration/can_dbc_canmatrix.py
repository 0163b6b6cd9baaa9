#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
# Decodes a `candump -L` log with docs/edgepose.dbc using canmatrix (Debian's python3-canmatrix),
# a DBC reader independent of ours. canmatrix and its dependencies are fetched with
# `apt-get download` and unpacked (never installed) into CACHE/canmatrix, once.
#   can_dbc_canmatrix.py CACHE DBC LOG   ->  one line per known frame: "NAME Signal=value ..."
# Exit 77 when canmatrix cannot be obtained (the caller reports it), 0 otherwise.
import glob
import logging
import os
import subprocess
import sys

cache, dbc, log = sys.argv[1:4]
root = os.path.join(cache, "canmatrix")
if not os.path.exists(os.path.join(root, "ok")):
    os.makedirs(root, exist_ok=True)
    for package in ["python3-canmatrix", "python3-attr", "python3-click", "python3-future", "python3-six"]:
        if subprocess.run(["apt-get", "download", package], cwd=root, capture_output=True).returncode != 0:
            print("SKIP: apt-get download %s failed" % package)
            sys.exit(77)
    for deb in glob.glob(os.path.join(root, "*.deb")):
        subprocess.run(["dpkg-deb", "-x", deb, root], check=True)
        os.remove(deb)
    open(os.path.join(root, "ok"), "w").close()
sys.path.insert(0, os.path.join(root, "usr/lib/python3/dist-packages"))
logging.disable(logging.CRITICAL)  # canmatrix logs every optional format it lacks
import canmatrix  # noqa: E402
import canmatrix.formats  # noqa: E402

db = canmatrix.formats.loadp_flat(dbc)
with open(log) as lines:
    for line in lines:
        _, _, body = line.split()
        can_id, data = body.split("#")
        frame = db.frame_by_id(canmatrix.ArbitrationId(int(can_id, 16), extended=len(can_id) == 8))
        if frame is None:
            continue
        decoded = frame.decode(bytes.fromhex(data))
        print(frame.name + " " + " ".join("%s=%.12g" % (k, float(v.phys_value)) for k, v in decoded.items()))
