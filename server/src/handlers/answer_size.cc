#include "handlers/answer_size.h"

#include <google/protobuf/descriptor.h>

#include <limits>
#include <memory>

namespace vantage::server::handlers {
namespace {

using google::protobuf::FieldDescriptor;

void FillToTheWidest(google::protobuf::Message* message) {
  const google::protobuf::Reflection* reflection = message->GetReflection();
  const google::protobuf::Descriptor* descriptor = message->GetDescriptor();
  for (int i = 0; i < descriptor->field_count(); ++i) {
    const FieldDescriptor* field = descriptor->field(i);
    if (field->is_repeated()) continue;
    switch (field->cpp_type()) {
      case FieldDescriptor::CPPTYPE_DOUBLE:
        reflection->SetDouble(message, field, 1.0);
        break;
      case FieldDescriptor::CPPTYPE_FLOAT:
        reflection->SetFloat(message, field, 1.0f);
        break;
      case FieldDescriptor::CPPTYPE_INT32:
        reflection->SetInt32(message, field, -1);  // ten bytes as a varint
        break;
      case FieldDescriptor::CPPTYPE_INT64:
        reflection->SetInt64(message, field, -1);
        break;
      case FieldDescriptor::CPPTYPE_UINT32:
        reflection->SetUInt32(message, field, std::numeric_limits<std::uint32_t>::max());
        break;
      case FieldDescriptor::CPPTYPE_UINT64:
        reflection->SetUInt64(message, field, std::numeric_limits<std::uint64_t>::max());
        break;
      case FieldDescriptor::CPPTYPE_BOOL:
        reflection->SetBool(message, field, true);
        break;
      case FieldDescriptor::CPPTYPE_ENUM: {
        const google::protobuf::EnumDescriptor* type = field->enum_type();
        reflection->SetEnum(message, field, type->value(type->value_count() - 1));
        break;
      }
      case FieldDescriptor::CPPTYPE_MESSAGE:
        FillToTheWidest(reflection->MutableMessage(message, field));
        break;
      case FieldDescriptor::CPPTYPE_STRING:
        break;
    }
  }
}

}  // namespace

std::size_t MaxElementBytes(const google::protobuf::Message& prototype) {
  std::unique_ptr<google::protobuf::Message> widest(prototype.New());
  FillToTheWidest(widest.get());
  // A field tag of up to two bytes and a length of up to five.
  return widest->ByteSizeLong() + 7;
}

Status CheckAnswerFits(const std::string& field, std::size_t count, std::size_t element_bytes,
                       std::size_t fixed, std::size_t max_message_bytes) {
  if (fixed + count * element_bytes <= max_message_bytes) return Status::Ok();
  const std::size_t fits =
      max_message_bytes > fixed ? (max_message_bytes - fixed) / element_bytes : 0;
  return Status::ResourceExhausted(
             field + " asks for an answer of up to " + std::to_string(count) + " elements of " +
             std::to_string(element_bytes) + " bytes, more than the server's message limit of " +
             std::to_string(max_message_bytes) + " bytes; at most " + std::to_string(fits) + " fit")
      .WithSubject("server:max_message_bytes");
}

}  // namespace vantage::server::handlers
