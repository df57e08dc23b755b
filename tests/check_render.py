#!/usr/bin/env python3
"""Checks what `sipdem render RUN_DIR --movie` made: one PNG snapshot per frame, of the
snapshot size, and a movie.mp4 and movie.gif that ffprobe decodes to as many frames.

usage: check_render.py RUN_DIR
"""
import glob
import json
import os
import struct
import subprocess
import sys


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    return struct.unpack(">II", head[16:24])


def decoded_frames(path):
    out = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                          "stream=nb_read_frames,codec_name,width,height", "-of", "json", path],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)["streams"][0]


def main():
    run = sys.argv[1]
    frames = sorted(glob.glob(os.path.join(run, "frames", "*.vtp")))
    pngs = sorted(glob.glob(os.path.join(run, "snapshots", "*.png")))
    failures = []
    if len(pngs) != len(frames) or not frames:
        failures.append(f"{len(pngs)} snapshots for {len(frames)} frames")
    sizes = {png_size(p) for p in pngs}
    if len(sizes) != 1 or any(w != 800 or h % 2 for w, h in sizes):
        failures.append(f"snapshot sizes {sizes}")
    for movie, codec in (("movie.mp4", "h264"), ("movie.gif", "gif")):
        s = decoded_frames(os.path.join(run, movie))
        print(f"{movie}: {s}")
        if s["codec_name"] != codec or int(s["nb_read_frames"]) != len(frames):
            failures.append(f"{movie}: {s}, expected {len(frames)} {codec} frames")
    for f in failures:
        print("FAIL:", f)
    print(f"{len(frames)} frames, snapshots {sizes}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
