"""Each shipped plan on a simulated event sequence, with stub action outcomes."""

from __future__ import annotations

import math

import pytest
from interaction_manager.executor import Event
from interaction_manager.manager import PlanManager
from interaction_manager.testing import StubBehaviours

PLACES = {"reception_desk": [2.5, 2.9, 1.57], "entrance": [3.2, 0.0, 0.0]}


def person(distance=1.5, present=True, group="", reason="facing the robot within 2.5 m for 2 s"):
    return {"present": present, "distance": distance, "group": group, "reason": reason}


class World:
    """A manager over the shipped plans, a stub behaviour port and a clock."""

    def __init__(self, library, **stub) -> None:
        self.stub = StubBehaviours(**stub)
        self.m = PlanManager(library, self.stub)
        self.t = 0.0
        self.m.update_facts({"places": PLACES, "people": {}, "groups": {}})

    def people(self, **people) -> None:
        groups: dict[str, list[str]] = {}
        for pid, f in people.items():
            if f.get("group"):
                groups.setdefault(f["group"], []).append(pid)
        self.m.update_facts({"people": people, "groups": groups})

    def step(self, dt=0.1, n=1) -> None:
        for _ in range(n):
            self.t += dt
            self.m.step(self.t)

    def state(self, name) -> str:
        return self.m.view(name).state


def test_approach_and_greet_runs_look_and_wave_concurrently(library):
    w = World(library, auto={"say": "succeeded"})
    w.people(p7=person(1.2))
    w.m.start("approach_and_greet", {"target": "p7"}, now=0.0)
    w.step()
    nav, track = w.stub.started  # the head follows the person during the approach
    assert (nav.kind, nav.params["target_id"], nav.params["mode"]) == ("navigate", "p7", "join")
    assert nav.explanation == "approaching person p7: facing the robot within 2.5 m for 2 s"
    assert (track.kind, track.params["target_id"], track.params["track"]) == ("look_at", "p7", True)
    w.stub.finish("navigate")
    w.step()
    assert w.stub.cancelled == [track.request_id]  # near: the tracking gives way to the look
    assert sorted(w.stub.running_kinds()) == ["gesture", "look_at"]  # concurrently
    w.stub.finish("gesture")
    w.step()
    assert w.state("approach_and_greet") == "running"  # waits for the look too (join)
    w.stub.finish("look_at", "timed_out")  # best effort: the greeting goes on
    w.step()
    say, gaze = w.stub.started[-2:]
    assert say.params == {
        "text": "Hello! I am ARI. How can I help you?",
        "to": "p7",
        "iconic": False,  # it has just waved: no second wave with the words
    }
    assert gaze.kind == "gaze" and gaze.params == {"mode": "conversation", "hold": True}
    assert w.state("approach_and_greet") == "running"  # in the conversation
    converse_out(w, "approach_and_greet", gaze, "p7")


def converse_out(w, plan, gaze, speaker):  # noqa: ANN001
    """After the greeting: speech keeps the plan in the conversation; quiet_s (6 s) of silence
    ends it, and its end cancels the conversation gaze hold."""
    for _ in range(3):
        w.step(1.0, n=4)
        w.m.post_event(Event("speech", {"speaker": speaker, "text": "well", "addressee": "robot"}))
        w.step()
        assert w.state(plan) == "running", "speech keeps the conversation going"
    assert gaze.request_id not in w.stub.cancelled
    w.step(1.0, n=8)
    view = w.m.view(plan)
    assert (view.state, view.message) == ("succeeded", "reached done")
    assert "is over" in w.m.runs[plan].history[-2].explanation
    assert gaze.request_id in w.stub.cancelled, "the plan's end releases the conversation gaze"


