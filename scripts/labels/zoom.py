#!/usr/bin/python3
"""A zoomed view of a raster window for digitising by eye (issue 17).

zoom.py IMAGE COL0 ROW0 SIZE SCALE OUT.png: the window of SIZE x SIZE native
pixels from (COL0, ROW0), each pixel SCALE screen pixels, a faint line on every
pixel border and a labelled line every 5 pixels (native column / row numbers),
so a vertex can be read off as a fractional (col, row) of the native grid:
the top-left corner of pixel (c, r) is (c, r), its centre (c + 0.5, r + 0.5).
"""
import sys
import numpy as np
from osgeo import gdal
from PIL import Image, ImageDraw

gdal.UseExceptions()
path, c0, r0, n, s, out = sys.argv[1], *map(int, sys.argv[2:6]), sys.argv[6]
ds = gdal.Open(path)
w, h = ds.RasterXSize, ds.RasterYSize
rgb = np.zeros((n, n, 3), np.uint8)
cw, rh = max(0, min(n, w - c0)), max(0, min(n, h - r0))
for b in range(3):
    rgb[:rh, :cw, b] = ds.GetRasterBand(b + 1).ReadAsArray(c0, r0, cw, rh)
m = 34
im = Image.new("RGB", (n * s + m, n * s + m), (255, 255, 255))
im.paste(Image.fromarray(rgb).resize((n * s, n * s), Image.NEAREST), (m, m))
d = ImageDraw.Draw(im)
for k in range(n + 1):
    major = (c0 + k) % 5 == 0
    col = (255, 255, 0) if major else (90, 90, 90)
    if s >= 6 or major:
        d.line([(m + k * s, m), (m + k * s, m + n * s)], fill=col, width=1)
    if major:
        d.text((m + k * s + 1, 2), str(c0 + k), fill=(0, 0, 0))
    major = (r0 + k) % 5 == 0
    col = (255, 255, 0) if major else (90, 90, 90)
    if s >= 6 or major:
        d.line([(m, m + k * s), (m + n * s, m + k * s)], fill=col, width=1)
    if major:
        d.text((1, m + k * s + 1), str(r0 + k), fill=(0, 0, 0))
im.save(out)
