"""rclpy.signals (accepted; the launch's end plays the part of SIGINT)."""

from enum import IntEnum


class SignalHandlerOptions(IntEnum):
    NO = 0
    SIGINT = 1
    SIGTERM = 2
    ALL = 3


def get_current_signal_handlers_options() -> SignalHandlerOptions:
    from graphsim.compat.program import current_program

    return SignalHandlerOptions(current_program().signal_handlers)


def install_signal_handlers(options: SignalHandlerOptions = SignalHandlerOptions.ALL) -> None:
    from graphsim.compat.program import current_program

    current_program().signal_handlers = int(options)


def uninstall_signal_handlers() -> None:
    install_signal_handlers(SignalHandlerOptions.NO)
