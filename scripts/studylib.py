"""What the impact study scripts share: running their cases two at a time, formatting a CSV
row, and writing the table atomically (temporary file, then rename)."""
import concurrent.futures, os


def fmt(v):
    if v is None:
        return ""
    if isinstance(v, float):
        return f"{v:.5g}"
    return str(v)


def run_pairwise(job, items):
    """`job` over `items`, two at a time (the machine's two cores), results in order."""
    with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
        return list(pool.map(job, items))


def table_lines(columns, rows):
    return [",".join(columns)] + [",".join(fmt(r[c]) for c in columns) for r in rows]


def write_table(lines, out):
    """Prints the lines and writes them to `out` through a temporary file."""
    for line in lines:
        print(line)
    tmp = out + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, out)
