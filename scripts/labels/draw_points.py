#!/usr/bin/python3
"""Draws the sample's reference points for labelling by eye (issue 17).

Stratified random sampling, seeded, so nobody hand-picks easy pixels: every
class of the shipped HSV map (out/haifa/classes.tif, `macchia build` of
scene.toml) is one stratum with PER_CLASS points, plus UNIFORM points drawn
uniformly over the image. Points are native Landsat pixel centres with image
data, at least MIN_SPACING_PX pixels apart. Writes points_drawn.csv and,
with --sheets DIR, contact sheets (context chip + close-up per point, the
pixel outlined in red) to label from.

Usage: draw_points.py IMAGE CLASSES_TIF OUT_CSV [--sheets DIR] [--batch 2]
"""
import argparse, csv, math
import numpy as np
from osgeo import gdal, osr

SEED = 20161217
PER_CLASS = 18
UNIFORM = 40
MIN_SPACING_PX = 2
# Batch 2 (ids from 221): batch 1 found dry and green grass, sand and bare
# ground on 11 of 220 points, too few to train or measure them, so a second
# draw takes 25 more points from each HSV stratum where they could be (same
# rules, another seed, away from batch 1's points).
BATCH2_SEED = SEED + 1
BATCH2_STRATA = ["beach_sand", "bare_soil", "dry_grass", "green_grass", "maquis"]
BATCH2_PER_CLASS = 25

gdal.UseExceptions()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("image"); ap.add_argument("classes"); ap.add_argument("out_csv")
    ap.add_argument("--sheets")
    ap.add_argument("--batch", type=int, default=1)
    a = ap.parse_args()
    img = gdal.Open(a.image)
    rgb = np.stack([img.GetRasterBand(b).ReadAsArray() for b in (1, 2, 3)], axis=-1)
    valid = (rgb > 0).any(axis=-1)
    gt = img.GetGeoTransform()
    src = osr.SpatialReference(wkt=img.GetProjection())
    src.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    ll = osr.SpatialReference(); ll.ImportFromEPSG(4326)
    ll.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    cls = gdal.Open(a.classes)
    cgt = cls.GetGeoTransform(); carr = cls.GetRasterBand(1).ReadAsArray()
    csrs = osr.SpatialReference(wkt=cls.GetProjection())
    csrs.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    to_cls = osr.CoordinateTransformation(src, csrs)
    to_ll = osr.CoordinateTransformation(src, ll)
    names = [c for c in (cls.GetRasterBand(1).GetCategoryNames() or [])]
    h, w = valid.shape
    # HSV class of every native pixel centre.
    stratum = np.full((h, w), -1, int)
    for r in range(h):
        for c in range(w):
            if not valid[r, c]:
                continue
            x = gt[0] + (c + 0.5) * gt[1]; y = gt[3] + (r + 0.5) * gt[5]
            X, Y, _ = to_cls.TransformPoint(x, y)
            cc = int((X - cgt[0]) / cgt[1]); rr = int((Y - cgt[3]) / cgt[5])
            if 0 <= rr < carr.shape[0] and 0 <= cc < carr.shape[1] and carr[rr, cc] < 254:
                stratum[r, c] = carr[rr, cc]
    rng = np.random.default_rng(SEED)
    taken = []

    def far_enough(r, c):
        return all(max(abs(r - r2), abs(c - c2)) >= MIN_SPACING_PX for r2, c2, _ in taken)

    for k in sorted(set(stratum[stratum >= 0].tolist())):
        cells = np.argwhere(stratum == k)
        order = rng.permutation(len(cells)); n = 0
        for i in order:
            r, c = cells[i]
            if far_enough(r, c):
                taken.append((int(r), int(c), names[k] if k < len(names) else str(k))); n += 1
            if n == PER_CLASS:
                break
    cells = np.argwhere(valid); n = 0
    for i in rng.permutation(len(cells)):
        r, c = cells[i]
        if far_enough(r, c):
            taken.append((int(r), int(c), "uniform")); n += 1
        if n == UNIFORM:
            break
    # Shuffle so the labeller never sees the stratum order.
    taken = [taken[i] for i in rng.permutation(len(taken))]
    first = 1
    if a.batch == 2:
        first = len(taken) + 1
        rng = np.random.default_rng(BATCH2_SEED)
        more = []
        for name in BATCH2_STRATA:
            k = names.index(name)
            cells = np.argwhere(stratum == k); n = 0
            for i in rng.permutation(len(cells)):
                r, c = cells[i]
                if far_enough(r, c) and all(max(abs(r - r2), abs(c - c2)) >= MIN_SPACING_PX
                                            for r2, c2, _ in more):
                    more.append((int(r), int(c), name)); n += 1
                if n == BATCH2_PER_CLASS:
                    break
        taken += [more[i] for i in rng.permutation(len(more))]
    with open(a.out_csv, "w", newline="") as f:
        wr = csv.writer(f)
        wr.writerow(["id", "stratum", "col", "row", "x_utm", "y_utm", "lon", "lat"])
        for i, (r, c, s) in enumerate(taken):
            x = gt[0] + (c + 0.5) * gt[1]; y = gt[3] + (r + 0.5) * gt[5]
            lon, lat, _ = to_ll.TransformPoint(x, y)
            wr.writerow([i + 1, s, c, r, f"{x:.1f}", f"{y:.1f}", f"{lon:.7f}", f"{lat:.7f}"])
    print(f"{len(taken)} points -> {a.out_csv}")
    if a.sheets:
        sheets(rgb, taken, a.sheets, first)


def sheets(rgb, taken, out, first=1):
    from PIL import Image, ImageDraw
    import os
    os.makedirs(out, exist_ok=True)
    h, w, _ = rgb.shape
    R, S = 16, 5  # context chip radius (px) and scale; close-up radius 4, scale 16
    cols, rows = 4, 5
    cell_w, cell_h = (2 * R + 1) * S + 9 * 16 + 12, (2 * R + 1) * S + 22
    per = cols * rows
    for s in range((first - 1) // per, math.ceil(len(taken) / per)):
        sheet = Image.new("RGB", (cols * cell_w, rows * cell_h), (255, 255, 255))
        d = ImageDraw.Draw(sheet)
        for j, (r, c, _) in enumerate(taken[s * per:(s + 1) * per]):
            i = s * per + j
            ox, oy = (j % cols) * cell_w, (j // cols) * cell_h
            for rad, sc, x0 in ((R, S, 0), (4, 16, (2 * R + 1) * S + 6)):
                chip = np.zeros((2 * rad + 1, 2 * rad + 1, 3), np.uint8)
                for dr in range(-rad, rad + 1):
                    for dc in range(-rad, rad + 1):
                        rr, cc = r + dr, c + dc
                        if 0 <= rr < h and 0 <= cc < w:
                            chip[dr + rad, dc + rad] = rgb[rr, cc]
                im = Image.fromarray(chip).resize(((2 * rad + 1) * sc,) * 2, Image.NEAREST)
                sheet.paste(im, (ox + x0, oy + 20))
                q = ImageDraw.Draw(sheet)
                px0 = ox + x0 + rad * sc - 1; py0 = oy + 20 + rad * sc - 1
                q.rectangle([px0, py0, px0 + sc + 1, py0 + sc + 1], outline=(255, 0, 0))
            d.text((ox + 2, oy + 4), f"#{i + 1}", fill=(0, 0, 0))
        sheet.save(os.path.join(out, f"sheet_{s + 1:02d}.png"))
    print(f"sheets -> {out}")


if __name__ == "__main__":
    main()
