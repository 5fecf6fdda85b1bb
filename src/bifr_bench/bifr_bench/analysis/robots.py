"""The robot configuration behind a bag: the installed file of its model, or a given one."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from bifr_model.config import MODELS, BenchModelConfig, load_config
from bifr_model.errors import ConfigError

from bifr_bench.analysis.errors import AnalysisError

#: The paper's spanwise stations r/R of each robot in its Δv vs r·φ̇ figure.
PAPER_STATIONS: Mapping[str, tuple[float, ...]] = {'A': (0.25, 0.35), 'B': (0.15,)}


def config_path(robot_model: str, overrides: Mapping[str, Path] | None = None) -> Path:
    """The configuration file of ``robot_model``: ``overrides[model]`` or the installed one."""
    if overrides and robot_model in overrides:
        return Path(overrides[robot_model])
    from bifr_bench.config import bench_config_path

    return bench_config_path(robot_model)


def robot_config(robot_model: str, overrides: Mapping[str, Path] | None = None
                 ) -> BenchModelConfig:
    """Load the configuration of ``robot_model`` and check that it is that robot's.

    Raises:
        AnalysisError: the file is unreadable, invalid, or of another robot.
    """
    path = config_path(robot_model, overrides)
    try:
        config = load_config(path)
    except ConfigError as error:
        raise AnalysisError(str(error)) from error
    if config.robot.model != robot_model:
        raise AnalysisError(f'{path} configures Model {config.robot.model}, but the bag is '
                            f'of Model {robot_model}')
    return config


def parse_config_overrides(words: list[str] | None) -> dict[str, Path]:
    """``['A=file.yaml', ...]`` → ``{'A': Path('file.yaml')}``.

    Raises:
        AnalysisError: a word that is not MODEL=FILE with MODEL A or B.
    """
    overrides: dict[str, Path] = {}
    for word in words or []:
        model, sep, path = word.partition('=')
        if not sep or model not in MODELS or not path:
            raise AnalysisError(f'--config {word!r}: expected MODEL=FILE with MODEL A or B')
        overrides[model] = Path(path)
    return overrides
