#!/usr/bin/python3
"""A plan that takes its whole time budget: a built-in scene's request (aquavis-scene) with the goal
shut inside a closed hollow box, so that no trajectory exists and the plan runs until its budget,
then answers NO_SAFE_TRAJECTORY. For tests that need a call in flight (drain, kill, retry).
Usage: slow_request.py IN.json OUT.json BUDGET_SECONDS"""
import json
import sys

request = json.load(open(sys.argv[1]))
g = request["goal"]
goal = [g.get("x", 0.0), g.get("y", 0.0), g.get("z", 0.0)]
half, wall = 1.6, 0.2
for axis in range(3):
    for side in (-1, 1):
        centre = list(goal)
        centre[axis] += side * half
        size = [2 * half + wall] * 3
        size[axis] = wall
        request.setdefault("scene", {}).setdefault("obstacles", []).append({
            "type": "BOX",
            "pose": {"position": dict(zip("xyz", centre)), "orientation": {"w": 1}},
            "size": dict(zip("xyz", size))})
request["options"] = {"states": 30, "timeBudget": float(sys.argv[3]), "maxIterations": 100000,
                      "samplingWarmStart": False, "detours": False}
json.dump(request, open(sys.argv[2], "w"))
