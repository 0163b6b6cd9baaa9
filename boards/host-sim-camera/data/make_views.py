#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Writes host-sim-camera's data: a textured planar target (target.png, 400 x 300 px for a
0.4 x 0.3 m target), the pinhole camera (K.yaml, 640 x 480, f = 600 px) and views of the target
rendered at known poses (views/*.png, poses in views/poses.csv). Deterministic (fixed seed);
needs only numpy. Run from anywhere: python3 make_views.py"""
import math
import os
import struct
import zlib

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
W, H, F, CX, CY = 640, 480, 600.0, 320.0, 240.0
TW, TH, SIZE_W, SIZE_H = 400, 300, 0.4, 0.3


def write_png(path, img):
    """8-bit grey PNG (PNG spec: IHDR colour type 0, filter 0 on every row, one IDAT)."""
    raw = b"".join(b"\x00" + img[r].tobytes() for r in range(img.shape[0]))
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", img.shape[1], img.shape[0], 8, 0, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def texture(rng):
    """Overlapping discs and boxes of random grey at several scales: corners and blobs everywhere."""
    img = np.full((TH, TW), 128.0)
    yy, xx = np.mgrid[0:TH, 0:TW]
    for scale in (60, 30, 14, 7):
        for _ in range(int(TW * TH / (scale * scale) * 0.6)):
            x, y, r, g = rng.uniform(0, TW), rng.uniform(0, TH), rng.uniform(0.4, 1.0) * scale, rng.uniform(0, 255)
            if rng.uniform() < 0.5:
                img[(xx - x) ** 2 + (yy - y) ** 2 < r * r] = g
            else:
                img[(abs(xx - x) < r) & (abs(yy - y) < 0.6 * r)] = g
    img[:6, :] = img[-6:, :] = 0  # a dark frame around the target
    img[:, :6] = img[:, -6:] = 0
    return img


def rotation(rx, ry, rz):
    a, b, c = (math.radians(v) for v in (rx, ry, rz))
    Rx = np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
    Ry = np.array([[math.cos(b), 0, math.sin(b)], [0, 1, 0], [-math.sin(b), 0, math.cos(b)]])
    Rz = np.array([[math.cos(c), -math.sin(c), 0], [math.sin(c), math.cos(c), 0], [0, 0, 1]])
    return Rx @ Ry @ Rz


def render(tmpl, R, t):
    """image = K [r1 r2 t] S template (S: template px -> target m about its centre, x right, y
    down); each image pixel is sampled from the template through the inverse, bilinearly."""
    K = np.array([[F, 0, CX], [0, F, CY], [0, 0, 1]])
    S = np.array([[SIZE_W / TW, 0, -SIZE_W / 2], [0, SIZE_H / TH, -SIZE_H / 2], [0, 0, 1]])
    Hm = K @ np.column_stack([R[:, 0], R[:, 1], t]) @ S
    inv = np.linalg.inv(Hm)
    yy, xx = np.mgrid[0:H, 0:W].astype(float)
    p = inv @ np.stack([xx.ravel(), yy.ravel(), np.ones(W * H)])
    u, v = p[0] / p[2], p[1] / p[2]
    inside = (u >= 0) & (u < TW - 1) & (v >= 0) & (v < TH - 1) & (p[2] > 0)
    u0, v0 = np.floor(np.where(inside, u, 0)).astype(int), np.floor(np.where(inside, v, 0)).astype(int)
    du, dv = np.where(inside, u, 0) - u0, np.where(inside, v, 0) - v0
    val = (tmpl[v0, u0] * (1 - du) * (1 - dv) + tmpl[v0, u0 + 1] * du * (1 - dv) +
           tmpl[v0 + 1, u0] * (1 - du) * dv + tmpl[v0 + 1, u0 + 1] * du * dv)
    out = np.where(inside, val, 90.0 + 20.0 * np.sin(xx.ravel() / 37.0))  # a plain, shaded background
    return np.clip(out.reshape(H, W), 0, 255).astype(np.uint8)


def main():
    rng = np.random.default_rng(20240611)
    tmpl = texture(rng)
    write_png(os.path.join(HERE, "target.png"), tmpl.astype(np.uint8))
    with open(os.path.join(HERE, "K.yaml"), "w") as f:
        f.write("%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                "   data: [ 600., 0., 320., 0., 600., 240., 0., 0., 1. ]\n"
                "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., 0., 0., 0., 0. ]\n")
    # A slow approach: 1.2 m -> 0.6 m, swinging in yaw and pitch (rx ry rz deg, tx ty tz m).
    poses = []
    for i in range(12):
        s = i / 11.0
        poses.append((12 * math.sin(2 * s), -20 + 35 * s, 5 * s, 0.05 * math.cos(3 * s), -0.03 + 0.05 * s, 1.2 - 0.6 * s))
    with open(os.path.join(HERE, "views", "poses.csv"), "w") as f:
        f.write("view,rx_deg,ry_deg,rz_deg,tx_m,ty_m,tz_m\n")
        for i, (rx, ry, rz, tx, ty, tz) in enumerate(poses):
            write_png(os.path.join(HERE, "views", "view%02d.png" % i), render(tmpl, rotation(rx, ry, rz), np.array([tx, ty, tz])))
            f.write("view%02d.png,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f\n" % (i, rx, ry, rz, tx, ty, tz))


if __name__ == "__main__":
    main()
