"""Readable labels of the shuttle.v1 enums, and back.

The server's outputs that name a state or a kind are proto enums
(ExecuteSummary.stop_reason, .axis_state, Run.state, Binding.limit,
PlanResponse.branch, .mode, Recommendation.kind, ...). The client prints
them, and its run-state filter takes them, as labels: the value's name
without its enum's prefix, lower-cased:

    label(execute_pb2.StopReason, execute_pb2.STOP_REASON_COMPLETED)  -> "completed"
    label(plan_pb2.Limit, plan_pb2.LIMIT_TORQUE_ENVELOPE)              -> "torque_envelope"
    label(runs_pb2.RunState, 0)                                        -> "unspecified"

The prefix follows from the enum type's name (CamelCase -> UPPER_SNAKE +
"_": StopReason -> STOP_REASON_), as protobuf's style guide names values.
"""

import re

_CAMEL_BOUNDARY = re.compile(r"(?<=[a-z0-9])(?=[A-Z])|(?<=[A-Z])(?=[A-Z][a-z])")


def _descriptor(enum):
    """The EnumDescriptor of an EnumTypeWrapper (execute_pb2.StopReason) or
    of an EnumDescriptor itself (a field descriptor's enum_type)."""
    descriptor = getattr(enum, "DESCRIPTOR", enum)
    if not hasattr(descriptor, "values_by_number"):
        raise TypeError(f"{enum!r} is not a protobuf enum type (e.g. execute_pb2.StopReason)")
    return descriptor


def _prefix(enum):
    """The prefix of an enum's value names: its type's name in UPPER_SNAKE
    and "_" (StopReason -> "STOP_REASON_", RecommendationKind ->
    "RECOMMENDATION_KIND_")."""
    return _CAMEL_BOUNDARY.sub("_", _descriptor(enum).name).upper() + "_"


def label(enum, value):
    """The readable label of `value` (an int, as a message's enum field reads)
    of `enum` (an EnumTypeWrapper such as execute_pb2.StopReason, or an
    EnumDescriptor): its name without the enum's prefix, lower-cased
    (STOP_REASON_COMPLETED -> "completed", AXIS_STATE_ESTOPPED ->
    "estopped", the zero value -> "unspecified"). A number the stubs do not
    know (a newer server's value) is returned as its digits ("12")."""
    descriptor = _descriptor(enum)
    known = descriptor.values_by_number.get(int(value))
    if known is None:
        return str(int(value))
    name, prefix = known.name, _prefix(descriptor)
    return (name[len(prefix):] if name.startswith(prefix) else name).lower()


def labels(enum, include_unspecified=False):
    """The labels of an enum's values, in number order; the zero
    ("unspecified") only when asked for."""
    descriptor = _descriptor(enum)
    return [label(descriptor, v.number) for v in sorted(descriptor.values, key=lambda v: v.number)
            if include_unspecified or v.number != 0]


def value_of(enum, text, what=None):
    """The enum value of a label (label's inverse; any case, surrounding
    spaces ignored; the zero value's "unspecified" is not taken). ValueError
    naming the valid labels for anything else; `what` (e.g. "state") names
    the option in that message."""
    descriptor = _descriptor(enum)
    wanted = str(text).strip().lower()
    for value in descriptor.values:
        if value.number != 0 and label(descriptor, value.number) == wanted:
            return value.number
    raise ValueError(f"{what or descriptor.name} '{text}': expected one of "
                     f"{', '.join(labels(descriptor))}")
