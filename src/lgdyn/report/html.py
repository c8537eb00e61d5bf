"""The report as one self-contained HTML file: inline CSS, figures as ``data:`` URIs, no
script and no reference to any other file or network address."""

from __future__ import annotations

import datetime
from collections.abc import Iterable, Sequence
from html import escape
from typing import Any

from lgdyn.io.papers import cite
from lgdyn.report.build import Report, Table
from lgdyn.report.evidence import LEVELS

STYLE = """
body { font-family: sans-serif; margin: 2em auto; max-width: 72em; color: #222; }
h1 { border-bottom: 2px solid #444; } h2 { border-bottom: 1px solid #aaa; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.6em 0 1.2em; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.5em; text-align: left; vertical-align: top; }
th { background: #eee; } caption { text-align: left; font-weight: bold; padding: 0.3em 0; }
figure { margin: 1em 0; } figure img { max-width: 100%; border: 1px solid #ccc; }
.unstable { color: #b00; font-weight: bold; } .estimated { background: #fff4d6; }
.missing { color: #864; }
"""


def _text(text: str) -> str:
    """Text a reader sees: the papers by author and year (not by file number), escaped."""
    return escape(cite(text))


def _table(table: Table, classes: Sequence[str] = ()) -> str:
    head = "".join(f"<th>{_text(h)}</th>" for h in table.head)
    rows = []
    for i, row in enumerate(table.rows):
        cls = f' class="{classes[i]}"' if i < len(classes) and classes[i] else ""
        cells = "".join(f'<td class="unstable">{_text(c)}</td>' if c == "UNSTABLE"
                        else f"<td>{_text(c)}</td>" for c in row)
        rows.append(f"<tr{cls}>{cells}</tr>")
    body = "".join(rows) or f'<tr><td colspan="{len(table.head)}">none</td></tr>'
    return (f"<table><caption>{_text(table.caption)}</caption><thead><tr>{head}</tr></thead>"
            f"<tbody>{body}</tbody></table>")


def _section(title: str, parts: Iterable[str]) -> str:
    return f"<section><h2>{escape(title)}</h2>{''.join(parts)}</section>"


def _sweep(summary: dict[str, Any]) -> list[str]:
    if not summary:
        return ["<p>No sweep given (<code>--sweep RESULT.zarr</code>).</p>"]
    plain = [(key, f"{value:.6g}" if isinstance(value, float) else str(value))
             for key, value in summary.items() if isinstance(value, int | float | str)]
    parts = [_table(Table("Sweep summary", ("quantity", "value"), tuple(plain)))]
    chance = summary.get("probability_unstable")
    if chance:
        parts.append(_table(Table(
            f"Probability of shimmy (an unstable point), {100 * chance['confidence']:.0f} % "
            "bounds", ("draws", "unstable", "estimate", "Clopper-Pearson", "Wilson"),
            ((str(chance["trials"]), str(chance["successes"]), f"{chance['estimate']:.4g}",
              "[{:.4g}, {:.4g}]".format(*chance["clopper_pearson"]),
              "[{:.4g}, {:.4g}]".format(*chance["wilson"])),))))
    for output, result in summary.get("sobol_indices", {}).items():
        if "not_estimated" in result:
            parts.append(f'<p class="missing">Sobol indices of {escape(output)}: not '
                         f"estimated ({escape(result['not_estimated'])})</p>")
            continue
        rows = tuple((name, f"{e['first']:.3f}", "[{:.3f}, {:.3f}]".format(
            *e["first_interval"]), f"{e['total']:.3f}", "[{:.3f}, {:.3f}]".format(
            *e["total_interval"])) for name in result["ranking"]
            for e in (result["inputs"][name],))
        parts.append(_table(Table(
            f"Sobol indices of {output} (N = {result['base_samples']}, "
            f"{100 * result['confidence']:.0f} % bootstrap intervals): driven most by "
            f"{result['ranking'][0]}", ("key", "first order S", "interval", "total S_T",
                                        "interval"), rows)))
    return parts


def render(report: Report) -> str:
    """The HTML text of ``report``."""
    now = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
    provenance = Table("Provenance", ("item", "value"), (
        ("configuration", report.config_path), ("command", report.command),
        ("lgdyn version", report.version), ("written", now),
        ("speed of the analyses", "none" if report.speed is None else f"{report.speed:g} m/s")))
    figures = [f'<figure><img src="{f.data_uri}" alt="{_text(f.caption)}">'
               f"<figcaption>{_text(f.caption)}</figcaption></figure>" for f in report.figures]
    pedigree = Table("Input pedigree: every parameter of the model", (
        "parameter", "value", "unit", "meaning", "model", "model's source", "origin"),
        tuple((r.path, r.value, r.unit, r.description, r.model, r.source, r.origin)
              for r in report.pedigree))
    pedigree_parts = [_table(pedigree, ["estimated" if r.estimated else ""
                                        for r in report.pedigree])]
    if report.estimates:
        pedigree_parts.append(_table(Table(
            "Tire data estimated by seed 000's rules (not measured)", ("key", "rule"),
            tuple(report.estimates.items()))))
    evidence = []
    for name, items in report.evidence.items():
        rows = tuple((e.kind, e.location, e.summary) for e in items)
        caption = f"Model {name}" + ("" if rows else ": no verification evidence recorded "
                                     "in lgdyn's evidence table")
        evidence.append(_table(Table(caption, ("kind", "where", "what it checks"), rows)))
    levels = ", ".join(str(level) for level in LEVELS)
    credibility = Table(f"NASA-STD-7009A credibility factors (levels {levels})",
                        ("factor", "level", "evidence in lgdyn", "gaps"),
                        tuple((c.factor, str(c.level), c.evidence, c.gaps)
                              for c in report.credibility))
    missing = [f'<li class="missing">{_text(item)}</li>' for item in report.missing]
    body = "".join([
        f"<h1>Design review: {escape(report.title)}</h1>", _table(provenance),
        _section("Figures", figures or ["<p>No figure could be drawn (below).</p>"]),
        _section("Modes, critical speeds and critical damping",
                 [_table(t) for t in report.tables] or ["<p>None computed (below).</p>"]),
        _section("Sweep", _sweep(report.sweep)),
        _section("Input pedigree", pedigree_parts),
        _section("Verification evidence behind each model", evidence),
        _section("Credibility (NASA-STD-7009A)", [_table(credibility)]),
        _section("Not computed", [f"<ul>{''.join(missing)}</ul>" if missing
                                  else "<p>Every section was computed.</p>"]),
    ])
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f"<title>{escape(report.title)}: lgdyn design review</title>"
            f"<style>{STYLE}</style></head><body>{body}</body></html>\n")
