#!/usr/bin/env python3
"""synth export --format dxf, read back by a DXF library (ezdxf): every joint's POINT
entity lies where linkages.csv puts it, within 1e-9, and the file passes ezdxf's audit.

Usage: export_dxf_test.py SYNTH_BINARY SOURCE_DIR WORK_DIR (exit 77: ezdxf is not installed).
"""
import csv
import os
import subprocess
import sys

try:
    import ezdxf
except ImportError:
    print("ezdxf is not installed (python3-ezdxf); skipped")
    sys.exit(77)

synth, source, work = sys.argv[1:4]
run = os.path.join(work, "five-points")
subprocess.run([synth, "fourbar", os.path.join(source, "tasks/fourbar-five-points.yaml"),
                "--quiet", "--no-cache", "--force", "--threads", "2", "--out", run], check=True)
dxf_path = os.path.join(work, "candidate-0.dxf")
subprocess.run([synth, "export", run, "--candidate", "0", "--format", "dxf", "--out", dxf_path],
               check=True)

doc = ezdxf.readfile(dxf_path)
auditor = doc.audit()
assert not auditor.has_errors, [str(e) for e in auditor.errors]
points = {e.dxf.layer: e.dxf.location for e in doc.modelspace().query("POINT")
          if e.dxf.layer.startswith("JOINT_")}
with open(os.path.join(run, "linkages.csv"), newline="") as f:
    row = next(r for r in csv.DictReader(f) if r["candidate"] == "0")
worst = 0.0
for joint in "ABCD":
    location = points["JOINT_" + joint]
    for axis, value in (("x", location.x), ("y", location.y)):
        worst = max(worst, abs(value - float(row[joint + "_" + axis])))
assert worst <= 1e-9, worst
curves = list(doc.modelspace().query("POLYLINE"))
assert curves and len(list(curves[0].vertices)) >= 60, "no sampled coupler curve"
print("joints A-D equal linkages.csv within %.1e (largest difference); %d curve(s)"
      % (worst, len(curves)))
