"""The chapter's humanoid: sensors, perception, planning and control as one ROS 2 graph."""

from __future__ import annotations

from typing import Any

from graphsim import World
from graphsim.msgs.geometry_msgs import PoseArray, Twist
from graphsim.msgs.nav_msgs import Path
from graphsim.msgs.sensor_msgs import Image, Imu, JointState
from graphsim.qos import qos_profile_sensor_data
from graphsim.tools.scenario import Param, ScenarioResult

description = ("Humanoid: IMU (200 Hz), joints (100 Hz) and camera (30 Hz) feed perception, planning and a "
               "balance controller; each loop keeps its rate when its callbacks fit in its period.")
params = {
    "detector_cost_s": Param(0.025, "seconds the detector takes per camera frame", minimum=0.0),
    "balance_cost_s": Param(0.0005, "seconds the balance controller takes per IMU sample", minimum=0.0),
    "image_width": Param(64, "camera image width in pixels (rgb8)", minimum=1, maximum=8192),
    "image_height": Param(48, "camera image height in pixels", minimum=1, maximum=8192),
    "visualizer": Param("no", "a node that subscribes to every topic, as rviz would", choices=("no", "yes")),
}
until = 3.0


def build(world: World, *, detector_cost_s: float, balance_cost_s: float, image_width: int = 64,
          image_height: int = 48, visualizer: str = "no") -> dict[str, Any]:
    def sensor(name: str, msg_type: type, topic: str, rate_hz: float, msg: Any) -> None:
        node = world.create_node(name)
        pub = node.create_publisher(msg_type, topic, qos_profile_sensor_data)
        node.create_timer(1.0 / rate_hz, lambda: pub.publish(msg))

    joints = [f"joint{i}" for i in range(20)]
    sensor("imu", Imu, "/imu", 200.0, Imu())
    sensor("joint_state_publisher", JointState, "/joint_states", 100.0,
           JointState(name=joints, position=[0.0] * 20, velocity=[0.0] * 20, effort=[0.0] * 20))
    sensor("camera", Image, "/camera/image_raw", 30.0, Image(height=image_height, width=image_width, encoding="rgb8",
                                                               step=3 * image_width,
                                                               data=bytes(image_width * image_height * 3)))
    detector = world.create_node("detector")
    detections = detector.create_publisher(PoseArray, "/detections", 10)
    detector.create_subscription(Image, "/camera/image_raw", lambda m: detections.publish(PoseArray()),
                                 qos_profile_sensor_data, cost=detector_cost_s)
    planner = world.create_node("planner")
    plan = planner.create_publisher(Path, "/plan", 10)
    planner.create_subscription(PoseArray, "/detections", lambda m: None, 1)  # only the newest matters
    planner.create_timer(0.1, lambda: plan.publish(Path()), cost=0.02)
    balance = world.create_node("balance_controller")
    cmd = balance.create_publisher(Twist, "/cmd_vel", 10)
    balance.create_subscription(Imu, "/imu", lambda m: cmd.publish(Twist()), qos_profile_sensor_data,
                                cost=balance_cost_s)
    balance.create_subscription(JointState, "/joint_states", lambda m: None, qos_profile_sensor_data, cost=0.0002)
    if visualizer == "yes":
        viz = world.create_node("visualizer")
        for msg_type, topic in ((Imu, "/imu"), (JointState, "/joint_states"), (Image, "/camera/image_raw"),
                                (PoseArray, "/detections"), (Path, "/plan"), (Twist, "/cmd_vel")):
            viz.create_subscription(msg_type, topic, lambda m: None, qos_profile_sensor_data, cost=0.001)
    return {"detector_cost": detector_cost_s}


def check(result: ScenarioResult) -> dict[str, bool]:
    stats = result.statistics
    imu = stats.subscription("/balance_controller", "/imu")
    camera = stats.subscription("/detector", "/camera/image_raw")
    keeps_up = result.built["detector_cost"] <= 1.0 / 30.0
    return {
        "the balance controller handles every IMU sample (its loop fits in 5 ms)": imu.dropped == 0 and imu.taken > 0,
        "a control command follows each IMU sample": stats.topics["/cmd_vel"].published == imu.taken,
        "the detector keeps up with the camera exactly when a frame's work fits in 33 ms":
            (camera.dropped == 0) == keeps_up,
        # ticks at 0.1, 0.2 ... s, and none at `until` itself (the run stops before it)
        "the planner plans at 10 Hz": stats.topics["/plan"].published == round(result.until * 10) - 1,
    }
