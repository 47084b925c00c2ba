#!/usr/bin/env python3
"""Real Kinect frames through the whole pipeline: scripts/tum_to_bag.py writes test/data/real/tum_fr1_xyz as a
bag, `rosbag play --clock` replays it into launch/pipeline.launch, and what comes out is checked against what
this file computes itself, with numpy, from the same PNGs, intrinsics and motion-capture poses:

1. each frame's obstacle_points are, pixel for pixel, where the independent projection puts them;
2. frames a second apart agree where they see the same desk, wall and objects;
3. every frame the bag holds was received and became a cloud;
4. the polygons are valid and cover the stored world points, but for lone noise points;
5. what the frames saw persistently is still in the world model at the end.

The callbacks only store what arrives; everything is evaluated after playback."""
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import numpy as np
import rosbag
import rospkg
import rospy
import rostest
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import PointCloud2

from depth_polygon_nav.msg import ObstaclePolygonArray

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from live_parameter_checks import DiagnosticsWatch, wait_for  # noqa: E402

PKG = rospkg.RosPack().get_path("depth_polygon_nav")
DATASET = os.path.join(PKG, "test/data/real/tum_fr1_xyz")
sys.path.insert(0, os.path.join(PKG, "scripts"))
import tum_to_bag as tum  # noqa: E402

# Half the recorded rate (15 Hz): the full pipeline keeps up with the Kinect on a quiet machine, and the test
# has to pass on a busy one; no queue on the way may drop a frame either way.
PLAY_RATE = 0.5
# The pipeline computes in float32 from the bag's millimetres, which this file rounds alike: its points differ
# from these float64 ones by float32 rounding of metre-scale values (~1e-6 m). 0.1 mm is far above that and
# far below the spacing of neighbouring pixels (>= 0.9 mm at min_range), so a shifted or wrong pixel fails.
POINT_TOL = 1e-4
# Two frames 1 s apart see the same surfaces with Kinect v1 depth noise (sigma ~ 1.5e-3 z^2: <= 2 cm at 3.5 m,
# a few mm at the desk) and mocap pose errors of a few mm: within 3 cm.
OVERLAP_TOL = 0.03
# The concave hull passes through its cluster's outer points; smoothing moves a boundary by at most its
# collinear tolerance (5 mm) and drops vertices closer than 1 cm: a stored point lies within 2 cm.
COVER_TOL = 0.02
CELL = 0.01  # m, the grid of the world model (config/world_model.yaml resolution)


def cloud_xy(msg):
    """(N, 2) float64 x, y of a PointCloud2 with float32 x and y fields."""
    offsets = {f.name: f.offset for f in msg.fields}
    dtype = np.dtype({"names": ["x", "y"], "formats": ["<f4", "<f4"], "offsets": [offsets["x"], offsets["y"]],
                      "itemsize": msg.point_step})
    a = np.frombuffer(msg.data, dtype=dtype, count=msg.width * msg.height)
    return np.column_stack([a["x"], a["y"]]).astype(float)


class CellGrid:
    """Dense rasters of points on cells of `cell` m over the box that holds every given point set."""

    def __init__(self, point_sets, cell=CELL):
        every = np.vstack([p for p in point_sets if len(p)])
        self.lo, self.cell = every.min(axis=0) - cell, cell
        self.shape = tuple(np.floor((every.max(axis=0) - self.lo) / cell).astype(int) + 2)

    def index(self, xy):
        ij = np.floor((xy - self.lo) / self.cell).astype(int)
        return ij[:, 0], ij[:, 1]

    def mark(self, xy):
        g = np.zeros(self.shape, bool)
        g[self.index(xy)] = True
        return g

    def centres(self, mask):
        return (np.column_stack(np.nonzero(mask)) + 0.5) * self.cell + self.lo


def dilate(mask, n):
    """Cells within n cells (a square) of a marked one, by a box sum over the summed-area table."""
    s = np.pad(mask.astype(np.int32), ((n + 1, n), (n + 1, n))).cumsum(axis=0).cumsum(axis=1)
    w = 2 * n + 1
    return (s[w:, w:] - s[:-w, w:] - s[w:, :-w] + s[:-w, :-w]) > 0


def near_any(query, reference, radius, cell=CELL):
    """For each query point: whether a reference point lies in a cell within `radius` of its cell (a square
    neighbourhood: a match within radius is found; one up to radius + 1.5 cells may count too)."""
    if len(reference) == 0 or len(query) == 0:
        return np.zeros(len(query), bool)
    grid = CellGrid([query, reference], cell)
    return dilate(grid.mark(reference), int(np.ceil(radius / cell)))[grid.index(query)]