def test_approach_and_greet_ends_its_conversation_on_a_handover_or_when_the_person_leaves(
    library,
):
    for ending in ("guide_request", "goodbye", "left"):
        w = World(library, auto={"say": "succeeded", "look_at": "succeeded",
                                 "gesture": "succeeded"})  # fmt: skip
        w.people(p7=person(1.2))
        w.m.start("approach_and_greet", {"target": "p7"}, now=0.0)
        w.step()
        w.stub.finish("navigate")
        w.step()
        assert w.stub.running_kinds() == ["gaze"] and w.state("approach_and_greet") == "running"
        if ending == "left":
            w.people()
            w.m.post_event(Event("person_left", {"person": "p7"}))
            why = "person p7 left after the greeting; the conversation is over"
        else:
            w.m.post_event(Event("intent", {"intent": ending, "speaker": "p7", "text": "..."}))
            why = f"p7 {ending.replace('_', ' ')}: the conversation with p7 ends here"
        w.step()
        view = w.m.view("approach_and_greet")
        assert (view.state, view.message) == ("succeeded", "reached done"), ending
        assert w.m.runs["approach_and_greet"].history[-2].explanation == why
        assert w.stub.running_kinds() == []
        assert w.stub.cancelled[-1] == w.stub.started[-1].request_id, "the gaze hold released"
    w.m.start("approach_and_greet", {"target": "p7"}, now=w.t)  # another intent goes on
    w.people(p7=person(1.2))
    w.step()
    w.stub.finish("navigate")
    w.step()
    w.m.post_event(Event("intent", {"intent": "ask_time", "speaker": "p7", "text": "time?"}))
    w.step()
    assert w.state("approach_and_greet") == "running"
    for _ in range(40):  # someone who talks on and on: the conversation ends after 180 s
        w.m.post_event(Event("speech", {"speaker": "p7", "text": "and", "addressee": "robot"}))
        w.step(5.0)
    view = w.m.view("approach_and_greet")
    assert (view.state, view.message) == ("succeeded", "reached done")
    said = w.m.runs["approach_and_greet"].history[-2].explanation
    assert said == "180.0 s in the conversation with p7: it is over"


def test_approach_follows_the_person_again_when_the_head_loses_them(library):
    w = World(library, auto={"say": "succeeded"})
    w.people(p7=person(1.2))
    w.m.start("approach_and_greet", {"target": "p7"}, now=0.0)
    w.step()
    w.stub.finish("look_at", "target_lost")  # the robot turned faster than the head
    w.step(n=3)
    assert w.stub.kinds() == ["navigate", "look_at"]  # not at once: after 0.5 s
    w.step(n=5)
    again = w.stub.started[-1]
    assert len(w.stub.started) == 3
    assert (again.kind, again.params["target_id"], again.params["track"]) == ("look_at", "p7", True)
    assert "person p7 out of the head's view: following them again" in [
        h.explanation for h in w.m.runs["approach_and_greet"].history
    ]
    w.stub.finish("navigate")
    w.step()
    assert w.stub.cancelled == [again.request_id]  # near: the tracking gives way to the look
    w.step(n=10)  # and is not started again
    assert [r.params.get("track") for r in w.stub.started if r.kind == "look_at"] == [
        True, True, None
    ]


def test_approach_does_not_follow_a_person_who_is_gone(library):
    w = World(library)
    w.people(p7=person(1.2))
    w.m.start("approach_and_greet", {"target": "p7"}, now=0.0)
    w.step()
    w.people()  # no longer in the social state
    w.stub.finish("look_at", "invalid")
    w.step(n=10)
    assert w.stub.kinds() == ["navigate", "look_at"]


def test_approach_looks_where_the_person_was_seen_when_they_are_out_of_view(library):
    w = World(library, auto={"say": "succeeded"})
    w.people(p7={**person(1.2), "x": 3.0, "y": -1.0})
    w.m.start("approach_and_greet", {"target": "p7"}, now=0.0)
    w.step()
    w.stub.finish("navigate")
    w.step()
    w.stub.finish("gesture")
    w.stub.finish("look_at", "invalid")  # not tracked right now: the server knows no p7
    w.step()
    look = w.stub.started[-1]
    assert (look.kind, look.params["target_type"], look.params["frame_id"]) == (
        "look_at", "point", "map"
    )
    assert look.params["point"] == [3.0, -1.0, 1.5]
    assert w.state("approach_and_greet") == "running"
    w.stub.finish("look_at")
    w.step()
    assert w.stub.kinds()[-2:] == ["say", "gaze"] and w.state("approach_and_greet") == "running"


