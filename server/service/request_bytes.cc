// Sizes, parsing and enum checks of raw requests.
#include "shuttle/server/service/request_bytes.h"

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "grpcpp/support/proto_buffer_reader.h"
#include "grpcpp/support/proto_buffer_writer.h"
#include "shuttle/base/field_error.h"

namespace shuttle::server {

absl::Status CheckRequestSize(const grpc::ByteBuffer& request, const RequestBound& bound) {
  const size_t bytes = request.Length();
  if (bytes <= bound.max_bytes) return absl::OkStatus();
  return base::InvalidField(
      "", absl::StrCat(bytes, " bytes"),
      absl::StrCat("a ", bound.method, " request holds at most ", bound.max_bytes,
                   " bytes (every list and text at its bound); nothing was read"));
}

absl::Status ParseRequest(const grpc::ByteBuffer& request, google::protobuf::Message& out) {
  grpc::ByteBuffer copy(request);  // shares the slices; the reader consumes its buffer
  grpc::ProtoBufferReader reader(&copy);
  if (!out.ParseFromZeroCopyStream(&reader)) {
    return absl::InvalidArgumentError(absl::StrCat("the request is not a valid ",
                                                   out.GetDescriptor()->full_name(), " message"));
  }
  return CheckEnumValues(out);
}

namespace {

absl::Status CheckEnumsUnder(const google::protobuf::Message& message, const std::string& prefix) {
  using google::protobuf::FieldDescriptor;
  const google::protobuf::Reflection& reflection = *message.GetReflection();
  std::vector<const FieldDescriptor*> fields;
  reflection.ListFields(message, &fields);
  for (const FieldDescriptor* field : fields) {
    const std::string path = prefix.empty() ? field->name() : absl::StrCat(prefix, ".", field->name());
    if (field->cpp_type() == FieldDescriptor::CPPTYPE_ENUM) {
      const auto known = [&](int value) { return field->enum_type()->FindValueByNumber(value) != nullptr; };
      const auto refuse = [&](const std::string& at, int value) {
        return base::InvalidField(at, value,
                                  absl::StrCat("not a ", field->enum_type()->name(),
                                               " value this server knows"));
      };
      if (field->is_repeated()) {
        for (int i = 0; i < reflection.FieldSize(message, field); ++i) {
          const int value = reflection.GetRepeatedEnumValue(message, field, i);
          if (!known(value)) return refuse(absl::StrCat(path, "[", i, "]"), value);
        }
      } else {
        const int value = reflection.GetEnumValue(message, field);
        if (!known(value)) return refuse(path, value);
      }
    } else if (field->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
      if (field->is_map()) continue;  // no enum maps in the contract
      if (field->is_repeated()) {
        for (int i = 0; i < reflection.FieldSize(message, field); ++i) {
          if (absl::Status s = CheckEnumsUnder(reflection.GetRepeatedMessage(message, field, i),
                                               absl::StrCat(path, "[", i, "]"));
              !s.ok()) {
            return s;
          }
        }
      } else if (absl::Status s = CheckEnumsUnder(reflection.GetMessage(message, field), path);
                 !s.ok()) {
        return s;
      }
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status CheckEnumValues(const google::protobuf::Message& message) {
  return CheckEnumsUnder(message, "");
}

grpc::ByteBuffer ToByteBuffer(const google::protobuf::Message& message) {
  grpc::ByteBuffer buffer;
  grpc::ProtoBufferWriter writer(&buffer, grpc::kProtoBufferWriterMaxBufferLength,
                                 static_cast<int>(message.ByteSizeLong()));
  message.SerializeToZeroCopyStream(&writer);
  return buffer;
}

}  // namespace shuttle::server
