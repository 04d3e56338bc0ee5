"""Seeded sentences with varied structure and the keywords that drive deictic and iconic strokes.

The sentences are what a receptionist robot says (greetings, directions, sizes, numbers, turns of
the conversation), built from templates and slot fillers; clauses are joined into longer ones so
that some utterances need several 34-frame windows. ``KEYWORDS`` maps each keyword to the gesture
``motion`` strokes with it.
"""

from __future__ import annotations

import random
import re

NUMBERS = tuple("one two three four five six seven eight nine ten twenty thirty".split())
ORDINALS = ("first", "second", "third")
# keyword -> gesture category (see motion.STROKES)
KEYWORDS: dict[str, str] = {
    **dict.fromkeys(["there", "that", "those", "left", "right", "down"], "there"),
    **dict.fromkeys(["you", "your", "yourself"], "you"),
    **dict.fromkeys(["i", "me", "my", "we", "our"], "self"),
    **dict.fromkeys(["big", "huge", "large", "enormous", "wide", "long", "many", "all"], "big"),
    **dict.fromkeys(["small", "little", "tiny", "few", "short"], "small"),
    **dict.fromkeys(["welcome", "hello", "hi", "thanks", "thank"], "welcome"),
    **dict.fromkeys([*NUMBERS, *ORDINALS], "number"),
    **dict.fromkeys(["no", "not", "never", "nobody", "nothing"], "no"),
    **dict.fromkeys(["up", "high", "above", "top", "stairs"], "up"),
    "here": "here",
}

# words a speaker does not stress in running speech (no beat on them)
FUNCTION_WORDS = frozenset(
    "a an the to of in on at for and but so or is are am was be it this these its because then "
    "can could will do does need with about only past".split()
)

_SLOTS: dict[str, list[str]] = {
    "greet": ["hello", "hi", "good morning", "good afternoon"],
    "place": ["hospital", "clinic", "waiting room", "day centre", "building", "reception"],
    "thing": ["lift", "desk", "door", "corridor", "garden", "cafe", "toilet", "pharmacy", "exit"],
    "things": ["rooms", "chairs", "doors", "doctors", "floors", "windows", "minutes", "people"],
    "big": ["big", "huge", "large", "enormous", "wide", "long"],
    "small": ["small", "little", "tiny", "short"],
    "num": list(NUMBERS),
    "ord": list(ORDINALS),
    "dir": ["over there", "to the left", "to the right", "down that corridor", "up the stairs"],
    "verb": ["wait", "sit", "rest", "stay", "read", "relax"],
    "who": ["the nurse", "your doctor", "a volunteer", "my colleague", "the receptionist"],
    "time": ["today", "soon", "in a moment", "this afternoon", "after lunch"],
    "adj": ["quiet", "busy", "bright", "warm", "calm", "new"],
}

_CLAUSES: list[str] = [
    "{greet}, welcome to the {place}",
    "welcome to our {place}",
    "the {thing} is {dir}",
    "please go {dir}, past the {thing}",
    "you can {verb} here",
    "could you {verb} here for a moment",
    "you will find the {thing} {dir}",
    "it is a {big} {place}",
    "the {thing} is really {big}",
    "this is only a {small} {thing}",
    "there are {num} {things} in the {place}",
    "there are only {num} {things} left",
    "your appointment is on the {ord} floor",
    "it takes about {num} minutes",
    "I am the robot of this {place}",
    "my name is ari and I can help you",
    "{who} will see you {time}",
    "{who} is not here {time}",
    "no, the {thing} is not {dir}",
    "you do not need to {verb}",
    "we have {num} {big} {things}",
    "the {place} is {adj} {time}",
    "thank you for waiting",
    "I will take you to the {thing}",
    "the {thing} is up on the {ord} floor",
    "look at all those {things}",
]
_JOINERS = [", and ", ", but ", " because ", ", so ", ". Then "]


def _fill(template: str, rng: random.Random) -> str:
    return re.sub(r"\{(\w+)\}", lambda m: rng.choice(_SLOTS[m.group(1)]), template)


def make_sentences(n: int, seed: int, max_clauses: int = 3) -> list[str]:
    """``n`` distinct sentences (1..max_clauses clauses), the same for the same seed.

    >>> make_sentences(2, seed=0)[0][0].isupper()
    True
    """
    if n < 1:
        raise ValueError(f"n must be >= 1, got {n}")
    rng = random.Random(seed)
    out: list[str] = []
    seen: set[str] = set()
    for _ in range(100 * n):
        k = rng.choices(range(1, max_clauses + 1), weights=[4, 3, 1][:max_clauses])[0]
        text = _fill(rng.choice(_CLAUSES), rng)
        for _ in range(k - 1):
            text += rng.choice(_JOINERS) + _fill(rng.choice(_CLAUSES), rng)
        text = text[0].upper() + text[1:] + rng.choice([".", ".", "!"] if k == 1 else ["."])
        if text not in seen:
            seen.add(text)
            out.append(text)
            if len(out) == n:
                return out
    raise ValueError(f"could not make {n} distinct sentences; ask for fewer")


def words_of(sentence: str) -> list[str]:
    """Lower-case words of a sentence, punctuation removed, in order."""
    return re.findall(r"[a-z']+", sentence.lower())


def keyword_categories(words: list[str]) -> list[str | None]:
    """The gesture category each word strokes with, or None.

    Existential "there" ("there are", "there is") points nowhere, as with a human speaker.
    """
    out = [KEYWORDS.get(w.lower()) for w in words]
    for i, w in enumerate(words[:-1]):
        if w == "there" and words[i + 1] in ("is", "are", "was", "were"):
            out[i] = None
    return out
