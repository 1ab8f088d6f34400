"""rclpy.type_description_service: Jazzy's per-node type description service, by its parameter's name.

graphsim's nodes declare the parameter (read-only, as rclpy's do) but serve no type descriptions.
"""

START_TYPE_DESCRIPTION_SERVICE_PARAM = "start_type_description_service"

__all__ = ["START_TYPE_DESCRIPTION_SERVICE_PARAM"]
