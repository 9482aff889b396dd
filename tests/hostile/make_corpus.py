#!/usr/bin/env python3
"""Writes the hostile-file corpus into tests/hostile/files/ (run it again to regenerate; the files are committed).

Every project here must be refused by `simplicia info` and `simplicia render` with exit 2 and one line on
stderr; expected.tsv gives the text that line must contain. Images are referenced by small projects.
"""
import json
import os
import shutil
import struct
import sys
import zlib

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
out = os.path.join(here, "files")


def write(name, data):
    path = os.path.join(out, name)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode("utf-8"))


def chunk(kind, payload):
    body = kind + payload
    return struct.pack(">I", len(payload)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)


def png(width, height, rows=None):
    """An RGB 8-bit PNG; rows (raw scanlines with filter bytes) default to grey for a small image."""
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    if rows is None:
        rows = b"".join(b"\x00" + b"\x80" * (3 * width) for _ in range(height))
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b"")


def project(image_path="ok.png", **overrides):
    p = {
        "format": "simplicia",
        "version": 1,
        "images": [{"id": "me", "path": image_path}],
        "features": [
            {"id": "nose", "kind": "line", "source": {"me": [[8, 4], [8, 10]]},
             "target": [{"t": 0, "points": [[8, 3], [9, 12]]}]},
        ],
    }
    p.update(overrides)
    return p


def dump(p):
    return json.dumps(p, ensure_ascii=False, indent=1)


