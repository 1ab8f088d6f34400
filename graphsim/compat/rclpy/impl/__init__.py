"""rclpy.impl."""
