"""The interaction manager driving the real behaviour servers on the fake ARI (issue 6).

Stack: the fake ARI in the interaction test world (src/interaction_manager/test/ros/
interaction_stack_world.yaml: p1 stands 4 m ahead facing the robot, p2 comes for 4 s of every
15 s), every behaviour server stack.launch includes (navigation, gaze, gestures), and the
interaction manager with its social state and dialogue stand-in, no plan autostarted.

Checked, in this order (each test starts from where the robot ended the previous one):
- a person who leaves mid-approach ends the plan cleanly: failed, saying so; the robot stops;
- stopping a plan cancels its running actions (the navigation goal is preempted) and the robot
  stops;
- approach_and_greet completes: ARI navigates to p1 keeping out of their intimate space,
  looks at them, waves and greets them;
- in a group conversation (join_group g1: c1, c2, c3), the greeting carries the wave the gesture
  selector chose, the plan switches the conversation gaze planner on, the head turns to each
  member who speaks (made to speak through /fake_ari/people_event) within TURN_BOUND_S, and the
  planner is off again once the conversation is over;
- fuzzed inputs (issue 15): every topic a node of the stack subscribes to, and drawn goals of
  each behaviour server, leave every node answering, the robot within its limits, each goal
  answered with a message, and the stack able to nod and drive after;
- each node of the behaviour stack killed (SIGKILL) while a task runs (issue 15): the robot stops,
  the plan and the command-line client say the server went away, roslaunch starts each node
  again (respawn) and the same plan then succeeds; likewise for the manager's own nodes.
Time bounds are generous: the machine may be loaded (2 cores, other tests running).
"""

from __future__ import annotations

import json
import re
import threading
from pathlib import Path

import pytest
from spring_common.testing import wait_for

ROOT = Path(__file__).resolve().parents[1]
WORLD = ROOT / "src/interaction_manager/test/ros/interaction_stack_world.yaml"
STACK = ROOT / "src/spring_bringup/launch/stack.launch"
ACTIVE = (0, 1, 6, 7)  # actionlib PENDING, ACTIVE, PREEMPTING, RECALLING
TURN_BOUND_S = 6.0  # the head points at a member within this long after they start speaking (s)
PAN_TOLERANCE_RAD = 0.12  # "points at": the pan joint this close to the angle aiming the eyes
FACE_Z = 1.6  # a standing person's face (spring_common.people.FaceHeights' default)
GROUP_GREETING = "Hello everyone! You called me?"  # join_group's default greeting
CANCELLED = (2, 8)  # PREEMPTED, RECALLED
FUZZ_EXAMPLES = 30  # drawn messages per input topic (issue 15: one fuzz pass per topic)
FUZZ_GOALS = 4  # drawn goals per behaviour server, sent through a client
FUZZ_CALLS = 8  # drawn requests per service a node of the stack offers
FUZZ_REPORT = ROOT / "test_results" / "fuzz_counts.txt"  # the fuzz pass's counts, kept
PER_ID_TOPIC = re.compile(r"^/humans/(persons|bodies|faces|voices)/[^/]+/")
# killed under a running plan, the manager alive; then the manager's own nodes (not the fake
# ARI: it stands in for the robot, whose drivers are not the stack's)
SERVER_NODES = ("/social_mpc", "/look_at_server", "/gaze_manager", "/conversation_gaze",
                "/sentence_encoder", "/gesture_server", "/co_speech_server")
MANAGER_NODES = ("/interaction_manager", "/social_state", "/dialogue_standin")
RESPAWN_S = 120.0  # the torch and JAX nodes load their models again (s, on a loaded machine)


class Goals:
    """The goals sent to the look_at and gesture servers (their /goal topics), and how the
    look_at goals ended (for the failure messages)."""

    def __init__(self) -> None:
        import rospy

        from spring_nvb_msgs.msg import GestureActionGoal, LookAtActionGoal, LookAtActionResult

        self.lock = threading.Lock()
        self.look_at: list = []
        self.gesture: list = []
        self.look_at_ends: list[str] = []
        self.subs = [
            rospy.Subscriber("/behaviour/look_at/goal", LookAtActionGoal,
                             lambda m: self._add(self.look_at, m.goal), queue_size=20),
            rospy.Subscriber("/behaviour/gesture/goal", GestureActionGoal,
                             lambda m: self._add(self.gesture, m.goal), queue_size=20),
            rospy.Subscriber("/behaviour/look_at/result", LookAtActionResult,
                             lambda m: self._add(self.look_at_ends, m.result.message),
                             queue_size=20),
        ]  # fmt: skip

    def _add(self, where: list, goal) -> None:  # noqa: ANN001
        with self.lock:
            where.append(goal)