def segment_distances(points, a, b):
    """(N, M) distances of N points to M segments a[j] -> b[j]."""
    d = b - a
    l2 = np.maximum((d * d).sum(axis=1), 1e-18)
    u = np.clip(((points[:, None, :] - a[None]) * d[None]).sum(axis=2) / l2, 0.0, 1.0)
    closest = a[None] + u[..., None] * d[None]
    return np.hypot(*(closest - points[:, None, :]).transpose(2, 0, 1))


def inside(points, v):
    """Even-odd rule: whether each of the (N, 2) points lies inside polygon v (M, 2)."""
    a, b = v, np.roll(v, 1, axis=0)
    x, y = points[:, :1], points[:, 1:]
    crosses = (a[None, :, 1] > y) != (b[None, :, 1] > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xs = (b[None, :, 0] - a[None, :, 0]) * (y - a[None, :, 1]) / (b[None, :, 1] - a[None, :, 1]) + a[None, :, 0]
    return ((crosses & (x < xs)).sum(axis=1) % 2) == 1


def polygon_faults(v):
    """What makes polygon v (M, 2) invalid: too few vertices, non-finite, no area, repeated vertices or edges
    that cross (a polygon that is not simple). Empty when valid."""
    if len(v) < 3:
        return ["%d vertices" % len(v)]
    if not np.all(np.isfinite(v)):
        return ["non-finite vertex"]
    faults = []
    area = 0.5 * np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1])
    if abs(area) < 1e-8:
        faults.append("area %.2g m^2" % area)
    a, b = v, np.roll(v, -1, axis=0)
    if np.any(np.hypot(*(b - a).T) < 1e-9):
        faults.append("a zero-length edge")
    m = len(v)
    for i in range(m):
        # Edges i and j (not neighbours) must not meet: strict orientation test on both.
        j = np.arange(i + 2, m if i > 0 else m - 1)
        if j.size == 0:
            continue

        def orient(p, q, r):
            return (q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1]) - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0])
        d1, d2 = orient(a[i], b[i], a[j]), orient(a[i], b[i], b[j])
        d3, d4 = orient(a[j], b[j], a[i]), orient(a[j], b[j], b[i])
        if np.any((d1 * d2 < 0) & (d3 * d4 < 0)):
            faults.append("edge %d crosses edge %d" % (i, int(j[np.flatnonzero((d1 * d2 < 0) & (d3 * d4 < 0))[0]])))
            break
    return faults


class Expected:
    """The independent projection of one frame: every pixel with a return inside [min_range, max_range] whose
    world height lies in the band, in row-major order; pixels within POINT_TOL of an edge may go either way."""

    def __init__(self, path, map_t_optical, band):
        self.path, self.pose = path, map_t_optical
        depth = self.depth()
        p, _ = tum.optical_points(depth)
        world = p @ map_t_optical[:3, :3].T + map_t_optical[:3, 3]
        d, z = p[:, 2], world[:, 2]
        valid = (d >= band["min_range"]) & (d <= band["max_range"])
        keep = valid & (z > band["h_min"]) & (z < band["h_max"])
        edge = (np.isclose(d, band["min_range"], atol=1e-9) | np.isclose(d, band["max_range"], atol=1e-9)
                | (np.abs(z - band["h_min"]) < POINT_TOL) | (np.abs(z - band["h_max"]) < POINT_TOL))
        candidate = keep | (edge & (d >= band["min_range"] - 1e-9) & (d <= band["max_range"] + 1e-9))
        self.xyz = world[candidate]
        self.xy = self.xyz[:, :2]
        self.either = edge[candidate]

    def depth(self):
        """The frame's depth image in metres, as the bag carries it (whole millimetres)."""
        return np.round(tum.read_png16(self.path) / (tum.UNITS_PER_METRE / 1000.0)) / 1000.0

    def sees(self, world, band):
        """Whether each world point (N, 3) lies in this frame's view with a return in range not nearer than
        10 cm in front of it (not hidden behind something else)."""
        p = (world - self.pose[:3, 3]) @ self.pose[:3, :3]
        with np.errstate(divide="ignore", invalid="ignore"):
            u = np.round(p[:, 0] / p[:, 2] * tum.FX + tum.CX)
            v = np.round(p[:, 1] / p[:, 2] * tum.FY + tum.CY)
        depth = self.depth()
        ok = (p[:, 2] > 0) & (u >= 0) & (u < depth.shape[1]) & (v >= 0) & (v < depth.shape[0])
        d = np.zeros(len(world))
        d[ok] = depth[v[ok].astype(int), u[ok].astype(int)]
        return ok & (d >= band["min_range"]) & (d <= band["max_range"]) & (d > p[:, 2] - 0.1)

    def match(self, got):
        """The expected points (N, 3) the cloud `got` (N, 2) holds, in order, or a text saying where it departs."""
        taken = ~self.either
        pos = 0
        start = 0
        for a in np.flatnonzero(self.either):
            pos += int(taken[start:a].sum())
            start = a + 1
            if pos < len(got) and np.max(np.abs(got[pos] - self.xy[a])) <= POINT_TOL:
                taken[a] = True
                pos += 1
        chosen = self.xyz[taken]
        if len(chosen) != len(got):
            return None, "%d points, the projection has %d (%d at a band edge)" % (
                len(got), len(chosen), int(self.either.sum()))
        err = np.max(np.abs(chosen[:, :2] - got), axis=1) if len(got) else np.zeros(1)
        if err.max() > POINT_TOL:
            k = int(np.argmax(err))
            return None, "point %d at (%.4f, %.4f), the projection's at (%.4f, %.4f)" % (k, *got[k], *chosen[k, :2])
        return chosen, None


