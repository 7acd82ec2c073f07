"""Geometry several steps share: mesh edge tables, flattening to the plane, polylines and polygons."""
