"""The report as one self-contained HTML page: figures embedded as base64 PNG, no
external resource, so the file can be mailed, archived or opened offline."""

from __future__ import annotations

import base64
import html
from collections.abc import Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class Section:
    """One figure of the page.

    Attributes:
        title: heading. caption: one sentence under the figure. png: the image.
        name: file name of the PNG beside the page (shown as a link).
    """

    title: str
    caption: str
    png: bytes
    name: str


_STYLE = """
body { font-family: sans-serif; max-width: 1100px; margin: 1em auto; padding: 0 1em;
       color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1.5em; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.3em 0.6em; text-align: right; }
th { background: #eee; }
td:first-child { text-align: center; }
figure { margin: 0 0 2em; }
img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.9em; color: #444; }
code { font-size: 0.9em; }
"""


def _markdown_rows(markdown: str) -> list[list[str]]:
    rows = []
    for line in markdown.strip().splitlines():
        cells = [c.strip() for c in line.strip().strip('|').split('|')]
        if all(set(c) <= set('-:') for c in cells):
            continue
        rows.append(cells)
    return rows


def table_html(markdown: str) -> str:
    """A Markdown pipe table as an HTML table (first row: header)."""
    rows = _markdown_rows(markdown)
    head = ''.join(f'<th>{html.escape(c)}</th>' for c in rows[0])
    body = ''.join('<tr>' + ''.join(f'<td>{html.escape(c)}</td>' for c in row) + '</tr>\n'
                   for row in rows[1:])
    return f'<table>\n<thead><tr>{head}</tr></thead>\n<tbody>\n{body}</tbody>\n</table>'


def report_page(title: str, intro: Sequence[str], tables: Sequence[tuple[str, str]],
                sections: Sequence[Section], bags: Sequence[str]) -> str:
    """The whole page.

    Args:
        title: page title. intro: paragraphs (plain text). tables: (heading, Markdown
            table). sections: the figures. bags: the bags the report was made from.
    """
    parts = ['<!DOCTYPE html>', '<html lang="en">', '<head>', '<meta charset="utf-8">',
             f'<title>{html.escape(title)}</title>', f'<style>{_STYLE}</style>', '</head>',
             '<body>', f'<h1>{html.escape(title)}</h1>']
    parts += [f'<p>{html.escape(p)}</p>' for p in intro]
    for heading, markdown in tables:
        parts += [f'<h2>{html.escape(heading)}</h2>', table_html(markdown)]
    for section in sections:
        data = base64.b64encode(section.png).decode('ascii')
        parts += [f'<h2>{html.escape(section.title)}</h2>', '<figure>',
                  f'<img src="data:image/png;base64,{data}" alt="{html.escape(section.title)}">',
                  f'<figcaption>{html.escape(section.caption)} '
                  f'(<code>{html.escape(section.name)}</code>)</figcaption>', '</figure>']
    parts += ['<h2>Bags</h2>', '<ul>']
    parts += [f'<li><code>{html.escape(b)}</code></li>' for b in bags]
    parts += ['</ul>', '</body>', '</html>', '']
    return '\n'.join(parts)
