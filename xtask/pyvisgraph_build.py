"""Times pyvisgraph's visibility-graph build on a scene printed by the costmap example
`random_scene_json`, for docs/performance.md. Usage: python3 pyvisgraph_build.py scene.json"""
import json
import statistics
import sys
import time

import pyvisgraph as vg
from pyvisgraph.visible_vertices import visible_vertices

scene = json.load(open(sys.argv[1]))
polygons = [[vg.Point(x, y) for x, y in poly] for poly in scene["obstacles"]]
runs = int(sys.argv[2]) if len(sys.argv) > 2 else 3
times = []
for _ in range(runs):
    graph = vg.VisGraph()
    start = time.perf_counter()
    graph.build(polygons, workers=1, status=False)
    # The terminals (vehicles, targets) join the graph as pyvisgraph adds start/goal points.
    for x, y in scene["points"]:
        visible_vertices(vg.Point(x, y), graph.graph)
    times.append(time.perf_counter() - start)
print(json.dumps({"median_seconds": statistics.median(times), "runs": times,
                  "edges": len(graph.visgraph.get_edges())}))
