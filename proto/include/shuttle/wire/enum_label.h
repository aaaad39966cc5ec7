// Readable labels of the wire's enums, for text output and messages: a
// value's name without its enum's prefix, lower-cased
// (STOP_REASON_COMPLETED -> "completed", AXIS_STATE_ESTOPPED -> "estopped",
// LIMIT_TORQUE_ENVELOPE -> "torque_envelope"). The prefix is the enum
// type's name in UPPER_SNAKE, as the proto style guide has every value
// start. The server's messages and shuttlectl's text both use it.
#pragma once

#include <string>

#include "google/protobuf/descriptor.h"
#include "google/protobuf/generated_enum_reflection.h"

namespace shuttle::wire {

// The label of `number` in `type`; "unknown(<number>)" for a number the
// enum does not have.
std::string EnumLabel(const google::protobuf::EnumDescriptor* type, int number);

// The value of `label` in `type` (EnumLabel's inverse, UNSPECIFIED
// included), or nullptr.
const google::protobuf::EnumValueDescriptor* EnumValueOfLabel(
    const google::protobuf::EnumDescriptor* type, const std::string& label);

// The labels of every value of `type` but UNSPECIFIED, comma-separated.
std::string EnumLabels(const google::protobuf::EnumDescriptor* type);

template <typename E>
std::string EnumLabel(E value) {
  return EnumLabel(google::protobuf::GetEnumDescriptor<E>(), static_cast<int>(value));
}

}  // namespace shuttle::wire