@pytest.fixture(scope="module")
def stack(ros_node, launch):  # noqa: ANN001, ANN201 - conftest fixtures; (ManagerClient, Goals)
    from interaction_manager.ros_testing import ManagerClient, behaviour_launches, launch_args

    servers = behaviour_launches(STACK)
    assert "social_mpc_nav" in {pkg for pkg, _, _ in servers}, (
        f"stack.launch includes no navigation launch (only {servers}): /behaviour/navigate "
        "cannot run"
    )
    launch("spring_bringup", "fake_ari.launch", world_file=str(WORLD))
    for pkg, launch_file, args in servers:
        launch(pkg, launch_file, **args)
    manager_args = launch_args(STACK, "interaction_manager", "interaction_manager.launch")
    launch("interaction_manager", "interaction_manager.launch",
           **{**manager_args, "autostart": "[]", "world_file": str(WORLD)})  # fmt: skip
    client = ManagerClient()
    goals = Goals()
    wait_for(lambda: not client.missing("approach_and_greet"), 120.0,
             "navigate, look_at and gesture servers up")  # fmt: skip
    wait_for(lambda: client.person("p1"), 60.0, "p1 in the social state")
    yield client, goals
    client.close()


def see(manager, pid: str) -> None:  # noqa: ANN001
    """Turn the head (a real LookAt goal) to where the world put ``pid``, until they are seen:
    a previous test may have left the robot facing elsewhere."""
    import actionlib
    import rospy
    from spring_common.world import load_world

    from spring_nvb_msgs.msg import LookAtAction, LookAtGoal

    x, y, _ = load_world(str(WORLD)).person(pid).pose
    client = actionlib.SimpleActionClient("/behaviour/look_at", LookAtAction)
    assert client.wait_for_server(rospy.Duration(30.0)), "no /behaviour/look_at"
    goal = LookAtGoal(target_type=LookAtGoal.TARGET_POINT, timeout=10.0)
    goal.point.header.frame_id = "map"
    goal.point.point.x, goal.point.point.y, goal.point.point.z = x, y, 1.5
    client.send_goal(goal)
    wait_for(lambda: manager.person(pid), 30.0, f"{pid} seen after turning the head to them")
    client.wait_for_result(rospy.Duration(15.0))


def wait_stopped(manager, what: str) -> None:  # noqa: ANN001
    """The robot stands still (odometry) and no navigation goal is active."""
    wait_for(lambda: manager.speed() < 0.02, 15.0, f"the robot stopped after {what}")
    wait_for(lambda: not any(s in ACTIVE for s in manager.nav_goal_states()), 15.0,
             f"no navigation goal active after {what}")  # fmt: skip


def test_a_person_leaving_mid_approach_ends_the_plan_cleanly(stack) -> None:  # noqa: ANN001
    manager, _ = stack
    # p2 is there 4 s of every 15 s: start the approach as they arrive (up to 3 visits, in case
    # the loaded machine saw them too late to start before they left)
    for visit in range(3):
        wait_for(lambda: manager.person("p2") is None, 30.0, "p2 away")
        wait_for(lambda: manager.person("p2"), 30.0, f"p2 arriving (visit {visit + 1})")
        manager.start("approach_and_greet", target="p2", timeout_s=60.0)
        p = manager.wait_ended("approach_and_greet", 45.0)
        if p.message != "reached failed: person p2 is not present":
            break
    assert p.state == "failed", (p.state, p.message)
    # the social state saw them leave, or the navigation server lost its target first
    assert p.message == "reached lost: person p2 left; interaction ended" or p.message.startswith(
        "navigate of transition 'approach' target_lost"
    ), p.message
    assert list(p.tasks) == []
    wait_stopped(manager, "the person left")
    assert manager.min_distance["p2"] > 1.5  # the robot never got near them


