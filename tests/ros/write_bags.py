#!/usr/bin/python3
"""Bags written by python3-rosbag, not by storm: a box room with one box moving at 1 m/s past a
sensor at rest, in each per-point time convention a real driver uses (tests/ros/README.md).

  write_bags.py MSG_DIR OUT_DIR

MSG_DIR is ros/msg (the storm_sil/Truth and livox_ros_driver2/CustomMsg definitions, which the
bags carry; genpy builds their classes, so no compiled package is used). Writes OUT_DIR/<name>.bag
for name in livox, offset_time, ouster, velodyne, untimed, custom, and OUT_DIR/expected.txt (one
line per bag: name, scans, the box's speed).
"""
import os
import struct
import sys

import numpy as np
import genpy
import genpy.dynamic
import rosbag
import rospy
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import PointCloud2, PointField
from std_msgs.msg import Header
from tf2_msgs.msg import TFMessage

T0 = 1_700_000_000.0          # an epoch stamp, as a robot's clock gives
SCANS = 60                    # 6 s at 10 Hz
PERIOD = 0.1
ROOM_LO, ROOM_HI = np.array([-5.0, -5.0, 0.0]), np.array([5.0, 5.0, 3.0])  # world frame, floor at z = 0
SENSOR = np.array([0.0, 0.0, 1.0])  # at rest, 1 m above the floor: /odom (or /tf) says so
BOX_SIZE = np.array([0.5, 0.5, 1.6])
SPEED = 1.0                   # m/s along +x


def box_center(t):
    return np.array([-3.0 + SPEED * t, 2.0, BOX_SIZE[2] / 2])


def definitions(msg_dir, root):
    """The full definition text of `root`, as a bag's connection carries it."""
    def text(t):
        with open(os.path.join(msg_dir, t + ".msg")) as f:
            return f.read()
    out, seen = text(root), {root}
    def deps(t):
        nonlocal out
        pkg = t.split("/")[0]
        for line in text(t).splitlines():
            line = line.split("#")[0].strip()
            if not line or "=" in line:
                continue
            ftype = line.split()[0].split("[")[0]
            if ftype in ("bool", "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64",
                         "float32", "float64", "string", "time", "duration"):
                continue
            full = "std_msgs/Header" if ftype == "Header" else ftype if "/" in ftype else pkg + "/" + ftype
            if full not in seen:
                seen.add(full)
                out += "\n" + "=" * 80 + "\nMSG: " + full + "\n" + text(full)
                deps(full)
    deps(root)
    return out


def rays(k):
    """Scan k's ray directions: a 1 x 2 deg grid over the Mid-360's field of view, shifted a little
    every scan (a Livox pattern does not repeat; a grid that repeats leaves voxels never seen)."""
    az = np.radians(np.arange(0.0, 360.0, 1.0) + (k * 0.618034) % 1.0)
    el = np.radians(np.arange(-7.0, 50.0, 2.0) + 2.0 * ((k * 0.381966) % 1.0))
    A, E = np.meshgrid(az, el)
    d = np.stack([np.cos(E) * np.cos(A), np.cos(E) * np.sin(A), np.sin(E)], axis=-1).reshape(-1, 3)
    return d


def cast(d, center):
    """Ranges along unit rays d from the sensor: the room's inside, or the box where it is nearer."""
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / d
        t_room = np.min(np.where(inv > 0, (ROOM_HI - SENSOR) * inv, (ROOM_LO - SENSOR) * inv), axis=1)
        lo, hi = center - BOX_SIZE / 2 - SENSOR, center + BOX_SIZE / 2 - SENSOR
        t1, t2 = lo * inv, hi * inv
        t_near = np.max(np.minimum(t1, t2), axis=1)
        t_far = np.min(np.maximum(t1, t2), axis=1)
    hit_box = (t_near <= t_far) & (t_near > 0) & (t_near < t_room)
    return np.where(hit_box, t_near, t_room), hit_box


