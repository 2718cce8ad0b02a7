"""Allocator families, so a figure shows one line per family by default instead of every
allocator: the representative drawn, and which family an allocator name belongs to."""

# (family, default representative, member base names) — base name: without warm- and -f32.
FAMILIES = [
    ("pseudo-inverse", "pseudo-inverse",
     {"pseudo-inverse", "weighted-pseudo-inverse", "svd-pseudo-inverse", "cod-pseudo-inverse",
      "cholesky-pseudo-inverse", "eigen-pseudo-inverse", "precomputed-pseudo-inverse"}),
    ("pseudo-inverse with clipping", "clipped-pseudo-inverse",
     {"clipped-pseudo-inverse", "redistributed-pseudo-inverse"}),
    ("pseudo-inverse + QP", "pseudo-inverse-qp", {"pseudo-inverse-qp"}),
    ("weighted least squares", "active-set-wls", {"active-set-wls", "ceres-wls"}),
    ("SLS / min-norm", "active-set-sls", {"active-set-sls", "active-set-min-norm"}),
    ("prioritized / PX4", "prioritized-allocation",
     {"prioritized-allocation", "prioritized-yaw-last", "px4-sequential-desaturation"}),
]

DOCS = {"pseudo-inverse": "docs/pseudo-inverse.md", "pseudo-inverse with clipping": "docs/pseudo-inverse.md",
        "pseudo-inverse + QP": "docs/two-stage-pseudo-inverse-qp.md",
        "weighted least squares": "docs/active-set-wls.md",
        "SLS / min-norm": "docs/min-norm-and-sls.md", "prioritized / PX4": "docs/prioritized.md"}


def base_name(allocator):
    name = allocator[len("warm-"):] if allocator.startswith("warm-") else allocator
    return name[:-len("-f32")] if name.endswith("-f32") else name


def family(allocator):
    base = base_name(allocator)
    for name, _, members in FAMILIES:
        if base in members:
            return name
    return base


def docs_page(allocator):
    if allocator.endswith("-f32"):
        return "docs/float32.md"
    if allocator.startswith("px4-"):
        return "docs/px4-sequential-desaturation.md"
    if allocator == "ceres-wls":
        return "docs/ceres-wls.md"
    return DOCS.get(family(allocator), "docs/library.md")


def representatives(allocators, recommended):
    """One allocator per family present (the recommended one where it is in that family; an f32
    twin only when recommended), in family order, then any recommended allocator of no family."""
    present = set(allocators)
    chosen = []
    for name, default, _ in FAMILIES:
        members = [a for a in allocators if family(a) == name]
        if not members:
            continue
        picks = [a for a in recommended if a in members]
        chosen += picks or [default if default in present else sorted(members)[0]]
    chosen += [a for a in recommended if a in present and a not in chosen]
    return list(dict.fromkeys(chosen))
