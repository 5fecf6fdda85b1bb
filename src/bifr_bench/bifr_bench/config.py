"""The bench's per-robot configuration files (robot, bench, aerodynamics, sensors).

The installed file of each robot (``share/bifr_bench/config/model_<M>.yaml``) is an overlay
of bifr_model's default of that robot (``model: <M>``, see :mod:`bifr_model.config`): it
holds only what the bench adds — ``uncertainty``, ``simulation``, ``sensors`` — and takes
every robot, bench and aerodynamics value from bifr_model, so that each exists once. Every
reader here (and bifr_model's) sees the merged document.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from bifr_model.config import MODELS, read_document
from bifr_model.errors import ConfigError

from bifr_bench.errors import StartupError
from bifr_bench.parameters import Parameter

ROBOT_MODELS = MODELS  # a configuration file is installed for each


def config_parameters(config_file_use: str = '',
                      robot_model_description: str = 'robot on the bench, selects the default '
                                                     'config_file') -> list[Parameter]:
    """The two parameters of a node that pick its configuration file
    (:func:`resolve_config_path`): ``robot_model`` and ``config_file``.

    Args:
        config_file_use: what the node reads in the file, appended to config_file's
            description (e.g. ``': rod length, masses'``).
        robot_model_description: robot_model's description.
    """
    return [Parameter('robot_model', 'A', robot_model_description, choices=ROBOT_MODELS),
            Parameter('config_file', '', 'per-robot configuration file (empty: the installed '
                      'one of robot_model)' + config_file_use)]


def bench_config_path(robot_model: str) -> Path:
    """The installed bench configuration file of Model A or B (an overlay of bifr_model's
    default, :func:`bifr_model.config.default_config_path`)."""
    from ament_index_python.packages import get_package_share_directory

    return (Path(get_package_share_directory('bifr_bench')) / 'config'
            / f'model_{robot_model}.yaml')


def resolve_config_path(robot_model: str, config_file: str) -> Path:
    """``config_file`` if given, else the installed file of ``robot_model``."""
    return Path(config_file) if config_file else bench_config_path(robot_model)


def node_section(path: Path | str, *keys: str) -> dict[str, Any]:
    """Return the section ``keys`` (e.g. ``sensors``, ``load_cell``) of a file ({} if absent).

    The first key is a top-level section (as :func:`bifr_model.config.read_section` reads
    it, an overlay resolved), the others nested mappings in it.

    Raises:
        StartupError: the file cannot be read, is not a mapping, or a section is not one.
    """
    return node_sections(path, keys)[0]


def node_sections(path: Path | str, *sections: tuple[str, ...]) -> list[dict[str, Any]]:
    """``node_section(path, *keys)`` of each ``keys`` in ``sections``, the file read once.

    Raises:
        StartupError: as ``node_section``.
    """
    try:
        document = read_document(path)
        if not isinstance(document, Mapping):
            raise ConfigError(f'{path}: the configuration must be a mapping of sections')
    except ConfigError as error:
        raise StartupError(f'config_file {str(path)!r}: {_without_path(str(error), path)}') \
            from error
    result = []
    for keys in sections:
        section: Any = document.get(keys[0], {})
        if not isinstance(section, Mapping):
            raise StartupError(f'config_file {str(path)!r}: section {keys[0]!r} = '
                               f'{section!r} is not a mapping')
        section = dict(section)
        for key in keys[1:]:
            section = section.get(key) or {}
            if not isinstance(section, dict):
                raise StartupError(f'config_file {str(path)!r}: {".".join(keys)} is not a '
                                   'mapping')
        result.append(dict(section))
    return result


def _without_path(message: str, path: Path | str) -> str:
    """bifr_model's message without its leading file name (the caller names the file)."""
    for prefix in (f'{path}: ', f'{str(path)!r}: ', f'{str(path)!r} '):
        if message.startswith(prefix):
            return message.removeprefix(prefix)
    return message


def load_model_config(path: Path) -> Any:
    """The robot, bench and aerodynamics of a configuration file, as bifr_model reads them.

    Raises:
        StartupError: the file is missing or a value is invalid (the message names it).
    """
    from bifr_model.config import load_config
    from bifr_model.errors import ConfigError

    try:
        return load_config(path)
    except (ConfigError, OSError) as error:
        # bifr_model's messages start with the file's name already.
        raise StartupError(f'config_file {str(path)!r}: {_without_path(str(error), path)}') \
            from error
