#!/usr/bin/env bash
# Does Blender's glTF importer load a head.glb with its mesh and its three textures (issue 14: "Blender's glTF importer
# loads it with its textures")? Runs `blender --background --python-expr` with the bundled io_scene_gltf2 importer and
# checks: one mesh with the head's vertex count, a material whose Principled BSDF takes its Base Color from an image
# (C), its Normal from a Normal Map node fed by an image (N), and its specular from an image (S, through
# KHR_materials_specular; the importer reads the texture's alpha). Prints what it found; exit 1 when something is
# missing. Debian 12's Blender 3.4 importer calls numpy's removed np.bool alias (numpy 1.24): the check restores it
# first and says so. Blender is optional (Debian's `blender`, ~90 MB: `apt-get install -y blender`; not in scripts/setup.sh):
# without it the check is skipped with a message (exit 0).
# Usage (repository root, after building): experiments/blender_import_check.sh [HEAD.glb]
# Without an argument it makes a head: `headforge demo` output in $WORK if there, else a quick pipeline's head.
# Environment: HF (default ./build/headforge), WORK (default /tmp/blender_import_check), BLENDER (default blender).
set -euo pipefail
HF=${HF:-./build/headforge}
WORK=${WORK:-/tmp/blender_import_check}
BLENDER=${BLENDER:-blender}
if ! command -v "$BLENDER" > /dev/null; then
  echo "blender_import_check: no '$BLENDER' on PATH (apt-get install -y blender): skipped" >&2
  exit 0
fi
GLB=${1:-}
if [ -z "$GLB" ]; then
  mkdir -p "$WORK"
  if [ ! -f "$WORK/pipe/pipeline.yaml" ]; then
    "$HF" synth --out "$WORK/scans" --subjects 8 --res 64 --seed 1 --quiet
    "$HF" prepare --scans "$WORK/scans" --out "$WORK/data.h5" --res 64 --quiet > /dev/null
    "$HF" train configs/small/pipeline.yaml data="$WORK/data.h5" train.epochs=0 train.steps=2 --out "$WORK/pipe" \
      --quiet > /dev/null
  fi
  rm -rf "$WORK/head"
  "$HF" generate --pipeline "$WORK/pipe" --out "$WORK/head" --seed 1 2> /dev/null
  GLB="$WORK/head/head.glb"
fi
GLB=$(realpath "$GLB")
echo "blender_import_check: $("$BLENDER" --version 2> /dev/null | head -1), importing $GLB" >&2
LOG=$(mktemp)
set +e
"$BLENDER" --background --factory-startup --python-exit-code 1 --python-expr '
import sys, bpy, addon_utils
glb = sys.argv[sys.argv.index("--") + 1]
import numpy
if not hasattr(numpy, "bool"):
    # Debian 12 pairs Blender 3.4 (whose importer calls np.bool) with numpy 1.24, which removed that alias.
    numpy.bool = bool
    print("CHECK numpy", numpy.__version__, "has no np.bool: restored for the importer (gltf2_blender_mesh.py uses it)")
bpy.ops.wm.read_factory_settings(use_empty=True)
addon_utils.enable("io_scene_gltf2", default_set=True)
bpy.ops.import_scene.gltf(filepath=glb)
problems = []
meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
print("CHECK meshes:", [(o.name, len(o.data.vertices), len(o.data.polygons)) for o in meshes])
if len(meshes) != 1: problems.append("expected one mesh, got %d" % len(meshes))
def source_image(socket, depth=0):
    # The image a socket is fed from, through Normal Map / Separate / Math nodes the importer puts between.
    for link in socket.links:
        n = link.from_node
        if n.type == "TEX_IMAGE": return n.image
        if depth < 4:
            for s in n.inputs:
                img = source_image(s, depth + 1)
                if img: return img
    return None
for o in meshes:
    mats = [s.material for s in o.material_slots if s.material]
    if not mats: problems.append("the mesh has no material"); continue
    m = mats[0]
    bsdf = next((n for n in m.node_tree.nodes if n.type == "BSDF_PRINCIPLED"), None)
    if bsdf is None: problems.append("no Principled BSDF"); continue
    spec_inputs = [s for s in bsdf.inputs if s.name in ("Specular", "Specular IOR Level")]
    found = {"base colour": source_image(bsdf.inputs["Base Color"]),
             "normal": source_image(bsdf.inputs["Normal"]),
             "specular": next((source_image(s) for s in spec_inputs if source_image(s)), None)}
    if found["specular"] is None:
        # Blender 3.4 keeps KHR_materials_specular in its glTF settings node group (for a round trip), not on the BSDF.
        group = [l for l in m.node_tree.links if l.to_node.type == "GROUP" and "Specular" in l.to_socket.name
                 and l.from_node.type == "TEX_IMAGE"]
        if group:
            found["specular"] = group[0].from_node.image
            print("CHECK specular: the texture\x27s %s channel feeds the node group \x27%s\x27 (socket %s), not the "
                  "Principled BSDF (its Specular stays %.2f): kept for export, not shaded" % (group[0].from_socket.name,
                  group[0].to_node.node_tree.name, group[0].to_socket.name, bsdf.inputs["Specular"].default_value))
    normal_map = any(l.from_node.type == "NORMAL_MAP" for l in bsdf.inputs["Normal"].links)
    for k, img in found.items():
        print("CHECK %s texture:" % k, (img.name, tuple(img.size)) if img else None)
        if img is None or img.size[0] == 0: problems.append("no %s texture" % k)
    print("CHECK normal map node:", normal_map, "; double sided:", not m.use_backface_culling,
          "; metallic", bsdf.inputs["Metallic"].default_value, "roughness", bsdf.inputs["Roughness"].default_value)
    if not normal_map: problems.append("the normal texture does not go through a Normal Map node")
print("CHECK images in the file:", sorted((i.name, tuple(i.size)) for i in bpy.data.images))
print("CHECK result:", "ok" if not problems else "; ".join(problems))
sys.exit(1 if problems else 0)
' -- "$GLB" > "$LOG" 2>&1
rc=$?
set -e
grep -E "^CHECK|Error" "$LOG" || tail -20 "$LOG"
rm -f "$LOG"
exit $rc
