"""sensor_msgs_py.point_cloud2: a PointCloud2's bytes read as a numpy structured array, and clouds built
from points, with sensor_msgs_py's names and rules (fields with count > 1 become name_0 ... name_N-1; the
byte order is the cloud's own; unnamed fields are called unnamed_field_I).
"""

from __future__ import annotations

import sys
from array import array
from collections import namedtuple
from collections.abc import Iterable, Sequence
from typing import Any

from graphsim.msgs.sensor_msgs import PointCloud2, PointField

DUMMY_FIELD_PREFIX = "unnamed_field"
FLOAT32 = 7  # PointField.FLOAT32
# PointField's datatypes, INT8 (1) to FLOAT64 (8), as numpy formats
_FORMATS = {1: "i1", 2: "u1", 3: "i2", 4: "u2", 5: "i4", 6: "u4", FLOAT32: "f4", 8: "f8"}


def _np() -> Any:
    import numpy

    return numpy


def dtype_from_fields(fields: Iterable[Any], point_step: int | None = None) -> Any:
    """The numpy dtype of one point, from the cloud's PointFields (offsets kept; itemsize point_step)."""
    np = _np()
    names: list[str] = []
    formats: list[str] = []
    offsets: list[int] = []
    for i, field in enumerate(fields):
        if field.datatype not in _FORMATS:
            raise ValueError(f"PointField {field.name!r} has datatype {field.datatype}, none of PointField's 1-8")
        if field.count < 1:
            raise ValueError(f"PointField {field.name!r} has count {field.count}: a field needs at least one value")
        name = field.name or f"{DUMMY_FIELD_PREFIX}_{i}"
        item = np.dtype(_FORMATS[field.datatype])
        for k in range(field.count):
            sub = f"{name}_{k}" if field.count > 1 else name
            if sub in names:
                raise ValueError(f"PointField name {sub!r} appears twice; field names must be unique")
            names.append(sub)
            formats.append(item.str)
            offsets.append(field.offset + k * item.itemsize)
    spec: dict[str, Any] = {"names": names, "formats": formats, "offsets": offsets}
    if point_step is not None:
        spec["itemsize"] = point_step
    return np.dtype(spec)


def read_points(cloud: Any, field_names: Sequence[str] | None = None, skip_nans: bool = False,
                uvs: Iterable[Any] | None = None, reshape_organized_cloud: bool = False) -> Any:
    """The cloud's points as a numpy structured array (a copy: the message keeps its own bytes)."""
    np = _np()
    if not isinstance(cloud, PointCloud2):
        raise TypeError(f"cloud must be a sensor_msgs.msg.PointCloud2, got {type(cloud).__name__}")
    dtype = dtype_from_fields(cloud.fields, point_step=cloud.point_step)
    count = cloud.width * cloud.height
    if len(cloud.data) < count * cloud.point_step:
        raise ValueError(f"the cloud has {len(cloud.data)} bytes of data for {count} points of "
                         f"{cloud.point_step} bytes; its width, height or point_step is wrong")
    points = np.frombuffer(bytes(cloud.data), dtype=dtype, count=count).copy()
    if field_names is not None:
        points = points[list(field_names)]
    if (sys.byteorder != "little") != bool(cloud.is_bigendian):
        points = points.byteswap()
    if skip_nans and not cloud.is_dense:
        keep = np.ones(len(points), dtype=bool)
        for name in points.dtype.names:
            keep &= ~np.isnan(points[name])
        points = points[keep]
    if uvs is not None:
        points = points[[u + v * cloud.width for u, v in uvs]]
    if reshape_organized_cloud and cloud.height > 1:
        points = points.reshape(cloud.width, cloud.height)
    return points


def read_points_numpy(cloud: Any, field_names: Sequence[str] | None = None, skip_nans: bool = False,
                      uvs: Iterable[Any] | None = None, reshape_organized_cloud: bool = False) -> Any:
    """The points as a plain 2-D numpy array: every field read must have the same datatype."""
    from numpy.lib.recfunctions import structured_to_unstructured

    chosen = [f for f in cloud.fields if field_names is None or f.name in field_names]
    if len({f.datatype for f in chosen}) > 1:
        raise ValueError("read_points_numpy needs fields of one datatype; use read_points for mixed ones")
    return structured_to_unstructured(read_points(cloud, field_names, skip_nans, uvs, reshape_organized_cloud))


def read_points_list(cloud: Any, field_names: Sequence[str] | None = None, skip_nans: bool = False,
                     uvs: Iterable[Any] | None = None) -> list[Any]:
    """The points as a list of namedtuples named Point."""
    points = read_points(cloud, field_names, skip_nans, uvs)
    point = namedtuple("Point", points.dtype.names)  # type: ignore[misc]
    return [point._make(p) for p in points.tolist()]


def create_cloud(header: Any, fields: Sequence[Any], points: Any, point_step: int | None = None) -> Any:
    """A PointCloud2 of the points: a structured array of the fields' dtype, a plain array (one datatype
    for every field), or any sequence of tuples; a 2-D array of points makes an organized cloud."""
    np = _np()
    dtype = dtype_from_fields(fields, point_step)
    if isinstance(points, np.ndarray):
        if points.dtype.names is None:
            if len({f.datatype for f in fields}) > 1:
                raise ValueError("a plain numpy array needs fields of one datatype; pass a structured array "
                                 "for fields of several")
            from numpy.lib.recfunctions import unstructured_to_structured

            points = unstructured_to_structured(points, dtype=dtype)
        elif points.dtype != dtype:
            raise ValueError("the structured array's dtype does not match the PointFields: check their order, "
                             "names and types")
    else:
        points = np.array([tuple(p) for p in points], dtype=dtype)
    if points.ndim > 2:
        raise ValueError(f"points have {points.ndim} dimensions; a cloud is organized in at most two")
    width = points.shape[0]
    height = points.shape[1] if points.ndim == 2 else 1
    data = array("B")
    data.frombytes(np.ascontiguousarray(points).tobytes())
    return PointCloud2(header=header, height=height, width=width, is_dense=False,
                       is_bigendian=sys.byteorder != "little", fields=list(fields), point_step=dtype.itemsize,
                       row_step=dtype.itemsize * width, data=data)


def create_cloud_xyz32(header: Any, points: Any) -> Any:
    """A cloud of x, y, z float32 points."""
    fields = [PointField(name=n, offset=4 * i, datatype=FLOAT32, count=1) for i, n in enumerate("xyz")]
    return create_cloud(header, fields, points)