def main():
    if os.path.isdir(out):
        shutil.rmtree(out)
    os.makedirs(out)
    write("ok.png", png(16, 16))
    valid = dump(project())

    # --- JSON syntax ---
    write("empty.simplicia.json", b"")
    write("truncated.simplicia.json", valid[: len(valid) // 2])
    write("non_utf8.simplicia.json", valid.replace('"nose"', '"n\xffse"').encode("latin-1"))
    write("nul_byte.simplicia.json", valid.replace('"nose"', '"no\x00se"'))
    marked = dump(project(features=[{"id": "nose", "kind": "point", "source": {"me": [[12345, 4]]}}]))
    write("nan_literal.simplicia.json", marked.replace("12345", "NaN"))
    write("not_an_object.simplicia.json", "[1, 2, 3]\n")
    write("trailing_garbage.simplicia.json", valid + "\n}")
    # 100000 nested arrays: as the whole document, and as the value of a field (so that a message quoting the
    # value must not recurse into it), and nested objects.
    depth = 100000
    write("deep_arrays.simplicia.json", "[" * depth + "]" * depth)
    write("deep_in_field.simplicia.json",
          '{"format": "simplicia", "version": 1, "images": ' + "[" * depth + "]" * depth + "}")
    write("deep_objects.simplicia.json", '{"a":' * depth + "1" + "}" * depth)
    write("deep_unclosed.simplicia.json", "[" * depth)

    # --- numbers ---
    write("huge_number.simplicia.json", marked.replace("12345", "1e999"))
    write("huge_integer.simplicia.json", valid.replace('"version": 1', '"version": 123456789012345678901234567890'))
    write("huge_coordinate.simplicia.json", dump(project(features=[
        {"id": "nose", "kind": "point", "source": {"me": [[1e300, 4]]}}])))
    write("negative_zero_canvas.simplicia.json", dump(project(canvas={"width": 0, "height": 16})))
    write("enormous_canvas.simplicia.json", dump(project(canvas={"width": 100000, "height": 100000})))

    # --- wrong types and values ---
    write("wrong_type_version.simplicia.json", dump(project(version="1")))
    write("wrong_type_features.simplicia.json", dump(project(features={"nose": 1})))
    write("wrong_type_point.simplicia.json", dump(project(features=[
        {"id": "nose", "kind": "point", "source": {"me": [["8", 4]]}}])))
    write("wrong_format.simplicia.json", dump(project(format="photoshop")))
    write("future_version.simplicia.json", dump(project(version=2)))
    write("unknown_field.simplicia.json", dump(project(colour="blue")))

    # --- ids ---
    write("missing_image_id.simplicia.json", dump(project(features=[
        {"id": "nose", "kind": "point", "source": {"nobody": [[8, 4]]}}])))
    write("duplicate_image_id.simplicia.json", dump(project(images=[
        {"id": "me", "path": "ok.png"}, {"id": "me", "path": "ok.png"}])))
    write("duplicate_feature_id.simplicia.json", dump(project(features=[
        {"id": "nose", "kind": "point", "source": {"me": [[8, 4]]}},
        {"id": "nose", "kind": "point", "source": {"me": [[9, 4]]}}])))
    write("duplicate_key.simplicia.json", valid.replace('"version": 1', '"version": 1, "version": 1'))
    write("empty_id.simplicia.json", dump(project(images=[{"id": "", "path": "ok.png"}])))

    # --- times ---
    write("time_negative.simplicia.json", dump(project(duration=2, features=[
        {"id": "nose", "kind": "point", "source": {"me": [[8, 4]]}, "target": [{"t": -1, "points": [[8, 5]]}]}])))
    write("time_not_increasing.simplicia.json", dump(project(duration=2, features=[
        {"id": "nose", "kind": "point", "source": {"me": [[8, 4]]},
         "target": [{"t": 1, "points": [[8, 5]]}, {"t": 0.5, "points": [[8, 6]]}]}])))
    write("time_nan_string.simplicia.json", dump(project(duration="soon")))
    write("duration_negative.simplicia.json", dump(project(duration=-3)))
    write("too_many_frames.simplicia.json", dump(project(duration=1e7, fps=60)))

    # --- images ---
    write("missing_image.simplicia.json", dump(project("does-not-exist.png")))
    good = png(64, 64, b"".join(b"\x00" + bytes((x * 7 + y * 3) & 255 for x in range(192)) for y in range(64)))
    write("truncated.png", good[: len(good) // 2])
    write("truncated_png.simplicia.json", dump(project("truncated.png")))
    with open(os.path.join(root, "tests", "data", "grace_hopper_160.jpg"), "rb") as f:
        jpeg = f.read()
    write("truncated.jpg", jpeg[: len(jpeg) // 2])
    write("truncated_jpeg.simplicia.json", dump(project("truncated.jpg")))
    write("zero_size.png", b"")
    write("zero_size_png.simplicia.json", dump(project("zero_size.png")))
    # A valid PNG header declaring 100000 x 100000 (30 GB of RGB) with one tiny IDAT: must be refused from the
    # header, before any pixel buffer is allocated.
    write("enormous.png", png(100000, 100000, b"\x00\x80\x80\x80"))
    write("enormous_png.simplicia.json", dump(project("enormous.png")))
    write("not_an_image.png", "this is text, not a PNG\n")
    write("not_an_image.simplicia.json", dump(project("not_an_image.png")))
    write("image_is_folder.simplicia.json", dump(project("subdir")))
    os.makedirs(os.path.join(out, "subdir"), exist_ok=True)
    write("subdir/README", "a folder that a project names as its image\n")

    # --- images that are not files, or files too big to read: test_hostile.sh makes special/ at test time (a
    # named pipe, 3 GB sparse files: never committed) ---
    write("device_image.simplicia.json", dump(project("/dev/zero")))
    write("fifo_image.simplicia.json", dump(project("special/fifo.png")))
    write("zeros_3gb_png.simplicia.json", dump(project("special/zeros.png")))
    write("png_then_zeros_3gb.simplicia.json", dump(project("special/png_then_zeros.png")))
    write("jpeg_then_zeros_3gb.simplicia.json", dump(project("special/jpeg_then_zeros.jpg")))

    # --- odd paths: spaces, unicode, quotes, a newline (the message must still be one line) ---
    write("odd path/with space ünï 'q' \"dq\".simplicia.json", dump(project("my face ü 'q' \"dq\".png")))
    write("newline_in_path.simplicia.json", dump(project("line1\nline2.png")))


if __name__ == "__main__":
    sys.exit(main())
