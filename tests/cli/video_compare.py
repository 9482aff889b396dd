#!/usr/bin/env python3
"""Helpers for the CLI video tests (no third-party packages): PSNR and max difference of raw rgb24 frames.

usage: video_compare.py psnr A.rgb B.rgb WIDTH HEIGHT      -> prints the PSNR (dB) of each frame, one a line
       video_compare.py maxdiff A.rgb B.rgb                -> prints the largest per-channel difference (0-255)
"""
import math
import sys


def frames(path, size):
    with open(path, "rb") as f:
        data = f.read()
    return [data[i:i + size] for i in range(0, len(data), size)]


def main():
    cmd = sys.argv[1]
    if cmd == "psnr":
        a, b, w, h = sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5])
        fa, fb = frames(a, w * h * 3), frames(b, w * h * 3)
        if len(fa) != len(fb) or not fa:
            print(f"frame count differs: {len(fa)} vs {len(fb)}")
            return 1
        for x, y in zip(fa, fb):
            se = sum((p - q) * (p - q) for p, q in zip(x, y))
            mse = se / len(x)
            print("inf" if mse == 0 else f"{10 * math.log10(255 * 255 / mse):.2f}")
        return 0
    if cmd == "maxdiff":
        with open(sys.argv[2], "rb") as f:
            x = f.read()
        with open(sys.argv[3], "rb") as f:
            y = f.read()
        if len(x) != len(y):
            print(f"size differs: {len(x)} vs {len(y)}")
            return 1
        print(max((abs(p - q) for p, q in zip(x, y)), default=0))
        return 0
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main())
