"""The world loader: shipped worlds load and make sense; malformed files name file, line, field."""

import math
import textwrap
from pathlib import Path

import numpy as np
import pytest
from spring_common.world import (
    OccupancyGrid,
    World,
    WorldError,
    load_world,
    point_in_polygon,
    rasterise,
    segment_distance,
)

WORLDS = Path(__file__).resolve().parents[3] / "spring_bringup" / "worlds"

MINIMAL = """\
name: tiny
bounds: [0.0, 0.0, 4.0, 3.0]
robot:
  pose: [1.0, 1.0, 0.0]
"""


def write(tmp_path: Path, text: str, name: str = "bad.yaml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


@pytest.fixture(scope="module")
def waiting_room() -> World:
    return load_world(WORLDS / "waiting_room.yaml")


def test_every_shipped_world_loads_and_its_places_and_robot_are_free():
    paths = sorted(WORLDS.glob("*.yaml"))
    assert {p.stem for p in paths} >= {"waiting_room", "empty_room"}
    for path in paths:
        world = load_world(path)
        grid = world.occupancy()
        assert world.name == path.stem
        assert not grid.is_occupied(*world.robot_pose[:2]), path.name
        for name, pose in world.places.items():
            assert not grid.is_occupied(*pose[:2]), f"{path.name}: place {name} is occupied"
        for person in world.people:
            if person.posture == "standing":
                assert not grid.is_occupied(*person.pose[:2]), f"{path.name}: {person.id}"


def test_waiting_room_has_what_the_scenario_needs(waiting_room):
    w = waiting_room
    x0, y0, x1, y1 = w.bounds
    assert 11.0 <= x1 - x0 <= 13.0 and 9.0 <= y1 - y0 <= 11.0
    assert {"reception_desk", "entrance"} <= set(w.places)
    kinds = [o.kind for o in w.obstacles]
    assert kinds.count("chair") >= 4 and "desk" in kinds
    assert any(p.posture == "sitting" for p in w.people)
    g1 = next(g for g in w.groups if g.id == "g1")
    assert len(g1.members) == 3
    motions = {p.motion.type for p in w.people}
    assert {"waypoints", "social_force"} <= motions
    late = [p for p in w.people if not p.present]
    assert late, "someone must arrive later"
    arrivals = {e.person for e in w.events if e.type == "arrive"}
    lookers = {e.person for e in w.events if e.type == "look_at_robot"}
    walkers = {e.person for e in w.events if e.type == "walk_to"}
    assert any(p.id in arrivals & lookers & walkers for p in late)
    says = [e for e in w.events if e.type == "say"]
    assert says and says[0].person in g1.members and says[0].text
    assert [e.t for e in w.events] == sorted(e.t for e in w.events)


def test_robot_sees_people_at_start(waiting_room):
    """Someone present stands within 5 m and 60 deg of the robot's heading."""
    x, y, theta = waiting_room.robot_pose
    seen = []
    for person in waiting_room.people:
        dx, dy = person.pose[0] - x, person.pose[1] - y
        bearing = math.atan2(dy, dx) - theta
        bearing = (bearing + math.pi) % (2 * math.pi) - math.pi
        if person.present and math.hypot(dx, dy) < 5.0 and abs(bearing) < math.radians(60):
            seen.append(person.id)
    assert len(seen) >= 2, seen


def test_waiting_room_entrance_leads_to_the_corridor(waiting_room):
    """The doorway is open: a straight line from the entrance place to the late arrival is free."""
    grid = waiting_room.occupancy()
    start = np.array(waiting_room.places["entrance"][:2])
    late = next(p for p in waiting_room.people if not p.present)
    end = np.array(late.pose[:2])
    samples = start + np.linspace(0, 1, 200)[:, None] * (end - start)
    assert not any(grid.is_occupied(*p) for p in samples)


def test_minimal_world_defaults(tmp_path):
    world = load_world(write(tmp_path, MINIMAL, "tiny.yaml"))
    assert world.resolution_m == 0.05
    assert world.walls == () and world.people == () and world.events == ()
    grid = world.occupancy()
    assert grid.data.shape == (60, 80) and grid.data.dtype == np.uint8
    assert not grid.data.any()


def test_rasterise_wall_and_polygon_cells():
    grid = rasterise(
        (0.0, 0.0, 2.0, 1.0), 0.1,
        walls=[_wall([[0.0, 0.5], [1.0, 0.5]], 0.2)],
        obstacles=[_box(1.5, 0.5, 0.2)],
    )
    assert isinstance(grid, OccupancyGrid) and grid.data.shape == (10, 20)
    assert set(np.unique(grid.data)) == {0, 100}
    assert grid.is_occupied(0.5, 0.5) and grid.is_occupied(0.5, 0.58)
    assert not grid.is_occupied(0.5, 0.75) and not grid.is_occupied(1.2, 0.5)
    assert grid.is_occupied(1.5, 0.5) and not grid.is_occupied(1.5, 0.85)
    assert grid.is_occupied(-0.1, 0.5), "outside the map counts as occupied"
    # a wall row is 2 cells thick (0.2 m at 0.1 m), columns 0..10 (end cap within 0.1 m)
    assert grid.data[:, 5].sum() == 2 * 100
    assert np.flatnonzero(grid.data[4]).tolist() == list(range(11)) + [13, 14, 15, 16]
    # a box whose sides lie on cell edges covers exactly its cells
    assert np.flatnonzero(grid.data[3]).tolist() == [13, 14, 15, 16]
    assert np.flatnonzero(grid.data[:, 14]).tolist() == [3, 4, 5, 6]


def test_thin_diagonal_wall_has_no_gap():
    grid = rasterise((0.0, 0.0, 4.0, 4.0), 0.1, walls=[_wall([[-0.1, 0.2], [4.1, 3.8]], 0.01)])
    occupied = grid.data > 0
    # no free 4-connected path from the lower-right corner to the upper-left one
    from scipy.ndimage import label

    labels, _ = label(~occupied)
    assert labels[0, -1] != labels[-1, 0]


def test_grid_cells_and_world_round_trip():
    grid = rasterise((-1.0, -2.0, 1.0, 2.0), 0.25)
    row, col = grid.world_to_cell(0.1, -1.9)
    assert (row, col) == (0, 4)
    assert grid.cell_to_world(row, col) == pytest.approx((0.125, -1.875))
    rows, cols = grid.world_to_cell(np.array([-0.99, 0.99]), np.array([1.99, -1.99]))
    assert rows.tolist() == [15, 0] and cols.tolist() == [0, 7]


def test_geometry_helpers():
    pts = np.array([[0.5, 0.5], [1.5, 0.5], [0.5, -0.1]])
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    assert point_in_polygon(pts, square).tolist() == [True, False, False]
    d = segment_distance(pts, np.array([0.0, 0.0]), np.array([1.0, 0.0]))
    assert d == pytest.approx([0.5, math.hypot(0.5, 0.5), 0.1])


def test_occupancy_is_cached_and_read_only(waiting_room):
    grid = waiting_room.occupancy()
    assert waiting_room.occupancy() is grid
    with pytest.raises(ValueError):
        grid.data[0, 0] = 0
    coarse = waiting_room.occupancy(0.1)
    assert coarse.data.shape == (100, 120)
    with pytest.raises(ValueError, match="resolution_m"):
        waiting_room.occupancy(0.0)


def test_lookups_list_what_exists(waiting_room):
    assert waiting_room.place("entrance")[0] == pytest.approx(3.2)
    with pytest.raises(KeyError, match="unknown place 'lobby'.*entrance"):
        waiting_room.place("lobby")
    with pytest.raises(KeyError, match="unknown person 'p99'.*p1"):
        waiting_room.person("p99")


BAD_CASES = [
    # (text to append to MINIMAL or a whole file, expected line, expected field and message)
    ("people:\n  - {id: p1, pose: [1, 2, 0]}\n  - id: p2\n    pose: [2, 2, 0]\n"
     "    posture: lying\n", 9, r"people\[1\]\.posture: 'lying' is not one of standing, sitting"),
    ("people:\n  - {id: P1, pose: [1, 2, 0]}\n", 6, r"people\[0\]\.id: 'P1' must match"),
    ("people:\n  - {id: p1, pose: [9, 2, 0]}\n", 6, r"people\[0\]\.pose: .*outside bounds"),
    ("people:\n  - {id: p1, pose: [1, 2]}\n", 6, r"people\[0\]\.pose: expected a pose"),
    ("people:\n  - {id: p1, pose: [1, 2, 0]}\n  - {id: p1, pose: [2, 2, 0]}\n", 7,
     r"people\[1\]\.id: duplicate person id 'p1'"),
    ("people:\n  - id: p1\n    pose: [1, 2, 0]\n    motion: {type: waypoints}\n", 8,
     r"people\[0\]\.motion: missing required field 'waypoints'"),
    ("people:\n  - id: p1\n    pose: [1, 2, 0]\n    motion: {type: fly}\n", 8,
     r"people\[0\]\.motion\.type: 'fly' is not one of static, waypoints, social_force"),
    ("people:\n  - id: p1\n    pose: [1, 2, 0]\n    motion:\n      type: social_force\n"
     "      goal: [1, 1]\n      speed_mps: -1\n", 11,
     r"people\[0\]\.motion\.speed_mps: -1\.0 must be > 0"),
    ("walls:\n  - {points: [[0, 0]], thickness: 0.1}\n", 6,
     r"walls\[0\]\.points: needs at least 2 entries"),
    ("walls:\n  - {points: [[0, 0], [1, 0]], thickness: .nan}\n", 6,
     r"walls\[0\]\.thickness: nan is not finite"),
    ("obstacles:\n  - {name: box, polygon: [[0, 0], [1, 0]]}\n", 6,
     r"obstacles\[0\]\.polygon: needs at least 3 entries"),
    ("obstacles:\n  - {name: box, polygon: [[0.5, 0.5], [1.5, 0.5], [1.5, 1.5]], colour: red}\n",
     6, r"obstacles\[0\]\.colour: unknown field 'colour'; allowed: name, polygon, kind"),
    ("colour: red\n", 5, r"colour: unknown field 'colour'"),
    ("people:\n  - {id: p1, pose: [1, 2, 0]}\ngroups:\n  - {id: g1, members: [p1, p9]}\n", 8,
     r"groups\[0\]\.members\[1\]: unknown person 'p9'; known: \['p1'\]"),
    ("people:\n  - {id: p1, pose: [1, 2, 0]}\ngroups:\n  - {id: g1, members: [p1]}\n", 8,
     r"groups\[0\]\.members: needs at least 2 entries"),
    ("people:\n  - {id: p1, pose: [1, 2, 0]}\n  - {id: p2, pose: [2, 2, 0]}\n"
     "  - {id: p3, pose: [3, 2, 0]}\ngroups:\n  - {id: g1, members: [p1, p2]}\n"
     "  - {id: g2, members: [p3, p1]}\n", 11,
     r"groups\[1\]\.members\[1\]: 'p1' is already in group 'g1'"),
    ("people:\n  - {id: p1, pose: [1, 2, 0]}\nevents:\n  - {t: 1, type: say, person: p1}\n", 8,
     r"events\[0\]: missing required field 'text'"),
    ("people:\n  - {id: p1, pose: [1, 2, 0]}\nevents:\n  - {t: 1, type: dance, person: p1}\n",
     8, r"events\[0\]\.type: 'dance' is not one of arrive"),
    ("people:\n  - {id: p1, pose: [1, 2, 0]}\nevents:\n  - {t: -1, type: leave, person: p1}\n",
     8, r"events\[0\]\.t: -1\.0 must be >= 0"),
    ("people:\n  - {id: p1, pose: [1, 2, 0]}\nevents:\n  - {t: 1, type: leave, person: p2}\n",
     8, r"events\[0\]\.person: unknown person 'p2'"),
    ("people:\n  - {id: p1, pose: [1, 2, 0]}\nevents:\n"
     "  - {t: 1, type: join_group, person: p1, group: g7}\n", 8,
     r"events\[0\]\.group: unknown group 'g7'"),
    ("places:\n  desk: [1, 2]\n", 6, r"places\.desk: expected a pose"),
    ("walls:\n  - {points: [[0.5, 0], [0.5, 3]], thickness: 0.2}\n"
     "robot_unused: 1\n", 7, r"robot_unused: unknown field"),
]


@pytest.mark.parametrize("extra, line, message", BAD_CASES)
def test_malformed_world_names_file_line_and_field(tmp_path, extra, line, message):
    path = write(tmp_path, MINIMAL + extra, "broken_world.yaml")
    with pytest.raises(WorldError, match=rf"^broken_world\.yaml:{line}: {message}"):
        load_world(path)


@pytest.mark.parametrize("text, line, message", [
    ("bounds: [0, 0, 4, 3]\nrobot: {pose: [1, 1, 0]}\n", 1, "missing required field 'name'"),
    ("name: x\nbounds: [4, 0, 0, 3]\nrobot: {pose: [1, 1, 0]}\n", 2,
     r"bounds: .* needs x_min < x_max"),
    ("name: x\nbounds: [0, 0, 4, 3]\nresolution: fine\nrobot: {pose: [1, 1, 0]}\n", 3,
     "resolution: expected a number, got 'fine'"),
    ("name: x\nbounds: [0, 0, 4, 3]\nrobot: {pose: [1, 1, 0]}\n"
     "obstacles:\n  - {polygon: [[0.5, 0.5], [1.5, 0.5], [1.5, 1.5], [0.5, 1.5]]}\n", 3,
     r"robot\.pose: \[1\.0, 1\.0, 0\.0\] lies in a wall or obstacle"),
    ("name: x\nbounds: [0, 0, 4, 3\nrobot: {pose: [1, 1, 0]}\n", 3, "not valid YAML"),
    ("- just\n- a list\n", 1, "expected a mapping"),
])
def test_malformed_top_level(tmp_path, text, line, message):
    path = write(tmp_path, text, "w.yaml")
    with pytest.raises(WorldError, match=rf"^w\.yaml:{line}: .*{message}"):
        load_world(path)


def test_missing_file_and_from_dict_errors(tmp_path):
    with pytest.raises(WorldError, match=r"^empty\.yaml: \(top\): the world file is empty"):
        load_world(write(tmp_path, "", "empty.yaml"))
    with pytest.raises(WorldError, match=r"nowhere\.yaml: cannot read"):
        load_world(tmp_path / "nowhere.yaml")
    with pytest.raises(WorldError, match=r"^<test>: people\[0\]\.posture: 'lying'"):
        World.from_dict({"name": "x", "bounds": [0, 0, 4, 3], "robot": {"pose": [1, 1, 0]},
                         "people": [{"id": "p1", "pose": [1, 2, 0], "posture": "lying"}]},
                        source="<test>")


def _wall(points, thickness):
    from spring_common.world import Wall

    return Wall(np.asarray(points, dtype=float), thickness)


def _box(cx, cy, half):
    from spring_common.world import Obstacle

    return Obstacle("box", np.array([[cx - half, cy - half], [cx + half, cy - half],
                                     [cx + half, cy + half], [cx - half, cy + half]]))
