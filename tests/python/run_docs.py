"""Runs every ```python block of a Markdown page (docs/python.md), each in a fresh interpreter from
the checkout's root, so the page's examples cannot rot. Usage: run_docs.py PAGE.md"""
import pathlib
import re
import subprocess
import sys
import time

page = pathlib.Path(sys.argv[1])
root = page.resolve().parents[1]
blocks = re.findall(r"^```python\n(.*?)^```", page.read_text(), flags=re.S | re.M)
if not blocks:
    sys.exit(f"{page}: no ```python block")
failed = 0
for n, code in enumerate(blocks, 1):
    first = code.strip().splitlines()[0]
    t0 = time.time()
    r = subprocess.run([sys.executable, "-c", code], cwd=root, capture_output=True, text=True)
    print(f"{page.name} example {n} ({first[:60]}): {'ok' if r.returncode == 0 else 'FAILED'} "
          f"in {time.time() - t0:.1f} s")
    if r.returncode != 0:
        failed += 1
        print(r.stdout + r.stderr)
    else:  # what it printed, last lines
        print("".join("    " + line + "\n" for line in r.stdout.splitlines()[-4:]), end="")
sys.exit(1 if failed else 0)
