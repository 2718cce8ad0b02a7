"""report.html: one self-contained page (figures beside it as PNG files). An inline script records,
once the page has loaded, whether every <img> decoded and every table is rectangular, into the
body's data-report-check attribute — what the headless-browser test reads back."""

import html
import re

CSS = """
body { font-family: "DejaVu Sans", Arial, sans-serif; margin: 1.5em auto; max-width: 1240px; color: #222;
       line-height: 1.4; padding: 0 1em; overflow-wrap: anywhere; }
.answer { border: 2px solid #2a6; background: #f3fbf5; border-radius: 6px; padding: 0.4em 1em; margin: 0.8em 0; }
.answer h3 { margin: 0.3em 0; } .answer p, .answer li { margin: 0.25em 0; } .answer .next { color: #333; }
.defects { border: 2px solid #c33; background: #fdf2f2; border-radius: 6px; padding: 0.4em 1em; margin: 0.8em 0; }
.num { white-space: nowrap; }
code { background: #eef; padding: 0 3px; border-radius: 3px; font-size: 0.92em; }
h1 { font-size: 1.7em; margin-bottom: 0.2em; } h2 { border-bottom: 1px solid #ccc; margin-top: 1.8em; }
h3 { margin-bottom: 0.3em; }
.provenance, .source, .note { color: #555; font-size: 0.85em; }
.scroll { overflow-x: auto; max-width: 100%; }
table { border-collapse: collapse; font-size: 0.8em; margin: 0.4em 0 0.3em 0; }
th, td { border: 1px solid #ccc; padding: 2px 6px; text-align: right; white-space: nowrap; }
th { background: #eef2f7; } td:first-child, th:first-child { text-align: left; }
table[id^="selection-"] td:nth-child(2) { text-align: left; font-family: monospace; }
td.text { text-align: left; white-space: normal; min-width: 14em; max-width: 44em; }
tr.agrees td.verdict { color: #17692d; } tr.disagrees td.verdict { color: #a11; font-weight: bold; }
tr.inconclusive td.verdict { color: #8a6d00; font-style: italic; }
figure { margin: 0.8em 0 1.2em 0; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; color: #444; }
nav a { margin-right: 1em; }
"""

COLLAPSE_ROWS = 25  # tables longer than this are folded whole, unless they say how many rows stay open

CHECK_SCRIPT = """
window.addEventListener('load', function () {
  var result = {images: 0, broken_images: [], tables: 0, broken_tables: []};
  document.querySelectorAll('img').forEach(function (img) {
    result.images += 1;
    if (!img.complete || img.naturalWidth === 0 || img.naturalHeight === 0) result.broken_images.push(img.getAttribute('src'));
  });
  document.querySelectorAll('table').forEach(function (table) {
    result.tables += 1;
    var widths = [];
    table.querySelectorAll('tr').forEach(function (tr) {
      var w = 0;
      tr.querySelectorAll('th, td').forEach(function (c) { w += c.colSpan || 1; });
      widths.push(w);
    });
    var body = table.querySelectorAll('tbody tr').length;
    var rectangular = widths.length > 0 && widths.every(function (w) { return w === widths[0] && w > 0; });
    if (!rectangular || body === 0) result.broken_tables.push({id: table.id, rows: body, widths: widths});
  });
  result.page_width = document.documentElement.scrollWidth;
  result.view_width = window.innerWidth;
  result.answers = [];
  document.querySelectorAll('section.answer').forEach(function (box) {
    var name = box.getAttribute('data-allocator'), vehicle = box.getAttribute('data-vehicle');
    var table = document.getElementById('selection-' + vehicle), ranked = false;
    if (table) table.querySelectorAll('td').forEach(function (td) { if (td.textContent === name) ranked = true; });
    result.answers.push({vehicle: vehicle, allocator: name, in_ranking: ranked, visible: box.offsetHeight > 0});
  });
  document.body.setAttribute('data-report-check', JSON.stringify(result));
});
"""


def _e(text):
    return html.escape(str(text))


def code(text):
    """Plain text with `backticks` as HTML with <code>."""
    text = re.sub(r"`([^`]+)`", r"<code>\1</code>", _e(text))
    return re.sub(r"(?<![\w.])(\d+(?:\.\d+)?e[-+]\d+)", r'<span class="num">\1</span>', text)


