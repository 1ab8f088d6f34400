"""sensor_msgs_py: point_cloud2, PointCloud2 messages to and from numpy arrays."""
