#!/usr/bin/env python3
"""A starting point for your own detector in the loop, in plain Python 3 (no extra packages).

It speaks the harness's exec protocol in text mode (harness/README.md, "External detectors"):

    storm run scenarios/ci/box_crossing.yaml --detector storm-ng,exec:harness/clients/example_client.py

The detector inside is deliberately simple, to be replaced by yours: background subtraction on a
0.2 m voxel grid in the world frame. Voxels hit during the first LEARN frames, or hit in STATIC
frames in a row later, are background; the other points between the floor and 2.5 m are grouped
into 26-connected voxel clusters, and each cluster with at least MIN_POINTS points is reported at
its centroid, with an id kept by nearest neighbour from the previous frame. It assumes a sensor
that does not move (it does not de-skew) and knows nothing of occlusion; it is here to show the
framing, not to compete.

Copy it, keep read_frame() and write_detections(), and put your code in Detector.process().
"""
import math
import sys

VOXEL = 0.2  # m
LEARN = 10  # frames of pure background learning
STATIC = 20  # frames in a row that make a voxel background later
MIN_POINTS = 5
Z_MIN, Z_MAX = 0.1, 2.5  # m, world frame
GATE = 0.6  # m, id kept when the nearest previous detection is this close


def read_frame(stdin):
    """One frame from the harness, or None at the end of input.

    Returns (index, stamp, T, points): T is the 3x4 row-major T_world_sensor at the stamp,
    points a list of (x, y, z, intensity, t) in the sensor frame.
    """
    head = stdin.readline()
    if not head:
        return None
    word, index, _t_start, stamp, n_points, n_poses = head.split()
    if word != b"frame":
        raise ValueError("expected a 'frame' line, got %r" % head)
    pose = [float(v) for v in stdin.readline().split()[1:]]
    stdin.readline()  # velocity VX VY VZ (sensor frame, m/s)
    stdin.readline()  # poses T0 DT, then n_poses pose lines for de-skewing
    for _ in range(int(n_poses)):
        stdin.readline()
    points = []
    for _ in range(int(n_points)):
        x, y, z, i, t = stdin.readline().split()
        points.append((float(x), float(y), float(z), float(i), float(t)))
    return int(index), stamp.decode(), pose, points


def write_detections(stdout, index, stamp, detections):
    """Answers one frame: echo its index and stamp, then one line per detection (world frame)."""
    lines = ["detections %d %s %d" % (index, stamp, len(detections))]
    for det_id, (x, y, z) in detections:
        lines.append("%d %.6f %.6f %.6f" % (det_id, x, y, z))
    stdout.write(("\n".join(lines) + "\n").encode())
    stdout.flush()


class Detector:
    def __init__(self):
        self.frames = 0
        self.background = set()
        self.run = {}  # voxel -> frames in a row it was hit
        self.previous = []  # (id, position)
        self.next_id = 1

    def process(self, pose, points):
        r = pose
        hit = {}
        for x, y, z, _i, _t in points:
            wx = r[0] * x + r[1] * y + r[2] * z + r[3]
            wy = r[4] * x + r[5] * y + r[6] * z + r[7]
            wz = r[8] * x + r[9] * y + r[10] * z + r[11]
            key = (math.floor(wx / VOXEL), math.floor(wy / VOXEL), math.floor(wz / VOXEL))
            hit.setdefault(key, []).append((wx, wy, wz))
        self.frames += 1
        self.run = {k: self.run.get(k, 0) + 1 for k in hit}
        if self.frames <= LEARN:
            self.background.update(hit)
            return []
        self.background.update(k for k, n in self.run.items() if n >= STATIC)
        fg = {k: v for k, v in hit.items()
              if k not in self.background and Z_MIN <= (k[2] + 0.5) * VOXEL <= Z_MAX}
        found = []
        seen = set()
        for start in fg:
            if start in seen:
                continue
            seen.add(start)
            stack, cluster = [start], []
            while stack:
                k = stack.pop()
                cluster.extend(fg[k])
                for dx in (-1, 0, 1):
                    for dy in (-1, 0, 1):
                        for dz in (-1, 0, 1):
                            n = (k[0] + dx, k[1] + dy, k[2] + dz)
                            if n in fg and n not in seen:
                                seen.add(n)
                                stack.append(n)
            if len(cluster) >= MIN_POINTS:
                c = [sum(p[j] for p in cluster) / len(cluster) for j in range(3)]
                found.append(tuple(c))
        out = []
        for c in found:
            best = min(self.previous, key=lambda p: math.dist(p[1], c), default=None)
            if best is not None and math.dist(best[1], c) <= GATE:
                det_id = best[0]
            else:
                det_id, self.next_id = self.next_id, self.next_id + 1
            out.append((det_id, c))
        self.previous = out
        return out


def main():
    stdin, stdout = sys.stdin.buffer, sys.stdout.buffer
    stdout.write(b"STORM-SIL-DETECTOR 1 text\n")  # hello: protocol version 1, text mode
    stdout.flush()
    detector = Detector()
    while True:
        frame = read_frame(stdin)
        if frame is None:
            return 0  # the harness closed our input: the run is over
        index, stamp, pose, points = frame
        write_detections(stdout, index, stamp, detector.process(pose, points))


if __name__ == "__main__":
    sys.exit(main())
