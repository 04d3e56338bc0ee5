"""A venv's ``python3`` for the install script's tests: ``-m pip`` is recorded and simulated.

Every ``-m pip ARGS`` call appends ARGS (a JSON list) to $FAKE_PIP_LOG. ``pip install`` of a torch
requirement is simulated over three sources: a local CPU wheel found without an index
(``--no-index``; offered when $FAKE_SOURCES names ``local``), PyTorch's CPU index (``--index-url``
$FAKE_CPU_INDEX; offered when it names ``cpu-index``) and the default index (always; its torch is
the CUDA build, which needs nvidia-* packages). The version of each is $FAKE_TORCH_VERSION, +cpu
for the first two. The installed torch is written as metadata into $FAKE_SITE. Any other call runs
this (real) interpreter without its site-packages and with only $FAKE_SITE on the path, so that
the script's own check sees what the simulated pip installed.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path


def matches(version: str, spec: str) -> bool:
    """PEP 440 ``==V`` or ``!=V``: a local label (+cpu) counts only where V has one."""
    op, want = spec[:2], spec[2:]
    same = version == want if "+" in want else version.partition("+")[0] == want
    return same if op == "==" else not same


def installed(site: Path) -> str | None:
    for info in site.glob("torch-*.dist-info"):
        return info.name[len("torch-") : -len(".dist-info")]
    return None


def install(site: Path, version: str) -> None:
    for info in site.glob("torch-*.dist-info"):
        for f in info.iterdir():
            f.unlink()
        info.rmdir()
    info = site / f"torch-{version}.dist-info"
    info.mkdir(parents=True)
    needs = "" if "+cpu" in version else "Requires-Dist: nvidia-cublas==13.1.0.3\n"
    meta = f"Metadata-Version: 2.1\nName: torch\nVersion: {version}\n{needs}"
    (info / "METADATA").write_text(meta)


def pip(args: list[str], site: Path) -> int:
    with open(os.environ["FAKE_PIP_LOG"], "a") as log:
        log.write(json.dumps(args) + "\n")
    if args[0] != "install" or "-r" in args:
        return 0
    (req,) = [a for a in args if a.startswith("torch")]
    specs = req[len("torch") :].split(",")
    have = installed(site)
    if have and all(matches(have, s) for s in specs) and "--force-reinstall" not in args:
        return 0  # already satisfied
    sources = set(os.environ.get("FAKE_SOURCES", "").split())
    if "--no-index" in args:
        offered = {"local"} & sources
    elif "--index-url" in args:
        url = args[args.index("--index-url") + 1]
        offered = {"cpu-index"} & sources if url == os.environ["FAKE_CPU_INDEX"] else set()
    else:
        offered = {"default"}
    pin = os.environ["FAKE_TORCH_VERSION"]
    versions = {"local": f"{pin}+cpu", "cpu-index": f"{pin}+cpu", "default": pin}
    found = [versions[s] for s in sorted(offered) if all(matches(versions[s], x) for x in specs)]
    if not found:
        print(f"ERROR: Could not find a version that satisfies {req}", file=sys.stderr)
        print(f"ERROR: No matching distribution found for {req}", file=sys.stderr)
        return 1
    install(site, found[0])
    return 0


def main() -> int:
    site = Path(os.environ["FAKE_SITE"])
    args = sys.argv[1:]
    if args[:2] == ["-m", "pip"]:
        return pip(args[2:], site)
    env = dict(os.environ, PYTHONPATH=str(site))
    os.execve(sys.executable, [sys.executable, "-S", *args], env)


if __name__ == "__main__":
    sys.exit(main())