def test_stopping_a_plan_cancels_its_actions_and_stops_the_robot(stack) -> None:  # noqa: ANN001
    manager, _ = stack
    see(manager, "p1")
    manager.start("approach_and_greet", target="p1", timeout_s=90.0)
    wait_for(lambda: any(t.kind == "navigate" for t in manager.plan("approach_and_greet").tasks),
             20.0, "the navigation task running")  # fmt: skip
    wait_for(lambda: manager.speed() > 0.05, 30.0, "the robot moving towards p1")
    assert manager.stop("approach_and_greet") == (
        "stopped approach_and_greet; its actions were cancelled"
    )
    p = manager.plan("approach_and_greet")
    assert (p.state, p.message, list(p.tasks)) == ("stopped", "stopped on request", [])
    wait_for(lambda: any(s in CANCELLED for s in manager.nav_goal_states()), 15.0,
             "the navigation goal preempted")  # fmt: skip
    wait_stopped(manager, "the plan stopped")


def test_approach_and_greet_completes(stack) -> None:  # noqa: ANN001
    manager, goals = stack
    greeting = "Hello p1, I am ARI!"
    see(manager, "p1")
    manager.start("approach_and_greet", target="p1", greeting=f'"{greeting}"', timeout_s=90.0)
    try:
        said = wait_for(lambda: manager.said(greeting), 150.0, "the greeting on robot_speech")
    except AssertionError as err:
        with goals.lock:
            head = goals.look_at_ends[-6:]
        raise AssertionError(f"{err}; plan: {manager.plan('approach_and_greet')}; look_at: "
                             f"{head}") from None  # fmt: skip
    assert said[0].addressee == "p1" and said[0].wav_path.endswith(".wav")
    near = manager.person("p1").distance  # greeting them (after it, the gaze may glance away)
    assert near < 2.0, f"greeted p1 from {near:.2f} m"
    # after the greeting: the conversation, over once no one spoke for quiet_s (or p1 is lost)
    p = manager.wait_ended("approach_and_greet", 30.0)
    assert (p.state, p.message) == ("succeeded", "reached done"), p.message
    with goals.lock:
        looks = [g for g in goals.look_at if g.target_id == "p1"]
        waves = [g for g in goals.gesture if g.name == "wave" and g.target_id == "p1"]
    assert looks and waves, (goals.look_at, goals.gesture)
    assert manager.min_distance["p1"] > 0.7, "the robot came into p1's intimate space"
    wait_stopped(manager, "the greeting")


class Conversation:
    """The head's pan (/joint_states), the people's TF frames, who the camera sees now (the fake
    ARI's ground truth), the conversation gaze planner's state, and a way to make a member speak
    (/fake_ari/people_event)."""

    def __init__(self) -> None:
        import rospy
        import tf2_ros
        from gaze_control.geometry import HeadKinematics
        from sensor_msgs.msg import JointState
        from spring_common.robot_model import RobotModel
        from std_msgs.msg import String

        from spring_nvb_msgs.msg import SimGroundTruth

        self.kin = HeadKinematics(RobotModel.from_urdf(rospy.get_param("/robot_description")))
        self.tf = tf2_ros.Buffer()
        self.tf_listener = tf2_ros.TransformListener(self.tf)
        self.joints = None
        self.planner: dict = {}
        self.perceived: set[str] = set()
        self.events = rospy.Publisher("/fake_ari/people_event", String, queue_size=5)
        self.subs = [
            rospy.Subscriber("/joint_states", JointState, self._on_joints, queue_size=5),
            rospy.Subscriber("/conversation_gaze/state", String, self._on_state, queue_size=5),
            rospy.Subscriber("/fake_ari/ground_truth", SimGroundTruth, self._on_truth,
                             queue_size=5),
        ]
        wait_for(lambda: self.events.get_num_connections() > 0, 30.0, "the fake ARI's events")

    def _on_joints(self, msg) -> None:  # noqa: ANN001
        if self.kin.pan.name in msg.name:
            self.joints = msg.position[msg.name.index(self.kin.pan.name)]

    def _on_state(self, msg) -> None:  # noqa: ANN001
        self.planner = json.loads(msg.data)

    def _on_truth(self, msg) -> None:  # noqa: ANN001
        self.perceived = {p.id for p in msg.people if p.perceived}

    def ideal_pan(self, person) -> float:  # noqa: ANN001 - spring_nvb_msgs/PersonState
        """The pan that aims the eyes at the person's face (their position in the social state,
        in the map), from where the robot stands now."""
        import numpy as np
        import rospy
        from spring_common.ros_tf import apply_transform

        tf = self.tf.lookup_transform("base_footprint", "map", rospy.Time(0), rospy.Duration(2.0))
        face = apply_transform(tf, np.array([person.x, person.y, FACE_Z]))
        return self.kin.solve(face).pan

    def say(self, pid: str, text: str) -> None:
        self.events.publish(json.dumps({"type": "say", "person": pid, "text": text}))

    def close(self) -> None:
        for sub in self.subs:
            sub.unregister()


