"""rclpy.parameter_client: AsyncParameterClient, another node's parameters through its parameter services."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from graphsim.msgs import rcl_interfaces as rcl
from graphsim.qos import QoSProfile, qos_profile_parameter_events, qos_profile_services_default
from graphsim.transport.parameters import Parameter


class AsyncParameterClient:
    """Calls `remote_node_name`'s parameter services (a relative name is in this node's namespace); every
    call returns the service's Future."""

    def __init__(self, node: Any, remote_node_name: str, qos_profile: QoSProfile = qos_profile_services_default,
                 callback_group: Any = None) -> None:
        self.node = node
        self.remote_node_name = remote_node_name

        def client(srv_type: Any, service: str) -> Any:
            return node.create_client(srv_type, f"{remote_node_name}/{service}", qos_profile=qos_profile,
                                      callback_group=callback_group)

        self._get_parameter_client = client(rcl.GetParameters, "get_parameters")
        self._list_parameter_client = client(rcl.ListParameters, "list_parameters")
        self._set_parameter_client = client(rcl.SetParameters, "set_parameters")
        self._get_parameter_types_client = client(rcl.GetParameterTypes, "get_parameter_types")
        self._describe_parameters_client = client(rcl.DescribeParameters, "describe_parameters")
        self._set_parameters_atomically_client = client(rcl.SetParametersAtomically, "set_parameters_atomically")
        self._clients = (self._get_parameter_client, self._list_parameter_client, self._set_parameter_client,
                         self._get_parameter_types_client, self._describe_parameters_client,
                         self._set_parameters_atomically_client)

    def services_are_ready(self) -> bool:
        return all(c.service_is_ready() for c in self._clients)

    def wait_for_services(self, timeout_sec: float | None = None) -> bool:
        """True once every parameter service of the remote node is there; False after timeout_sec."""
        if timeout_sec is None:
            return all(c.wait_for_service() for c in self._clients)
        end = self.node.get_clock().now().nanoseconds + round(timeout_sec * 1e9)
        for c in self._clients:
            left = (end - self.node.get_clock().now().nanoseconds) / 1e9
            if not c.wait_for_service(timeout_sec=max(0.0, left)):
                return False
        return True

    def list_parameters(self, prefixes: list[str] | None = None, depth: int | None = None,
                        callback: Callable[[Any], None] | None = None) -> Any:
        request = rcl.ListParameters.Request(prefixes=list(prefixes or []), depth=depth or 0)
        return self._call(self._list_parameter_client, request, callback)

    def get_parameters(self, names: list[str], callback: Callable[[Any], None] | None = None) -> Any:
        return self._call(self._get_parameter_client, rcl.GetParameters.Request(names=list(names)), callback)

    def set_parameters(self, parameters: Sequence[Any], callback: Callable[[Any], None] | None = None) -> Any:
        request = rcl.SetParameters.Request(parameters=[_as_msg(p) for p in parameters])
        return self._call(self._set_parameter_client, request, callback)

    def describe_parameters(self, names: list[str], callback: Callable[[Any], None] | None = None) -> Any:
        return self._call(self._describe_parameters_client, rcl.DescribeParameters.Request(names=list(names)),
                          callback)

    def get_parameter_types(self, names: list[str], callback: Callable[[Any], None] | None = None) -> Any:
        return self._call(self._get_parameter_types_client, rcl.GetParameterTypes.Request(names=list(names)),
                          callback)

    def set_parameters_atomically(self, parameters: Sequence[Any],
                                  callback: Callable[[Any], None] | None = None) -> Any:
        request = rcl.SetParametersAtomically.Request(parameters=[_as_msg(p) for p in parameters])
        return self._call(self._set_parameters_atomically_client, request, callback)

    def delete_parameters(self, names: list[str], callback: Callable[[Any], None] | None = None) -> Any:
        """Set each to NOT_SET: the remote node undeclares it if it is dynamically typed."""
        return self.set_parameters([Parameter(n, Parameter.Type.NOT_SET) for n in names], callback)

    def load_parameter_file(self, parameter_file: str, use_wildcard: bool = False,
                            callback: Callable[[Any], None] | None = None) -> Any:
        from graphsim.compat.rclpy.parameter import parameter_dict_from_yaml_file

        return self.set_parameters(list(parameter_dict_from_yaml_file(parameter_file, use_wildcard).values()),
                                   callback)

    def load_parameter_file_atomically(self, parameter_file: str, use_wildcard: bool = False,
                                       callback: Callable[[Any], None] | None = None) -> Any:
        from graphsim.compat.rclpy.parameter import parameter_dict_from_yaml_file

        params = list(parameter_dict_from_yaml_file(parameter_file, use_wildcard).values())
        return self.set_parameters_atomically(params, callback)

    def on_parameter_event(self, callback: Callable[[Any], None],
                           qos_profile: QoSProfile = qos_profile_parameter_events, callback_group: Any = None) -> Any:
        """A subscription to /parameter_events (every node's, as in rclpy)."""
        return self.node.create_subscription(rcl.ParameterEvent, "/parameter_events", callback, qos_profile,
                                             callback_group=callback_group)

    def destroy(self) -> None:
        for c in self._clients:
            self.node.destroy_client(c)

    @staticmethod
    def _call(client: Any, request: Any, callback: Callable[[Any], None] | None) -> Any:
        future = client.call_async(request)
        if callback is not None:
            future.add_done_callback(callback)
        return future


def _as_msg(parameter: Any) -> Any:
    return parameter.to_parameter_msg() if isinstance(parameter, Parameter) else parameter


__all__ = ["AsyncParameterClient"]
