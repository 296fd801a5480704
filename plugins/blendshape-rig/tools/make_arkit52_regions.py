#!/usr/bin/env python3
"""Writes the default region labels of the ARKit-52 head (arkit52.regions.json).

Usage: make_arkit52_regions.py mh_head_arkit52.glb arkit52.regions.json

The regions are chosen by which morph targets move which vertices, on the face skin only:
the skin is the largest connected part of the mesh (4459 vertices); the eyeballs, eyelashes,
teeth and tongue are separate parts and are left out, because the cloning algorithm compares
skin surfaces and those parts have no counterpart on the other faces.

For a target t, rel_t(v) = |delta_t(v)| / max over the skin of |delta_t|. Then
  mouth         = rel_mouthClose >= 0.45  or  rel_mouthPucker >= 0.8       (the lips)
  jaw           = rel_jawOpen >= 0.3, minus the mouth                   (chin and lower jaw)
  left_eye      = x > 0 and (rel_eyeBlinkLeft >= 0.1 or rel_eyeLookUpLeft >= 0.5)  (lids)
  left_eyebrow  = x > 0 and (rel_browDownLeft >= 0.5 or rel_browOuterUpLeft >= 0.5
                             or rel_browInnerUp >= 0.5), minus the left eye
and the right side mirrored (x < 0, the *Right targets). Left is the subject's left: the
*Left targets move vertices with x > 0. The thresholds were tuned by rendering the coloured
face and looking at it. Colours are fm::defaultRegionTemplates(). Python standard library only.
"""
import json
import math
import struct
import sys

COLOURS = {  # fm::defaultRegionTemplates()
    "mouth": [139, 0, 0], "jaw": [0, 160, 0], "left_eye": [30, 80, 230],
    "right_eye": [230, 210, 0], "left_eyebrow": [0, 210, 230], "right_eyebrow": [150, 60, 200],
}


def read_glb(path):
    data = open(path, "rb").read()
    magic, version, length = struct.unpack_from("<4sII", data, 0)
    assert magic == b"glTF" and version == 2 and length == len(data), "not a GLB 2 file"
    json_length, json_type = struct.unpack_from("<II", data, 12)
    assert json_type == 0x4E4F534A
    gltf = json.loads(data[20:20 + json_length])
    bin_start = 20 + json_length + 8

    def accessor(index):
        acc = gltf["accessors"][index]
        view = gltf["bufferViews"][acc["bufferView"]]
        assert "byteStride" not in view and "sparse" not in acc
        width = {"SCALAR": 1, "VEC3": 3}[acc["type"]]
        code = {5126: "f", 5125: "I"}[acc["componentType"]]
        start = bin_start + view.get("byteOffset", 0) + acc.get("byteOffset", 0)
        values = struct.unpack_from("<%d%s" % (acc["count"] * width, code), data, start)
        return [values[k:k + width] for k in range(0, len(values), width)]

    primitive = gltf["meshes"][0]["primitives"][0]
    positions = accessor(primitive["attributes"]["POSITION"])
    indices = [i[0] for i in accessor(primitive["indices"])]
    names = gltf["meshes"][0]["extras"]["targetNames"]
    targets = {name: accessor(t["POSITION"]) for name, t in zip(names, primitive["targets"])}
    return positions, indices, targets


def largest_part(count, indices):
    parent = list(range(count))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    for k in range(0, len(indices), 3):
        a, b, c = (find(i) for i in indices[k:k + 3])
        parent[b] = a
        parent[find(c)] = a
    parts = {}
    for v in range(count):
        parts.setdefault(find(v), []).append(v)
    return set(max(parts.values(), key=len))


def main(glb, out):
    positions, indices, targets = read_glb(glb)
    skin = largest_part(len(positions), indices)

    def rel(name):
        size = [math.sqrt(sum(c * c for c in d)) for d in targets[name]]
        peak = max(size[v] for v in skin)
        return [s / peak for s in size]

    cache = {}

    def moved(rules, side=0):
        chosen = set()
        for name, threshold in rules:
            r = cache.setdefault(name, rel(name))
            chosen |= {v for v in skin if r[v] >= threshold and side * positions[v][0] >= 0
                       and (side == 0 or positions[v][0] != 0)}
        return chosen

    mouth = moved([("mouthClose", 0.45), ("mouthPucker", 0.8)])
    regions = {"mouth": mouth, "jaw": moved([("jawOpen", 0.3)]) - mouth}
    for side, word in ((1, "left"), (-1, "right")):
        suffix = word.capitalize()
        eye = moved([("eyeBlink" + suffix, 0.1), ("eyeLookUp" + suffix, 0.5)], side)
        brow = moved([("browDown" + suffix, 0.5), ("browOuterUp" + suffix, 0.5),
                      ("browInnerUp", 0.5)], side) - eye
        regions[word + "_eye"] = eye
        regions[word + "_eyebrow"] = brow

    order = ["mouth", "jaw", "left_eye", "right_eye", "left_eyebrow", "right_eyebrow"]
    lines = ['{', ' "format": "facemap.regions",', ' "version": 1,', ' "face": "arkit52",',
             ' "vertexCount": %d,' % len(positions), ' "regions": [']
    for k, name in enumerate(order):
        ids = ", ".join(str(v) for v in sorted(regions[name]))
        lines.append('  {"name": "%s", "colour": %s,\n   "vertices": [%s]}%s'
                     % (name, json.dumps(COLOURS[name]), ids, "," if k + 1 < len(order) else ""))
        print("%-14s %4d vertices" % (name, len(regions[name])))
    lines += [' ]', '}']
    with open(out, "w") as handle:
        handle.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
