"""trajectory_msgs: joint and multi-DOF trajectories (what a controller takes)."""

from graphsim.msgs import geometry_msgs as _geo  # noqa: F401
from graphsim.msgs.idl import define_from_text as _d

JointTrajectoryPoint = _d("trajectory_msgs/msg/JointTrajectoryPoint",
                          "float64[] positions\nfloat64[] velocities\nfloat64[] accelerations\nfloat64[] effort\n"
                          "builtin_interfaces/Duration time_from_start")
JointTrajectory = _d("trajectory_msgs/msg/JointTrajectory",
                     "std_msgs/Header header\nstring[] joint_names\nJointTrajectoryPoint[] points")
MultiDOFJointTrajectoryPoint = _d("trajectory_msgs/msg/MultiDOFJointTrajectoryPoint",
                                  "geometry_msgs/Transform[] transforms\ngeometry_msgs/Twist[] velocities\n"
                                  "geometry_msgs/Twist[] accelerations\nbuiltin_interfaces/Duration time_from_start")
MultiDOFJointTrajectory = _d("trajectory_msgs/msg/MultiDOFJointTrajectory",
                             "std_msgs/Header header\nstring[] joint_names\nMultiDOFJointTrajectoryPoint[] points")