def test_approach_ends_cleanly_when_the_person_leaves(library):
    w = World(library)
    w.people(p7=person())
    w.m.start("approach_and_greet", {"target": "p7"}, now=0.0)
    w.step()
    w.people()
    w.m.post_event(Event("person_left", {"person": "p7"}))
    w.step()
    view = w.m.view("approach_and_greet")
    assert (
        view.state == "failed" and view.message == "reached lost: person p7 left; interaction ended"
    )
    # the navigation and the head's tracking were cancelled
    assert sorted(w.stub.cancelled) == sorted(r.request_id for r in w.stub.started)
    assert [r.kind for r in w.stub.started] == ["navigate", "look_at"]


def test_approach_fails_when_navigation_is_missing(library):
    w = World(library, absent={"/behaviour/navigate"})
    w.people(p7=person())
    w.m.start("approach_and_greet", {"target": "p7"}, now=0.0)
    w.step()
    view = w.m.view("approach_and_greet")
    assert view.state == "failed"
    assert (
        "navigate of transition 'approach' unavailable: capability /behaviour/navigate"
        in view.message
    )


def test_approach_of_an_absent_person_fails_at_once(library):
    w = World(library)
    w.m.start("approach_and_greet", {"target": "ghost"}, now=0.0)
    w.step()
    assert w.m.view("approach_and_greet").message == "reached failed: person ghost is not present"
    assert w.stub.started == []


def test_join_group(library):
    w = World(library, auto={"say": "succeeded", "look_at": "succeeded"})
    w.people(p2=person(2.0, group="g1"), p3=person(2.5, group="g1"))
    w.m.start("join_group", {"group": "g1"}, now=0.0)
    w.step()
    nav, track = w.stub.started  # the head follows the group while joining
    assert (nav.params["target_type"], nav.params["target_id"]) == ("group", "g1")
    assert nav.explanation == "joining group g1 (2 people: ['p2', 'p3'])"
    assert (track.params["target_type"], track.params["track"]) == ("group", True)
    w.stub.finish("navigate")
    w.step()
    assert w.stub.kinds() == ["navigate", "look_at", "look_at", "say", "gaze"]
    say, gaze = w.stub.started[-2:]
    assert "iconic" not in say.params, "the selector picks the greeting's gesture (a wave)"
    assert gaze.params == {"mode": "conversation", "hold": True}
    converse_out(w, "join_group", gaze, "p3")


def test_join_group_follows_the_group_again_when_the_head_loses_it(library):
    w = World(library, auto={"say": "succeeded"})
    w.people(p2=person(2.0, group="g1"), p3=person(2.5, group="g1"))
    w.m.start("join_group", {"group": "g1"}, now=0.0)
    w.step()
    w.stub.finish("look_at", "target_lost")
    w.step(n=8)
    again = w.stub.started[-1]
    assert len(w.stub.started) == 3
    assert (again.kind, again.params["target_id"], again.params["track"]) == ("look_at", "g1", True)
    w.people()  # the group out of view: not followed again while it is not seen
    w.stub.finish("look_at", "target_lost")
    w.step(n=10)
    assert w.stub.kinds() == ["navigate", "look_at", "look_at"]


def test_join_group_tries_the_approach_twice(library):
    w = World(library, auto={"say": "succeeded", "look_at": "succeeded"})
    w.people(p2=person(2.0, group="g1"), p3=person(2.5, group="g1"))
    w.m.start("join_group", {"group": "g1"}, now=0.0)
    w.step()
    w.stub.finish("navigate", "failed")  # e.g. no progress: stuck behind someone
    w.step()
    assert w.state("join_group") == "running"
    assert [s.kind for s in w.stub.started].count("navigate") == 2
    assert w.m.view("join_group").explanation == "joining group g1 again: the first approach failed"
    w.stub.finish("navigate", "failed")
    w.step()
    assert w.state("join_group") == "failed"


