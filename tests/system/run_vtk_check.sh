#!/usr/bin/env bash
# The VTK outside check of one scene (docs/vtk_check.md):
#
#   run_vtk_check.sh DMVR SCENE.json OUT_DIR MIN_PSNR_DB
#
# 1. writes OUT_DIR/scene.json: the scene without its "shading" block (the check is unshaded)
#    and with the volume path made absolute;
# 2. renders it with `DMVR render --model float` (OUT_DIR/dmvr.png) and with VTK's
#    vtkFixedPointVolumeRayCastMapper under xvfb-run (vtk_reference.py, OUT_DIR/vtk.png);
# 3. runs `DMVR compare --models float --reference OUT_DIR/vtk.png --json OUT_DIR/compare.json`
#    and passes when the PSNR is at least MIN_PSNR_DB.
# Exit 77 (ctest SKIP_RETURN_CODE) when xvfb-run or a python3 with VTK is missing.
# $DMVR_VTK_PYTHON picks the interpreter; otherwise python3 on PATH, then /usr/bin/python3
# (Debian's python3-vtk9 installs for the system python, which a pyenv python3 does not see).
set -u
SKIP=77

if [ $# -ne 4 ]; then
  echo "usage: $0 DMVR SCENE.json OUT_DIR MIN_PSNR_DB" >&2
  exit 2
fi
dmvr=$1 scene=$2 out=$3 floor=$4
here=$(cd "$(dirname "$0")" && pwd)

if ! command -v xvfb-run >/dev/null 2>&1; then
  echo "vtk_check: xvfb-run not found (apt-get install xvfb xauth); skipping"
  exit $SKIP
fi

py=""
for cand in ${DMVR_VTK_PYTHON:-} python3 /usr/bin/python3; do
  if command -v "$cand" >/dev/null 2>&1 &&
     "$cand" -c 'import numpy, vtkmodules.vtkRenderingVolume' >/dev/null 2>&1; then
    py=$cand
    break
  fi
done
if [ -z "$py" ]; then
  echo "vtk_check: no python3 with the vtk modules (apt-get install python3-vtk9); skipping"
  exit $SKIP
fi

mkdir -p "$out" || exit 1

# 1. The unshaded copy. The volume path resolves as dmvr resolves it: beside the scene, then
#    in $DMVR_DATA.
"$py" - "$scene" "$out/scene.json" <<'EOF' || exit 1
import json, os, sys
src, dst = sys.argv[1], sys.argv[2]
with open(src) as fh:
    doc = json.load(fh)
doc.pop("shading", None)
vol = doc.get("volume", {})
if "file" in vol and not os.path.isabs(vol["file"]):
    beside = os.path.join(os.path.dirname(os.path.abspath(src)), vol["file"])
    data = os.path.join(os.environ.get("DMVR_DATA", ""), vol["file"])
    found = beside if os.path.exists(beside) else data if os.path.exists(data) else beside
    vol["file"] = os.path.normpath(found)
with open(dst, "w") as fh:
    json.dump(doc, fh, indent=2)
EOF

# 2. Both renderers.
"$dmvr" render "$out/scene.json" -o "$out/dmvr.png" --model float || exit 1
xvfb-run -a -s "-screen 0 1280x1024x24" \
  "$py" "$here/vtk_reference.py" "$out/scene.json" -o "$out/vtk.png"
rc=$?
if [ $rc -eq $SKIP ]; then exit $SKIP; fi
if [ $rc -ne 0 ]; then
  echo "vtk_check: vtk_reference.py failed (exit $rc)" >&2
  exit 1
fi

# 3. dmvr's comparison, then the floor.
"$dmvr" compare "$out/scene.json" --models float --reference "$out/vtk.png" \
  --json "$out/compare.json" || exit 1
"$py" - "$out/compare.json" "$floor" "$scene" <<'EOF'
import json, math, sys
path, floor, scene = sys.argv[1], float(sys.argv[2]), sys.argv[3]
with open(path) as fh:
    doc = json.load(fh)
pairs = [p for p in doc.get("pairs", []) if "reference" in (p.get("a"), p.get("b"))]
if not pairs:
    sys.exit(f"vtk_check: no reference pair in {path}")
ok = True
for p in pairs:
    psnr = p.get("psnr_db")
    psnr = math.inf if psnr is None else float(psnr)  # identical images: no finite PSNR
    print(f"vtk_check {scene}: {p['a']} vs {p['b']}: psnr_db={psnr:.2f} "
          f"max_error={p.get('max_error')} identical_fraction={p.get('identical_fraction'):.4f} "
          f"(floor {floor:.1f} dB)")
    ok = ok and psnr >= floor
sys.exit(0 if ok else 1)
EOF
