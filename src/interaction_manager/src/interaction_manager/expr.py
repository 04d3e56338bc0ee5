"""Safe expressions for guards and templates of Petri-net plans.

Guards (``guard: "present(target) and distance(target) < 2.5"``) and templates
(``text: "Hello ${target}!"``) are Python expressions restricted to a whitelist of syntax:
names, constants, attribute and subscript access on dicts, comparisons, ``and/or/not``,
arithmetic, ``in``, conditional expressions and calls of registered functions. They are parsed
and checked once, at plan load (a typo is a load error naming the plan and the transition), and
evaluated against a knowledge base at run time, never with ``eval``.

Example:
    >>> e = Expression.parse("distance(target) < limit", {"target", "limit"}, {"distance"})
    >>> e.evaluate({"target": "p1", "limit": 2.0}, {"distance": lambda pid: 1.5})
    True
"""

from __future__ import annotations

import ast
import operator
import re
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any


class ExpressionError(ValueError):
    """A malformed or unsafe expression (load time) or one that cannot be evaluated (run time)."""


_BINOPS: dict[type, Callable[[Any, Any], Any]] = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.Mod: operator.mod,
}
_CMPOPS: dict[type, Callable[[Any, Any], bool]] = {
    ast.Eq: operator.eq,
    ast.NotEq: operator.ne,
    ast.Lt: operator.lt,
    ast.LtE: operator.le,
    ast.Gt: operator.gt,
    ast.GtE: operator.ge,
    ast.In: lambda a, b: a in b,
    ast.NotIn: lambda a, b: a not in b,
    ast.Is: operator.is_,
    ast.IsNot: operator.is_not,
}
_ALLOWED = (
    ast.Expression, ast.Name, ast.Load, ast.Constant, ast.Attribute, ast.Subscript, ast.Compare,
    ast.BoolOp, ast.And, ast.Or, ast.UnaryOp, ast.Not, ast.USub, ast.BinOp, ast.IfExp, ast.Call,
    ast.List, ast.Tuple, *_BINOPS, *_CMPOPS,
)  # fmt: skip


@dataclass(frozen=True)
class Expression:
    """A parsed, checked expression. ``names``: the knowledge-base names it reads."""

    source: str
    tree: ast.Expression
    names: frozenset[str]

    @classmethod
    def parse(cls, source: str, known_names: Iterable[str], functions: Iterable[str]) -> Expression:
        """Parse ``source``; ExpressionError on syntax outside the whitelist or unknown names."""
        if not isinstance(source, str) or not source.strip():
            raise ExpressionError(f"expected a non-empty expression string, got {source!r}")
        try:
            tree = ast.parse(source.strip(), mode="eval")
        except SyntaxError as err:
            raise ExpressionError(f"syntax error in {source!r} at column {err.offset}") from None
        known, funcs = set(known_names), set(functions)
        names: set[str] = set()
        for node in ast.walk(tree):
            if not isinstance(node, _ALLOWED):
                raise ExpressionError(f"{type(node).__name__} is not allowed in {source!r}")
            if isinstance(node, ast.Call):
                if not isinstance(node.func, ast.Name) or node.func.id not in funcs:
                    name = getattr(node.func, "id", ast.unparse(node.func))
                    raise ExpressionError(
                        f"unknown function {name!r} in {source!r}; "
                        f"known: {', '.join(sorted(funcs))}"
                    )
                if node.keywords:
                    raise ExpressionError(f"keyword arguments are not allowed in {source!r}")
            elif isinstance(node, ast.Attribute) and node.attr.startswith("_"):
                raise ExpressionError(f"private attribute {node.attr!r} in {source!r}")
            elif isinstance(node, ast.Name) and node.id not in funcs:
                if node.id not in known | {"True", "False", "None"}:
                    raise ExpressionError(
                        f"unknown name {node.id!r} in {source!r}; known: {', '.join(sorted(known))}"
                    )
                names.add(node.id)
        return cls(source.strip(), tree, frozenset(names))

    def evaluate(self, env: Mapping[str, Any], functions: Mapping[str, Callable[..., Any]]) -> Any:
        """Value of the expression; ExpressionError (with the source) if it cannot be computed."""
        try:
            return _eval(self.tree.body, env, functions)
        except ExpressionError:
            raise
        except Exception as err:  # noqa: BLE001 - any failure of a user expression is reported
            raise ExpressionError(f"cannot evaluate {self.source!r}: {err}") from None