def test_join_group_tries_again_when_the_group_comes_back_into_view(library):
    w = World(library, auto={"say": "succeeded", "look_at": "succeeded"})
    w.people(p2=person(2.0, group="g1"), p3=person(2.5, group="g1"))
    w.m.start("join_group", {"group": "g1", "gone_s": 3.0}, now=0.0)
    w.step()
    w.people()  # out of the camera's view
    w.stub.finish("navigate", "target_lost")
    w.step(1.0, n=2)
    assert w.state("join_group") == "running"
    assert [s.kind for s in w.stub.started].count("navigate") == 1  # waiting for the group
    w.people(p2=person(2.0, group="g1"), p3=person(2.5, group="g1"))
    w.step()
    assert [s.kind for s in w.stub.started].count("navigate") == 2
    w.stub.finish("navigate")
    w.step(1.0, n=8)  # the greeting, then 6 s of silence
    assert w.state("join_group") == "succeeded"
    w.m.start("join_group", {"group": "g1", "gone_s": 3.0}, now=w.t)
    w.step()
    w.people()
    w.stub.finish("navigate", "target_lost")
    w.step(1.0, n=4)
    assert w.state("join_group") == "failed"
    assert "out of sight for 3.0 s" in w.m.view("join_group").message


def test_guide_checks_that_the_person_follows(library):
    w = World(library, auto={"say": "succeeded"})
    w.people(p7=person(1.0))
    w.m.start("guide", {"person": "p7", "place": "reception_desk"}, now=0.0)
    w.step()
    assert w.stub.started[0].params["text"] == "Please follow me to the reception desk."
    nav = w.stub.started[1]
    assert (nav.kind, nav.params["mode"], nav.params["pose"]) == (
        "navigate",
        "guide",
        [2.5, 2.9, 1.57],
    )
    w.step(1.0)  # meanwhile the head keeps the person in view
    look = w.stub.started[-1]
    assert (look.kind, look.params["target_id"], look.params["track"]) == ("look_at", "p7", True)
    w.stub.finish("look_at", "target_lost")  # out of view: tried again a second later
    w.step(0.5)
    assert w.stub.running_kinds() == ["navigate"]
    w.step(1.1)
    assert sorted(w.stub.running_kinds()) == ["look_at", "navigate"]
    w.people(p7=person(4.0))  # falls behind
    w.step()
    assert w.stub.started[-1].params["text"] == "Please follow me."
    assert w.m.view("guide").marking == {"lagging": 1}
    lagging = "person p7 is 4.0 m away, farther than 3.0 m: asking them to follow"
    assert w.m.view("guide").explanation == lagging
    w.people(p7=person(2.0))  # catches up
    w.step()
    assert w.m.view("guide").marking == {"guiding": 1}
    w.stub.finish("navigate")
    w.step()
    assert w.stub.started[-1].params["text"] == "Here is the reception desk."
    assert w.state("guide") == "succeeded"


def test_guide_gives_up_when_the_person_does_not_follow(library):
    w = World(library, auto={"say": "succeeded"})
    w.people(p7=person(1.0))
    w.m.start("guide", {"person": "p7", "place": "reception_desk", "give_up_s": 5.0}, now=0.0)
    w.step()
    w.people()  # out of sight: no distance
    w.step(1.0, n=4)
    assert w.state("guide") == "running"
    lagging = "person p7 is out of sight, farther than 3.0 m: asking them to follow"
    assert w.m.view("guide").explanation == lagging
    w.step(1.0, n=2)
    view = w.m.view("guide")
    assert (
        view.state == "failed"
        and view.message == "reached failed: person p7 did not follow for 5.0 s"
    )
    # the navigation and the head's tracking were cancelled: the robot stops
    assert sorted(r.split("#")[0] for r in w.stub.cancelled) == ["guide/lead", "guide/watch"]


