#!/usr/bin/env python3
"""Synthesises the example clips of this folder (no capture involved; see README.md).

candide3-talk.csv   3 s at 30 fps of CANDIDE-3 animation units: the jaw opens and closes
                    twice, the outer brows rise once, the lips stretch at the end.
livelinkface-blink.csv  1 s at 60 fps in Live Link Face's CSV layout (Timecode,
                    BlendShapeCount, 52 ARKit curves): a blink and a small jaw opening.
"""
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def bump(t, start, end):
    """0 outside [start, end], a raised-cosine bump of height 1 inside."""
    if t <= start or t >= end:
        return 0.0
    return 0.5 - 0.5 * math.cos(2.0 * math.pi * (t - start) / (end - start))


def candide():
    rows = ["time,AUV11_jaw_drop,AUV5_outer_brow_raiser,AUV2_lip_stretcher"]
    for f in range(91):
        t = f / 30.0
        jaw = 0.9 * bump(t, 0.1, 1.1) + 0.6 * bump(t, 1.2, 2.0)
        brow = 0.8 * bump(t, 0.6, 2.2)
        stretch = 0.5 * bump(t, 2.1, 3.0)
        rows.append(f"{t:.6f},{jaw:.6f},{brow:.6f},{stretch:.6f}")
    return "\n".join(rows) + "\n"


ARKIT = ["EyeBlinkLeft", "EyeLookDownLeft", "EyeLookInLeft", "EyeLookOutLeft", "EyeLookUpLeft",
         "EyeSquintLeft", "EyeWideLeft", "EyeBlinkRight", "EyeLookDownRight", "EyeLookInRight",
         "EyeLookOutRight", "EyeLookUpRight", "EyeSquintRight", "EyeWideRight", "JawForward",
         "JawRight", "JawLeft", "JawOpen", "MouthClose", "MouthFunnel", "MouthPucker",
         "MouthRight", "MouthLeft", "MouthSmileLeft", "MouthSmileRight", "MouthFrownLeft",
         "MouthFrownRight", "MouthDimpleLeft", "MouthDimpleRight", "MouthStretchLeft",
         "MouthStretchRight", "MouthRollLower", "MouthRollUpper", "MouthShrugLower",
         "MouthShrugUpper", "MouthPressLeft", "MouthPressRight", "MouthLowerDownLeft",
         "MouthLowerDownRight", "MouthUpperUpLeft", "MouthUpperUpRight", "BrowDownLeft",
         "BrowDownRight", "BrowInnerUp", "BrowOuterUpLeft", "BrowOuterUpRight", "CheekPuff",
         "CheekSquintLeft", "CheekSquintRight", "NoseSneerLeft", "NoseSneerRight", "TongueOut"]


def livelink():
    rows = ["Timecode,BlendShapeCount," + ",".join(ARKIT)]
    for f in range(60):
        t = f / 60.0
        values = {name: 0.0 for name in ARKIT}
        values["EyeBlinkLeft"] = values["EyeBlinkRight"] = bump(t, 0.2, 0.5)
        values["JawOpen"] = 0.4 * bump(t, 0.4, 1.0)
        frame = 12 + f
        code = f"10:15:{30 + frame // 60:02d}:{frame % 60:02d}.000"
        rows.append(code + ",52," + ",".join(f"{values[n]:.4f}" for n in ARKIT))
    return "\n".join(rows) + "\n"


if __name__ == "__main__":
    with open(os.path.join(HERE, "candide3-talk.csv"), "w") as out:
        out.write(candide())
    with open(os.path.join(HERE, "livelinkface-blink.csv"), "w") as out:
        out.write(livelink())
