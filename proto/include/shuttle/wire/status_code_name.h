// The canonical name of a gRPC status code ("INVALID_ARGUMENT"), as the
// CLI prints it and the server's metrics label it.
#pragma once

#include "grpcpp/support/status.h"

namespace shuttle::wire {

// "UNKNOWN_CODE" for a number that is no gRPC code.
const char* StatusCodeName(grpc::StatusCode code);

}  // namespace shuttle::wire
