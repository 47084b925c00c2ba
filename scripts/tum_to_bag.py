#!/usr/bin/env python3
"""Writes a TUM RGB-D sequence (depth PNGs + motion-capture poses, e.g. test/data/real/tum_fr1_xyz) as a rosbag
that replays like a Kinect on a robot: registered depth (16UC1, mm) with its camera_info, and tf.

    scripts/tum_to_bag.py DATASET_DIR OUT.bag [--frames N]

Frames (REP-103/105): `map` is z up with the floor at z = 0. The mocap world is neither gravity aligned nor
at floor level, so it hangs below `map` as `mocap` (tf_static, estimated from the frames themselves, see
estimate_floor); the mocap pose of the optical centre, interpolated at each depth stamp, is mocap ->
openni_rgb_optical_frame on /tf. The camera was handheld: base_footprint (on /tf, at each depth stamp) is its
ground point, heading along its optical axis, standing in for the robot the world model centres its window on.

The module also serves the tests, which project the same PNGs with the same poses independently."""
import argparse
import struct
import sys
import zlib

import numpy as np

FX = FY = 525.0  # the dataset's registered depth: ROS default intrinsics, no distortion
CX, CY = 319.5, 239.5
UNITS_PER_METRE = 5000.0
OPTICAL_FRAME = "openni_rgb_optical_frame"
DEPTH_TOPIC = "/camera/depth_registered/image_raw"
INFO_TOPIC = "/camera/depth_registered/camera_info"


