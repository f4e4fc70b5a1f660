// One call of any method with raw bytes as its messages (the generic stub), for tests and the
// request fuzzer: what the server answers to bytes a generated stub would never send.
#pragma once

#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include <chrono>
#include <memory>
#include <string>
#include <vector>

namespace vantage::server::test {

struct RawAnswer {
  grpc::Status status;
  std::vector<std::string> messages;
};

// One call of `method` with `requests` as raw messages, whatever the method's kind: the generic
// stub streams both ways, and the server treats the messages as its method's kind does.
inline RawAnswer RawCall(const std::shared_ptr<grpc::Channel>& channel, const std::string& method,
                         const std::vector<std::string>& requests) {
  grpc::GenericStub stub(channel);
  grpc::CompletionQueue queue;
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  RawAnswer answer;
  void* tag = nullptr;
  bool ok = false;
  auto next = [&] { return queue.Next(&tag, &ok) && ok; };
  std::unique_ptr<grpc::GenericClientAsyncReaderWriter> call =
      stub.PrepareCall(&context, "/vantage.v1.ViewPlanner/" + method, &queue);
  call->StartCall(&tag);
  bool open = next();
  for (const std::string& bytes : requests) {
    if (!open) break;
    grpc::Slice slice(bytes);
    grpc::ByteBuffer buffer(&slice, 1);
    call->Write(buffer, &tag);
    open = next();
  }
  if (open) {
    call->WritesDone(&tag);
    open = next();
  }
  while (open) {
    grpc::ByteBuffer received;
    call->Read(&received, &tag);
    if (!next()) break;
    grpc::Slice slice;
    if (!received.DumpToSingleSlice(&slice).ok()) break;
    answer.messages.emplace_back(reinterpret_cast<const char*>(slice.begin()), slice.size());
  }
  call->Finish(&answer.status, &tag);
  queue.Next(&tag, &ok);
  queue.Shutdown();
  while (queue.Next(&tag, &ok)) {
  }
  return answer;
}

}  // namespace vantage::server::test
