import launch
import launch.actions
import launch.events
import launch_ros.actions
import launch_ros.event_handlers
import launch_ros.events
import launch_ros.events.lifecycle
import lifecycle_msgs.msg


def generate_launch_description():
    talker_node = launch_ros.actions.LifecycleNode(
        name='lc_talker', namespace='', package='lifecycle', executable='lifecycle_talker', output='screen')
    to_inactive = launch.actions.RegisterEventHandler(
        launch_ros.event_handlers.OnStateTransition(
            target_lifecycle_node=talker_node, goal_state='inactive',
            entities=[
                launch.actions.LogInfo(msg="node 'talker' reached the 'inactive' state, 'activating'."),
                launch.actions.EmitEvent(event=launch_ros.events.lifecycle.ChangeState(
                    lifecycle_node_matcher=launch.events.matches_action(talker_node),
                    transition_id=lifecycle_msgs.msg.Transition.TRANSITION_ACTIVATE)),
            ]))
    to_active = launch.actions.RegisterEventHandler(
        launch_ros.event_handlers.OnStateTransition(
            target_lifecycle_node=talker_node, start_state='activating', goal_state='active',
            entities=[
                launch.actions.LogInfo(msg="node 'talker' reached the 'active' state, launching 'listener'."),
                launch_ros.actions.Node(package='lifecycle', executable='lifecycle_listener', output='screen'),
            ]))
    configure = launch.actions.EmitEvent(event=launch_ros.events.lifecycle.ChangeState(
        lifecycle_node_matcher=launch.events.matches_action(talker_node),
        transition_id=lifecycle_msgs.msg.Transition.TRANSITION_CONFIGURE))
    return launch.LaunchDescription([to_inactive, to_active, talker_node, configure])
