"""turtlesim turtlesim_node, without its window: turtles that move, hit walls, teleport and rotate.

As turtlesim's TurtleFrame: a node named turtlesim; every 16 ms (the first tick only starts the clock) each
turtle takes its teleport requests, steps its rotate_absolute goal, stops when its last cmd_vel is more
than 1 s old, turns, moves (x right, y up, in a 11.088889 m square), is clamped at the walls with
turtlesim's warning, and publishes its pose and the color under it. Services clear, reset, spawn and kill,
and per turtle cmd_vel, pose, color_sensor, set_pen, teleport_absolute, teleport_relative and the
rotate_absolute action, under the node's namespace. Not drawn: the canvas. The color sensor reads the pen's
color once the turtle has drawn (moved with its pen on) since the last clear, else the background's.
"""

import math

import rclpy
from geometry_msgs.msg import Twist
from rcl_interfaces.msg import IntegerRange, ParameterDescriptor
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import QoSProfile
from rclpy.task import Future
from std_srvs.srv import Empty
from turtlesim.action import RotateAbsolute
from turtlesim.msg import Color, Pose
from turtlesim.srv import Kill, SetPen, Spawn, TeleportAbsolute, TeleportRelative

SIZE = (500 - 1) / 45.0  # the canvas, in metres: 500 pixels, 45 to the metre
DT = 0.016  # each update's step (turtlesim's 16 ms timer)
PEN = (179, 184, 255)


def normalize_angle(angle):
    return angle - 2.0 * math.pi * math.floor((angle + math.pi) / (2.0 * math.pi))


class Turtle:
    def __init__(self, frame, name, x, y, theta):
        self.frame, self.name = frame, name
        self.x, self.y, self.orient = x, y, theta  # y up, as poses report it
        self.lin_x = self.lin_y = self.ang = 0.0
        self.last_command_ns = frame.get_clock().now().nanoseconds
        self.pen, self.pen_width, self.pen_on, self.drawn = PEN, 3, True, False
        self.teleports = []
        self.goal = None  # (goal handle, its future, the orientation it started from)
        node, qos = frame, QoSProfile(depth=7)
        self.pose_pub = node.create_publisher(Pose, f"{name}/pose", qos)
        self.color_pub = node.create_publisher(Color, f"{name}/color_sensor", qos)
        self.cmd_sub = node.create_subscription(Twist, f"{name}/cmd_vel", self.on_cmd_vel, qos)
        self.services = [
            node.create_service(SetPen, f"{name}/set_pen", self.on_set_pen),
            node.create_service(TeleportRelative, f"{name}/teleport_relative", self.on_teleport_relative),
            node.create_service(TeleportAbsolute, f"{name}/teleport_absolute", self.on_teleport_absolute)]
        self.action = ActionServer(node, RotateAbsolute, f"{name}/rotate_absolute", self.execute_rotation,
                                   goal_callback=lambda goal: GoalResponse.ACCEPT,
                                   cancel_callback=lambda goal_handle: CancelResponse.ACCEPT,
                                   handle_accepted_callback=self.on_rotation_accepted)

    def destroy(self):
        self.end_goal("abort")
        for entity in (self.pose_pub, self.color_pub):
            self.frame.destroy_publisher(entity)
        self.frame.destroy_subscription(self.cmd_sub)
        for srv in self.services:
            self.frame.destroy_service(srv)
        self.action.destroy()

    # -- what comes in ----------------------------------------------------------------------------
    def on_cmd_vel(self, msg):
        if self.goal is not None:
            self.frame.get_logger().warning("Velocity command received during rotation goal. Aborting goal")
            self.end_goal("abort")
        self.last_command_ns = self.frame.get_clock().now().nanoseconds
        self.lin_x = msg.linear.x
        self.lin_y = msg.linear.y if self.frame.get_parameter("holonomic").value else 0.0
        self.ang = msg.angular.z

    def on_set_pen(self, request, response):
        self.pen, self.pen_width, self.pen_on = (request.r, request.g, request.b), request.width, not request.off
        return response

    def on_teleport_relative(self, request, response):
        self.teleports.append(("relative", request.linear, request.angular))
        return response

    def on_teleport_absolute(self, request, response):
        self.teleports.append(("absolute", (request.x, request.y), request.theta))
        return response

    def on_rotation_accepted(self, goal_handle):
        if self.goal is not None:
            self.frame.get_logger().warning(
                "Rotation goal received before a previous goal finished. Aborting previous goal")
            self.end_goal("abort")
        self.goal = (goal_handle, Future(), self.orient)
        goal_handle.execute()

    async def execute_rotation(self, goal_handle):
        mine = self.goal
        if mine is None or mine[0] is not goal_handle:  # already ended (aborted before it began)
            goal_handle.abort()
            return RotateAbsolute.Result()
        outcome, delta = await mine[1]
        getattr(goal_handle, "succeed" if outcome == "succeed" else outcome)()
        return RotateAbsolute.Result(delta=delta)

    def end_goal(self, outcome):
        if self.goal is not None:
            _, future, start = self.goal
            self.goal = None
            if not future.done():
                future.set_result((outcome, normalize_angle(start - self.orient)))

    # -- one update (turtlesim's Turtle::update) ---------------------------------------------------
    def update(self, now_ns):
        for kind, a, b in self.teleports:
            moved_from = (self.x, self.y)
            if kind == "relative":
                self.orient += b
                self.x += math.cos(self.orient) * a
                self.y += math.sin(self.orient) * a
            else:
                self.x, self.y, self.orient = a[0], min(a[1], SIZE), b  # turtlesim caps y here only
            self.drawn = self.drawn or (self.pen_on and (self.x, self.y) != moved_from)
        self.teleports.clear()
        if self.goal is not None:
            handle = self.goal[0]
            if handle.is_cancel_requested:
                self.end_goal("canceled")
                self.lin_x = self.lin_y = self.ang = 0.0
            else:
                remaining = normalize_angle(normalize_angle(handle.request.theta) - self.orient)
                if abs(remaining) < 0.02:
                    self.end_goal("succeed")
                    self.lin_x = self.lin_y = self.ang = 0.0
                else:
                    handle.publish_feedback(RotateAbsolute.Feedback(remaining=remaining))
                    self.lin_x = self.lin_y = 0.0
                    self.ang = -1.0 if remaining < 0.0 else 1.0
                    self.last_command_ns = now_ns
        if now_ns - self.last_command_ns > 1_000_000_000:  # the last command is over a second old: stop
            self.lin_x = self.lin_y = self.ang = 0.0
        self.orient = normalize_angle(self.orient + self.ang * DT)
        before = (self.x, self.y)
        self.x += (math.cos(self.orient) * self.lin_x - math.sin(self.orient) * self.lin_y) * DT
        self.y += (math.sin(self.orient) * self.lin_x + math.cos(self.orient) * self.lin_y) * DT
        if not (0.0 <= self.x <= SIZE and 0.0 <= self.y <= SIZE):
            # turtlesim reports the position on its screen, whose y points down
            self.frame.get_logger().warning(
                f"Oh no! I hit the wall! (Clamping from [x={self.x:f}, y={SIZE - self.y:f}])")
        self.x, self.y = max(0.0, min(self.x, SIZE)), max(0.0, min(self.y, SIZE))
        self.drawn = self.drawn or (self.pen_on and (self.x, self.y) != before)
        self.pose_pub.publish(Pose(x=self.x, y=self.y, theta=self.orient,
                                   linear_velocity=math.hypot(self.lin_x, self.lin_y), angular_velocity=self.ang))
        r, g, b = self.pen if self.drawn else self.frame.background()
        self.color_pub.publish(Color(r=r, g=g, b=b))