def test_guide_to_an_unknown_place(library):
    w = World(library)
    w.people(p7=person())
    w.m.start("guide", {"person": "p7", "place": "moon"}, now=0.0)
    w.step()
    assert w.m.view("guide").message.startswith(
        "reached failed: no place named 'moon' in the world"
    )


def test_idle_glances_and_makes_alive_gestures(library):
    w = World(library, auto={"look_at": "succeeded", "gesture": "failed"})
    w.m.start("idle", {"period_s": 2.0}, now=0.0)
    w.step(0.5, n=3)
    assert w.stub.kinds() == []
    w.step(0.5, n=1)  # 2 s
    assert w.stub.kinds() == ["look_at"]
    w.step(0.5, n=4)  # + 1 s look ahead, + 1 s alive gesture
    assert w.stub.kinds() == ["look_at", "look_at", "gesture"]
    assert w.stub.started[-1].params["name"] == "alive_1"
    w.step(0.5, n=4)  # a failed gesture does not end idle; the cycle goes on
    assert w.stub.kinds()[-1] == "look_at" and w.state("idle") == "running"


def test_warmup_supervises_the_interactions(library):
    """Start-up -> idle; wants_to_interact -> approach_and_greet; a call -> join_group, queued
    until the approach ends; a guide request -> guide; back to idle in between."""
    w = World(library, auto={"say": "succeeded", "look_at": "succeeded", "gesture": "succeeded"})
    w.m.start("warmup", now=0.0)
    w.step()
    assert w.state("idle") == "running"
    w.people(p7=person(1.2), p2=person(2.0, group="g1"), p3=person(2.2, group="g1"))
    w.m.post_event(Event("wants_to_interact", {"person": "p7", "reason": "facing"}))
    w.step()
    assert w.state("idle") == "stopped" and w.state("approach_and_greet") == "running"
    assert (
        w.m.view("warmup").explanation
        == "approaching person p7: facing the robot within 2.5 m for 2 s"
    )
    w.m.post_event(Event("intent", {"intent": "call_robot", "speaker": "p2", "text": "come here"}))
    w.step()
    assert w.state("join_group") == "idle"  # waits for the approach to end
    w.stub.finish("navigate")  # the approach's navigation
    w.step()
    assert w.state("approach_and_greet") == "running"  # in the conversation after the greeting
    w.step(1.0, n=8)  # no one speaks: it is over
    assert w.state("approach_and_greet") == "succeeded"
    assert w.state("join_group") == "running" and w.state("idle") == "stopped"
    w.stub.finish("navigate")  # the group's
    w.step(1.0, n=8)
    assert w.state("join_group") == "succeeded" and w.state("idle") == "running"
    w.m.post_event(
        Event(
            "intent",
            {
                "intent": "guide_request",
                "speaker": "p7",
                "text": "where is the reception desk?",
                "place": "reception_desk",
            },
        )
    )
    w.step()
    assert w.state("guide") == "running" and w.m.view("guide").args["place"] == "reception_desk"
    w.stub.finish("navigate")
    w.step()
    assert w.state("guide") == "succeeded" and w.state("idle") == "running"
    assert w.m.runs["warmup"].kb["interactions"] == 3
    w.m.post_event(Event("shutdown"))
    w.step()
    assert w.state("warmup") == "succeeded"


def test_warmup_does_not_approach_members_of_the_group_it_joined(library):
    """In the group, its members face the robot within reach: not a new interaction."""
    w = World(library, auto={"say": "succeeded", "look_at": "succeeded", "gesture": "succeeded"})
    w.m.start("warmup", now=0.0)
    w.step()
    w.people(p2=person(1.5, group="g1"), p4=person(1.2, group="g1"), p8=person(2.0, group="g2"))
    w.m.post_event(Event("intent", {"intent": "call_robot", "speaker": "p2", "text": "come here"}))
    w.step()
    w.stub.finish("navigate")
    w.step(1.0, n=8)  # the greeting, then 6 s of silence
    assert w.state("join_group") == "succeeded" and w.state("idle") == "running"
    w.m.post_event(Event("wants_to_interact", {"person": "p4", "reason": "facing"}))
    w.step()
    assert w.state("approach_and_greet") == "idle" and w.state("idle") == "running"
    w.m.post_event(Event("wants_to_interact", {"person": "p8", "reason": "facing"}))  # another
    w.step()
    assert w.state("approach_and_greet") == "running"
    assert w.m.view("approach_and_greet").args["target"] == "p8"


