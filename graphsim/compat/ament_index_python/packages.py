"""ament_index_python.packages: a package's share directory (its source folder) and prefix."""

from __future__ import annotations

import os
import pathlib


class PackageNotFoundError(KeyError):
    pass


def _search_paths() -> list[str]:
    from graphsim.compat import _workspace_folders

    return _workspace_folders()


def _package_folder(package_name: str) -> str:
    if not isinstance(package_name, str) or not package_name:
        raise ValueError(f"a package name is a non-empty string, got {package_name!r}")
    searched = _search_paths()
    for folder in searched:
        candidate = os.path.join(folder, package_name)
        if os.path.isfile(os.path.join(candidate, "package.xml")):
            return candidate
    from graphsim.compat.executables import HERE

    shipped = HERE / package_name
    if package_name.isidentifier() and shipped.is_dir():
        return str(shipped)
    raise PackageNotFoundError(f"package '{package_name}' not found, searching: {searched}")  # ament's words


def get_package_share_directory(package_name: str, print_warning: bool = True) -> str:
    """The package's share directory: here its source folder (a folder of that name with a package.xml)."""
    return _package_folder(package_name)


def get_package_share_path(package_name: str, print_warning: bool = True) -> pathlib.Path:
    return pathlib.Path(_package_folder(package_name))


def get_package_prefix(package_name: str) -> str:
    """The folder that holds the package (an install prefix holds share/PACKAGE; a source tree holds the
    package itself)."""
    return os.path.dirname(_package_folder(package_name))
