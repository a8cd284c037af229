#!/usr/bin/env python3
"""Checks that a GTKWave save file fits a trace: every signal the save file shows exists in the
FST trace with the same range, so `gtkwave TRACE SAVE` opens with every trace line filled.

  check_gtkw.py TRACE.fst SAVE.gtkw

Exit 0 when every signal is found; otherwise one line per missing signal (with the trace's
nearest names) and exit 1. Needs fst2vcd (GTKWave's tools).
"""
import re
import subprocess
import sys


def trace_signals(fst):
    """Hierarchical names in the trace, as GTKWave writes them: TOP.unit.name[msb:lsb]."""
    vcd = subprocess.run(["fst2vcd", "-f", fst], check=True, capture_output=True, text=True).stdout
    names, scope = set(), []
    for line in vcd.splitlines():
        words = line.split()
        if not words:
            continue
        if words[0] == "$enddefinitions":
            break
        if words[0] == "$scope":
            scope.append(words[2])
        elif words[0] == "$upscope":
            scope.pop()
        elif words[0] == "$var":
            width, name = int(words[2]), words[4]
            rng = words[5] if len(words) > 6 and words[5].startswith("[") else ""
            if not rng and width > 1:
                rng = "[%d:0]" % (width - 1)
            names.add(".".join(scope + [name]) + rng)
    return names


def save_signals(gtkw):
    """The signal lines of a save file (not comments, options, formats or group markers)."""
    out = []
    with open(gtkw) as f:
        for line in f:
            line = line.strip()
            if line and line[0] not in "[*@-#":
                out.append(line)
    return out


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    fst, gtkw = sys.argv[1], sys.argv[2]
    have = trace_signals(fst)
    missing = [s for s in save_signals(gtkw) if s not in have]
    for s in missing:
        base = re.sub(r"\[.*\]$", "", s)
        near = sorted(n for n in have if n.startswith(base))
        print("%s: %s is not in %s%s" % (gtkw, s, fst, " (there: %s)" % ", ".join(near) if near else ""))
    if not save_signals(gtkw):
        print("%s: no signals" % gtkw)
        sys.exit(1)
    sys.exit(1 if missing else 0)


if __name__ == "__main__":
    main()
