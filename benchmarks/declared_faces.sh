#!/usr/bin/env bash
# Declared against loaded face counts over a model folder (default: Debian's assimp-testmodels).
# Runs `sightline info --json` on every mesh file and reads its `declared` block (the counts the
# file's header states: PLY, OFF, binary STL; see io/face_account.hpp for how polygons count)
# and its warnings. Prints one line per file whose declared triangle count differs from the
# loaded one, or that got a face-loss warning, then a summary. With BASELINE=OLD_SIGHTLINE it
# also loads every file with that binary and lists files whose triangle count changed.
# Usage: benchmarks/declared_faces.sh [SIGHTLINE] [MODELS_DIR]
set -uo pipefail
BIN=${1:-build/tools/sightline}
MODELS=${2:-/usr/share/assimp/models}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
find "$MODELS" -type f \( -iname '*.obj' -o -iname '*.stl' -o -iname '*.ply' -o -iname '*.off' \
  -o -iname '*.3ds' -o -iname '*.dae' -o -iname '*.fbx' -o -iname '*.gltf' -o -iname '*.glb' \
  -o -iname '*.blend' -o -iname '*.lwo' -o -iname '*.ase' -o -iname '*.ac' -o -iname '*.x' \
  -o -iname '*.nff' -o -iname '*.amf' -o -iname '*.ifc' -o -iname '*.ms3d' -o -iname '*.md2' \
  -o -iname '*.md3' -o -iname '*.mdl' -o -iname '*.cob' -o -iname '*.irr' -o -iname '*.3mf' \
  -o -iname '*.m3d' -o -iname '*.ogex' -o -iname '*.smd' -o -iname '*.q3o' -o -iname '*.b3d' \) \
  | sort > "$TMP/files"
i=0
while read -r f; do
  i=$((i + 1))
  timeout 120 "$BIN" info "$f" --json > "$TMP/$i.json" 2>/dev/null || echo '{}' > "$TMP/$i.json"
  if [[ -n ${BASELINE:-} ]]; then
    timeout 120 "$BASELINE" info "$f" --json > "$TMP/$i.base.json" 2>/dev/null ||
      echo '{}' > "$TMP/$i.base.json"
  fi
  printf '%s\t%s\n' "$f" "$i" >> "$TMP/index"
done < "$TMP/files"
python3 - "$TMP" "$MODELS" <<'PY'
import json, os, sys
tmp, models = sys.argv[1], sys.argv[2]
loaded = stated = differ = warned = changed = silent = 0
for line in open(os.path.join(tmp, "index")):
    f, i = line.rstrip("\n").split("\t")
    rel = os.path.relpath(f, models)
    j = json.load(open(os.path.join(tmp, i + ".json")))
    base_path = os.path.join(tmp, i + ".base.json")
    if os.path.exists(base_path):
        b = json.load(open(base_path))
        if b.get("triangles") != j.get("triangles"):
            changed += 1
            print(f"CHANGED {rel}: triangles {b.get('triangles')} before, {j.get('triangles')} now")
    if "triangles" not in j:
        continue
    loaded += 1
    d = j.get("declared", {})
    loss = [w for w in j.get("warnings", []) if "declares" in w or "vertices (" in w]
    if d.get("source"):
        stated += 1
    dt, lt = d.get("triangles"), d.get("loaded_triangles")
    if dt is not None and dt != lt:
        differ += 1
        if not loss:
            silent += 1
        print(f"DIFFER {rel}: {d.get('source')}: {d.get('faces')} faces, {dt} triangles "
              f"({d.get('triangle_rule')}), {lt} loaded" + ("" if loss else "  [NO WARNING]"))
    if loss:
        warned += 1
        for w in loss:
            print(f"WARNING {rel}: {w}")
print(f"summary: {loaded} files loaded, {stated} state face counts, {differ} differ from the "
      f"loaded count ({silent} of them without a warning), {warned} with a face-loss warning"
      + (f", {changed} changed triangle count against the baseline" if changed or
         os.path.exists(os.path.join(tmp, "1.base.json")) else ""))
PY
