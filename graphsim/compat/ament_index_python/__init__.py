"""ament_index_python: where a package's installed files are, for a program that reads its own package's
configuration, meshes or URDF (`get_package_share_directory('my_robot')`).

graphsim runs packages from their sources, without a build, so a package's share directory is its source
folder, which holds what colcon would install there (launch/, config/, urdf/): a folder of that name with a
package.xml in the colcon workspace around the program or the working directory (the folders
graphsim.compat searches for interface packages), else one of graphsim's standard packages
(graphsim.compat.executables). Launch files get the same answer through the launch file's own lookup.
"""

from graphsim.compat.ament_index_python.packages import (
    PackageNotFoundError,
    get_package_prefix,
    get_package_share_directory,
    get_package_share_path,
)

__all__ = ["PackageNotFoundError", "get_package_prefix", "get_package_share_directory", "get_package_share_path"]