def test_warmup_looks_at_a_caller_seen_alone_then_joins_their_group(library):
    """A call from someone whose group is out of view: look at them; join once it is seen."""
    w = World(library, auto={"say": "succeeded", "gesture": "succeeded"})
    w.m.start("warmup", now=0.0)
    w.step()
    w.people(p3=person(2.0))  # the group's other members are out of the camera's view
    w.m.post_event(Event("intent", {"intent": "call_robot", "speaker": "p3", "text": "robot!"}))
    w.step()
    look = w.stub.started[-1]
    assert (look.kind, look.params["target_id"]) == ("look_at", "p3")
    assert w.state("join_group") == "idle" and w.state("idle") == "running"
    w.stub.finish("look_at")
    w.people(p2=person(2.2, group="g1"), p3=person(2.0, group="g1"))  # now in view
    w.step()
    assert w.state("join_group") == "running" and w.m.view("join_group").args["group"] == "g1"


def test_warmup_gives_up_on_a_caller_whose_group_never_shows(library):
    w = World(library, auto={"look_at": "succeeded"})
    w.m.start("warmup", now=0.0)
    w.step()
    w.people(p3=person(2.0))
    w.m.post_event(Event("intent", {"intent": "call_robot", "speaker": "p3", "text": "robot!"}))
    w.step(n=60)
    assert w.state("join_group") == "idle" and w.state("idle") == "running"
    assert "not joining" in w.m.view("warmup").explanation
    w.people(p2=person(2.2, group="g1"), p3=person(2.0, group="g1"))  # too late: forgotten
    w.step(n=5)
    assert w.state("join_group") == "idle"


@pytest.mark.parametrize(
    "intent", [{"intent": "guide_request", "place": "moon"}, {"intent": "call_robot"}]
)
def test_warmup_ignores_requests_it_cannot_serve(library, intent):
    w = World(library)
    w.people(p9=person(2.0))  # p9 is in no group
    w.m.start("warmup", now=0.0)
    w.step()
    w.m.post_event(Event("intent", {"speaker": "p9", "text": "...", **intent}))
    w.step()
    assert w.state("guide") == "idle" and w.state("join_group") == "idle"
    assert w.state("idle") == "running"


def test_guide_turns_round_at_the_place_to_find_the_person(library):
    w = World(library, auto={"say": "succeeded", "look_at": "target_lost"})
    w.people(p7=person(1.0))
    w.m.start("guide", {"person": "p7", "place": "reception_desk", "wait_at_place_s": 3.0}, now=0.0)
    w.step()
    w.people()  # out of the camera's view, behind the robot
    w.step()
    w.stub.finish("navigate")  # at the place, nobody in view
    w.step()
    turn = w.stub.started[-1]
    assert (turn.kind, turn.params["pose"], turn.params["frame_id"]) == (
        "navigate",
        [0.0, 0.0, 3.1416],
        "base_footprint",
    )
    assert w.state("guide") == "running"
    w.people(p7=person(1.5))  # turned round: there they are
    w.stub.finish("navigate")
    w.step()
    assert w.stub.started[-1].params["text"] == "Here is the reception desk."
    assert w.state("guide") == "succeeded"


