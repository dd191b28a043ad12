"""Groups a `perf report --no-children --sort symbol --stdio` listing (stdin) into the DEM
step's parts: integration, neighbour rebuild, contact forces, walls, output and the rest."""
import re
import sys

PARTS = [
    ("integration (AB2 of the active disks, free-flight bookkeeping)",
     r"integrate_active|integrate\b|advance_lazy|merge_woken|wake\b|prefetch_state"),
    ("neighbour rebuild (cell list, Verlet list, touch predictions, sorting)",
     r"NeighborList::build|rebuild|build_full_list|predict_touch|spatial_sort|schedule|introsort|__memmove|__memset"),
    ("contact forces (pairs)",
     r"pair_forces|pair_contact|apply_pair_records|add_pair_sums|compute_forces|linear_spring_dashpot"),
    ("walls", r"wall_forces"),
    ("output (fields, CSV, checkpoints, syncing positions)",
     r"fields::|Csv|csv|frame_blob|checkpoint|sync_positions|flush_records|load_records|health_problem|fmt::|fnv|write|contacts\b|kinetic_energy"),
    ("kernel (page faults, system calls)", r"\[k\]"),
]

totals = {name: 0.0 for name, _ in PARTS}
other = 0.0
top = []
for line in sys.stdin:
    m = re.match(r"\s+([0-9.]+)%\s+(.*)", line)
    if not m:
        continue
    pct, sym = float(m.group(1)), m.group(2).strip()
    top.append((pct, sym))
    for name, pattern in PARTS:
        if re.search(pattern, sym):
            totals[name] += pct
            break
    else:
        other += pct
for name, _ in PARTS:
    print(f"  {totals[name]:5.1f} %  {name}")
print(f"  {other:5.1f} %  other")
print("  top functions:")
for pct, sym in sorted(top, reverse=True)[:8]:
    print(f"    {pct:5.1f} %  {re.sub(r'[(].*', '', sym)[:90]}")
