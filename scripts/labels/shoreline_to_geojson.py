#!/usr/bin/python3
"""The digitised shoreline (shoreline_vertices.csv: line,col,row in native
pixel coordinates of IMAGE, the top-left corner of pixel (c, r) at (c, r)) as
GeoJSON LineStrings in WGS 84 (issue 17).

shoreline_to_geojson.py IMAGE VERTICES_CSV OUT.geojson
"""
import csv, json, sys
from osgeo import gdal, osr

gdal.UseExceptions()
ds = gdal.Open(sys.argv[1])
gt = ds.GetGeoTransform()
src = osr.SpatialReference(wkt=ds.GetProjection())
src.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
ll = osr.SpatialReference(); ll.ImportFromEPSG(4326)
ll.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
to_ll = osr.CoordinateTransformation(src, ll)
lines = {}
for r in csv.DictReader(open(sys.argv[2])):
    x = gt[0] + float(r["col"]) * gt[1]; y = gt[3] + float(r["row"]) * gt[5]
    lon, lat, _ = to_ll.TransformPoint(x, y)
    lines.setdefault(int(r["line"]), []).append([round(lon, 8), round(lat, 8)])
feats = [{"type": "Feature", "properties": {"line": k},
          "geometry": {"type": "LineString", "coordinates": v}} for k, v in sorted(lines.items())]
with open(sys.argv[3], "w") as f:
    json.dump({"type": "FeatureCollection", "name": "haifa_reference_shoreline", "features": feats},
              f, separators=(",", ":"))
    f.write("\n")
print(f"{len(feats)} lines, {sum(len(v) for v in lines.values())} vertices -> {sys.argv[3]}")
