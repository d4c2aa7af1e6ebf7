"""Replacing one `## ` section of a generated Markdown report, shared by the scripts that write one."""
from pathlib import Path


def replace_section(report: Path, title: str, lines: list) -> None:
    """Replaces the section headed `title` of `report` (up to the next `## ` heading), or appends it."""
    text = report.read_text().split("\n") if report.is_file() else []
    if title in text:
        start = text.index(title)
        end = next((k for k in range(start + 1, len(text)) if text[k].startswith("## ")), len(text))
        text[start:end] = lines
    else:
        text += [""] + lines
    report.write_text("\n".join(text).rstrip("\n") + "\n")
