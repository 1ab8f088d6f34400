"""geometry_msgs types (Jazzy field names, types and defaults)."""

from graphsim.msgs import std_msgs as _std  # noqa: F401  (Header)
from graphsim.msgs.idl import define_from_text as _d

Vector3 = _d("geometry_msgs/msg/Vector3", "float64 x\nfloat64 y\nfloat64 z")
Point = _d("geometry_msgs/msg/Point", "float64 x\nfloat64 y\nfloat64 z")
Point32 = _d("geometry_msgs/msg/Point32", "float32 x\nfloat32 y\nfloat32 z")
Quaternion = _d("geometry_msgs/msg/Quaternion", "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1")
Pose = _d("geometry_msgs/msg/Pose", "Point position\nQuaternion orientation")
Pose2D = _d("geometry_msgs/msg/Pose2D", "float64 x\nfloat64 y\nfloat64 theta")
Transform = _d("geometry_msgs/msg/Transform", "Vector3 translation\nQuaternion rotation")
Twist = _d("geometry_msgs/msg/Twist", "Vector3 linear\nVector3 angular")
Accel = _d("geometry_msgs/msg/Accel", "Vector3 linear\nVector3 angular")
Wrench = _d("geometry_msgs/msg/Wrench", "Vector3 force\nVector3 torque")
Inertia = _d("geometry_msgs/msg/Inertia", "float64 m\nVector3 com\nfloat64 ixx\nfloat64 ixy\nfloat64 ixz\n"
             "float64 iyy\nfloat64 iyz\nfloat64 izz")
Polygon = _d("geometry_msgs/msg/Polygon", "Point32[] points")
PoseWithCovariance = _d("geometry_msgs/msg/PoseWithCovariance", "Pose pose\nfloat64[36] covariance")
TwistWithCovariance = _d("geometry_msgs/msg/TwistWithCovariance", "Twist twist\nfloat64[36] covariance")
AccelWithCovariance = _d("geometry_msgs/msg/AccelWithCovariance", "Accel accel\nfloat64[36] covariance")
PoseArray = _d("geometry_msgs/msg/PoseArray", "std_msgs/Header header\nPose[] poses")
PoseStamped = _d("geometry_msgs/msg/PoseStamped", "std_msgs/Header header\nPose pose")
PointStamped = _d("geometry_msgs/msg/PointStamped", "std_msgs/Header header\nPoint point")
Vector3Stamped = _d("geometry_msgs/msg/Vector3Stamped", "std_msgs/Header header\nVector3 vector")
QuaternionStamped = _d("geometry_msgs/msg/QuaternionStamped", "std_msgs/Header header\nQuaternion quaternion")
TwistStamped = _d("geometry_msgs/msg/TwistStamped", "std_msgs/Header header\nTwist twist")
AccelStamped = _d("geometry_msgs/msg/AccelStamped", "std_msgs/Header header\nAccel accel")
WrenchStamped = _d("geometry_msgs/msg/WrenchStamped", "std_msgs/Header header\nWrench wrench")
PolygonStamped = _d("geometry_msgs/msg/PolygonStamped", "std_msgs/Header header\nPolygon polygon")
PoseWithCovarianceStamped = _d("geometry_msgs/msg/PoseWithCovarianceStamped",
                               "std_msgs/Header header\nPoseWithCovariance pose")
TwistWithCovarianceStamped = _d("geometry_msgs/msg/TwistWithCovarianceStamped",
                                "std_msgs/Header header\nTwistWithCovariance twist")
TransformStamped = _d("geometry_msgs/msg/TransformStamped",
                      "std_msgs/Header header\nstring child_frame_id\nTransform transform")
