#!/usr/bin/env python3
"""Writes the project that makes the bundled test footage (examples/footage/): a portrait's face features, from a
`simplicia landmarks` project, animated as a talking head. The head sways and turns (a similarity about the face's
centre) and the mouth opens and closes about 2.5 times a second (the lower lip, chin and lower jaw move down),
keyed on every frame, so the true position of every landmark that a feature carries is known at every frame: the
feature's target.

usage: make_footage.py LANDMARKS.simplicia.json OUT.simplicia.json [--seconds S] [--fps F]
Then scripts/make_footage.sh renders it and adds noise, recompression and a sound track.
"""
import argparse
import json
import math

# How far each landmark id moves down when the mouth is fully open, as a fraction of the opening.
OPENING = {56: 1.0, 57: 1.0, 58: 1.0, 7: 1.0, 8: 1.0, 9: 1.0, 55: 0.6, 59: 0.6, 6: 0.6, 10: 0.6, 5: 0.3, 11: 0.3}


def pose(t, centre):
    """The head's similarity at t: (cos, sin, translation) applied about `centre`."""
    angle = math.radians(4.0 * math.sin(2 * math.pi * t / 3.0))
    shift = (8.0 * math.sin(2 * math.pi * t / 3.0), 4.0 * math.sin(2 * math.pi * t / 2.0))
    return math.cos(angle), math.sin(angle), shift


def moved(point, landmark, t, centre, mouth_px):
    c, s, (tx, ty) = pose(t, centre)
    x, y = point
    open_now = mouth_px * max(0.0, math.sin(2 * math.pi * 2.5 * t))
    y += OPENING.get(landmark, 0.0) * open_now
    dx, dy = x - centre[0], y - centre[1]
    return [round(centre[0] + c * dx - s * dy + tx, 4), round(centre[1] + s * dx + c * dy + ty, 4)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("landmarks")
    ap.add_argument("out")
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--fps", type=float, default=25.0)
    args = ap.parse_args()
    with open(args.landmarks) as f:
        project = json.load(f)
    image = project["images"][0]
    marks = image["landmarks"]
    centre = (sum(p[0] for p in marks) / len(marks), sum(p[1] for p in marks) / len(marks))
    width = max(p[0] for p in marks) - min(p[0] for p in marks)
    mouth_px = 0.06 * width  # the mouth opens by 6% of the face's width
    frames = int(round(args.seconds * args.fps)) + 1
    project["fps"] = args.fps
    project["duration"] = (frames - 1) / args.fps
    for feature in project["features"]:
        ids = feature.get("landmark_ids")
        if not ids:
            continue
        source = feature["source"][image["id"]]
        feature["target"] = [
            {"t": round(k / args.fps, 6), "points": [moved(p, i, k / args.fps, centre, mouth_px) for p, i in zip(source, ids)]}
            for k in range(frames)
        ]
    with open(args.out, "w") as f:
        json.dump(project, f, indent=1)
        f.write("\n")


if __name__ == "__main__":
    main()