def scan(k):
    """Points (sensor frame), their firing offsets in s from the scan start, box hits."""
    d = rays(k)
    n = len(d)
    offsets = np.arange(n) * (PERIOD / n)
    t_mid = k * PERIOD + PERIOD / 2
    r, on_box = cast(d, box_center(t_mid))
    return d * r[:, None], offsets, on_box


def cloud(layout, stamp, pts, offsets, seq):
    """A PointCloud2 in one driver's layout."""
    n = len(pts)
    header = Header(seq=seq, stamp=rospy.Time.from_sec(stamp), frame_id="lidar")
    F = PointField
    if layout == "livox":      # livox_ros_driver2: timestamp float64, absolute ns
        fields = [("x", F.FLOAT32), ("y", F.FLOAT32), ("z", F.FLOAT32), ("intensity", F.FLOAT32),
                  ("tag", F.UINT8), ("line", F.UINT8), ("timestamp", F.FLOAT64)]
        rows = [(p[0], p[1], p[2], 100.0, 0, 0, (stamp + o) * 1e9) for p, o in zip(pts, offsets)]
        fmt = "<ffffBBd"
    elif layout == "offset_time":  # uint32 ns since the header stamp
        fields = [("x", F.FLOAT32), ("y", F.FLOAT32), ("z", F.FLOAT32), ("reflectivity", F.UINT8),
                  ("offset_time", F.UINT32)]
        rows = [(p[0], p[1], p[2], 100, int(round(o * 1e9))) for p, o in zip(pts, offsets)]
        fmt = "<fffBI"
    elif layout == "ouster":   # Ouster: t uint32 ns since the header stamp, ring uint16
        fields = [("x", F.FLOAT32), ("y", F.FLOAT32), ("z", F.FLOAT32), ("intensity", F.FLOAT32),
                  ("t", F.UINT32), ("ring", F.UINT16)]
        rows = [(p[0], p[1], p[2], 50.0, int(round(o * 1e9)), 0) for p, o in zip(pts, offsets)]
        fmt = "<ffffIH"
    elif layout == "velodyne":  # Velodyne: time float32 s, relative to a header stamped at the scan's end
        header.stamp = rospy.Time.from_sec(stamp + PERIOD)
        fields = [("x", F.FLOAT32), ("y", F.FLOAT32), ("z", F.FLOAT32), ("intensity", F.FLOAT32),
                  ("ring", F.UINT16), ("time", F.FLOAT32)]
        rows = [(p[0], p[1], p[2], 50.0, 0, o - PERIOD) for p, o in zip(pts, offsets)]
        fmt = "<ffffHf"
    else:                      # no per-point time: one instant, stamped at the scan's end
        header.stamp = rospy.Time.from_sec(stamp + offsets[-1])
        fields = [("x", F.FLOAT32), ("y", F.FLOAT32), ("z", F.FLOAT32)]
        rows = [(p[0], p[1], p[2]) for p in pts]
        fmt = "<fff"
    step = struct.calcsize(fmt)
    offsets_in_point, at = [], 0
    for c in fmt[1:]:
        offsets_in_point.append(at)
        at += struct.calcsize("<" + c)
    msg = PointCloud2(header=header, height=1, width=n, is_bigendian=False, point_step=step,
                      row_step=step * n, is_dense=True)
    msg.fields = [PointField(name=nm, offset=off, datatype=dt, count=1)
                  for (nm, dt), off in zip(fields, offsets_in_point)]
    msg.data = b"".join(struct.pack(fmt, *r) for r in rows)
    return msg


