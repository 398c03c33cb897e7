#!/usr/bin/python3
"""Joins drawn points and their labels into the training file (issue 17).

to_geojson.py POINTS_CSV LABELS_CSV OUT.geojson: every labelled point (skips
left out) as a GeoJSON Point in WGS 84 with `class` = the class name of
scene_trained.toml, `label` as written and the point's `id`. Fails when a
drawn point has no label row or a label is unknown, so none is lost silently.
"""
import csv, json, sys

CLASS_OF = {"water": "sea", "sand": "beach_sand", "bare": "bare_soil", "dry_grass": "dry_grass",
            "green_grass": "green_grass", "woodland": "woodland", "built": "built_up"}

points = {r["id"]: r for r in csv.DictReader(open(sys.argv[1]))}
labels = {r["id"]: r for r in csv.DictReader(open(sys.argv[2]))}
missing = sorted(set(points) - set(labels), key=int)
if missing:
    sys.exit(f"no label for points {missing}")
features, skipped = [], {}
for pid in sorted(points, key=int):
    lab = labels[pid]["label"].strip()
    if lab == "skip":
        reason = labels[pid]["note"].split()[0].strip(",:;").lower() if labels[pid]["note"] else "?"
        skipped[reason] = skipped.get(reason, 0) + 1
        continue
    if lab not in CLASS_OF:
        sys.exit(f"point {pid}: unknown label {lab!r}")
    p = points[pid]
    features.append({"type": "Feature",
                     "properties": {"id": int(pid), "class": CLASS_OF[lab], "label": lab},
                     "geometry": {"type": "Point",
                                  "coordinates": [float(p["lon"]), float(p["lat"])]}})
out = {"type": "FeatureCollection", "name": "haifa_training_points", "features": features}
with open(sys.argv[3], "w") as f:
    json.dump(out, f, indent=None, separators=(",", ":"))
    f.write("\n")
counts = {}
for f_ in features:
    counts[f_["properties"]["label"]] = counts.get(f_["properties"]["label"], 0) + 1
print(f"{len(features)} labelled points, skipped {skipped}; per label {counts}")
