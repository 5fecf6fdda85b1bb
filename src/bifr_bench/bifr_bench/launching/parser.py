"""The subset of the ROS 2 XML launch format that ``bifr launch`` runs.

Tags (attributes; ``if``/``unless`` on every action):

* ``<launch>`` — the root.
* ``<arg name default description>`` with optional ``<choice value>`` children.
* ``<let name value>``.
* ``<include file>`` with ``<arg name value>`` children; the included file is evaluated in a
  scope of its own (its ``<arg>``/``<let>`` do not leak out).
* ``<group scoped>`` with any actions; ``scoped="false"`` lets its variables out.
* ``<push-ros-namespace namespace>`` (or ``push_ros_namespace``): namespace of the nodes after
  it in its group.
* ``<node pkg exec name namespace output args ros_args exec_name on_exit>`` with ``<param name
  value>``, ``<param from>``, ``<remap from to>`` and ``<env name value>`` children.
* ``<executable cmd name cwd output on_exit>`` with ``<env name value>`` children.

Every other tag or attribute is an error naming it — bifr never ignores part of a file.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from bifr_bench.launching.description import OUTPUTS, ArgumentSpec, LaunchPlan, ProcessSpec
from bifr_bench.launching.errors import LaunchError
from bifr_bench.launching.executables import find_executable
from bifr_bench.launching.substitutions import Scope, SubstitutionError, evaluate, split_command
from bifr_bench.launching.xml_tree import Element, parse_file

_CONDITIONS = frozenset({'if', 'unless'})
_ATTRIBUTES: dict[str, frozenset[str]] = {
    'launch': frozenset({'version'}),
    'arg': frozenset({'name', 'default', 'description'}) | _CONDITIONS,
    'let': frozenset({'name', 'value'}) | _CONDITIONS,
    'include': frozenset({'file'}) | _CONDITIONS,
    'group': frozenset({'scoped'}) | _CONDITIONS,
    'push-ros-namespace': frozenset({'namespace'}) | _CONDITIONS,
    'push_ros_namespace': frozenset({'namespace'}) | _CONDITIONS,
    'node': frozenset({'pkg', 'exec', 'name', 'namespace', 'output', 'args', 'ros_args',
                       'exec_name', 'on_exit'}) | _CONDITIONS,
    'executable': frozenset({'cmd', 'name', 'cwd', 'output', 'on_exit'}) | _CONDITIONS,
}
_CHILDREN: dict[str, dict[str, frozenset[str]]] = {
    'arg': {'choice': frozenset({'value'})},
    'include': {'arg': frozenset({'name', 'value'})},
    'node': {'param': frozenset({'name', 'value', 'from'}),
             'remap': frozenset({'from', 'to'}),
             'env': frozenset({'name', 'value'})},
    'executable': {'env': frozenset({'name', 'value'})},
}
_ACTIONS = ('arg', 'let', 'include', 'group', 'push-ros-namespace', 'push_ros_namespace',
            'node', 'executable')
_MAX_INCLUDE_DEPTH = 32


@dataclass
class _Context:
    """The state evaluation carries through a file: variables, namespace, where we are."""

    variables: dict[str, str]
    namespace: str
    path: Path
    depth: int = 0
    listing: bool = False  # only the declared arguments are wanted (--show-args)

    def scope(self) -> Scope:
        return Scope(self.variables, self.path)

    def child(self, path: Path | None = None) -> _Context:
        return _Context(dict(self.variables), self.namespace, path or self.path,
                        self.depth + (path is not None), self.listing)


def load(path: Path | str, arguments: Mapping[str, str] | None = None,
         listing: bool = False) -> LaunchPlan:
    """Evaluate a launch file into the processes it starts.

    Args:
        path: the XML launch file.
        arguments: ``name:=value`` arguments of the command line.
        listing: only collect the declared arguments (``--show-args``): a required argument
            that is not given is no error, no process is evaluated, and a condition that
            cannot be evaluated without it counts as true, so that every ``<arg>`` of the
            file and of the files it includes is listed — once per name, as ros2 launch's
            ``LaunchDescription.get_launch_arguments`` lists them.

    Raises:
        LaunchError: anything bifr cannot run, with file and line.
    """
    path = Path(path).resolve()
    arguments = dict(arguments or {})
    plan = LaunchPlan()
    context = _Context(dict(arguments), '', path, listing=listing)
    _load_file(path, context, plan)
    declared = {argument.name for argument in plan.arguments}
    undeclared = sorted(set(arguments) - declared)
    if undeclared:
        raise LaunchError(f"argument(s) {', '.join(undeclared)} given but not declared by the "
                          f"launch file (it declares: {', '.join(sorted(declared)) or 'none'})",
                          path)
    return plan


def _load_file(path: Path, context: _Context, plan: LaunchPlan) -> None:
    if path.suffix != '.xml':
        kind = {'.py': 'Python', '.yaml': 'YAML', '.yml': 'YAML'}.get(path.suffix)
        raise LaunchError(f'{kind + " launch files are" if kind else "this file type is"} not '
                          'supported by bifr launch; use the XML format (*.launch.xml)', path)
    root = parse_file(path)
    if root.tag != 'launch':
        raise root.error(f'the root tag is <{root.tag}>, not <launch>')
    _check_attributes(root)
    _actions(root.children, context, plan)


def _check_attributes(element: Element, allowed: frozenset[str] | None = None) -> None:
    allowed = _ATTRIBUTES[element.tag] if allowed is None else allowed
    unknown = sorted(set(element.attributes) - allowed)
    if unknown:
        raise element.error(f"attribute(s) {', '.join(unknown)} of <{element.tag}> not "
                            f"supported by bifr launch (supported: {', '.join(sorted(allowed))})")


def _check_children(element: Element) -> None:
    allowed = _CHILDREN.get(element.tag, {})
    for child in element.children:
        if child.tag not in allowed:
            inside = ', '.join(f'<{t}>' for t in allowed) or 'nothing'
            raise child.error(f'unsupported tag <{child.tag}> in <{element.tag}> (bifr launch '
                              f'supports {inside} there)')
        _check_attributes(child, allowed[child.tag])


def _value(element: Element, name: str, context: _Context, default: str | None = None,
           required: bool = True) -> str | None:
    raw = element.attributes.get(name)
    if raw is None:
        if required and default is None:
            raise element.error(f'<{element.tag}> needs the attribute {name}')
        return default
    try:
        return evaluate(raw, context.scope())
    except SubstitutionError as error:
        raise element.error(f'{name}="{raw}": {error}') from error


def _required(element: Element, name: str, context: _Context) -> str:
    value = _value(element, name, context)
    assert value is not None
    return value


def _boolean(element: Element, name: str, text: str) -> bool:
    lowered = text.strip().lower()
    if lowered in ('true', '1'):
        return True
    if lowered in ('false', '0'):
        return False
    raise element.error(f'{name}="{text}" is not a boolean (true, false, 1 or 0)')


def _enabled(element: Element, context: _Context) -> bool:
    if 'if' in element.attributes and 'unless' in element.attributes:
        raise element.error(f'<{element.tag}> has both if and unless')
    if 'if' in element.attributes:
        return _boolean(element, 'if', _required(element, 'if', context))
    if 'unless' in element.attributes:
        return not _boolean(element, 'unless', _required(element, 'unless', context))
    return True


def _actions(elements: list[Element], context: _Context, plan: LaunchPlan) -> None:
    for element in elements:
        if element.tag not in _ACTIONS:
            raise element.error(f'unsupported tag <{element.tag}> (bifr launch supports: '
                                + ', '.join(f'<{t}>' for t in _ACTIONS) + ')')
        _check_attributes(element)
        if element.tag != 'group':
            _check_children(element)
        if context.listing and element.tag in ('node', 'executable'):
            continue
        try:
            enabled = _enabled(element, context)
        except LaunchError:
            if not context.listing:
                raise
            enabled = True
        if not enabled:
            continue
        if context.listing and element.tag == 'let':
            try:
                _let(element, context, plan)
            except LaunchError:
                pass  # its value needs an argument not given: nothing to list depends on it
            continue
        handler = _HANDLERS[element.tag]
        handler(element, context, plan)


def _arg(element: Element, context: _Context, plan: LaunchPlan) -> None:
    name = _required(element, 'name', context)
    try:
        default = _value(element, 'default', context, required=False)
    except LaunchError:
        if not context.listing:
            raise
        default = element.attributes['default']  # it needs an argument not given: as written
    choices = tuple(_required(c, 'value', context) for c in element.children)
    if name not in context.variables:
        if default is None and not context.listing:
            raise element.error(f"argument '{name}' has no default and was not given: "
                                f'add {name}:=VALUE')
        if default is not None:
            context.variables[name] = default
    if choices and name in context.variables and context.variables[name] not in choices:
        raise element.error(f"argument '{name}' is '{context.variables[name]}'; "
                            f"choose from {', '.join(choices)}")
    description = element.attributes.get('description', '')
    if any(declared.name == name for declared in plan.arguments):
        return  # declared again (an included file): listed once, as ros2 launch lists it
    plan.arguments.append(ArgumentSpec(name, default, description, choices,
                                       f'{element.path}:{element.line}'))


def _let(element: Element, context: _Context, plan: LaunchPlan) -> None:
    context.variables[_required(element, 'name', context)] = _required(element, 'value', context)


def _include(element: Element, context: _Context, plan: LaunchPlan) -> None:
    file = Path(_required(element, 'file', context))
    if not file.is_absolute():
        file = element.path.parent / file
    if not file.is_file():
        raise element.error(f'included file {file} does not exist')
    if context.depth >= _MAX_INCLUDE_DEPTH:
        raise element.error(f'includes nest deeper than {_MAX_INCLUDE_DEPTH} (a cycle?)')
    child = context.child(file.resolve())
    for argument in element.children:
        try:
            child.variables[_required(argument, 'name', context)] = _required(argument, 'value',
                                                                              context)
        except LaunchError:
            if not context.listing:
                raise
    _load_file(file.resolve(), child, plan)


def _group(element: Element, context: _Context, plan: LaunchPlan) -> None:
    scoped = _boolean(element, 'scoped', _value(element, 'scoped', context, default='true')
                      or 'true')
    _actions(element.children, context.child() if scoped else context, plan)


def _push_namespace(element: Element, context: _Context, plan: LaunchPlan) -> None:
    context.namespace = _join_namespace(context.namespace,
                                        _required(element, 'namespace', context))


def _join_namespace(base: str, namespace: str) -> str:
    if namespace.startswith('/'):
        return namespace.rstrip('/') or '/'
    parts = [p for p in (base.strip('/') + '/' + namespace.strip('/')).split('/') if p]
    return '/' + '/'.join(parts) if parts else ''


def _output(element: Element, context: _Context) -> str:
    output = _value(element, 'output', context, default='log') or 'log'
    if output not in OUTPUTS:
        raise element.error(f'output="{output}": choose from {", ".join(OUTPUTS)}')
    return output


def _on_exit(element: Element, context: _Context) -> bool:
    on_exit = _value(element, 'on_exit', context, required=False)
    if on_exit is not None and on_exit != 'shutdown':
        raise element.error(f'on_exit="{on_exit}": bifr launch supports on_exit="shutdown" only')
    return on_exit == 'shutdown'


def _env(element: Element, context: _Context) -> tuple[tuple[str, str], ...]:
    return tuple((_required(e, 'name', context), _required(e, 'value', context))
                 for e in element.children if e.tag == 'env')


def _split(element: Element, name: str, context: _Context) -> list[str]:
    """A command-line attribute split as ros2 launch splits it (literal text, then
    substitution: see substitutions.split_command)."""
    raw = element.attributes.get(name)
    if raw is None:
        return []
    try:
        return split_command(raw, context.scope())
    except SubstitutionError as error:
        raise element.error(f'{name}="{raw}": {error}') from error


def _node(element: Element, context: _Context, plan: LaunchPlan) -> None:
    package = _required(element, 'pkg', context)
    executable = _required(element, 'exec', context)
    try:
        path = find_executable(package, executable)
    except LaunchError as error:
        raise element.error(str(error)) from error
    name = _value(element, 'name', context, required=False)
    namespace = _value(element, 'namespace', context, required=False)
    namespace = _join_namespace(context.namespace, namespace) if namespace is not None \
        else context.namespace
    ros_args: list[str] = []
    if name:
        ros_args += ['-r', f'__node:={name}']
    if namespace:
        ros_args += ['-r', f'__ns:={namespace}']
    for child in element.children:
        if child.tag == 'param':
            ros_args += _param(child, context)
        elif child.tag == 'remap':
            ros_args += ['-r', f"{_required(child, 'from', context)}:="
                               f"{_required(child, 'to', context)}"]
    ros_args += _split(element, 'ros_args', context)
    argv = [str(path), *_split(element, 'args', context)]
    if ros_args:
        argv += ['--ros-args', *ros_args]
    label = _value(element, 'exec_name', context, required=False) or name or executable
    plan.processes.append(ProcessSpec(
        name=label, argv=tuple(argv), env=_env(element, context), output=_output(element, context),
        shutdown_on_exit=_on_exit(element, context), source=f'{element.path}:{element.line}'))


def _param(element: Element, context: _Context) -> list[str]:
    has_name, has_from = 'name' in element.attributes, 'from' in element.attributes
    if has_name == has_from:
        raise element.error('<param> takes either name and value, or from')
    if has_from:
        file = Path(_required(element, 'from', context))
        if not file.is_absolute():
            file = element.path.parent / file
        if not file.is_file():
            raise element.error(f'parameter file {file} does not exist')
        return ['--params-file', str(file)]
    if 'value' not in element.attributes:
        raise element.error('<param name=...> needs a value (nested <param> groups are not '
                            'supported by bifr launch)')
    value = _required(element, 'value', context)
    # The ROS command line cannot take `name:=` with nothing after it; an empty value is
    # the empty string, as ros2 launch passes it.
    return ['-p', f"{_required(element, 'name', context)}:={value if value else repr('')}"]


def _executable(element: Element, context: _Context, plan: LaunchPlan) -> None:
    argv = _split(element, 'cmd', context)
    if not argv:
        raise element.error('<executable> needs a non-empty cmd')
    cwd = _value(element, 'cwd', context, required=False)
    label = _value(element, 'name', context, required=False) or Path(argv[0]).name
    plan.processes.append(ProcessSpec(
        name=label, argv=tuple(argv), env=_env(element, context),
        cwd=Path(cwd) if cwd else None, output=_output(element, context),
        shutdown_on_exit=_on_exit(element, context), source=f'{element.path}:{element.line}'))


_HANDLERS = {
    'arg': _arg,
    'let': _let,
    'include': _include,
    'group': _group,
    'push-ros-namespace': _push_namespace,
    'push_ros_namespace': _push_namespace,
    'node': _node,
    'executable': _executable,
}
