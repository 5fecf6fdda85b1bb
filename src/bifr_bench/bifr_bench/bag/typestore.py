"""The rosbags type store of the bench: ROS 2 Jazzy's types plus the installed interfaces.

rosbags knows the standard Jazzy messages. Every other type (bifr_msgs, or any interface
package on the ament index) is registered from its installed ``share/PKG/msg/NAME.msg``,
together with the types it depends on, the first time it is needed.
"""

from __future__ import annotations

from pathlib import Path

from ament_index_python.packages import PackageNotFoundError, get_package_share_directory
from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.store import Typestore

from bifr_bench.bag.errors import UnknownTypeError


def bench_typestore() -> Typestore:
    """Return a new type store with the Jazzy types and every bifr_msgs message."""
    store = get_typestore(Stores.ROS2_JAZZY)
    share = _share_of('bifr_msgs')
    if share is not None:
        for path in sorted((share / 'msg').glob('*.msg')):
            ensure_type(store, f'bifr_msgs/msg/{path.stem}')
    return store


def ensure_type(store: Typestore, type_name: str) -> None:
    """Register ``type_name`` (``pkg/msg/Name``) and its dependencies if the store lacks them.

    Raises:
        UnknownTypeError: the type's .msg file is not installed.
    """
    if type_name in store.fielddefs:
        return
    package, _, name = type_name.split('/')
    share = _share_of(package)
    path = share / 'msg' / f'{name}.msg' if share is not None else None
    if path is None or not path.is_file():
        raise UnknownTypeError(f'message type {type_name} is unknown: no {package}/msg/{name}.msg '
                       'is installed (is its package built and sourced?)')
    types = get_types_from_msg(path.read_text(), type_name)
    for _, description in types[type_name][1]:
        for dependency in _referenced_types(description):
            ensure_type(store, dependency)
    store.register(types)


def _referenced_types(field: object) -> list[str]:
    """Names of message types a rosbags field description refers to."""
    found: list[str] = []
    if isinstance(field, tuple):
        for item in field:
            if isinstance(item, str) and item.count('/') == 2:
                found.append(item)
            else:
                found.extend(_referenced_types(item))
    return found


def _share_of(package: str) -> Path | None:
    try:
        return Path(get_package_share_directory(package))
    except (PackageNotFoundError, ValueError):
        return None
