// Errors a program can read (AIP-193): the google.rpc details a status carries beside its message.
#pragma once

#include <google/protobuf/descriptor.h>

#include <optional>
#include <string>
#include <string_view>

#include "google/rpc/status.pb.h"
#include "vantage/status.h"

namespace vantage::wire {

// The field of `request` that a message about it names, as a path ("sensor_pose.orientation",
// "robot_states[2]"): the message's first word when it is a path into the request's fields, or the
// one path in the request that ends with that word ("resolution" -> "config.model.resolution").
// Nothing when the message names no field of the request.
std::optional<std::string> FieldPathIn(std::string_view message,
                                       const google::protobuf::Descriptor& request);

// The google.rpc.Status for a non-OK status of a call whose request is of type `request` (null
// when unknown): its code and message, and for INVALID_ARGUMENT a google.rpc.BadRequest with the
// field's path when the message names one; for RESOURCE_EXHAUSTED a google.rpc.QuotaFailure with
// the status's subject ("server" when it has none).
google::rpc::Status DetailsOf(const Status& status, const std::string& message,
                              const google::protobuf::Descriptor* request);

}  // namespace vantage::wire