class RealDataReplay(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_real_data_replay")
        cls.dir = tempfile.mkdtemp(prefix="dpn_real_bag_")
        cls.bag = os.path.join(cls.dir, "tum_fr1_xyz.bag")
        subprocess.check_call([sys.executable, os.path.join(PKG, "scripts/tum_to_bag.py"), DATASET, cls.bag])
        cls.lock = threading.Lock()
        cls.clouds, cls.worlds, cls.polygons, cls.clock = {}, {}, {}, []
        cls.diagnostics = DiagnosticsWatch()
        cls.subs = [rospy.Subscriber("/obstacle_points", PointCloud2, cls.store, (cls.clouds, None), queue_size=200),
                    rospy.Subscriber("/world_points", PointCloud2, cls.store, (cls.worlds, 5), queue_size=50),
                    rospy.Subscriber("/polygons", ObstaclePolygonArray, cls.store, (cls.polygons, None),
                                     queue_size=50),
                    rospy.Subscriber("/clock", Clock, lambda m: cls.clock.append(m.clock.to_sec()))]
        cls.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        time.sleep(1.0)
        subprocess.check_call(["rosbag", "play", "--clock", "-q", "-r", str(PLAY_RATE), "-d", "1", cls.bag])
        cls.settle()
        cls.load_truth()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    @classmethod
    def store(cls, msg, args):
        """Keeps a message by its stamp (the last `keep` of them when keep is set)."""
        into, keep = args
        with cls.lock:
            into[round(msg.header.stamp.to_sec(), 6)] = msg
            if keep and len(into) > keep:
                del into[min(into)]

    @classmethod
    def settle(cls):
        """Runs the clock on after playback (the nodelets' timers and diagnostics run on ROS time, which stopped
        with the bag) until DepthToPoints has reported every frame and the polygons of the last world arrived."""
        with rosbag.Bag(cls.bag) as b:
            cls.frame_count = b.get_message_count(tum.DEPTH_TOPIC)
        now = [max(cls.clock)]

        def done():
            now[0] += 0.01
            cls.clock_pub.publish(Clock(clock=rospy.Time.from_sec(now[0])))
            s = cls.diagnostics.values("/depth_to_points")
            with cls.lock:
                last_world = max(cls.worlds) if cls.worlds else None
                polygonized = last_world in cls.polygons
            return (s and int(s["received"]) >= cls.frame_count and int(s["frames waiting for tf"]) == 0
                    and len(cls.clouds) >= int(s["processed"]) and polygonized)
        wait_for(done, 30.0, period=0.01)
        cls.status = cls.diagnostics.values("/depth_to_points")

    @classmethod
    def load_truth(cls):
        """The independent projection of every frame, with the band the pipeline was configured with."""
        cls.band = {k: rospy.get_param("/depth_to_points/" + k) for k in ("min_range", "max_range", "h_min", "h_max")}
        frames = tum.load_frames(DATASET)
        stamps, poses = tum.load_groundtruth(DATASET)
        with rosbag.Bag(cls.bag) as b:
            static = next(b.read_messages("/tf_static"))[1].transforms[0]
        t, q = static.transform.translation, static.transform.rotation
        cls.map_t_mocap = np.eye(4)
        cls.map_t_mocap[:3, :3] = tum.quaternion_matrix([q.x, q.y, q.z, q.w])
        cls.map_t_mocap[:3, 3] = [t.x, t.y, t.z]
        cls.frames = [(round(s, 6), Expected(path, cls.map_t_mocap @ tum.interpolate_pose(
            stamps, poses, s), cls.band)) for s, path in frames]

    def cloud(self, stamp):
        msg = self.clouds.get(stamp)
        return None if msg is None else cloud_xy(msg)

    def test_1_points_where_the_independent_projection_puts_them(self):
        self.assertEqual(len(self.frames), self.frame_count)
        faults, total = [], 0
        for stamp, expected in self.frames:
            got = self.cloud(stamp)
            if got is None:
                faults.append("%.6f: no cloud" % stamp)
                continue
            self.assertEqual(self.clouds[stamp].header.frame_id, "map")
            _, why = expected.match(got)
            total += len(got)
            if why:
                faults.append("%.6f: %s" % (stamp, why))
        print("obstacle points of %d frames: %d, every one within %.1g m of its pixel's: %s"
              % (len(self.frames), total, POINT_TOL, not faults))
        self.assertEqual(faults, [])
        self.assertGreater(total, 1000 * len(self.frames))  # the desk and what stands on it, in every frame

    def test_2_frames_agree_where_they_overlap(self):
        """Frame k + 30 (1 s later: the camera has moved 0.1-0.75 m) against frame k, where k's camera sees what
        k + 30's points stand for: each of those points has one of frame k's within OVERLAP_TOL. Placed with
        frame k's pose instead (a pose 1 s stale), they must disagree, or the check could not see a wrong pose.
        In 2D the desk top is one dense patch that hides shifts within it: only its edges, the objects' and the
        walls' disagree then, so the stale pose is judged on the median share."""
        step, shares = 30, []
        for (s0, e0), (s1, e1) in list(zip(self.frames, self.frames[step:]))[::5]:
            a, b = self.cloud(s0), self.cloud(s1)
            chosen, why = e1.match(b) if b is not None else (None, "no cloud")
            self.assertIsNotNone(a, "no cloud at %.6f" % s0)
            self.assertIsNone(why, why)
            seen = e0.sees(chosen, self.band)
            self.assertGreater(seen.mean(), 0.2, "frames %.3f and %.3f hardly overlap" % (s0, s1))
            stale = e0.pose @ np.linalg.inv(e1.pose)
            shares.append((near_any(b[seen], a, OVERLAP_TOL).mean(),
                           near_any((chosen[seen] @ stale[:3, :3].T + stale[:3, 3])[:, :2], a, OVERLAP_TOL).mean(),
                           seen.mean()))
        shares = np.array(shares)
        print("frames %d apart: %.2f-%.2f of the later one's points in the earlier one's view; of them within %.2f m "
              "of its points: min %.4f, median %.4f; with the earlier pose: median %.4f"
              % (step, shares[:, 2].min(), shares[:, 2].max(), OVERLAP_TOL, shares[:, 0].min(),
                 np.median(shares[:, 0]), np.median(shares[:, 1])))
        self.assertGreaterEqual(len(shares), (len(self.frames) - step) // 5)
        self.assertGreater(shares[:, 0].min(), 0.98)
        self.assertLess(np.median(shares[:, 1]), 0.95)

    def test_3_every_frame_became_a_cloud(self):
        s = self.status
        self.assertTrue(s, "no /diagnostics from depth_to_points")
        self.assertEqual(int(s["received"]), self.frame_count)
        self.assertEqual(int(s["processed"]), self.frame_count)
        for key in ("dropped for tf", "dropped for bad input", "dropped for a full queue"):
            self.assertEqual(int(s[key]), 0, key)
        missing = [st for st, _ in self.frames if st not in self.clouds]
        self.assertEqual(missing, [])
        # Informational: the world model places a frame whose robot pose tf has not delivered in time at the last
        # known one (harmless here: it only centres the 10 m window).
        late = self.diagnostics.values("/world_model").get("frames placed at the last known robot position")
        print("world model: frames placed at the last known robot position: %s" % late)

    def final_world(self):
        with self.lock:
            stamp = max(self.worlds)
            return stamp, cloud_xy(self.worlds[stamp]), self.polygons.get(stamp)

    def test_4_polygons_valid_and_cover_the_world(self):
        stamp, world, msg = self.final_world()
        self.assertIsNotNone(msg, "no polygons of the last world (%.6f)" % stamp)
        self.assertEqual(msg.header.frame_id, "map")
        polygons = [np.array([[p.x, p.y] for p in o.polygon.points]) for o in msg.polygons]
        self.assertGreater(len(polygons), 0)
        faults = ["%d: %s" % (i, f) for i, v in enumerate(polygons) for f in polygon_faults(v)]
        self.assertEqual(faults, [])
        covered = np.zeros(len(world), bool)
        for v in polygons:
            lo, hi = v.min(axis=0) - COVER_TOL, v.max(axis=0) + COVER_TOL
            near = np.flatnonzero(~covered & np.all((world >= lo) & (world <= hi), axis=1))
            if near.size:
                d = segment_distances(world[near], v, np.roll(v, -1, axis=0)).min(axis=1)
                covered[near] = inside(world[near], v) | (d <= COVER_TOL)
        # Uncovered points must be what the polygonizer drops: noise no other noise point is within
        # noise_radius of (two such would be a group with a polygon; a cluster's points are covered).
        radius = rospy.get_param("/polygonizer/noise_radius")
        loose = world[~covered]
        apart = np.hypot(*(loose[:, None, :] - loose[None]).transpose(2, 0, 1)) if len(loose) < 5000 else None
        self.assertIsNotNone(apart, "%d of %d world points outside every polygon" % (len(loose), len(world)))
        np.fill_diagonal(apart, np.inf)
        grouped = int((apart.min(axis=1) <= radius).sum()) if len(loose) > 1 else 0
        print("world %.3f: %d points, %d polygons; %d points outside them, all lone: %s"
              % (stamp, len(world), len(polygons), len(loose), grouped == 0))
        self.assertEqual(grouped, 0, "uncovered points with another within %.2f m" % radius)
        self.assertLess(len(loose), 0.01 * len(world))

    def test_5_nothing_real_dropped(self):
        """Cells the independent projection fills in 10 frames or more (1/3 s, longer than the world model's
        decay_time) hold something static and real: the desk top and its edge, the objects on it, the walls.
        FRA forgets only what a later frame sees as free, so a world point must stand in each at the end. The
        desk top is the most populated height; its edge is within 3 cm of cells no frame filled (the floor
        beyond lies below the band); the objects stand more than 5 cm above it."""
        _, world, _ = self.final_world()
        grid = CellGrid([e.xy for _, e in self.frames] + [world])
        stored = dilate(grid.mark(world), 2)
        z = np.concatenate([e.xyz[::10, 2] for _, e in self.frames])
        counts, edges = np.histogram(z, bins=np.arange(self.band["h_min"], self.band["h_max"], 0.01))
        desk = edges[np.argmax(counts)] + 0.005
        seen, top, above = (np.zeros(grid.shape, np.int32) for _ in range(3))
        for _, e in self.frames:
            xyz = e.xyz[~e.either]
            seen += grid.mark(xyz[:, :2])
            top += grid.mark(xyz[np.abs(xyz[:, 2] - desk) < 0.03, :2])
            above += grid.mark(xyz[xyz[:, 2] > desk + 0.05, :2])
        settled = 10
        parts = [("filled in %d frames or more" % settled, seen >= settled, 5000),
                 ("the desk's edge", (top >= settled) & dilate(seen == 0, 3), 300),
                 ("objects above the desk", above >= settled, 500)]
        print("desk top at %.3f m; cells filled once or more: %d, with a world point within 2 cells %.4f"
              % (desk, (seen > 0).sum(), stored[seen > 0].mean()))
        for name, cells, least in parts:
            share = stored[cells].mean()
            print("%s: %d cells, with a world point within 2 cells %.4f" % (name, cells.sum(), share))
            self.assertGreater(cells.sum(), least, name)
            missing = grid.centres(cells & ~stored)[:5].round(3).tolist()
            self.assertGreater(share, 0.995, "%s: missing e.g. %s" % (name, missing))


if __name__ == "__main__":
    rostest.rosrun("depth_polygon_nav", "real_data_replay", RealDataReplay)