class TurtleFrame(Node):
    def __init__(self):
        super().__init__("turtlesim")
        for channel, value in (("Red", 69), ("Green", 86), ("Blue", 255)):
            self.declare_parameter(f"background_{channel[0].lower()}", value, ParameterDescriptor(
                description=f"{channel} channel of the background color",
                integer_range=[IntegerRange(from_value=0, to_value=255, step=1)]))
        self.declare_parameter("holonomic", False, ParameterDescriptor(
            description="If true, then turtles will be holonomic"))
        self.turtles = {}
        self.id_counter = 0
        self.started = False
        self.create_service(Empty, "clear", self.on_clear)
        self.create_service(Empty, "reset", self.on_reset)
        self.create_service(Spawn, "spawn", self.on_spawn)
        self.create_service(Kill, "kill", self.on_kill)
        self.get_logger().info(f"Starting turtlesim with node name {self.get_fully_qualified_name()}")
        self.spawn("", SIZE / 2.0, SIZE / 2.0, 0.0)
        self.create_timer(DT, self.on_update)

    def background(self):
        return tuple(self.get_parameter(f"background_{c}").value for c in "rgb")

    def spawn(self, name, x, y, theta):
        if not name:
            while True:
                self.id_counter += 1
                name = f"turtle{self.id_counter}"
                if name not in self.turtles:
                    break
        elif name in self.turtles:
            return ""
        self.turtles[name] = Turtle(self, name, x, y, theta)
        self.get_logger().info(f"Spawning turtle [{name}] at x=[{x:f}], y=[{y:f}], theta=[{theta:f}]")
        return name

    def on_spawn(self, request, response):
        name = self.spawn(request.name, request.x, request.y, request.theta)
        if not name:
            self.get_logger().error(f"A turtle named [{request.name}] already exists")
        response.name = name
        return response

    def on_kill(self, request, response):
        turtle = self.turtles.pop(request.name, None)
        if turtle is None:
            self.get_logger().error(f"Tried to kill turtle [{request.name}], which does not exist")
        else:
            turtle.destroy()
        return response

    def on_clear(self, request, response):
        self.get_logger().info("Clearing turtlesim.")
        for turtle in self.turtles.values():
            turtle.drawn = False
        return response

    def on_reset(self, request, response):
        self.get_logger().info("Resetting turtlesim.")
        for turtle in self.turtles.values():
            turtle.destroy()
        self.turtles.clear()
        self.id_counter = 0
        self.spawn("", SIZE / 2.0, SIZE / 2.0, 0.0)
        return response

    def on_update(self):
        if not self.started:  # turtlesim's first tick only notes the time
            self.started = True
            return
        now_ns = self.get_clock().now().nanoseconds
        for turtle in list(self.turtles.values()):
            turtle.update(now_ns)


def main():
    rclpy.init()
    try:
        rclpy.spin(TurtleFrame())
    except (KeyboardInterrupt, ExternalShutdownException):
        pass


main()
