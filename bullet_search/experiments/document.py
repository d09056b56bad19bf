"""A tiny document model rendered both as Markdown and as a self-contained HTML page.

Blocks are headings, paragraphs, tables, images and videos; the HTML embeds every image and
video as base64 (H.264 ``.mp4`` plays in every browser) so the page is one file that can be
mailed or archived. Files are written atomically (temporary
name, then rename), so a half-written report never sits under the final name.
"""

from __future__ import annotations

import base64
import html
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from bullet_search.ownership import HTML_META, replace_file

VIDEO_MIME = {".mp4": "video/mp4", ".webm": "video/webm"}


@dataclass
class Document:
    title: str
    blocks: list[tuple[str, Any]] = field(default_factory=list)

    def heading(self, text: str, level: int = 2) -> None:
        self.blocks.append(("heading", (level, text)))

    def paragraph(self, text: str) -> None:
        self.blocks.append(("paragraph", text))

    def table(self, headers: list[str], rows: list[list[Any]]) -> None:
        self.blocks.append(("table", (headers, [[str(c) for c in r] for r in rows])))

    def image(self, path: Path, caption: str) -> None:
        self.blocks.append(("image", (Path(path), caption)))

    def video(self, path: Path, caption: str) -> None:
        self.blocks.append(("video", (Path(path), caption)))

    # --- rendering ---------------------------------------------------------------------------
    def markdown(self) -> str:
        lines = [f"# {self.title}", ""]
        for kind, value in self.blocks:
            if kind == "heading":
                level, text = value
                lines += [f"{'#' * level} {text}", ""]
            elif kind == "paragraph":
                lines += [value, ""]
            elif kind == "table":
                headers, rows = value
                lines.append("| " + " | ".join(headers) + " |")
                lines.append("|" + "|".join("---" for _ in headers) + "|")
                lines += ["| " + " | ".join(c.replace("|", "\\|") for c in r) + " |" for r in rows]
                lines.append("")
            elif kind == "image":
                path, caption = value
                lines += [f"![{caption}]({path.name})", "", f"*{caption}*", ""]
            elif kind == "video":
                path, caption = value
                lines += [f"[video: {caption}]({path.name})", ""]
        return "\n".join(lines).rstrip() + "\n"

    def html(self) -> str:
        e = html.escape
        parts = [
            "<!DOCTYPE html>",
            f'<html lang="en"><head><meta charset="utf-8">{HTML_META}',
            f"<title>{e(self.title)}</title>",
            "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;"
            "color:#222}table{border-collapse:collapse;margin:1em 0;font-size:0.9em}"
            "th,td{border:1px solid #bbb;padding:3px 8px;text-align:right}"
            "th{background:#eee}td:first-child,th:first-child{text-align:left}"
            "figure{display:inline-block;margin:0.5em;vertical-align:top}"
            "img,video{max-width:100%;border:1px solid #ddd}"
            "figcaption{font-size:0.85em;color:#555;max-width:60em}"
            "code{background:#f4f4f4}td.n{white-space:nowrap}"
            "summary{cursor:pointer}summary h2{display:inline}"
            "nav ol{columns:2;font-size:0.9em}</style></head><body>",
            f"<h1>{e(self.title)}</h1>",
        ]
        sections = [v[1] for k, v in self.blocks if k == "heading" and v[0] == 2]
        if len(sections) > 1:  # a long page: contents, and each section folds
            parts.append(
                "<nav><strong>Contents</strong> (each section folds: click its title)<ol>"
                + "".join(f'<li><a href="#s{i}">{e(t)}</a></li>' for i, t in enumerate(sections))
                + "</ol></nav>"
            )
        open_section = False
        for kind, value in self.blocks:
            if kind == "heading":
                level, text = value
                if level == 2 and len(sections) > 1:
                    if open_section:
                        parts.append("</details>")
                    index = sections.index(text) if text in sections else 0
                    parts.append(
                        f'<details open id="s{index}"><summary><h2>{e(text)}</h2></summary>'
                    )
                    open_section = True
                else:
                    parts.append(f"<h{level}>{e(text)}</h{level}>")
            elif kind == "paragraph":
                parts.append(f"<p>{_inline(value)}</p>")
            elif kind == "table":
                headers, rows = value
                parts.append(
                    "<table><thead><tr>"
                    + "".join(f"<th>{e(h)}</th>" for h in headers)
                    + "</tr></thead><tbody>"
                )
                parts += ["<tr>" + "".join(_cell(c) for c in r) + "</tr>" for r in rows]
                parts.append("</tbody></table>")
            elif kind == "image":
                path, caption = value
                data = base64.b64encode(path.read_bytes()).decode("ascii")
                parts.append(
                    f'<figure><img alt="{e(caption)}" src="data:image/png;base64,'
                    f'{data}"><figcaption>{e(caption)}</figcaption></figure>'
                )
            elif kind == "video":
                path, caption = value
                data = base64.b64encode(path.read_bytes()).decode("ascii")
                mime = VIDEO_MIME.get(path.suffix.lower(), "video/mp4")
                parts.append(
                    f'<figure><video controls muted loop playsinline preload="auto" '
                    f'title="{e(caption)}" src="data:{mime};base64,{data}"></video>'
                    f"<figcaption>{e(caption)}</figcaption></figure>"
                )
        if open_section:
            parts.append("</details>")
        parts.append("</body></html>")
        return "\n".join(parts) + "\n"


NOWRAP_CHARS = 40
"""Cells up to this long stay on one line ("78.473 ± 2.673" never breaks at the ±)."""


def _cell(value: Any) -> str:
    text = str(value)
    cls = ' class="n"' if len(text) <= NOWRAP_CHARS else ""
    return f"<td{cls}>{html.escape(text)}</td>"


def _inline(text: str) -> str:
    """Escape, then turn `code` spans into <code> (the only inline markup used)."""
    out, code = [], False
    for i, piece in enumerate(html.escape(text).split("`")):
        if i:
            code = not code
        out.append(f"<code>{piece}</code>" if code else piece)
    return "".join(out)


def write_text_atomic(path: Path, text: str) -> None:
    """``text`` as ``path`` (UTF-8), replacing only a file bullet-search wrote."""
    replace_file(path, text.encode("utf-8"))
