"""nav_msgs types and services."""

from graphsim.msgs import geometry_msgs as _geo  # noqa: F401
from graphsim.msgs.idl import define_from_text as _d
from graphsim.msgs.idl import define_service_from_text as _s

MapMetaData = _d("nav_msgs/msg/MapMetaData", "builtin_interfaces/Time map_load_time\nfloat32 resolution\n"
                 "uint32 width\nuint32 height\ngeometry_msgs/Pose origin")
OccupancyGrid = _d("nav_msgs/msg/OccupancyGrid", "std_msgs/Header header\nMapMetaData info\nint8[] data")
Odometry = _d("nav_msgs/msg/Odometry", "std_msgs/Header header\nstring child_frame_id\n"
              "geometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist")
Path = _d("nav_msgs/msg/Path", "std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses")
GridCells = _d("nav_msgs/msg/GridCells", "std_msgs/Header header\nfloat32 cell_width\nfloat32 cell_height\n"
               "geometry_msgs/Point[] cells")
GetMap = _s("nav_msgs/srv/GetMap", "---\nnav_msgs/OccupancyGrid map")
GetPlan = _s("nav_msgs/srv/GetPlan", "geometry_msgs/PoseStamped start\ngeometry_msgs/PoseStamped goal\n"
             "float32 tolerance\n---\nnav_msgs/Path plan")
SetMap = _s("nav_msgs/srv/SetMap", "nav_msgs/OccupancyGrid map\ngeometry_msgs/PoseWithCovarianceStamped initial_pose\n"
            "---\nbool success")