def test_in_a_group_conversation_the_head_turns_to_each_speaker(stack) -> None:  # noqa: ANN001
    import actionlib
    import rospy

    from spring_nvb_msgs.msg import LookAtAction, LookAtGoal, NavigateAction, NavigateGoal

    manager, goals = stack
    talk = Conversation()
    try:
        # the camera sees the group once two of its members are in view: stand 2 m from its
        # centre (the robot is where the tests before left it), facing it, and look at it
        nav = actionlib.SimpleActionClient("/behaviour/navigate", NavigateAction)
        assert nav.wait_for_server(rospy.Duration(30.0)), "no /behaviour/navigate"
        there = NavigateGoal(target_type=NavigateGoal.TARGET_POSE, timeout=90.0)
        there.pose.x, there.pose.y, there.pose.theta = 2.2, -1.0, -2.214
        nav.send_goal(there)
        assert nav.wait_for_result(rospy.Duration(120.0)), "no navigation result"
        assert nav.get_result().status == 0, nav.get_result().message
        head = actionlib.SimpleActionClient("/behaviour/look_at", LookAtAction)
        assert head.wait_for_server(rospy.Duration(30.0)), "no /behaviour/look_at"
        goal = LookAtGoal(target_type=LookAtGoal.TARGET_POINT, timeout=10.0)
        goal.point.header.frame_id = "map"
        goal.point.point.x, goal.point.point.y, goal.point.point.z = 1.0, -2.6, 1.5
        head.send_goal(goal)
        wait_for(lambda: (p := manager.person("c2")) and p.group_id == "g1", 30.0, "group g1 seen")
        head.wait_for_result(rospy.Duration(15.0))
        wait_for(lambda: rospy.get_param("/interaction_manager/gesture_selector", "") == "ready",
                 120.0, "the interaction manager's gesture selector loaded")  # fmt: skip
        with goals.lock:
            gestures_before = len(goals.gesture)
        # quiet_s: long enough for the longest wait between two turns below (a speaker's turn,
        # then up to 15 s for the next member in view); the test ends the conversation itself
        manager.start("join_group", group="g1", quiet_s=40.0)
        said = wait_for(lambda: manager.said(GROUP_GREETING), 150.0, "the group greeting")
        # where the members stand (still), as last seen: the camera (86 deg) may not hold all
        # three in view at the end of the greeting
        members = {pid: wait_for(lambda p=pid: manager.seen(p), 5.0, f"{pid} ever seen")
                   for pid in ("c1", "c2", "c3")}  # fmt: skip

        def sent() -> list[str]:
            with goals.lock:
                return [g.name for g in goals.gesture[gestures_before:]]

        # join_group sends no gesture itself: the wave is the selector's, for "Hello", the
        # first word (sent as the speech starts)
        try:
            wait_for(lambda: "wave" in sent(), 3.0, "the wave with the greeting")
        except AssertionError as err:
            raise AssertionError(f"{err}; gestures sent: {sent()}") from None
        assert said[0].addressee == "g1"
        wait_for(lambda: talk.planner.get("enabled"), 10.0, "the plan enables conversation gaze")
        wait_stopped(manager, "joining the group")
        rospy.sleep(said[0].duration + 1.0)  # the greeting (and its wave) over
        # each turn, of the members the camera sees now, the one nearest to where the head looks
        # speaks: the robot hears only people it sees (ROS4HRI voices belong to tracks; the
        # camera sees 86 deg), and from the robot's place in the group its neighbouring members
        # are 25-35 deg apart, as it stops a little nearer or farther. A member out of view
        # cannot be heard, so cannot be a speaker here.
        pans = {pid: talk.ideal_pan(person) for pid, person in members.items()}
        spoken: dict[str, float] = {}  # speaker -> the pan that aims at them
        turns = []  # how far the head had to turn for each speaker (rad)
        while pans:
            try:
                wait_for(lambda: set(pans) & talk.perceived, 15.0, "a member to speak in view")
            except AssertionError:
                break  # the others stay out of view: checked below
            pan0 = talk.joints
            pid = min(set(pans) & talk.perceived, key=lambda p: abs(pans[p] - pan0))
            target = spoken[pid] = pans.pop(pid)
            turns.append(abs(target - pan0))
            talk.say(pid, f"Robot, this is {pid}: I have a question for you, if I may ask it.")
            heard = (f"{pid} heard speaking (pan {pan0:+.2f}, theirs {target:+.2f}, the others "
                     f"{pans}; planner {talk.planner})")  # fmt: skip
            wait_for(lambda p=pid: (x := manager.person(p)) and x.speaking, 5.0, heard)
            try:
                wait_for(lambda t=target: abs(talk.joints - t) < PAN_TOLERANCE_RAD, TURN_BOUND_S,
                         f"the head on {pid}")  # fmt: skip
            except AssertionError as err:
                where = f"pan {pan0:+.2f} -> {talk.joints:+.2f}, theirs {target:+.2f}"
                plan = manager.plan("join_group")
                raise AssertionError(f"{err}: {where}; planner {talk.planner}; plan {plan.state}: "
                                     f"{plan.message}") from None
            wait_for(lambda p=pid: not manager.person(p).speaking, 10.0, f"{pid} done speaking")
        # the head came within PAN_TOLERANCE_RAD of each speaker's pan: real turns, provided
        # their tolerance windows lie apart, with a window's width between them, so the head
        # moved at least that far (between turns the planner may already have looked at the next
        # one, so a single turn can be small)
        assert len(spoken) >= 2, f"only {sorted(spoken)} came into view to speak; pans {pans}"
        spread = max(spoken.values()) - min(spoken.values())
        assert spread > 3 * PAN_TOLERANCE_RAD, f"speakers' pans too close to tell apart: {spoken}"
        assert max(turns) > 0.25, f"no real head turn: {turns}"
        # a member in view says goodbye: a handover intent, the conversation ends at once
        # (else quiet_s of silence ends it)
        pid = wait_for(lambda: sorted(set(members) & talk.perceived), 15.0, "a member in view")[0]
        talk.say(pid, "Goodbye, robot!")
        p = manager.wait_ended("join_group", 60.0)
        assert (p.state, p.message) == ("succeeded", "reached done"), p.message
        wait_for(lambda: not talk.planner.get("enabled"), 10.0, "conversation gaze off at the end")
    finally:
        talk.close()


