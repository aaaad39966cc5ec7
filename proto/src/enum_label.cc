// Enum labels: the value's name less the UPPER_SNAKE type-name prefix.
#include "shuttle/wire/enum_label.h"

#include <cctype>

namespace shuttle::wire {
namespace {

// "StopReason" -> "STOP_REASON_".
std::string PrefixOf(const google::protobuf::EnumDescriptor* type) {
  std::string prefix;
  const std::string& name = type->name();
  for (size_t i = 0; i < name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if (std::isupper(c) && i > 0) prefix += '_';
    prefix += static_cast<char>(std::toupper(c));
  }
  return prefix + "_";
}

std::string LabelOf(const google::protobuf::EnumDescriptor* type, const std::string& value_name) {
  const std::string prefix = PrefixOf(type);
  std::string label =
      value_name.compare(0, prefix.size(), prefix) == 0 ? value_name.substr(prefix.size())
                                                         : value_name;
  for (char& c : label) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return label;
}

}  // namespace

std::string EnumLabel(const google::protobuf::EnumDescriptor* type, int number) {
  const google::protobuf::EnumValueDescriptor* value = type->FindValueByNumber(number);
  if (value == nullptr) return "unknown(" + std::to_string(number) + ")";
  return LabelOf(type, value->name());
}

const google::protobuf::EnumValueDescriptor* EnumValueOfLabel(
    const google::protobuf::EnumDescriptor* type, const std::string& label) {
  for (int i = 0; i < type->value_count(); ++i) {
    if (LabelOf(type, type->value(i)->name()) == label) return type->value(i);
  }
  return nullptr;
}

std::string EnumLabels(const google::protobuf::EnumDescriptor* type) {
  std::string out;
  for (int i = 0; i < type->value_count(); ++i) {
    if (type->value(i)->number() == 0) continue;
    if (!out.empty()) out += ", ";
    out += LabelOf(type, type->value(i)->name());
  }
  return out;
}

}  // namespace shuttle::wire
