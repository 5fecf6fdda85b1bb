"""The bench's per-robot configuration files (robot, bench, aerodynamics, sensors)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from bifr_model.config import MODELS, yaml_problem

from bifr_bench.errors import StartupError

ROBOT_MODELS = MODELS  # a configuration file is installed for each


def default_config_path(robot_model: str) -> Path:
    """The installed configuration file of Model A or B."""
    from ament_index_python.packages import get_package_share_directory

    return (Path(get_package_share_directory('bifr_bench')) / 'config'
            / f'model_{robot_model}.yaml')


def resolve_config_path(robot_model: str, config_file: str) -> Path:
    """``config_file`` if given, else the installed file of ``robot_model``."""
    return Path(config_file) if config_file else default_config_path(robot_model)


def node_section(path: Path, *keys: str) -> dict[str, Any]:
    """Return the section ``keys`` (e.g. ``sensors``, ``load_cell``) of a file ({} if absent).

    Raises:
        StartupError: the file cannot be read or is not a mapping.
    """
    try:
        content = yaml.safe_load(Path(path).read_text())
    except OSError as error:
        raise StartupError(f'config_file {str(path)!r}: cannot read ({error.strerror})') \
            from error
    except yaml.YAMLError as error:
        raise StartupError(f'config_file {str(path)!r}: not valid YAML '
                           f'({yaml_problem(error)})') from error
    if not isinstance(content, dict):
        raise StartupError(f'config_file {str(path)!r}: expected a mapping of sections')
    section: Any = content
    for key in keys:
        section = section.get(key) or {}
        if not isinstance(section, dict):
            raise StartupError(f'config_file {str(path)!r}: {".".join(keys)} is not a mapping')
    return section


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
        message = str(error)
        for prefix in (f'{path}: ', f'{str(path)!r}: '):
            message = message.removeprefix(prefix)
        raise StartupError(f'config_file {str(path)!r}: {message}') from error