def _eval(node: ast.AST, env: Mapping[str, Any], fns: Mapping[str, Callable[..., Any]]) -> Any:
    if isinstance(node, ast.Constant):
        return node.value
    if isinstance(node, ast.Name):
        if node.id in ("True", "False", "None"):
            return {"True": True, "False": False, "None": None}[node.id]
        if node.id not in env:
            raise ExpressionError(f"{node.id!r} is not in the knowledge base")
        return env[node.id]
    if isinstance(node, ast.Attribute):  # dict access with dots: event.person
        base = _eval(node.value, env, fns)
        if isinstance(base, Mapping):
            return base.get(node.attr)
        return getattr(base, node.attr)
    if isinstance(node, ast.Subscript):
        base = _eval(node.value, env, fns)
        key = _eval(node.slice, env, fns)
        return base.get(key) if isinstance(base, Mapping) else base[key]
    if isinstance(node, ast.BoolOp):
        values = (_eval(v, env, fns) for v in node.values)
        return all(values) if isinstance(node.op, ast.And) else any(values)
    if isinstance(node, ast.UnaryOp):
        value = _eval(node.operand, env, fns)
        return (not value) if isinstance(node.op, ast.Not) else -value
    if isinstance(node, ast.BinOp):
        return _BINOPS[type(node.op)](_eval(node.left, env, fns), _eval(node.right, env, fns))
    if isinstance(node, ast.Compare):
        left = _eval(node.left, env, fns)
        for op, comp in zip(node.ops, node.comparators, strict=True):
            right = _eval(comp, env, fns)
            if not _CMPOPS[type(op)](left, right):
                return False
            left = right
        return True
    if isinstance(node, ast.IfExp):
        test = _eval(node.test, env, fns)
        return _eval(node.body if test else node.orelse, env, fns)
    if isinstance(node, ast.Call):
        return fns[node.func.id](*(_eval(a, env, fns) for a in node.args))  # type: ignore[attr-defined]
    if isinstance(node, (ast.List, ast.Tuple)):
        return [_eval(e, env, fns) for e in node.elts]
    raise ExpressionError(f"cannot evaluate {ast.unparse(node)!r}")


_TEMPLATE = re.compile(r"\$\{([^}]*)\}")


@dataclass(frozen=True)
class Template:
    """A value with ``${expr}`` parts. A string that is exactly one ``${expr}`` keeps its type."""

    source: Any
    parts: tuple[Expression, ...]

    @classmethod
    def parse(cls, value: Any, known_names: Iterable[str], functions: Iterable[str]) -> Template:
        """Check every ``${...}`` of a string, or recursively of a list/dict value."""
        known, funcs = set(known_names), set(functions)
        parts: list[Expression] = []
        for text in _strings(value):
            parts += [Expression.parse(m, known, funcs) for m in _TEMPLATE.findall(text)]
        return cls(value, tuple(parts))

    @property
    def names(self) -> frozenset[str]:
        return frozenset().union(*(p.names for p in self.parts))

    def render(self, env: Mapping[str, Any], functions: Mapping[str, Callable[..., Any]]) -> Any:
        """The value with every ``${expr}`` replaced by its value in ``env``."""
        return _render(self.source, env, functions)


def _strings(value: Any) -> Iterable[str]:
    if isinstance(value, str):
        yield value
    elif isinstance(value, Mapping):
        for v in value.values():
            yield from _strings(v)
    elif isinstance(value, (list, tuple)):
        for v in value:
            yield from _strings(v)


def _render(value: Any, env: Mapping[str, Any], fns: Mapping[str, Callable[..., Any]]) -> Any:
    if isinstance(value, str):
        whole = _TEMPLATE.fullmatch(value)
        if whole:
            return Expression.parse(whole.group(1), env.keys(), fns.keys()).evaluate(env, fns)
        return _TEMPLATE.sub(
            lambda m: str(Expression.parse(m.group(1), env.keys(), fns.keys()).evaluate(env, fns)),
            value,
        )
    if isinstance(value, Mapping):
        return {k: _render(v, env, fns) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_render(v, env, fns) for v in value]
    return value
