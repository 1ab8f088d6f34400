"""sensor_msgs_py.point_cloud2 mirror: clouds to and from numpy, sensor_msgs_py's field rules, and a cloud
that crosses a topic intact."""

import numpy as np
import pytest

from graphsim.compat.sensor_msgs_py.point_cloud2 import (
    create_cloud,
    create_cloud_xyz32,
    dtype_from_fields,
    read_points,
    read_points_list,
    read_points_numpy,
)
from graphsim.msgs.sensor_msgs import PointField
from graphsim.msgs.std_msgs import Header
from tests.compat_helpers import run_programs


def test_xyz_round_trip_and_skip_nans():
    pts = np.array([[1.0, 2.0, 3.0], [np.nan, 0.0, 0.0], [4.0, 5.0, 6.0]], dtype=np.float32)
    cloud = create_cloud_xyz32(Header(frame_id="lidar"), pts)
    assert (cloud.width, cloud.height, cloud.point_step, cloud.row_step, len(cloud.data)) == (3, 1, 12, 36, 36)
    assert not cloud.is_dense and cloud.header.frame_id == "lidar"
    assert np.array_equal(read_points_numpy(cloud, skip_nans=True), pts[[0, 2]])
    assert read_points_list(cloud, field_names=["x", "z"], skip_nans=True)[1]._asdict() == {"x": 4.0, "z": 6.0}
    assert read_points(cloud, uvs=[(2, 0)])["y"].tolist() == [5.0]


def test_mixed_fields_counts_and_padding():
    fields = [PointField(name="x", offset=0, datatype=PointField.FLOAT32, count=1),
              PointField(name="rgb", offset=4, datatype=PointField.UINT8, count=3),
              PointField(name="", offset=8, datatype=PointField.UINT16, count=1)]
    dtype = dtype_from_fields(fields, point_step=16)
    assert dtype.names == ("x", "rgb_0", "rgb_1", "rgb_2", "unnamed_field_2") and dtype.itemsize == 16
    cloud = create_cloud(Header(), fields, [(1.5, 1, 2, 3, 7), (2.5, 4, 5, 6, 8)], point_step=16)
    back = read_points(cloud)
    assert back["rgb_2"].tolist() == [3, 6] and back["unnamed_field_2"].tolist() == [7, 8]
    with pytest.raises(ValueError, match="fields of one datatype"):
        read_points_numpy(cloud)
    with pytest.raises(ValueError, match="appears twice"):
        dtype_from_fields([fields[0], fields[0]])


def test_an_organized_cloud_keeps_its_shape_and_short_data_is_refused():
    grid = np.zeros((4, 2, 3), dtype=np.float32)
    grid[..., 0] = np.arange(8, dtype=np.float32).reshape(4, 2)
    cloud = create_cloud_xyz32(Header(), grid.reshape(4, 2, 3)[:, :, :])
    assert (cloud.width, cloud.height) == (4, 2)
    assert read_points(cloud, reshape_organized_cloud=True).shape == (4, 2)
    cloud.width = 100
    with pytest.raises(ValueError, match="width, height or point_step is wrong"):
        read_points(cloud)


def test_a_cloud_crosses_a_topic_intact(tmp_path):
    talker = """
import numpy as np
import rclpy
from sensor_msgs.msg import PointCloud2
from sensor_msgs_py import point_cloud2
from std_msgs.msg import Header

rclpy.init()
node = rclpy.create_node("lidar")
pub = node.create_publisher(PointCloud2, "points", 1)
pts = np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]], dtype=np.float32)
node.create_timer(0.5, lambda: pub.publish(point_cloud2.create_cloud_xyz32(Header(frame_id="lidar"), pts)))
rclpy.spin(node)
"""
    listener = """
import rclpy
from sensor_msgs.msg import PointCloud2
from sensor_msgs_py.point_cloud2 import read_points_numpy

rclpy.init()
node = rclpy.create_node("mapper")
node.create_subscription(PointCloud2, "points",
                         lambda m: node.get_logger().info(str(read_points_numpy(m).sum(axis=0).tolist())), 1)
rclpy.spin(node)
"""
    _, logs, _ = run_programs(tmp_path, {"lidar.py": talker, "mapper.py": listener}, ["lidar.py", "mapper.py"],
                              until=1.2)
    assert [(t, text) for t, name, text in logs if name == "mapper"] == [(0.5, "[5.0, 7.0, 9.0]"),
                                                                         (1.0, "[5.0, 7.0, 9.0]")]
