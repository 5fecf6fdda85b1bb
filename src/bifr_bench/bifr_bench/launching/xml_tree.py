"""XML launch files as a tree of elements that remember their file and line."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from xml.parsers import expat

from bifr_bench.launching.errors import LaunchError


@dataclass
class Element:
    """One XML element: tag, attributes, children, and where it is."""

    tag: str
    attributes: dict[str, str]
    path: Path
    line: int
    children: list[Element] = field(default_factory=list)

    def error(self, message: str) -> LaunchError:
        """A ``LaunchError`` located at this element."""
        return LaunchError(message, self.path, self.line)


def parse_file(path: Path) -> Element:
    """Parse an XML file into its root ``Element``.

    Raises:
        LaunchError: the file cannot be read or is no well-formed XML.
    """
    try:
        data = path.read_bytes()
    except OSError as error:
        raise LaunchError(f'cannot read launch file: {error.strerror}', path) from error
    parser = expat.ParserCreate()
    stack: list[Element] = []
    roots: list[Element] = []

    def start(tag: str, attributes: dict[str, str]) -> None:
        element = Element(tag, dict(attributes), path, parser.CurrentLineNumber)
        (stack[-1].children if stack else roots).append(element)
        stack.append(element)

    def end(tag: str) -> None:
        stack.pop()

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    try:
        parser.Parse(data, True)
    except expat.ExpatError as error:
        raise LaunchError(f'not well-formed XML: {expat.errors.messages[error.code]}', path,
                          error.lineno) from error
    return roots[0]
