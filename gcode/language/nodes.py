"""The values of a compiled line as closures: constants (folded where an expression is made
of them), LinuxCNC's checks on a value read (a finite number) and on a parameter number, and
the binary operations, each raising a :class:`~subtraj.gcode.language.items.LineError` at the
column of what failed (found only then: errors are rare)."""

from __future__ import annotations

from subtraj.gcode.language.expressions import BINARY, Refusal, Value, binary, checked
from subtraj.gcode.language.items import LineError, Node, Scope, integer
from subtraj.gcode.language.text import LineText

__all__ = ["const", "constant_of", "checked_value", "binary_node", "index_of", "checked_index",
           "setting_index", "label_of", "MAX_PARAMETER"]

#: Numbered parameters are 1 .. MAX_PARAMETER - 1.
MAX_PARAMETER = 5602


def const(value: float) -> Node:
    """A constant node (its value readable: :func:`constant_of`)."""
    def fixed(scope: Scope) -> Value:
        return value
    fixed.value = value  # type: ignore[attr-defined]
    return fixed


def constant_of(node: Node) -> float | None:
    """The value of a constant node (None: not a constant)."""
    return getattr(node, "value", None)


def checked_value(node: Node, line: LineText, at: int) -> Node:
    """``node`` as LinuxCNC reads a value: it must be a finite number."""
    constant = constant_of(node)
    if constant is not None:  # a constant expression is folded
        try:
            return const(checked(constant))  # type: ignore[arg-type]
        except Refusal as refusal:
            raise LineError(line.col(at), str(refusal)) from None

    def read(scope: Scope) -> Value:
        try:
            return checked(node(scope))
        except Refusal as refusal:
            raise LineError(line.col(at), str(refusal)) from None
    return read


def binary_node(name: str, left: Node, right: Node, line: LineText, at: int) -> Node:
    operation = BINARY[name][1]
    a, b = constant_of(left), constant_of(right)
    if a is not None and b is not None:
        try:
            return const(operation(a, b))
        except Refusal as refusal:
            raise LineError(line.col(at), str(refusal)) from None

    def apply(scope: Scope) -> Value:
        x, y = left(scope), right(scope)
        try:
            if x is None or y is None:
                return binary(name, x, y)
            return operation(x, y)
        except Refusal as refusal:
            raise LineError(line.col(at), str(refusal)) from None
    return apply


def index_of(value: Value, line: LineText, at: int) -> int | None:
    if value is None:
        return None
    whole = integer(value)
    if whole is None:
        raise LineError(line.col(at), "non integer value for integer")
    return whole


def checked_index(value: float | int, line: LineText, at: int) -> int:
    whole = index_of(float(value), line, at)
    assert whole is not None
    if not 1 <= whole < MAX_PARAMETER:
        raise LineError(line.col(at), "parameter number out of range")
    return whole


def setting_index(index: Node, line: LineText, at: int) -> Node:
    """The target of ``#[expr] = ...``, evaluated as the line is read."""
    def target(scope: Scope) -> Value:
        which = index_of(index(scope), line, at)
        if which is None:
            raise LineError(line.col(at), "a parameter number only the machine knows: "
                            "subtraj cannot tell which parameter this sets")
        return float(checked_index(which, line, at))
    return target


def label_of(node: Node, line: LineText, at: int) -> str | Node:
    """An O-word number: a str, or a node giving it (``o[#1]``)."""
    constant = constant_of(node)
    if constant is not None:
        return str(index_of(constant, line, at))

    def label(scope: Scope) -> Value:
        return node(scope)
    return label


