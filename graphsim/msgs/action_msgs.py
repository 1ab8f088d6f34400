"""action_msgs types: goal status and cancelling (ROS2-BEHAVIOUR F1)."""

from typing import Final

from graphsim.msgs import builtin_interfaces as _builtin  # noqa: F401
from graphsim.msgs import define_message, define_service
from graphsim.msgs import unique_identifier_msgs as _uuid  # noqa: F401

STATUS_UNKNOWN: Final = 0
STATUS_ACCEPTED: Final = 1
STATUS_EXECUTING: Final = 2
STATUS_CANCELING: Final = 3
STATUS_SUCCEEDED: Final = 4
STATUS_CANCELED: Final = 5
STATUS_ABORTED: Final = 6
ERROR_NONE: Final = 0
ERROR_REJECTED: Final = 1
ERROR_UNKNOWN_GOAL_ID: Final = 2
ERROR_GOAL_TERMINATED: Final = 3

GoalInfo = define_message("action_msgs/msg/GoalInfo",
                          {"goal_id": "unique_identifier_msgs/msg/UUID", "stamp": "builtin_interfaces/msg/Time"})
GoalStatus = define_message(
    "action_msgs/msg/GoalStatus",
    {"goal_info": "action_msgs/msg/GoalInfo", "status": "int8"},
    constants={"STATUS_UNKNOWN": STATUS_UNKNOWN, "STATUS_ACCEPTED": STATUS_ACCEPTED,
               "STATUS_EXECUTING": STATUS_EXECUTING, "STATUS_CANCELING": STATUS_CANCELING,
               "STATUS_SUCCEEDED": STATUS_SUCCEEDED, "STATUS_CANCELED": STATUS_CANCELED,
               "STATUS_ABORTED": STATUS_ABORTED},
)
GoalStatusArray = define_message("action_msgs/msg/GoalStatusArray",
                                 {"status_list": "sequence<action_msgs/msg/GoalStatus>"})
CancelGoal = define_service(
    "action_msgs/srv/CancelGoal",
    {"goal_info": "action_msgs/msg/GoalInfo"},
    {"return_code": "int8", "goals_canceling": "sequence<action_msgs/msg/GoalInfo>"},
    response_constants={"ERROR_NONE": ERROR_NONE, "ERROR_REJECTED": ERROR_REJECTED,
                        "ERROR_UNKNOWN_GOAL_ID": ERROR_UNKNOWN_GOAL_ID,
                        "ERROR_GOAL_TERMINATED": ERROR_GOAL_TERMINATED},
)
