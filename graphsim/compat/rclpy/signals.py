"""rclpy.signals (accepted; the launch's end plays the part of SIGINT)."""

from enum import IntEnum


class SignalHandlerOptions(IntEnum):
    NO = 0
    SIGINT = 1
    SIGTERM = 2
    ALL = 3
