"""lifecycle's lifecycle_service_client: /lc_client takes /lc_talker through configure, activate, deactivate,
activate, deactivate, cleanup and shutdown, 10 s apart, through its change_state and get_state services (3 s
to answer each), then exits; its log lines are the C++ demo's."""

import threading
import time

import rclpy
from lifecycle_msgs.msg import State, Transition
from lifecycle_msgs.srv import ChangeState, GetState
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.task import Future

LIFECYCLE_NODE = "lc_talker"
TIME_OUT = 3.0


def answered(future, time_out):
    """The future's result once done (at most time_out seconds), else None."""
    done = threading.Event()
    future.add_done_callback(lambda _: done.set())
    return future.result() if done.wait(time_out) else None


class LifecycleServiceClient(Node):
    def __init__(self):
        super().__init__("lc_client")
        self.get_state_client = self.create_client(GetState, "/lc_talker/get_state")
        self.change_state_client = self.create_client(ChangeState, "/lc_talker/change_state")

    def get_state(self):
        log = self.get_logger()
        if not self.get_state_client.wait_for_service(TIME_OUT):
            log.error(f"Service {self.get_state_client.srv_name} is not available.")
            return State.PRIMARY_STATE_UNKNOWN
        result = answered(self.get_state_client.call_async(GetState.Request()), TIME_OUT)
        if result is None:
            log.error(f"Server time out while getting current state for node {LIFECYCLE_NODE}")
            return State.PRIMARY_STATE_UNKNOWN
        log.info(f"Node {LIFECYCLE_NODE} has current state {result.current_state.label}.")
        return result.current_state.id

    def change_state(self, transition):
        log = self.get_logger()
        if not self.change_state_client.wait_for_service(TIME_OUT):
            log.error(f"Service {self.change_state_client.srv_name} is not available.")
            return False
        request = ChangeState.Request()
        request.transition.id = transition
        result = answered(self.change_state_client.call_async(request), TIME_OUT)
        if result is None:
            log.error(f"Server time out while getting current state for node {LIFECYCLE_NODE}")
            return False
        if result.success:
            log.info(f"Transition {transition} successfully triggered.")
            return True
        log.warning(f"Failed to trigger transition {transition}")
        return False


def callee_script(client):
    steps = [Transition.TRANSITION_CONFIGURE, Transition.TRANSITION_ACTIVATE, Transition.TRANSITION_DEACTIVATE,
             Transition.TRANSITION_ACTIVATE, Transition.TRANSITION_DEACTIVATE, Transition.TRANSITION_CLEANUP,
             Transition.TRANSITION_UNCONFIGURED_SHUTDOWN]
    for i, transition in enumerate(steps):
        if i:
            time.sleep(10.0)
        if not client.change_state(transition) or not client.get_state():
            return


def main(args=None):
    rclpy.init(args=args)
    client = LifecycleServiceClient()
    executor = SingleThreadedExecutor()
    executor.add_node(client)
    script = Future()  # done when the script is: the executor spins until then, as the C++ demo's does

    def run():
        try:
            callee_script(client)
        finally:
            script.set_result(None)

    threading.Thread(target=run, daemon=True).start()
    try:
        executor.spin_until_future_complete(script)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    rclpy.try_shutdown()


if __name__ == "__main__":
    main()
