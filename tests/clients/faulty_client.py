#!/usr/bin/env python3
"""An exec-protocol client (text mode) that misbehaves on purpose, for tests/test_external.cpp.

    faulty_client.py MODE FRAME

answers frames before FRAME correctly (no detections), then at FRAME:
  crash   exits with status 3 without answering
  hang    sleeps for an hour
  garbage writes a line that is not an answer
  wrong   answers for the next frame's index
  nan     answers with a detection at x = nan
  nohello (FRAME ignored) writes no hello line and exits
  badhello writes a hello line of another protocol version
"""
import sys
import time

mode, at = sys.argv[1], int(sys.argv[2])
out = sys.stdout.buffer
if mode == "nohello":
    sys.exit(0)
out.write(b"STORM-SIL-DETECTOR 9 text\n" if mode == "badhello" else b"STORM-SIL-DETECTOR 1 text\n")
out.flush()
stdin = sys.stdin.buffer
while True:
    head = stdin.readline()
    if not head:
        sys.exit(0)
    _, index, _t0, stamp, n_points, n_poses = head.split()
    for _ in range(3 + int(n_poses) + int(n_points)):
        stdin.readline()
    index = int(index)
    if index == at:
        if mode == "crash":
            sys.exit(3)
        if mode == "hang":
            time.sleep(3600)
        if mode == "garbage":
            out.write(b"hello world\n")
            out.flush()
            continue
        if mode == "wrong":
            index += 1
        if mode == "nan":
            out.write(b"detections %d %s 1\n7 nan 0 0\n" % (index, stamp))
            out.flush()
            continue
    out.write(b"detections %d %s 0\n" % (index, stamp))
    out.flush()
