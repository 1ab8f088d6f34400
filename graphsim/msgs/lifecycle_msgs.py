"""lifecycle_msgs types: the managed-node state machine's states, transitions, services and events."""

from graphsim.msgs import define_message, define_service

STATES = {"PRIMARY_STATE_UNKNOWN": 0, "PRIMARY_STATE_UNCONFIGURED": 1, "PRIMARY_STATE_INACTIVE": 2,
          "PRIMARY_STATE_ACTIVE": 3, "PRIMARY_STATE_FINALIZED": 4, "TRANSITION_STATE_CONFIGURING": 10,
          "TRANSITION_STATE_CLEANINGUP": 11, "TRANSITION_STATE_SHUTTINGDOWN": 12,
          "TRANSITION_STATE_ACTIVATING": 13, "TRANSITION_STATE_DEACTIVATING": 14,
          "TRANSITION_STATE_ERRORPROCESSING": 15}
TRANSITIONS = {"TRANSITION_CREATE": 0, "TRANSITION_CONFIGURE": 1, "TRANSITION_CLEANUP": 2, "TRANSITION_ACTIVATE": 3,
               "TRANSITION_DEACTIVATE": 4, "TRANSITION_UNCONFIGURED_SHUTDOWN": 5, "TRANSITION_INACTIVE_SHUTDOWN": 6,
               "TRANSITION_ACTIVE_SHUTDOWN": 7, "TRANSITION_DESTROY": 8,
               "TRANSITION_ON_CONFIGURE_SUCCESS": 10, "TRANSITION_ON_CONFIGURE_FAILURE": 11,
               "TRANSITION_ON_CONFIGURE_ERROR": 12, "TRANSITION_ON_CLEANUP_SUCCESS": 20,
               "TRANSITION_ON_CLEANUP_FAILURE": 21, "TRANSITION_ON_CLEANUP_ERROR": 22,
               "TRANSITION_ON_ACTIVATE_SUCCESS": 30, "TRANSITION_ON_ACTIVATE_FAILURE": 31,
               "TRANSITION_ON_ACTIVATE_ERROR": 32, "TRANSITION_ON_DEACTIVATE_SUCCESS": 40,
               "TRANSITION_ON_DEACTIVATE_FAILURE": 41, "TRANSITION_ON_DEACTIVATE_ERROR": 42,
               "TRANSITION_ON_SHUTDOWN_SUCCESS": 50, "TRANSITION_ON_SHUTDOWN_FAILURE": 51,
               "TRANSITION_ON_SHUTDOWN_ERROR": 52, "TRANSITION_ON_ERROR_SUCCESS": 60,
               "TRANSITION_ON_ERROR_FAILURE": 61, "TRANSITION_ON_ERROR_ERROR": 62,
               "TRANSITION_CALLBACK_SUCCESS": 97, "TRANSITION_CALLBACK_FAILURE": 98,
               "TRANSITION_CALLBACK_ERROR": 99}

State = define_message("lifecycle_msgs/msg/State", {"id": "uint8", "label": "string"}, constants=STATES)
Transition = define_message("lifecycle_msgs/msg/Transition", {"id": "uint8", "label": "string"},
                            constants=TRANSITIONS)
TransitionDescription = define_message("lifecycle_msgs/msg/TransitionDescription", {
    "transition": "lifecycle_msgs/msg/Transition", "start_state": "lifecycle_msgs/msg/State",
    "goal_state": "lifecycle_msgs/msg/State"})
TransitionEvent = define_message("lifecycle_msgs/msg/TransitionEvent", {
    "timestamp": "uint64", "transition": "lifecycle_msgs/msg/Transition", "start_state": "lifecycle_msgs/msg/State",
    "goal_state": "lifecycle_msgs/msg/State"})

ChangeState = define_service("lifecycle_msgs/srv/ChangeState", {"transition": "lifecycle_msgs/msg/Transition"},
                             {"success": "bool"})
GetState = define_service("lifecycle_msgs/srv/GetState", {}, {"current_state": "lifecycle_msgs/msg/State"})
GetAvailableStates = define_service("lifecycle_msgs/srv/GetAvailableStates", {},
                                    {"available_states": "sequence<lifecycle_msgs/msg/State>"})
GetAvailableTransitions = define_service(
    "lifecycle_msgs/srv/GetAvailableTransitions", {},
    {"available_transitions": "sequence<lifecycle_msgs/msg/TransitionDescription>"})
