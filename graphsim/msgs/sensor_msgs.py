"""sensor_msgs types (Jazzy field names, types and constants)."""

from graphsim.msgs import geometry_msgs as _geo  # noqa: F401
from graphsim.msgs.idl import define_from_text as _d

_H = "std_msgs/Header header\n"
Imu = _d("sensor_msgs/msg/Imu", _H + "geometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\n"
         "geometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\n"
         "geometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance")
LaserScan = _d("sensor_msgs/msg/LaserScan", _H + "float32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\n"
               "float32 time_increment\nfloat32 scan_time\nfloat32 range_min\nfloat32 range_max\nfloat32[] ranges\n"
               "float32[] intensities")
Image = _d("sensor_msgs/msg/Image", _H + "uint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\n"
           "uint32 step\nuint8[] data")
CompressedImage = _d("sensor_msgs/msg/CompressedImage", _H + "string format\nuint8[] data")
RegionOfInterest = _d("sensor_msgs/msg/RegionOfInterest", "uint32 x_offset\nuint32 y_offset\nuint32 height\n"
                      "uint32 width\nbool do_rectify")
CameraInfo = _d("sensor_msgs/msg/CameraInfo", _H + "uint32 height\nuint32 width\nstring distortion_model\n"
                "float64[] d\nfloat64[9] k\nfloat64[9] r\nfloat64[12] p\nuint32 binning_x\nuint32 binning_y\n"
                "RegionOfInterest roi")
JointState = _d("sensor_msgs/msg/JointState", _H + "string[] name\nfloat64[] position\nfloat64[] velocity\n"
                "float64[] effort")
Range = _d("sensor_msgs/msg/Range", "uint8 ULTRASOUND=0\nuint8 INFRARED=1\n" + _H + "uint8 radiation_type\n"
           "float32 field_of_view\nfloat32 min_range\nfloat32 max_range\nfloat32 range\nfloat32 variance")
Temperature = _d("sensor_msgs/msg/Temperature", _H + "float64 temperature\nfloat64 variance")
FluidPressure = _d("sensor_msgs/msg/FluidPressure", _H + "float64 fluid_pressure\nfloat64 variance")
Illuminance = _d("sensor_msgs/msg/Illuminance", _H + "float64 illuminance\nfloat64 variance")
RelativeHumidity = _d("sensor_msgs/msg/RelativeHumidity", _H + "float64 relative_humidity\nfloat64 variance")
MagneticField = _d("sensor_msgs/msg/MagneticField", _H + "geometry_msgs/Vector3 magnetic_field\n"
                   "float64[9] magnetic_field_covariance")
Joy = _d("sensor_msgs/msg/Joy", _H + "float32[] axes\nint32[] buttons")
NavSatStatus = _d("sensor_msgs/msg/NavSatStatus", "int8 STATUS_NO_FIX=-1\nint8 STATUS_FIX=0\nint8 STATUS_SBAS_FIX=1\n"
                  "int8 STATUS_GBAS_FIX=2\nuint16 SERVICE_GPS=1\nuint16 SERVICE_GLONASS=2\nuint16 SERVICE_COMPASS=4\n"
                  "uint16 SERVICE_GALILEO=8\nint8 status\nuint16 service")
NavSatFix = _d("sensor_msgs/msg/NavSatFix", "uint8 COVARIANCE_TYPE_UNKNOWN=0\nuint8 COVARIANCE_TYPE_APPROXIMATED=1\n"
               "uint8 COVARIANCE_TYPE_DIAGONAL_KNOWN=2\nuint8 COVARIANCE_TYPE_KNOWN=3\n" + _H + "NavSatStatus status\n"
               "float64 latitude\nfloat64 longitude\nfloat64 altitude\nfloat64[9] position_covariance\n"
               "uint8 position_covariance_type")
PointField = _d("sensor_msgs/msg/PointField", "uint8 INT8=1\nuint8 UINT8=2\nuint8 INT16=3\nuint8 UINT16=4\n"
                "uint8 INT32=5\nuint8 UINT32=6\nuint8 FLOAT32=7\nuint8 FLOAT64=8\nstring name\nuint32 offset\n"
                "uint8 datatype\nuint32 count")
PointCloud2 = _d("sensor_msgs/msg/PointCloud2", _H + "uint32 height\nuint32 width\nPointField[] fields\n"
                 "bool is_bigendian\nuint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense")


def _numbered(prefix: str, names: str) -> str:
    return "".join(f"uint8 {prefix}_{name}={n}\n" for n, name in enumerate(names.split()))


# BatteryState's constants match linux's power_supply.h enums, numbered from 0
_POWER_SUPPLY = (_numbered("POWER_SUPPLY_STATUS", "UNKNOWN CHARGING DISCHARGING NOT_CHARGING FULL")
                 + _numbered("POWER_SUPPLY_HEALTH", "UNKNOWN GOOD OVERHEAT DEAD OVERVOLTAGE UNSPEC_FAILURE COLD "
                             "WATCHDOG_TIMER_EXPIRE SAFETY_TIMER_EXPIRE")
                 + _numbered("POWER_SUPPLY_TECHNOLOGY", "UNKNOWN NIMH LION LIPO LIFE NICD LIMN TERNARY"))
BatteryState = _d("sensor_msgs/msg/BatteryState", _POWER_SUPPLY + _H + "float32 voltage\nfloat32 temperature\n"
                  "float32 current\nfloat32 charge\nfloat32 capacity\nfloat32 design_capacity\nfloat32 percentage\n"
                  "uint8 power_supply_status\nuint8 power_supply_health\nuint8 power_supply_technology\n"
                  "bool present\nfloat32[] cell_voltage\nfloat32[] cell_temperature\nstring location\n"
                  "string serial_number")
JoyFeedback = _d("sensor_msgs/msg/JoyFeedback", "uint8 TYPE_LED=0\nuint8 TYPE_RUMBLE=1\nuint8 TYPE_BUZZER=2\n"
                 "uint8 type\nuint8 id\nfloat32 intensity")
JoyFeedbackArray = _d("sensor_msgs/msg/JoyFeedbackArray", "JoyFeedback[] array")
TimeReference = _d("sensor_msgs/msg/TimeReference", _H + "builtin_interfaces/Time time_ref\nstring source")
ChannelFloat32 = _d("sensor_msgs/msg/ChannelFloat32", "string name\nfloat32[] values")
PointCloud = _d("sensor_msgs/msg/PointCloud", _H + "geometry_msgs/Point32[] points\nChannelFloat32[] channels")
LaserEcho = _d("sensor_msgs/msg/LaserEcho", "float32[] echoes")
MultiEchoLaserScan = _d("sensor_msgs/msg/MultiEchoLaserScan", _H + "float32 angle_min\nfloat32 angle_max\n"
                        "float32 angle_increment\nfloat32 time_increment\nfloat32 scan_time\nfloat32 range_min\n"
                        "float32 range_max\nLaserEcho[] ranges\nLaserEcho[] intensities")
MultiDOFJointState = _d("sensor_msgs/msg/MultiDOFJointState", _H + "string[] joint_names\n"
                        "geometry_msgs/Transform[] transforms\ngeometry_msgs/Twist[] twist\n"
                        "geometry_msgs/Wrench[] wrench")
