"""Substitutions of the ROS 2 XML launch format: ``$(name arg ...)`` in attribute values.

Supported: ``$(var NAME)``, ``$(env NAME [DEFAULT])``, ``$(find-pkg-share PKG)``,
``$(find-pkg-prefix PKG)`` and ``$(dirname)`` (the directory of the current launch file).
Arguments may be single-quoted and may hold substitutions themselves. Anything else
(``$(eval ...)``, ``$(command ...)``, ``$(anon ...)``, ...) is an error naming it.
"""

from __future__ import annotations

import os
import shlex
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

from ament_index_python.packages import (
    PackageNotFoundError,
    get_package_prefix,
    get_package_share_directory,
)

SUPPORTED = ('var', 'env', 'find-pkg-share', 'find-pkg-prefix', 'dirname')


class SubstitutionError(ValueError):
    """A substitution bifr cannot evaluate; the message says which and why."""


@dataclass(frozen=True)
class Scope:
    """What substitutions see: the launch variables and the current file."""

    variables: Mapping[str, str]
    path: Path


def evaluate(text: str, scope: Scope) -> str:
    """``text`` with every substitution replaced by its value.

    Raises:
        SubstitutionError: an unsupported or malformed substitution, an unset variable, an
            unknown package.
    """
    value, end = _text(text, 0, scope, stop='')
    assert end == len(text)
    return value


def split_command(text: str, scope: Scope) -> list[str]:
    """A command line (``<executable cmd>``, ``<node args>``) as ros2 launch splits it.

    As launch's ``ExecuteProcess._parse_cmdline`` (launch 3.4, Jazzy): each piece of literal
    text is split like a shell line (``shlex``) *before* substitution, and a substitution's
    value is never split: ``-o $(var bag)`` is two arguments whatever spaces the bag path
    holds. A piece touching a substitution (``$(var d)/x``) joins its argument; white space
    ends it. A quote is part of one piece, so a quote around a substitution is an error, as
    upstream (``'$(var a)'``: no closing quotation).

    Raises:
        SubstitutionError: a malformed substitution or an unbalanced quote in a piece.
    """
    arguments: list[str] = []
    current: list[str] = []

    def close() -> None:
        nonlocal current
        if current:  # a substitution whose value is empty is an (empty) argument
            arguments.append(''.join(current))
        current = []

    for literal, piece in _pieces(text, scope):
        if not literal:
            current.append(piece)
            continue
        try:
            tokens = shlex.split(piece)
        except ValueError as error:
            raise SubstitutionError(f"{error} in '{piece}' (a quote cannot span a "
                                    'substitution)') from error
        if not tokens:  # white space only: it separates two substitutions
            close()
            continue
        if piece[0].isspace() and current:
            close()
        current.append(tokens[0])
        if len(tokens) > 1:
            close()
            arguments.extend(tokens[1:-1])
            current.append(tokens[-1])
        if piece[-1].isspace():
            close()
    close()
    return arguments


def _pieces(text: str, scope: Scope) -> list[tuple[bool, str]]:
    """``text`` as pieces: (True, literal text) and (False, a substitution's value)."""
    pieces: list[tuple[bool, str]] = []
    literal: list[str] = []
    i = 0
    while i < len(text):
        if text.startswith('$(', i):
            if literal:
                pieces.append((True, ''.join(literal)))
                literal = []
            value, i = _substitution(text, i + 2, scope)
            pieces.append((False, value))
        else:
            literal.append(text[i])
            i += 1
    if literal:
        pieces.append((True, ''.join(literal)))
    return pieces


def _text(text: str, i: int, scope: Scope, stop: str) -> tuple[str, int]:
    """Evaluate from ``i`` up to (not including) a character in ``stop`` at nesting level 0."""
    out: list[str] = []
    while i < len(text):
        if text.startswith('$(', i):
            value, i = _substitution(text, i + 2, scope)
            out.append(value)
        elif text[i] in stop:
            break
        else:
            out.append(text[i])
            i += 1
    return ''.join(out), i


def _substitution(text: str, i: int, scope: Scope) -> tuple[str, int]:
    start = i
    while i < len(text) and not text[i].isspace() and text[i] != ')':
        i += 1
    name = text[start:i]
    args: list[str] = []
    while True:
        while i < len(text) and text[i].isspace():
            i += 1
        if i >= len(text):
            raise SubstitutionError(f"unterminated substitution '$({text[start:]}'")
        if text[i] == ')':
            i += 1
            break
        if text[i] == "'":
            end = text.find("'", i + 1)
            if end < 0:
                raise SubstitutionError(f"unterminated quote in '$({text[start:]}'")
            args.append(evaluate(text[i + 1:end], scope))
            i = end + 1
        else:
            value, i = _text(text, i, scope, stop=' \t\n)')
            args.append(value)
    return _apply(name, args, scope), i


def _apply(name: str, args: list[str], scope: Scope) -> str:
    handler = _HANDLERS.get(name)
    if handler is None:
        hint = (' (bifr launch evaluates no Python; use <arg>/<let> and $(var ...))'
                if name == 'eval' else '')
        raise SubstitutionError(f"substitution '$({name} ...)' is not supported by bifr "
                                f"launch{hint}; supported: {', '.join(SUPPORTED)}")
    return handler(args, scope)


def _arity(name: str, args: list[str], low: int, high: int) -> None:
    if not low <= len(args) <= high:
        wanted = str(low) if low == high else f'{low} to {high}'
        raise SubstitutionError(f'$({name}) takes {wanted} argument(s), not {len(args)}')


def _var(args: list[str], scope: Scope) -> str:
    _arity('var', args, 1, 1)
    if args[0] not in scope.variables:
        known = ', '.join(sorted(scope.variables)) or 'none'
        raise SubstitutionError(f"launch variable '{args[0]}' is not set (set: {known})")
    return scope.variables[args[0]]


def _env(args: list[str], scope: Scope) -> str:
    _arity('env', args, 1, 2)
    value = os.environ.get(args[0], args[1] if len(args) == 2 else None)
    if value is None:
        raise SubstitutionError(f"environment variable '{args[0]}' is not set "
                                f"(give a default: $(env {args[0]} DEFAULT))")
    return value


def _package(function: Callable[[str], str], name: str) -> Callable[[list[str], Scope], str]:
    def find(args: list[str], scope: Scope) -> str:
        _arity(name, args, 1, 1)
        try:
            return function(args[0])
        except (PackageNotFoundError, ValueError) as error:
            raise SubstitutionError(f"$({name} {args[0]}): package '{args[0]}' not found "
                                    '(is it built and sourced?)') from error
    return find


def _dirname(args: list[str], scope: Scope) -> str:
    _arity('dirname', args, 0, 0)
    return str(scope.path.parent)


_HANDLERS: dict[str, Callable[[list[str], Scope], str]] = {
    'var': _var,
    'env': _env,
    'find-pkg-share': _package(get_package_share_directory, 'find-pkg-share'),
    'find-pkg-prefix': _package(get_package_prefix, 'find-pkg-prefix'),
    'dirname': _dirname,
}