def test_fuzzed_inputs_leave_every_node_alive_and_the_robot_within_its_limits(stack) -> None:  # noqa: ANN001
    """Issue 15's fuzz pass: every topic a node of the stack subscribes to gets FUZZ_EXAMPLES
    drawn messages in a 1 kHz burst (spring_common.ros_fuzz), then each behaviour server a few
    drawn goals, then each service FUZZ_CALLS drawn requests. Every node still answers, the
    robot stayed within its base and joint limits, every goal ended with a readable message,
    every service call was answered by its handler, and valid goals succeed afterwards."""
    import actionlib
    import rosnode
    import rospy
    from actionlib_msgs.msg import GoalID
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import JointState
    from spring_common.fuzz import FuzzValues, draw, message_strategy
    from spring_common.robot_model import BaseLimits, RobotModel
    from spring_common.ros_fuzz import fuzz_services, fuzz_topics, input_services, input_topics
    from std_srvs.srv import SetBool

    from spring_nvb_msgs.msg import (
        CoSpeechAction,
        CoSpeechGoal,
        GestureAction,
        GestureGoal,
        LookAtAction,
        LookAtGoal,
        NavigateAction,
        NavigateGoal,
    )

    manager, _ = stack
    limits = BaseLimits.from_params(rospy.get_param("/mobile_base_controller"))
    model = RobotModel.from_urdf(rospy.get_param("/robot_description"))
    nodes = set(rosnode.get_node_names()) - {rospy.get_name(), "/rosout"}
    values = FuzzValues(ids=("p1", "p2", "c1", "g1", "wave", "nod", "corner"),
                        frames=("map", "odom", "base_footprint", "person_p1"))
    speeds: list[tuple[float, float]] = []
    joints: dict[str, float] = {}  # the farthest beyond its limits each joint went (rad)

    def on_joints(msg) -> None:  # noqa: ANN001
        for name, q in zip(msg.name, msg.position, strict=False):
            if name in model.joints:
                j = model.joint(name)
                joints[name] = max(joints.get(name, 0.0), j.lower - q, q - j.upper)

    subs = [rospy.Subscriber("/odom", Odometry, lambda m: speeds.append(
                (m.twist.twist.linear.x, m.twist.twist.angular.z)), queue_size=100),
            rospy.Subscriber("/joint_states", JointState, on_joints, queue_size=100)]  # fmt: skip
    topics = input_topics(exclude_nodes={rospy.get_name()})
    assert {"/nav_vel", "/look_at", "/behaviour/navigate/goal"} <= set(topics), sorted(topics)
    counts = fuzz_topics(topics, values, examples=FUZZ_EXAMPLES)
    table = "".join(f"  {n:4d}  {topic}  ({topics[topic]})\n"
                    for topic, n in sorted(counts.items()))
    print(f"\nmessages tried per topic:\n{table}")
    FUZZ_REPORT.parent.mkdir(exist_ok=True)
    FUZZ_REPORT.write_text(f"messages tried per topic ({FUZZ_EXAMPLES} drawn each):\n{table}")
    # a person's own topics (/humans/persons/<id>/...) come and go with them (p2 visits)
    missed = [t for t, n in counts.items() if not n and not PER_ID_TOPIC.match(t)]
    assert not missed, f"topics not fuzzed: {missed}"
    servers = {"/behaviour/navigate": (NavigateAction, NavigateGoal),
               "/behaviour/look_at": (LookAtAction, LookAtGoal),
               "/behaviour/gesture": (GestureAction, GestureGoal),
               "/behaviour/co_speech": (CoSpeechAction, CoSpeechGoal)}  # fmt: skip
    # drawn goals through a client: each ends, with a readable message
    unanswered = []
    for name, (action, goal_cls) in servers.items():
        client = actionlib.SimpleActionClient(name, action)
        assert client.wait_for_server(rospy.Duration(30.0)), f"{name} gone after the fuzz"
        client.cancel_all_goals()  # whatever the fuzzed goals started
        for goal in draw(message_strategy(goal_cls, values), FUZZ_GOALS):
            client.send_goal(goal)
            if not client.wait_for_result(rospy.Duration(2.0)):
                client.cancel_goal()
                client.wait_for_result(rospy.Duration(15.0))
            result, state = client.get_result(), client.get_state()
            if state == actionlib.GoalStatus.RECALLED:
                continue  # cancelled before it started: no result to read
            if state not in (2, 3, 4, 5) or result is None or not result.message:
                unanswered.append((name, state, goal, result))
    for sub in subs:
        sub.unregister()
    assert not unanswered, f"goals without a readable answer: {unanswered[:3]}"
    # drawn requests to every service a node offers (the manager's plan services, the sentence
    # encoder, conversation gaze's switch), the plans' names among the strings: each call is
    # answered, none fails in its handler
    plans = list(manager.list().names)
    services = input_services(exclude_nodes={rospy.get_name()})
    assert {"/interaction_manager/start_plan", "/sentence_encoder/encode",
            "/conversation_gaze/enable"} <= set(services), sorted(services)  # fmt: skip
    calls = fuzz_services(services, FuzzValues(ids=(*values.ids, *plans), frames=values.frames),
                          examples=FUZZ_CALLS)  # fmt: skip
    table = "".join(f"  {c.calls:4d}  {name}  ({services[name]})\n"
                    for name, c in sorted(calls.items()))  # fmt: skip
    print(f"\nrequests tried per service:\n{table}")
    with FUZZ_REPORT.open("a") as report:
        report.write(f"requests tried per service ({FUZZ_CALLS} drawn each):\n{table}")
    # (a request without fields, as list_plans', is drawn once: it has one example)
    failed = {name: c for name, c in calls.items()
              if c.unanswered or c.handler_errors or not c.calls}  # fmt: skip
    assert not failed, f"services that failed a drawn request: {failed}"
    for plan in plans:  # whatever the drawn requests started
        if manager.plan(plan).state == "running":
            manager.stop(plan)
    rospy.ServiceProxy("/conversation_gaze/enable", SetBool)(False)
    silent = sorted(n for n in nodes if not rosnode.rosnode_ping(n, max_count=1))
    assert not silent, f"nodes that no longer answer after the fuzz: {silent}"
    wait_stopped(manager, "the fuzz")
    fast = [(v, w) for v, w in speeds if not (limits.min_linear_mps - 1e-3 <= v
            <= limits.max_linear_mps + 1e-3 and abs(w) <= limits.max_angular_radps + 1e-3)]
    assert speeds and not fast, f"base velocities beyond the limits: {fast[:5]}"
    beyond = {n: d for n, d in joints.items() if d > 1e-3}
    assert joints and not beyond, f"joints beyond their limits (rad): {beyond}"
    # and the stack carries on: a nod and a drive succeed, even after a cancel request stamped
    # an hour ahead (actionlib alone would refuse every goal for that hour)
    ahead = GoalID(stamp=rospy.Time.now() + rospy.Duration(3600.0))
    for name in ("/behaviour/gesture", "/behaviour/navigate"):
        cancel = rospy.Publisher(f"{name}/cancel", GoalID, queue_size=1)
        wait_for(lambda c=cancel: c.get_num_connections(), 10.0, f"{name}/cancel connected")
        cancel.publish(ahead)
    rospy.sleep(0.5)
    nod = actionlib.SimpleActionClient("/behaviour/gesture", GestureAction)
    nod.wait_for_server(rospy.Duration(10.0))
    nod.send_goal(GestureGoal(name="nod", timeout=20.0))
    assert nod.wait_for_result(rospy.Duration(30.0)) and nod.get_result().error_code == 1, (
        nod.get_state(), nod.get_goal_status_text(), nod.get_result())
    nav = actionlib.SimpleActionClient("/behaviour/navigate", NavigateAction)
    nav.wait_for_server(rospy.Duration(10.0))
    there = NavigateGoal(target_type=NavigateGoal.TARGET_POSE, timeout=60.0)
    there.pose.x, there.pose.y, there.pose.theta = 0.0, 0.0, 0.0  # the world's start pose
    nav.send_goal(there)
    assert nav.wait_for_result(rospy.Duration(90.0)), "no navigation result after the fuzz"
    # the state, not only the result's status: a recalled goal's empty result reads SUCCEEDED
    # (0); a fuzzed goal stamped in the future made the server recall every later one
    assert nav.get_state() == actionlib.GoalStatus.SUCCEEDED, (
        nav.get_state(), nav.get_goal_status_text())
    assert nav.get_result().status == 0, nav.get_result().message