def read_png16(path):
    """A 16-bit greyscale PNG as a uint16 array (zlib + numpy; the dataset uses the None, Sub and Up filters)."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("%s: not a PNG file" % path)
    pos, idat, header = 8, [], None
    while pos + 8 <= len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", data[pos + 8:pos + 21])
        elif kind == b"IDAT":
            idat.append(data[pos + 8:pos + 8 + length])
        pos += 12 + length
    if header is None or header[2:5] != (16, 0, 0) or header[6] != 0:
        raise ValueError("%s: need a 16-bit greyscale, non-interlaced PNG, got IHDR %s" % (path, header))
    width, height = header[0], header[1]
    rows = np.frombuffer(zlib.decompress(b"".join(idat)), np.uint8).reshape(height, 2 * width + 1)
    out = np.empty((height, width, 2), np.uint8)
    previous = np.zeros((width, 2), np.uint8)
    for v in range(height):
        line = rows[v, 1:].reshape(width, 2)
        kind = rows[v, 0]
        if kind == 0:
            out[v] = line
        elif kind == 1:  # Sub: each byte adds the one a pixel (2 bytes) before it
            out[v] = np.cumsum(line, axis=0, dtype=np.uint8)
        elif kind == 2:  # Up: each byte adds the one above it
            out[v] = line + previous
        else:
            raise ValueError("%s: row %d uses PNG filter %d (only None, Sub, Up are read)" % (path, v, kind))
        previous = out[v]
    return (out[..., 0].astype(np.uint16) << 8) | out[..., 1]


def read_list(path, columns):
    """The rows of a TUM list file (`#` comments) with at least `columns` fields."""
    rows = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            fields = line.split()
            if not fields or fields[0].startswith("#"):
                continue
            if len(fields) < columns:
                raise ValueError("%s:%d: need %d fields, got %d" % (path, n, columns, len(fields)))
            rows.append(fields)
    return rows


def load_frames(dataset, count=None):
    """[(stamp, png path)] of the depth frames in depth.txt, the first `count` of them."""
    rows = read_list(dataset + "/depth.txt", 2)[:count]
    return [(float(stamp), dataset + "/" + name) for stamp, name in rows]


def load_groundtruth(dataset):
    """(N,) stamps and (N, 7) poses tx ty tz qx qy qz qw of the optical centre in the mocap world."""
    rows = np.array(read_list(dataset + "/groundtruth.txt", 8), dtype=float)[:, :8]
    if not np.all(np.isfinite(rows)) or np.any(np.diff(rows[:, 0]) <= 0):
        raise ValueError(dataset + "/groundtruth.txt: stamps must increase and values be finite")
    return rows[:, 0], rows[:, 1:]


def quaternion_matrix(q):
    x, y, z, w = np.asarray(q, float) / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def matrix_quaternion(r):
    """x y z w of a rotation matrix (Shepperd's method: the largest diagonal term keeps it well conditioned)."""
    t = np.trace(r)
    i = int(np.argmax([t, r[0, 0], r[1, 1], r[2, 2]]))
    if i == 0:
        s = 2.0 * np.sqrt(1.0 + t)
        q = [(r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s, s / 4]
    else:
        a, b, c = [(0, 1, 2), (1, 2, 0), (2, 0, 1)][i - 1]
        s = 2.0 * np.sqrt(1.0 + r[a, a] - r[b, b] - r[c, c])
        q = [0.0, 0.0, 0.0, (r[c, b] - r[b, c]) / s]
        q[a], q[b], q[c] = s / 4, (r[a, b] + r[b, a]) / s, (r[a, c] + r[c, a]) / s
    return np.array(q)


def interpolate_pose(stamps, poses, t, max_gap=0.05):
    """4x4 mocap_T_optical at t: translation linear, rotation slerp between the samples around t. Raises when
    t is outside the samples or they are more than max_gap s apart there (a mocap dropout)."""
    k = int(np.searchsorted(stamps, t))
    if k == 0 or k == len(stamps) or stamps[k] - stamps[k - 1] > max_gap:
        raise ValueError("no motion-capture poses around t = %.6f within %.3f s" % (t, max_gap))
    a = (t - stamps[k - 1]) / (stamps[k] - stamps[k - 1])
    q0, q1 = poses[k - 1, 3:] / np.linalg.norm(poses[k - 1, 3:]), poses[k, 3:] / np.linalg.norm(poses[k, 3:])
    if q0 @ q1 < 0:
        q1 = -q1
    angle = np.arccos(min(1.0, q0 @ q1))
    q = q0 if angle < 1e-9 else (np.sin((1 - a) * angle) * q0 + np.sin(a * angle) * q1) / np.sin(angle)
    m = np.eye(4)
    m[:3, :3] = quaternion_matrix(q)
    m[:3, 3] = (1 - a) * poses[k - 1, :3] + a * poses[k, :3]
    return m


def optical_points(depth_m):
    """(N, 3) points in the optical frame of the pixels with a return, row-major, and their (N,) flat indices."""
    v, u = np.nonzero(depth_m > 0)
    z = depth_m[v, u]
    return np.column_stack([(u - CX) / FX * z, (v - CY) / FY * z, z]), v * depth_m.shape[1] + u


def fit_plane(points, rng, threshold, max_tilt, iterations=300):
    """RANSAC plane (unit normal with positive z, point on it, inlier mask) with a normal within max_tilt
    (rad) of z, refined by least squares over its inliers."""
    best = np.zeros(len(points), bool)
    for _ in range(iterations):
        a, b, c = points[rng.choice(len(points), 3, replace=False)]
        n = np.cross(b - a, c - a)
        if np.linalg.norm(n) < 1e-9:
            continue
        n = n / np.linalg.norm(n) * np.sign(n[2])
        if np.arccos(min(1.0, n[2])) > max_tilt:
            continue
        inliers = np.abs((points - a) @ n) < threshold
        if inliers.sum() > best.sum():
            best = inliers
    if best.sum() < 3:
        raise ValueError("no plane within %.1f deg of the mocap z axis" % np.degrees(max_tilt))
    centre = points[best].mean(axis=0)
    n = np.linalg.svd(points[best] - centre, full_matrices=False)[2][2]
    return n * np.sign(n[2]), centre, best


def estimate_floor(frames, stamps, poses, step=10, pixel_step=7):
    """4x4 map_T_mocap and a description. Assumption: the desk, the largest horizontal plane of these frames,
    is level, so its normal is gravity (z of map); the floor is the most populated height, along that normal,
    of the points more than 0.5 m below the desk (it is seen beyond the desk's edge)."""
    cloud = []
    for stamp, path in frames[::step]:
        p, _ = optical_points(read_png16(path) / UNITS_PER_METRE)
        m = interpolate_pose(stamps, poses, stamp)
        cloud.append(p[::pixel_step] @ m[:3, :3].T + m[:3, 3])
    cloud = np.vstack(cloud)
    rng = np.random.default_rng(1)
    up, desk_point, _ = fit_plane(cloud, rng, threshold=0.01, max_tilt=np.radians(10))
    heights = cloud @ up
    desk = desk_point @ up
    below = heights[heights < desk - 0.5]
    if below.size < 200:
        raise ValueError("only %d points below the desk: the floor is not seen" % below.size)
    counts, edges = np.histogram(below, bins=np.arange(below.min(), below.max() + 0.02, 0.02))
    k = int(np.argmax(counts))
    floor = float(np.median(below[(below >= edges[k] - 0.02) & (below < edges[k + 1] + 0.02)]))
    # The smallest rotation taking `up` to z keeps map's x and y near the mocap's.
    axis = np.cross(up, [0.0, 0.0, 1.0])
    s, c = np.linalg.norm(axis), up[2]
    k_ = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    rotation = np.eye(3) + k_ + k_ @ k_ * ((1 - c) / (s * s)) if s > 1e-12 else np.eye(3)
    m = np.eye(4)
    m[:3, :3] = rotation
    m[2, 3] = -floor
    text = ("gravity from the desk plane: %.2f deg off mocap z; floor %.3f m and desk %.3f m along it (the desk "
            "top %.3f m above the floor; %d floor-level points)"
            % (np.degrees(np.arccos(c)), floor, desk, desk - floor, below.size))
    return m, text


def ground_pose(map_t_optical):
    """4x4 map_T_base_footprint: the camera's ground point, x along its optical axis's horizontal direction."""
    forward = map_t_optical[:3, 2]
    yaw = np.arctan2(forward[1], forward[0])
    m = np.eye(4)
    m[:2, :2] = [[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]]
    m[:2, 3] = map_t_optical[:2, 3]
    return m


def transform_msg(parent, child, matrix, stamp):
    from geometry_msgs.msg import TransformStamped
    t = TransformStamped()
    t.header.stamp, t.header.frame_id, t.child_frame_id = stamp, parent, child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = matrix[:3, 3]
    q = t.transform.rotation
    q.x, q.y, q.z, q.w = matrix_quaternion(matrix[:3, :3])
    return t


def camera_info(stamp):
    from sensor_msgs.msg import CameraInfo
    info = CameraInfo()
    info.header.stamp, info.header.frame_id = stamp, OPTICAL_FRAME
    info.width, info.height = 640, 480
    info.distortion_model, info.D = "plumb_bob", [0.0] * 5
    info.K = [FX, 0, CX, 0, FY, CY, 0, 0, 1]
    info.R = [1, 0, 0, 0, 1, 0, 0, 0, 1]
    info.P = [FX, 0, CX, 0, 0, FY, CY, 0, 0, 0, 1, 0]
    return info


def depth_image(depth_units, stamp):
    """16UC1 in millimetres, as a Kinect driver publishes it (0 stays "no return")."""
    from sensor_msgs.msg import Image
    mm = np.round(depth_units / (UNITS_PER_METRE / 1000.0)).astype("<u2")
    img = Image()
    img.header.stamp, img.header.frame_id = stamp, OPTICAL_FRAME
    img.height, img.width = mm.shape
    img.encoding, img.is_bigendian, img.step = "16UC1", 0, 2 * mm.shape[1]
    img.data = mm.tobytes()
    return img


def write_bag(dataset, out, count=None):
    import rosbag
    import rospy
    from tf2_msgs.msg import TFMessage
    frames = load_frames(dataset, count)
    stamps, poses = load_groundtruth(dataset)
    map_t_mocap, text = estimate_floor(frames, stamps, poses)
    print(text)
    start = rospy.Time.from_sec(frames[0][0])
    # A latched connection, so that `rosbag play` latches /tf_static as a static broadcaster does.
    latched = {"callerid": "/tum_to_bag", "latching": "1", "type": TFMessage._type, "md5sum": TFMessage._md5sum,
               "message_definition": TFMessage._full_text}
    with rosbag.Bag(out, "w") as bag:
        bag.write("/tf_static", TFMessage([transform_msg("map", "mocap", map_t_mocap, start)]), start,
                  connection_header=latched)
        for stamp, path in frames:
            t = rospy.Time.from_sec(stamp)
            mocap_t_optical = interpolate_pose(stamps, poses, stamp)
            tf = [transform_msg("mocap", OPTICAL_FRAME, mocap_t_optical, t),
                  transform_msg("map", "base_footprint", ground_pose(map_t_mocap @ mocap_t_optical), t)]
            bag.write("/tf", TFMessage(tf), t)
            bag.write(INFO_TOPIC, camera_info(t), t)
            bag.write(DEPTH_TOPIC, depth_image(read_png16(path), t), t)
    return len(frames)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("dataset", help="directory with depth.txt, groundtruth.txt and depth/")
    parser.add_argument("out", help="bag to write")
    parser.add_argument("--frames", type=int, default=None, help="only the first N depth frames")
    args = parser.parse_args(argv)
    try:
        n = write_bag(args.dataset.rstrip("/"), args.out, args.frames)
    except (OSError, ValueError) as e:
        sys.exit("tum_to_bag: %s" % e)
    print("wrote %d depth frames to %s" % (n, args.out))


if __name__ == "__main__":
    main(sys.argv[1:])