@pytest.mark.parametrize("seen_x, turn", [(0.5, -3.0), (-0.5, 3.0)])  # right, left
def test_guide_turns_round_on_the_side_where_the_person_was_last_seen(library, seen_x, turn):
    # an exact half turn went either way: in the demo, away from p4 standing beside the robot
    w = World(library, auto={"say": "succeeded", "look_at": "target_lost"})
    w.m.update_facts({"robot": {"x": 0.0, "y": 0.0, "theta": math.pi / 2}})  # facing +y
    w.people(p7=person(1.0))
    w.m.start("guide", {"person": "p7", "place": "reception_desk"}, now=0.0)
    w.step()
    w.people(p7={**person(1.0), "x": seen_x, "y": -1.0})  # behind, on one side
    w.step()
    w.people()  # then out of view: gone from the people
    w.step()
    w.stub.finish("navigate")
    w.step()
    assert w.stub.started[-1].params["pose"] == [0.0, 0.0, turn]


def test_guide_fails_when_the_person_is_not_there_after_turning_round(library):
    w = World(library, auto={"say": "succeeded", "look_at": "target_lost"})
    w.people(p7=person(1.0))
    w.m.start("guide", {"person": "p7", "place": "reception_desk", "wait_at_place_s": 3.0}, now=0.0)
    w.step()
    w.people()
    w.step()
    w.stub.finish("navigate")
    w.step()
    w.stub.finish("navigate")  # turned round: still nobody
    w.step(1.0, n=2)
    assert w.state("guide") == "running"  # waits wait_at_place_s
    w.step(1.0, n=2)
    assert w.m.view("guide").message == (
        "reached failed: arrived at the reception_desk but p7 did not follow (waited 3.0 s)"
    )


def test_join_group_waits_out_a_group_briefly_out_of_sight(library):
    w = World(library, auto={"say": "succeeded", "look_at": "succeeded"})
    w.people(p2=person(2.0, group="g1"), p3=person(2.5, group="g1"))
    w.m.start("join_group", {"group": "g1", "gone_s": 3.0}, now=0.0)
    w.step()
    w.people()  # the robot turned: nobody in view
    w.m.post_event(Event("group_dissolved", {"group": "g1", "members": ["p2", "p3"]}))
    w.step(1.0, n=2)
    assert w.state("join_group") == "running" and w.m.view("join_group").marking == {"unsure": 1}
    w.people(p2=person(2.0, group="g1"), p3=person(2.5, group="g1"))  # in view again
    w.step()
    assert w.m.view("join_group").marking == {"joining": 1}
    w.people()
    w.m.post_event(Event("group_dissolved", {"group": "g1", "members": ["p2", "p3"]}))
    w.step(1.0, n=4)
    view = w.m.view("join_group")
    assert (view.state, view.message) == (
        "failed",
        "reached failed: group g1 dissolved (out of sight for 3.0 s)",
    )
    assert "join_group/approach_group" in [r.split("#")[0] for r in w.stub.cancelled]


def held(on: bool) -> dict:
    return {"autonomy": {"autonomous": True, "held": on, "remaining_s": -1.0 if on else 0.0,
                         "reason": "goals of other clients are running" if on else "",
                         "external_goals": ["/behaviour/look_at: /look_at_1-1-2.0"] if on else []}}


def test_warmup_and_idle_start_nothing_while_other_clients_hold_the_planner(library):
    """A rosrun goal holds the planner: no new interaction, no idle glance; both resume after."""
    w = World(library, auto={"say": "succeeded", "look_at": "succeeded", "gesture": "succeeded"})
    w.m.update_facts(held(True))
    w.m.start("warmup", now=0.0)
    w.step(dt=0.5, n=40)  # 20 s: idle would have glanced twice by now
    assert w.state("idle") == "running" and w.stub.started == []
    w.people(p7=person(1.2))
    w.m.post_event(Event("wants_to_interact", {"person": "p7", "reason": "facing"}))
    w.step()
    assert w.state("approach_and_greet") == "idle" and w.state("idle") == "running"
    w.m.update_facts(held(False))  # the hold is over; the node posts wants_to_interact again
    w.step(dt=0.5, n=20)
    assert w.stub.kinds()[:1] == ["look_at"]  # idle glances again
    w.m.post_event(Event("wants_to_interact", {"person": "p7", "reason": "facing"}))
    w.step()
    assert w.state("approach_and_greet") == "running"