def write_poses(bag, layout, start, end):
    """The sensor's pose over the scan, 100 Hz: nav_msgs/Odometry on /odom, or for the Ouster
    layout a /tf chain world -> base_link (static, 0.8 m up) -> os_sensor (0.2 m up)."""
    for t in np.arange(start, end + 0.0099, 0.01):
        stamp = rospy.Time.from_sec(min(t, end))
        if layout == "ouster":
            x = TransformStamped()
            x.header = Header(stamp=stamp, frame_id="base_link")
            x.child_frame_id = "os_sensor"
            x.transform.translation.z = 0.2
            x.transform.rotation.w = 1.0
            bag.write("/tf", TFMessage(transforms=[x]), stamp)
        else:
            o = Odometry()
            o.header = Header(stamp=stamp, frame_id="world")
            o.child_frame_id = "lidar"
            o.pose.pose.position.z = SENSOR[2]
            o.pose.pose.orientation.w = 1.0
            bag.write("/odom", o, stamp)
    if layout == "ouster" and abs(start - T0) < 1e-6:
        x = TransformStamped()
        x.header = Header(stamp=rospy.Time.from_sec(start), frame_id="world")
        x.child_frame_id = "base_link"
        x.transform.translation.z = 0.8
        x.transform.rotation.w = 1.0
        bag.write("/tf_static", TFMessage(transforms=[x]), rospy.Time.from_sec(start))


def main():
    msg_dir, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    truth_types = genpy.dynamic.generate_dynamic("storm_sil/Truth", definitions(msg_dir, "storm_sil/Truth"))
    livox_types = genpy.dynamic.generate_dynamic("livox_ros_driver2/CustomMsg",
                                                 definitions(msg_dir, "livox_ros_driver2/CustomMsg"))
    scans = [scan(k) for k in range(SCANS)]
    expected = []
    for layout in ["livox", "offset_time", "ouster", "velodyne", "untimed", "custom"]:
        path = os.path.join(out, layout + ".bag")
        with rosbag.Bag(path + ".tmp", "w") as bag:
            for k, (pts, offsets, on_box) in enumerate(scans):
                start = T0 + k * PERIOD
                end = start + offsets[-1]
                if layout == "custom":
                    m = livox_types["livox_ros_driver2/CustomMsg"]()
                    m.header = Header(seq=k, stamp=rospy.Time.from_sec(start), frame_id="livox_frame")
                    m.timebase = int(round(start * 1e9))
                    m.point_num = len(pts)
                    m.lidar_id = 0
                    m.rsvd = [0, 0, 0]
                    P = livox_types["livox_ros_driver2/CustomPoint"]
                    m.points = [P(offset_time=int(round(o * 1e9)), x=p[0], y=p[1], z=p[2], reflectivity=100,
                                  tag=0, line=0) for p, o in zip(pts, offsets)]
                    bag.write("/livox/lidar", m, rospy.Time.from_sec(end))
                else:
                    bag.write("/points", cloud(layout, start, pts, offsets, k), rospy.Time.from_sec(end))
                write_poses(bag, layout, start, end)
                T = truth_types["storm_sil/Truth"]()
                T.header = Header(seq=k, stamp=rospy.Time.from_sec(end), frame_id="world")
                T.scan_start, T.scan_end = start, end
                T.sensor.orientation.w = 1.0
                T.sensor.position.z = SENSOR[2]
                o = truth_types["storm_sil/TrueObject"]()
                c = box_center(end - T0)
                o.id, o.name, o.kind = 1, "box", "box"
                o.center.x, o.center.y, o.center.z = c
                o.reference.x, o.reference.y, o.reference.z = c
                o.box_min.x, o.box_min.y, o.box_min.z = c - BOX_SIZE / 2
                o.box_max.x, o.box_max.y, o.box_max.z = c + BOX_SIZE / 2
                o.velocity.x = SPEED
                o.returns = int(on_box.sum())
                o.proximity = -1.0
                T.objects = [o]
                bag.write("/storm/truth", T, rospy.Time.from_sec(end))
        os.replace(path + ".tmp", path)
        expected.append(f"{layout} {SCANS} {SPEED}")
    with open(os.path.join(out, "expected.txt"), "w") as f:
        f.write("\n".join(expected) + "\n")


if __name__ == "__main__":
    main()