def answer_html(answer):
    options = "".join(f"<li>{code(o)}</li>" for o in answer.options + ([answer.baseline] if answer.baseline else []))
    defects = "".join(f"<li>{code(d)}</li>" for d in answer.defects)
    head = f"deploy <code>{_e(answer.allocator)}</code>" if answer.allocator else "no usable allocator"
    return (f'<section class="answer" id="answer-{_e(answer.vehicle)}" data-vehicle="{_e(answer.vehicle)}" '
            f'data-allocator="{_e(answer.allocator or "")}"><h3>{_e(answer.vehicle)}: {head}</h3>'
            f'<p class="deploy">{code(answer.deploy)}</p><ul>{options}</ul>'
            + (f'<p class="next">{code(answer.next_step)}</p>' if answer.next_step else "")
            + (f'<div class="defects"><b>Not shown as fact:</b><ul>{defects}</ul></div>' if defects else "")
            + "</section>")


def note_html(text):
    return f'<p class="note">{code(text)}</p>'


def defects_html(defects):
    items = "".join(f"<li>{_e(d.text())}</li>" for d in defects[:50])
    more = f"<li>… and {len(defects) - 50} more</li>" if len(defects) > 50 else ""
    return (f'<div class="defects" id="defects"><b>{len(defects)} numbers in the result files cannot be right</b> '
            f"(non-finite, beyond 1e100, or a miss outside [0, 1] of the force scale); the page shows them as "
            f"⚠ defect, not as results:<ul>{items}{more}</ul></div>")


def _grid(table, rows, suffix=""):
    head = "".join(f"<th>{_e(h)}</th>" for h in table.header)
    return (f'<div class="scroll"><table id="{_e(table.identifier + suffix)}"><thead><tr>{head}</tr></thead>'
            f'<tbody>{"".join(rows)}</tbody></table></div>')


def _rows(table):
    body = []
    for row in table.rows:
        verdict = row[-1] if table.identifier == "paper-claims" else ""
        css = f' class="{_e(verdict.replace(" ", "-"))}"' if verdict else ""
        cells = []
        for i, cell in enumerate(row):
            classes = []
            if len(str(cell)) > 40:
                classes.append("text")
            if table.identifier == "paper-claims" and i == len(row) - 1:
                classes.append("verdict")
            cls = f' class="{" ".join(classes)}"' if classes else ""
            cells.append(f"<td{cls}>{_e(cell)}</td>")
        body.append(f"<tr{css}>{''.join(cells)}</tr>")
    return body


def table_html(table):
    """Short tables open; long ones folded (so the figures stay in view), except their first
    `open_rows` rows when the table names them."""
    body = _rows(table)
    note = f'<p class="note">{_e(table.note)}</p>' if table.note else ""
    keep = table.open_rows
    if keep is not None and len(body) > keep:
        grid = (_grid(table, body[:keep]) + f"<details><summary>{len(body) - keep} more rows (click to show)</summary>"
                + _grid(table, body[keep:], "-rest") + "</details>")
    elif len(body) > COLLAPSE_ROWS:
        grid = f"<details><summary>{len(body)} rows (click to show)</summary>{_grid(table, body)}</details>"
    else:
        grid = _grid(table, body)
    return (f'<h3 id="h-{_e(table.identifier)}">{_e(table.title)}</h3>{grid}'
            f'<p class="source">Source: {_e(table.source)}</p>{note}')


def figure_html(figure):
    """(file, caption) or (file, caption, (linked file, link text)): a figure with every allocator, linked."""
    name, caption = figure[:2]
    link = (f' <a href="figures/{_e(figure[2][0])}">{_e(figure[2][1])}</a>' if len(figure) > 2 and figure[2]
            else "")
    return (f'<figure><img src="figures/{_e(name)}" alt="{_e(caption)}">'
            f"<figcaption>{_e(caption)}{link}</figcaption></figure>")


def page(title, provenance_line, sections):
    """sections: [(anchor, heading, intro, [html fragments])]."""
    nav = " ".join(f'<a href="#{_e(a)}">{_e(h)}</a>' for a, h, _, _ in sections)
    parts = [f'<!DOCTYPE html><html lang="en"><head><meta charset="utf-8"><title>{_e(title)}</title>'
             f"<style>{CSS}</style></head><body>", f"<h1>{_e(title)}</h1>",
             f'<p class="provenance">{_e(provenance_line)}</p>', f"<nav>{nav}</nav>"]
    for anchor, heading, intro, fragments in sections:
        parts.append(f'<h2 id="{_e(anchor)}">{_e(heading)}</h2>')
        if intro:
            parts.append(f"<p>{_e(intro)}</p>")
        parts.extend(fragments)
    parts.append(f"<script>{CHECK_SCRIPT}</script></body></html>\n")
    return "\n".join(parts)
