"""report.md: a CI job summary. The answer per vehicle first, then any defective numbers, the top
five of each ranking, the paper's claims when simulated, and links to every figure; the page
(report.html) has every table."""

TOP = 5


def _cell(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def table_markdown(table, rows=None):
    rows = table.rows if rows is None else rows
    lines = [f"### {table.title}", "", "| " + " | ".join(_cell(h) for h in table.header) + " |",
             "|" + "---|" * len(table.header)]
    lines += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in rows]
    if len(rows) < len(table.rows):
        lines += ["", f"{len(table.rows) - len(rows)} more rows in report.html."]
    lines += ["", f"Source: {table.source}."]
    return "\n".join(lines) + "\n"


def answer_markdown(answer):
    head = f"`{answer.allocator}`" if answer.allocator else "no usable allocator"
    lines = [f"### {answer.vehicle}: deploy {head}", "", answer.deploy, ""]
    lines += [f"- {o}" for o in answer.options + ([answer.baseline] if answer.baseline else [])]
    lines += ["", answer.next_step] if answer.next_step else []
    lines += [""] + [f"- ⚠ {d}" for d in answer.defects] if answer.defects else []
    return "\n".join(lines) + "\n"


def defects_markdown(defects):
    lines = [f"**⚠ {len(defects)} numbers in the result files cannot be right** (shown as defects, not results):", ""]
    lines += [f"- {d.text()}" for d in defects[:20]]
    if len(defects) > 20:
        lines.append(f"- … and {len(defects) - 20} more (report.html)")
    return "\n".join(lines) + "\n"


def summary(title, provenance_line, sections):
    by_anchor = {anchor: (heading, intro, items) for anchor, heading, intro, items in sections}
    heading, _, items = by_anchor["answer"]
    out = [f"# {title}", "", f"## {heading}", ""]
    render = {"answer": answer_markdown, "defects": defects_markdown, "note": lambda text: text + "\n"}
    out += [render[kind](item) for kind, item in items]
    out += ["## Top five of each ranking", ""]
    out += [table_markdown(t, t.rows[:TOP]) for kind, t in by_anchor["selection"][2] if kind == "table"]
    if "claims" in by_anchor:
        out += [table_markdown(t) for kind, t in by_anchor["claims"][2] if kind == "table"]
    out += ["## Figures", ""]
    for _, _, _, entries in sections:
        out += [f"- [{item[1].split(':')[0]}](figures/{item[0]})" for kind, item in entries if kind == "figure"]
    out += ["", "Every table, figure and source: report.html beside this file.", "", provenance_line]
    return "\n".join(out) + "\n"