def test_each_node_killed_mid_task_respawns_and_the_stack_carries_on(stack) -> None:  # noqa: ANN001
    """Issue 15's kill pass, one SIGKILL per node, as roslaunch's ``respawn`` meets it. First the
    behaviour servers, while the manager's plan drives to p1 and ``gesture.py`` waves: the robot
    stops within the base's command timeout, the plan fails and the client exits, both saying the
    server went away; every node comes back and the same plan then succeeds (the manager's
    action clients reconnected). Then the manager's own nodes, mid-plan: they come back with no
    plan running, and the plan succeeds again."""
    import os
    import signal
    import subprocess

    import actionlib
    import rospy
    from actionlib_msgs.msg import GoalStatusArray
    from spring_common.robot_model import BaseLimits
    from spring_common.ros_graph import node_pid

    from spring_nvb_msgs.msg import NavigateAction, NavigateGoal

    manager, _goals = stack
    limits = BaseLimits.from_params(rospy.get_param("/mobile_base_controller"))
    stop_s = limits.stop_time_s

    def kill(nodes: tuple[str, ...]) -> dict[str, int]:
        pids = {n: wait_for(lambda n=n: node_pid(n), 30.0, f"{n}'s process") for n in nodes}
        for pid in pids.values():
            os.kill(pid, signal.SIGKILL)
        return pids

    def respawned(pids: dict[str, int]) -> None:
        back = lambda: [n for n, old in pids.items() if node_pid(n) in (None, old)]  # noqa: E731
        wait_for(lambda: not back(), RESPAWN_S, f"every killed node started again ({list(pids)})",
                 period_s=0.5)

    def start_greeting() -> None:
        """approach_and_greet p1, started again while the manager counts p1 as not present at
        its start (the camera may have just lost them: the previous test turned the head)."""
        for _ in range(3):
            see(manager, "p1")
            manager.start("approach_and_greet", target="p1", timeout_s=90.0)
            p = wait_for(lambda: p if ((p := manager.plan("approach_and_greet")).tasks
                                       or p.state != "running") else None,
                         30.0, "the plan's first task")
            if p.state == "running" or not p.message.endswith("is not present"):
                return
        raise AssertionError(f"p1 not present for the manager: {p.message}")

    def greet_p1() -> None:
        start_greeting()
        p = manager.wait_ended("approach_and_greet", 150.0)
        assert (p.state, p.message) == ("succeeded", "reached done"), p.message

    # from 5.5 m away from p1, so that the kill comes while the robot drives
    nav = actionlib.SimpleActionClient("/behaviour/navigate", NavigateAction)
    assert nav.wait_for_server(rospy.Duration(10.0)), "no /behaviour/navigate"
    back_off = NavigateGoal(target_type=NavigateGoal.TARGET_POSE, timeout=60.0)
    back_off.pose.x = -1.5
    nav.send_goal(back_off)
    assert nav.wait_for_result(rospy.Duration(90.0)), "no result of the drive to x = -1.5 m"
    assert nav.get_state() == actionlib.GoalStatus.SUCCEEDED, nav.get_goal_status_text()
    see(manager, "p1")
    # gesture.py's goal, as the server reports it: this process's subscription to the status
    # is long made, while one to the new client's goal topic could miss its only goal
    cli_goals: set[str] = set()
    status = rospy.Subscriber(
        "/behaviour/gesture/status", GoalStatusArray,
        lambda msg: cli_goals.update(s.goal_id.id for s in msg.status_list
                                     if s.goal_id.id.startswith("/gesture_cli")))
    # the wave (7.3 s) and the drive (about 10 s) at once: gesture.py's start takes seconds
    wave = subprocess.Popen(["rosrun", "gesture_generation", "gesture.py", "wave"],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    start_greeting()
    wait_for(lambda: cli_goals, 30.0, "gesture.py's wave at the server")
    status.unregister()
    wait_for(lambda: manager.speed() > 0.05, 30.0, "the robot driving towards p1")
    assert wave.poll() is None, f"the wave ended before the kill: {wave.communicate()[0]}"
    tasks = [t.kind for t in manager.plan("approach_and_greet").tasks]
    assert "navigate" in tasks, f"the approach is over before the kill: {tasks}"
    pids = kill(SERVER_NODES)
    wait_for(lambda: manager.speed() < 0.02, stop_s + 2.0, "the robot stopped after the kill")
    p = manager.wait_ended("approach_and_greet", 30.0)
    assert p.state == "failed" and "went away" in p.message, (p.state, p.message)
    out, _ = wave.communicate(timeout=30.0)
    assert wave.returncode == 1 and "went away" in out, (wave.returncode, out)
    respawned(pids)
    # the manager sees its servers again (its clients reconnected), and the plan succeeds
    wait_for(lambda: not manager.missing("approach_and_greet"), RESPAWN_S,
             "the manager's action clients connected to the new servers")
    greet_p1()
    # the manager's own nodes, mid-plan
    start_greeting()
    assert manager.plan("approach_and_greet").state == "running"
    pids = kill(MANAGER_NODES)
    respawned(pids)
    wait_for(lambda: manager.person("p1") and manager.plan("approach_and_greet").state != "running",
             RESPAWN_S, "the new manager and social state answering")
    assert manager.plan("approach_and_greet").state == "idle"  # a new manager: no plan running
    wait_stopped(manager, "the manager's restart")
    greet_p1()
